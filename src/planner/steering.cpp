#include "mortonplan/planner/steering.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace mortonplan {

SteerParams steer_params_for(const PlanningSpace& space, double step, double time_weight) {
  SteerParams p{step, time_weight, space.constraints().max_speed};
  if (!space.validator().lane_rules().empty()) p.lanes = &space.validator().lane_rules();
  return p;
}

namespace {

/// The speed limit [map units per time step] of a planar step from p by d: max_speed and the lanes'.
double speed_limit_of(const SteerParams& p, Vec2 from, Vec2 d) {
  double limit = p.max_speed > 0.0 ? p.max_speed : std::numeric_limits<double>::infinity();
  if (p.lanes) limit = std::min(limit, p.lanes->speed_bound(from, from + d));
  return limit;
}

}  // namespace

bool within_speed_limits(const SteerParams& p, const StateXYT& from, const StateXYT& to) {
  if (p.max_speed <= 0.0 && !p.lanes) return true;
  const Vec2 d = to.xy() - from.xy();
  return norm(d) <= speed_limit_of(p, from.xy(), d) * (to.t - from.t);
}

StateXYT steer(const StateXYT& from, const StateXYT& to, const SteerParams& p, bool reverse) {
  assert(to.t > from.t);
  Vec2 d = to.xy() - from.xy();
  double dt = to.t - from.t;
  const double dist = std::sqrt(norm2(d) + dt * dt * p.time_weight * p.time_weight);
  if (dist > p.step) {
    const double s = p.step / dist;
    d = d * s;
    dt *= s;
  }
  if (p.lanes && p.follow_lanes)
    d = reverse ? -p.lanes->steer_direction(from.xy(), -d) : p.lanes->steer_direction(from.xy(), d);
  // Time moves forward even when the scaled dt is below half an ulp of from.t (a step that is tiny
  // against a far sample at a late time; found by fuzz_plan): the next double after from.t then,
  // which to.t > from.t is at least.
  double t = from.t + dt;
  if (!(t > from.t)) t = std::nextafter(from.t, to.t);
  if (p.max_speed > 0.0 || p.lanes) {
    // The time difference the validator will see, after rounding of from.t + dt.
    const double limit = speed_limit_of(p, from.xy(), d) * (t - from.t);
    const double n = norm(d);
    if (n > limit) d = d * (limit / n);
  }
  return {from.x + d.x, from.y + d.y, t};
}

std::optional<StateXYT> goal_connection(const PlanningSpace& space, const StateXYT& from, const SteerParams& p) {
  const auto& goals = space.problem().goals;
  const Constraints& c = space.constraints();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::optional<StateXYT> best;
  double best_d2 = p.step * p.step;
  const auto consider = [&](std::size_t g, Vec2 target) {
    const GoalState& goal = goals[g];
    const double dxy = norm(target - from.xy());
    // Earliest admissible arrival: after `from`, inside the goal window, within the speed limits
    // and, under the goal's velocity interval, at a speed in it.
    const double vmax = p.max_speed > 0.0 || p.lanes ? speed_limit_of(p, from.xy(), target - from.xy()) : kInf;
    // dt_limit: the earliest arrival the speed limits alone allow; the goal's band may push it later.
    const double dt_limit = vmax < kInf ? std::max(1e-6, dxy / vmax * (1.0 + 1e-12)) : 1e-6;
    double dt_min = dt_limit, dt_max = kInf;
    if (c.goal_velocity && goal.velocity) {
      const double dt_s = space.scenario().dt;  // [s per step]
      if (goal.velocity->hi * dt_s > 0.0) dt_min = std::max(dt_min, dxy / (goal.velocity->hi * dt_s) * (1.0 + 1e-12));
      if (goal.velocity->lo > 0.0) dt_max = dxy / (goal.velocity->lo * dt_s) * (1.0 - 1e-12);
    }
    // A goal that accepts a stop may be reached at any speed the limits allow, before its window
    // too: the caller then waits there (PlanningSpace::stop_in_goal).
    const bool stop = c.goal_velocity && goal.velocity && goal.velocity->contains(0.0);
    double t = std::max(goal.time.lo, from.t + dt_min);
    if (stop && (t > goal.time.hi || t - from.t > dt_max)) {
      t = from.t + dt_limit;
      dt_max = kInf;
      if (!(t < std::min(goal.time.hi, space.t_max()))) return;  // no time left to wait
    }
    if (t > goal.time.hi || t > space.t_max() || t - from.t > dt_max) return;
    const double wt = (t - from.t) * p.time_weight;
    const double d2 = dxy * dxy + wt * wt;
    if (d2 > best_d2) return;
    const StateXYT arrival{target.x, target.y, t};
    const StateXYT motion[2] = {from, arrival};
    const Arrival a = arrival_of(motion);  // the arithmetic validate_path uses
    if (!space.accepts_arrival(g, a.speed, a.heading) && !(stop && space.stop_in_goal(from, arrival))) return;
    best_d2 = d2;
    best = arrival;
  };
  for (std::size_t g = 0; g < goals.size(); ++g) {
    const Vec2 target = space.goal_target(g, from.xy());
    const GoalState& goal = goals[g];
    const Vec2 d = target - from.xy();
    if (norm2(d) > best_d2) continue;  // the goal is out of reach: no point of it is nearer
    if (c.goal_orientation && goal.orientation && (d == Vec2{} || !goal.heading_ok(std::atan2(d.y, d.x)))) {
      // The nearest goal point lies in a direction the goal does not accept: aim along the middle of
      // its orientation interval instead.
      const double mid = 0.5 * (goal.orientation->lo + goal.orientation->hi);
      if (const auto along = space.goal_along(g, from.xy(), mid, p.step)) consider(g, *along);
      continue;
    }
    consider(g, target);
  }
  return best;
}

Path extract_path(std::span<const TreeNode> nodes, std::uint32_t leaf) {
  Path path;
  for (std::uint32_t i = leaf; i != TreeNode::kNoParent; i = nodes[i].parent) path.push_back(nodes[i].state);
  std::reverse(path.begin(), path.end());
  return path;
}

std::optional<StateXYT> sample_goal_root(const PlanningSpace& space, std::mt19937_64& rng, int attempts) {
  for (int i = 0; i < attempts; ++i) {
    const StateXYT g = space.sample_goal(rng);
    if (g.t > space.t0() && space.problem().goal_reached(g) && !space.validator().state_fault(g)) return g;
  }
  return std::nullopt;
}

}  // namespace mortonplan
