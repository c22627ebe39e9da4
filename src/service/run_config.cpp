#include "mortonplan/service/run_config.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <utility>

#include "mortonplan/collision/lane_rules.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/core/vehicle.hpp"
#include "mortonplan/io/commonroad_reader.hpp"
#include "mortonplan/io/synthetic.hpp"

namespace mortonplan {
namespace {

std::string param_names(const ParamSet& p) {
  return join(p.specs(), ", ", [](const ParamSpec& s) { return "--" + s.name; });
}

bool parse_flag_bool(std::string_view text, std::string_view flag) {
  if (text == "1" || text == "true" || text == "on") return true;
  if (text == "0" || text == "false" || text == "off") return false;
  throw InputError("--" + std::string(flag) + ": expected true or false, got '" + std::string(text) + "'");
}

}  // namespace

void apply_synthetic_options(SyntheticConfig& c, const ParamOverrides& options) {
  const auto find = [&](std::string_view name) -> const std::string* {
    const std::string* found = nullptr;
    for (const auto& [n, v] : options)
      if (n == name) found = &v;
    return found;
  };
  static constexpr std::array<std::string_view, 8> kNames{"map-size", "time-steps", "obstacles", "seed",
                                                          "style",    "gap",        "window",    "exact-time-goal"};
  for (const auto& [n, v] : options)
    if (std::find(kNames.begin(), kNames.end(), n) == kNames.end())
      throw InputError("--" + n + ": not an option of generate (its options: --" + join(kNames, ", --") + ")");
  if (const std::string* v = find("map-size")) c.map_size = parse_real_in(*v, "--map-size", 1e-9, 1e6);
  if (const std::string* v = find("time-steps"))
    c.time_steps = static_cast<int>(parse_integer_in(*v, "--time-steps", 1, 100000));
  if (const std::string* v = find("obstacles"))
    c.obstacles = static_cast<int>(parse_integer_in(*v, "--obstacles", 0, 100000));
  if (const std::string* v = find("seed"))
    c.seed = static_cast<std::uint64_t>(parse_integer_in(*v, "--seed", 0, std::numeric_limits<long long>::max()));
  if (const std::string* v = find("style")) c.style = parse_choice(kSyntheticStyleChoices, *v, "--style");
  const std::string* gap = find("gap");
  const std::string* window = find("window");
  if (gap && c.style != SyntheticStyle::Gate && c.style != SyntheticStyle::Corridor)
    throw InputError("--gap: only with --style gate or corridor");
  if (window && c.style != SyntheticStyle::Gate) throw InputError("--window: only with --style gate");
  if (gap) c.gap = parse_real_in(*gap, "--gap", 1e-9, 1e6);
  if (window) c.window = static_cast<int>(parse_integer_in(*window, "--window", 1, 100000));
  if (const std::string* v = find("exact-time-goal")) c.exact_time_goal = parse_flag_bool(*v, "exact-time-goal");
}

JudgedConstraints judged_constraints(const Scenario& scenario, const std::optional<Constraints>& recorded,
                                     const ConstraintOptions& options, bool trust_recorded, const std::string& what) {
  const Constraints defaults = apply_constraint_options(default_constraints(scenario), scenario, options);
  if (!recorded) return {defaults, "the scenario's defaults (the result records none)"};
  const Constraints own = apply_constraint_options(*recorded, scenario, options);
  const std::vector<std::string> weaker = weaker_than(own, defaults);
  if (weaker.empty()) return {own, "the result's"};
  if (!trust_recorded)
    throw InputError(what + ": planned under weaker constraints than the scenario's defaults (" + join(weaker, ", ") +
                     "): judge it under them (the flags relax them) or under its own with --trust-result-constraints");
  return {own, "the result's, trusted (weaker than the scenario's defaults: " + join(weaker, ", ") + ")"};
}

Constraints default_constraints(const Scenario& scenario) {
  Constraints c;
  c.road_keeping = !scenario.lanelets.empty();
  const bool road = !scenario.lanelets.empty() && !is_synthetic(scenario);
  c.lane_direction = road;
  c.speed_limits = road && std::any_of(scenario.lanelets.begin(), scenario.lanelets.end(), [&](const Lanelet& l) {
                     return lanelet_speed_limit_mps(l, scenario.traffic_signs).has_value();
                   });
  for (const PlanningProblem& p : scenario.problems)
    for (const GoalState& g : p.goals) {
      c.goal_velocity = c.goal_velocity || (road && g.velocity.has_value());
      c.goal_orientation = c.goal_orientation || (road && g.orientation.has_value());
    }
  c.traffic_lights =
      road && std::any_of(scenario.lanelets.begin(), scenario.lanelets.end(), [](const Lanelet& l) {
        return !l.traffic_light_refs.empty() || (l.stop_line && !l.stop_line->traffic_light_refs.empty());
      });
  // A real CommonRoad scenario is planned for a car: CommonRoad's point mass of vehicle type 1.
  if (!is_synthetic(scenario)) c = with_vehicle_type(c, kVehicleTypes[0], scenario.dt);
  return c;
}

PlanRequest plan_request(const Scenario& scenario, std::size_t problem_index, const ConstraintOptions& options,
                         std::uint64_t seed, ParamSet params) {
  PlanRequest req;
  req.scenario = &scenario;
  req.problem_index = problem_index;
  req.constraints = apply_constraint_options(default_constraints(scenario), scenario, options);
  req.seed = seed;
  req.params = std::move(params);
  return req;
}

ParamSet planner_params(const PlannerInfo& info, const ParamOverrides& overrides) {
  ParamSet p = default_params(info);
  for (const auto& [name, value] : overrides) {
    if (!p.has(name))
      throw InputError("--" + name + ": not a parameter of planner '" + info.name +
                       "' (its parameters: " + param_names(p) + ")");
    p.set(name, value);
  }
  return p;
}

ParamSet planner_params_lenient(const PlannerInfo& info, const ParamOverrides& overrides) {
  ParamSet p = default_params(info);
  for (const auto& [name, value] : overrides)
    if (p.has(name)) p.set(name, value);
  return p;
}

}  // namespace mortonplan
