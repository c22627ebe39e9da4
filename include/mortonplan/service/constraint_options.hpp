#pragma once
// The constraint and traffic-rule options (--radius, --off-road, --ignore-lane-direction, ...),
// declared once: one table binds each option's name, kind, range and help to its field of
// ConstraintOptions, and the CLI's flags (apps/cli_common.cpp ConstraintFlags), Python's keyword
// arguments (set_constraint_option), `profile`'s arguments to its runs (constraint_option_args) and
// the help texts all come from it. apply_constraint_options says what each option does to a
// scenario's Constraints. Pure functions, thread-safe.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mortonplan/core/constraints.hpp"
#include "mortonplan/core/scenario.hpp"

namespace mortonplan {

/// Constraint options as the user gives them; unset fields keep the base value.
struct ConstraintOptions {
  std::optional<double> radius;          ///< [map units], finite, >= 0
  std::optional<double> max_speed_mps;   ///< [map units per second], finite, >= 0; 0 = unlimited
  bool off_road = false;                 ///< turn road keeping off
  std::optional<double> clearance;       ///< [map units], finite, >= 0
  bool ignore_lane_direction = false;    ///< turn the lane-direction rule off
  std::optional<double> lane_angle_deg;  ///< the rule's allowed angle [deg], in [0, 180]
  bool opposite_lanes = false;           ///< lanelets with an opposite neighbour may be driven both ways
  bool ignore_speed_limits = false;      ///< turn the lanelets' speed limits off
  bool ignore_traffic_lights = false;    ///< turn the traffic lights off
  bool stop_at_yellow = false;           ///< yellow binds like red
  bool ignore_goal_velocity = false;     ///< turn the goal's velocity interval off
  bool ignore_goal_orientation = false;  ///< turn the goal's orientation interval off
  bool ignore_traffic_rules = false;     ///< every traffic rule off: the paper's setting
  std::optional<std::string> vehicle;    ///< the vehicle model: "pm" (point mass) or "none"
  std::optional<double> vehicle_type;    ///< CommonRoad's vehicle type, 1, 2 or 3 (with the point-mass model)
  std::optional<double> max_accel_mps2;  ///< the friction circle [map units per second^2], > 0 (point mass)
};

/// One option: a number (`number` set: its value in [0, max]), a switch (`flag` set) or a choice
/// (`choice` set: one of `choices`, '|'-separated).
struct ConstraintOptionSpec {
  std::string_view name;   ///< the flag without "--" (Python: with '_' for '-')
  std::string_view group;  ///< the CLI help's group: "Constraints" or "Traffic rules"
  std::string_view help;   ///< what it does, with its unit, range and default
  std::optional<double> ConstraintOptions::*number = nullptr;
  bool ConstraintOptions::*flag = nullptr;
  double max = 1e300;
  std::optional<std::string> ConstraintOptions::*choice = nullptr;
  std::string_view choices = "";
  double min = 0.0;  ///< a number's least value (its range is [min, max])
};

/// The options, in the order the CLI lists them: radius, clearance, max-speed, off-road, then the
/// traffic rules' ignore-lane-direction, lane-angle, opposite-lanes, ignore-speed-limits,
/// ignore-traffic-lights, stop-at-yellow, ignore-goal-velocity, ignore-goal-orientation,
/// ignore-traffic-rules, then the vehicle's vehicle, vehicle-type, max-accel.
std::span<const ConstraintOptionSpec> constraint_option_specs();

/// Whether `name` (without "--") is one of the options.
bool is_constraint_option(std::string_view name);
/// The option names, in the table's order.
const std::vector<std::string>& constraint_option_names();
/// Sets the option `name` from text, with the CLI's ranges and messages: "--radius: TEXT is out of
/// range [0, 1e+300]", "--off-road: expected true or false, got 'x'" (switches take true/false, 1/0,
/// on/off). Throws InputError "--name: not a constraint option" for another name.
void set_constraint_option(ConstraintOptions& options, std::string_view name, std::string_view text);
/// The command-line arguments that give `options` ("--radius", "0.5", "--off-road", ...), numbers as
/// text that reads back as the same double; in the table's order.
std::vector<std::string> constraint_option_args(const ConstraintOptions& options);

/// base with the given options applied; max_speed = max_speed_mps * scenario.dt [map units per step].
/// The vehicle first: --vehicle none clears the point-mass fields (radius 0, unlimited speed, as a
/// scenario without the model has); --vehicle pm / --vehicle-type set the type's body and limits
/// (with_vehicle_type, core/vehicle.hpp); --max-accel replaces its a_max; then --radius, --clearance
/// and --max-speed replace what the vehicle gave. Throws InputError "--radius: ..." / "--clearance:
/// ..." / "--max-speed: ..." on negative or non-finite values, "--lane-angle: ..." outside [0, 180],
/// "--vehicle-type: ..." for another value than 1, 2, 3, and "--vehicle-type: only with the point-mass
/// model (--vehicle pm)" / "--max-accel: ..." without it.
Constraints apply_constraint_options(Constraints base, const Scenario& scenario, const ConstraintOptions& options);

}  // namespace mortonplan
