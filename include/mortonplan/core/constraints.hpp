#pragma once
// The motion constraints a path must satisfy besides collision freedom (docs/semantics.md).

#include <string>

namespace mortonplan {

struct Constraints {
  /// Vehicle disc radius [map units]; 0 = a point.
  double radius = 0.0;
  /// Safety margin [map units]: at every instant the disc stays more than this far from every
  /// obstacle that exists then (docs/semantics.md); 0 = none. Checked as a disc of radius
  /// radius + clearance.
  double clearance = 0.0;
  /// Maximum planar speed [map units per time step]; 0 = unlimited. The CLI takes
  /// [map units per second] and multiplies by Scenario::dt.
  double max_speed = 0.0;
  /// The vehicle's centre stays inside the union of lanelet polygons.
  bool road_keeping = false;
  /// The vehicle's centre stays inside Scenario::bounds when the scenario has them.
  bool keep_in_bounds = true;
  /// On a lanelet, every motion's planar direction is within lane_angle_deg of the lanelet's
  /// direction there (the lane-direction rule, docs/semantics.md "Traffic rules").
  bool lane_direction = false;
  /// The allowed angle of the lane-direction rule [deg], in [0, 180].
  double lane_angle_deg = 90.0;
  /// With lane_direction: a lanelet that has an opposite-direction neighbour may be driven both ways.
  bool opposite_lanes = false;
  /// On a lanelet with a posted speed limit (its speed-limit signs, 2018b's speedLimit), every
  /// motion's planar speed is within it (docs/semantics.md "Traffic rules"); combined with max_speed.
  bool speed_limits = false;
  /// While a light binds (red, red-and-yellow; yellow with stop_at_yellow), the disc does not touch
  /// the stop line of a lanelet that refers to it (docs/semantics.md "Traffic rules").
  bool traffic_lights = false;
  /// With traffic_lights: yellow binds too.
  bool stop_at_yellow = false;
  /// A path arrives at a goal with a velocity interval at a speed in it: its last motion's planar
  /// speed (docs/semantics.md "Goal speed and heading").
  bool goal_velocity = false;
  /// A path arrives at a goal with an orientation interval at a heading in it: the direction of its
  /// last motion that moves in the plane (the initial orientation when none does).
  bool goal_orientation = false;

  bool operator==(const Constraints&) const = default;
};

/// The traffic rules that are on, in the order of docs/semantics.md ("lane direction, speed limits,
/// traffic lights, goal velocity, goal orientation"); "" for none. What messages and summaries name.
inline std::string traffic_rules_text(const Constraints& c) {
  std::string out;
  const auto add = [&](bool on, const char* name) {
    if (on) out += (out.empty() ? "" : ", ") + std::string(name);
  };
  add(c.lane_direction, "lane direction");
  add(c.speed_limits, "speed limits");
  add(c.traffic_lights, "traffic lights");
  add(c.goal_velocity, "goal velocity");
  add(c.goal_orientation, "goal orientation");
  return out;
}

}  // namespace mortonplan
