#include "mortonplan/eval/run_config.hpp"

#include <algorithm>
#include <cmath>
#include <regex>

#include "mortonplan/collision/lane_rules.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/io/synthetic.hpp"

namespace mortonplan {
namespace {

std::string param_names(const ParamSet& p) {
  return join(p.specs(), ", ", [](const ParamSpec& s) { return "--" + s.name; });
}

}  // namespace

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
  return c;
}

Constraints apply_constraint_options(Constraints base, const Scenario& scenario, const ConstraintOptions& options) {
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

double time_weight_of(const ParamSet& params) { return params.has("time-weight") ? params.real("time-weight") : 1.0; }

std::string config_key(const std::string& benchmark_id, const std::string& fallback) {
  // "ZAM_Synthetic-l100_T10_N5_s3" (io/synthetic.hpp synthetic_name) and "synthetic_l100_T10_N5_s3".
  static const std::regex synthetic(R"((?:^|[-_])(l[0-9.]+_T[0-9]+_N[0-9]+)_s[0-9]+$)", std::regex::icase);
  std::smatch m;
  if (std::regex_search(benchmark_id, m, synthetic)) return m[1].str();
  return benchmark_id.empty() ? fallback : benchmark_id;
}

}  // namespace mortonplan
