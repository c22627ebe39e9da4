#include "mortonplan/service/constraint_options.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "mortonplan/core/error.hpp"
#include "mortonplan/core/params.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/core/vehicle.hpp"

namespace mortonplan {
namespace {

using O = ConstraintOptions;
constexpr std::string_view kConstraints = "Constraints";
constexpr std::string_view kRules = "Traffic rules";

constexpr std::string_view kVehicle = "Vehicle";

constexpr std::array<ConstraintOptionSpec, 16> kSpecs{{
    {"radius", kConstraints, "vehicle disc radius [map units], >= 0 (default 0: a point)", &O::radius, nullptr},
    {"clearance", kConstraints,
     "safety margin [map units], >= 0: the disc stays more than this far from every obstacle (default 0)",
     &O::clearance, nullptr},
    {"max-speed", kConstraints,
     "maximum planar speed [map units per second], >= 0; converted with the scenario's dt (default 0: unlimited)",
     &O::max_speed_mps, nullptr},
    {"off-road", kConstraints, "turn road keeping off (default: on when the scenario has lanelets)", nullptr,
     &O::off_road},
    {"ignore-lane-direction", kRules,
     "turn the lane-direction rule off (default: on for a road network, i.e. a scenario with lanelets that is not "
     "synthetic; docs/semantics.md, \"Traffic rules\")",
     nullptr, &O::ignore_lane_direction},
    {"lane-angle", kRules, "the lane-direction rule's allowed angle [deg], 0..180 (default 90)", &O::lane_angle_deg,
     nullptr, 180.0},
    {"opposite-lanes", kRules, "a lanelet with an opposite-direction neighbour may be driven both ways (overtaking)",
     nullptr, &O::opposite_lanes},
    {"ignore-speed-limits", kRules, "turn the lanelets' posted speed limits off (default: on when a lanelet has one)",
     nullptr, &O::ignore_speed_limits},
    {"ignore-traffic-lights", kRules,
     "turn the traffic lights off (default: on when a lanelet refers to one: its stop line is an obstacle while the "
     "light shows red or red-and-yellow)",
     nullptr, &O::ignore_traffic_lights},
    {"stop-at-yellow", kRules, "a traffic light's yellow binds like its red", nullptr, &O::stop_at_yellow},
    {"ignore-goal-velocity", kRules,
     "do not ask the last motion's speed to lie in the goal's velocity interval (default: asked when the goal has "
     "one)",
     nullptr, &O::ignore_goal_velocity},
    {"ignore-goal-orientation", kRules,
     "do not ask the arrival's heading to lie in the goal's orientation interval (default: asked when the goal has "
     "one)",
     nullptr, &O::ignore_goal_orientation},
    {"ignore-traffic-rules", kRules,
     "turn every traffic rule off: the paper's setting (space, time and obstacles only)", nullptr,
     &O::ignore_traffic_rules},
    {"vehicle", kVehicle,
     "the vehicle model: pm (CommonRoad's point mass: |a| <= a_max, |v| <= v_max, the type's rectangle; "
     "docs/semantics.md, \"Vehicle dynamics\") or none (a disc that changes velocity at once) (default: pm, type 1, "
     "on a real CommonRoad scenario; none on a synthetic one)",
     nullptr, nullptr, 1e300, &O::vehicle, "pm|none"},
    {"vehicle-type", kVehicle,
     "CommonRoad's vehicle type of the point-mass model: 1 (Ford Escort, 4.298 x 1.674 m, v_max 45.8 m/s), 2 (BMW "
     "320i, 4.508 x 1.610 m, 50.8 m/s), 3 (VW Vanagon, 4.569 x 1.844 m, 41.7 m/s); a_max 11.5 m/s^2 each (default 1)",
     &O::vehicle_type, nullptr, 3.0, nullptr, "", 1.0},
    {"max-accel", kVehicle,
     "the point-mass model's a_max [map units per second^2], > 0 (default: the vehicle type's, 11.5)",
     &O::max_accel_mps2, nullptr},
}};

bool parse_flag_bool(std::string_view text, std::string_view flag) {
  if (text == "1" || text == "true" || text == "on") return true;
  if (text == "0" || text == "false" || text == "off") return false;
  throw InputError("--" + std::string(flag) + ": expected true or false, got '" + std::string(text) + "'");
}

/// `text` when it is one of the spec's choices; else InputError "--vehicle: expected one of pm|none, got 'x'".
std::string choice_value(const ConstraintOptionSpec& s, std::string_view text) {
  for (std::string_view rest = s.choices; !rest.empty();) {
    const std::size_t bar = rest.find('|');
    if (rest.substr(0, bar) == text) return std::string(text);
    rest = bar == std::string_view::npos ? std::string_view() : rest.substr(bar + 1);
  }
  throw InputError("--" + std::string(s.name) + ": expected one of " + std::string(s.choices) + ", got '" +
                   std::string(text) + "'");
}

/// The vehicle options applied to `c`: the model, the type, a_max.
Constraints apply_vehicle_options(Constraints c, const Scenario& scenario, const ConstraintOptions& options) {
  if (options.vehicle && *options.vehicle == "none") c = without_vehicle(c);
  int type = c.point_mass ? c.vehicle_type : 1;
  if (options.vehicle_type) {
    const double t = *options.vehicle_type;
    if (!(t == 1.0 || t == 2.0 || t == 3.0))
      throw InputError("--vehicle-type: expected 1, 2 or 3 (CommonRoad's vehicle types), got " + format_general(t, 17));
    if (!c.point_mass && !(options.vehicle && *options.vehicle == "pm"))
      throw InputError("--vehicle-type: only with the point-mass model (--vehicle pm)");
    type = static_cast<int>(t);
  }
  if ((options.vehicle && *options.vehicle == "pm") || options.vehicle_type)
    c = with_vehicle_type(c, *vehicle_type(type), scenario.dt);
  if (options.max_accel_mps2) {
    const double a = *options.max_accel_mps2;
    if (!c.point_mass) throw InputError("--max-accel: only with the point-mass model (--vehicle pm)");
    if (!std::isfinite(a) || a <= 0) throw InputError("--max-accel: expected a finite number > 0");
    c.max_accel = a * scenario.dt * scenario.dt;
  }
  return c;
}

}  // namespace

std::span<const ConstraintOptionSpec> constraint_option_specs() { return kSpecs; }

bool is_constraint_option(std::string_view name) {
  return std::any_of(kSpecs.begin(), kSpecs.end(), [&](const ConstraintOptionSpec& s) { return s.name == name; });
}

const std::vector<std::string>& constraint_option_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const ConstraintOptionSpec& s : kSpecs) out.emplace_back(s.name);
    return out;
  }();
  return names;
}

void set_constraint_option(ConstraintOptions& options, std::string_view name, std::string_view text) {
  for (const ConstraintOptionSpec& s : kSpecs) {
    if (s.name != name) continue;
    if (s.number)
      options.*s.number = parse_real_in(text, "--" + std::string(name), s.min, s.max);
    else if (s.choice)
      options.*s.choice = choice_value(s, text);
    else
      options.*s.flag = parse_flag_bool(text, name);
    return;
  }
  throw InputError("--" + std::string(name) + ": not a constraint option");
}

std::vector<std::string> constraint_option_args(const ConstraintOptions& options) {
  std::vector<std::string> args;
  for (const ConstraintOptionSpec& s : kSpecs) {
    if (s.number && options.*s.number) {
      args.push_back("--" + std::string(s.name));
      args.push_back(format_general(*(options.*s.number), 17));  // reads back as the same double
    } else if (s.flag && options.*s.flag) {
      args.push_back("--" + std::string(s.name));
    } else if (s.choice && options.*s.choice) {
      args.push_back("--" + std::string(s.name));
      args.push_back(*(options.*s.choice));
    }
  }
  return args;
}

Constraints apply_constraint_options(Constraints base, const Scenario& scenario, const ConstraintOptions& options) {
  base = apply_vehicle_options(base, scenario, options);
  if (options.radius) {
    const double r = *options.radius;
    if (!std::isfinite(r) || r < 0) throw InputError("--radius: expected a finite number >= 0");
    base.radius = r;
  }
  if (options.clearance) {
    const double d = *options.clearance;
    if (!std::isfinite(d) || d < 0) throw InputError("--clearance: expected a finite number >= 0");
    base.clearance = d;
  }
  if (options.max_speed_mps) {
    const double v = *options.max_speed_mps;
    if (!std::isfinite(v) || v < 0) throw InputError("--max-speed: expected a finite number >= 0");
    base.max_speed = v * scenario.dt;
  }
  if (options.off_road) base.road_keeping = false;
  if (options.ignore_lane_direction || options.ignore_traffic_rules) base.lane_direction = false;
  if (options.ignore_speed_limits || options.ignore_traffic_rules) base.speed_limits = false;
  if (options.ignore_traffic_lights || options.ignore_traffic_rules) base.traffic_lights = false;
  if (options.stop_at_yellow) base.stop_at_yellow = true;
  if (options.ignore_goal_velocity || options.ignore_traffic_rules) base.goal_velocity = false;
  if (options.ignore_goal_orientation || options.ignore_traffic_rules) base.goal_orientation = false;
  if (options.lane_angle_deg) {
    const double a = *options.lane_angle_deg;
    if (!(a >= 0.0 && a <= 180.0)) throw InputError("--lane-angle: expected an angle in [0, 180] degrees");
    base.lane_angle_deg = a;
  }
  if (options.opposite_lanes) base.opposite_lanes = true;
  return base;
}

}  // namespace mortonplan
