#pragma once
// The motion constraints a path must satisfy besides collision freedom (docs/semantics.md).

#include <array>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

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
  /// The vehicle model (docs/semantics.md "Vehicle dynamics"): false = a disc that may change its
  /// velocity at once (the paper's setting); true = CommonRoad's point-mass model: a state at every
  /// time step, constant acceleration between them with |a| <= max_accel, |v| <= max_speed at every
  /// instant, the path starting at the problem's initial velocity and arriving at the goal's speed and
  /// orientation as the vehicle's state there; the body is the vehicle_length x vehicle_width
  /// rectangle heading along the velocity (radius is its covering disc for collisions).
  bool point_mass = false;
  /// With point_mass: CommonRoad's vehicle type the limits and body come from (1, 2, 3); else 0.
  int vehicle_type = 0;
  /// With point_mass: the friction circle's radius [map units per time step^2] (a [m/s^2] * dt^2).
  double max_accel = 0.0;
  /// With point_mass: the body's length (along the heading) and width [map units].
  double vehicle_length = 0.0;
  double vehicle_width = 0.0;

  bool operator==(const Constraints&) const = default;
};

/// One field of Constraints as a result file records it (its `constraints` object): the JSON key and
/// the member, a number in [0, max] (`range`: how a message words a bounded one) or a flag. The
/// writer, the reader and their tests iterate this table, so that a field is named once.
struct ConstraintField {
  std::string_view key;
  double Constraints::*number = nullptr;
  bool Constraints::*flag = nullptr;
  double max = 1e300;
  std::string_view range = "";
};
inline constexpr std::array<ConstraintField, 17> kConstraintFields{{
    {"radius", &Constraints::radius},
    {"clearance", &Constraints::clearance},
    {"max_speed", &Constraints::max_speed},  // [map units per time step]; the writer adds max_speed_mps
    {"road_keeping", nullptr, &Constraints::road_keeping},
    {"keep_in_bounds", nullptr, &Constraints::keep_in_bounds},
    {"lane_direction", nullptr, &Constraints::lane_direction},
    {"lane_angle_deg", &Constraints::lane_angle_deg, nullptr, 180.0, "an angle in [0, 180] degrees"},
    {"opposite_lanes", nullptr, &Constraints::opposite_lanes},
    {"speed_limits", nullptr, &Constraints::speed_limits},
    {"traffic_lights", nullptr, &Constraints::traffic_lights},
    {"stop_at_yellow", nullptr, &Constraints::stop_at_yellow},
    {"goal_velocity", nullptr, &Constraints::goal_velocity},
    {"goal_orientation", nullptr, &Constraints::goal_orientation},
    {"point_mass", nullptr, &Constraints::point_mass},  // the writer adds vehicle_type
    {"max_accel", &Constraints::max_accel},             // [map units per step^2]; the writer adds max_accel_mps2
    {"vehicle_length", &Constraints::vehicle_length},
    {"vehicle_width", &Constraints::vehicle_width},
}};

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

/// What a path is judged under, in one line: "radius 0.5, clearance 0, max speed 0.4 [map units per
/// step], road keeping, traffic rules: lane direction, goal velocity" (what `validate` prints).
inline std::string constraints_text(const Constraints& c) {
  const auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.9g", v);
    return std::string(b);
  };
  std::string out = "radius " + num(c.radius) + ", clearance " + num(c.clearance) + ", max speed " +
                    (c.max_speed > 0.0 ? num(c.max_speed) + " [map units per step]" : std::string("unlimited"));
  out += c.road_keeping ? ", road keeping" : ", off road";
  const std::string rules = traffic_rules_text(c);
  out += ", traffic rules: " + (rules.empty() ? std::string("none") : rules);
  if (c.lane_direction) {
    out += " (lane angle " + num(c.lane_angle_deg) + " deg";
    out += c.opposite_lanes ? ", opposite lanes allowed)" : ")";
  }
  if (c.traffic_lights && c.stop_at_yellow) out += " (stop at yellow)";
  if (c.point_mass)
    out += ", vehicle: point mass, type " + std::to_string(c.vehicle_type) + " (" + num(c.vehicle_length) + " x " +
           num(c.vehicle_width) + ", max accel " + num(c.max_accel) + " [map units per step^2])";
  return out;
}

/// The ways `given` asks less of a path than `required` does, each as "radius 0 < 2.31" or "road
/// keeping off"; empty when `given` is at least as strict in every respect (a larger radius or
/// clearance, a lower speed limit, every rule on that `required` has on, a narrower lane angle, no
/// opposite-lane driving that `required` forbids). How `validate` decides whether to trust the
/// constraints a result records (docs/semantics.md, "Which constraints a result is judged under").
inline std::vector<std::string> weaker_than(const Constraints& given, const Constraints& required) {
  std::vector<std::string> out;
  const auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.9g", v);
    return std::string(b);
  };
  const auto less = [&](double g, double r, const char* name, const char* unit) {
    if (g < r) out.push_back(std::string(name) + " " + num(g) + " < " + num(r) + unit);
  };
  less(given.radius, required.radius, "radius", "");
  less(given.clearance, required.clearance, "clearance", "");
  if (required.max_speed > 0.0 && !(given.max_speed > 0.0 && given.max_speed <= required.max_speed))
    out.push_back("max speed " + (given.max_speed > 0.0 ? num(given.max_speed) : std::string("unlimited")) + " > " +
                  num(required.max_speed) + " [map units per step]");
  const auto rule = [&](bool g, bool r, const char* name) {
    if (r && !g) out.push_back(std::string(name) + " off");
  };
  rule(given.road_keeping, required.road_keeping, "road keeping");
  rule(given.keep_in_bounds, required.keep_in_bounds, "keep in bounds");
  rule(given.lane_direction, required.lane_direction, "lane direction");
  if (required.lane_direction && given.lane_direction) {
    if (given.lane_angle_deg > required.lane_angle_deg)
      out.push_back("lane angle " + num(given.lane_angle_deg) + " > " + num(required.lane_angle_deg) + " [deg]");
    if (given.opposite_lanes && !required.opposite_lanes) out.push_back("opposite lanes allowed");
  }
  rule(given.speed_limits, required.speed_limits, "speed limits");
  rule(given.traffic_lights, required.traffic_lights, "traffic lights");
  if (required.traffic_lights && given.traffic_lights)
    rule(given.stop_at_yellow, required.stop_at_yellow, "stop at yellow");
  rule(given.goal_velocity, required.goal_velocity, "goal velocity");
  rule(given.goal_orientation, required.goal_orientation, "goal orientation");
  rule(given.point_mass, required.point_mass, "vehicle dynamics");
  if (required.point_mass && given.point_mass) {
    if (given.max_accel > required.max_accel)
      out.push_back("max accel " + num(given.max_accel) + " > " + num(required.max_accel) + " [map units per step^2]");
    less(given.vehicle_length, required.vehicle_length, "vehicle length", "");
    less(given.vehicle_width, required.vehicle_width, "vehicle width", "");
  }
  return out;
}

}  // namespace mortonplan
