#include "mortonplan/planner/pm_steering.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "mortonplan/core/vehicle.hpp"
#include "mortonplan/planner/steering.hpp"

namespace mortonplan {

PmSteerParams pm_steer_params_for(const PlanningSpace& space, double step, double time_weight) {
  const Constraints& c = space.constraints();
  PmSteerParams p;
  p.max_accel = c.max_accel;
  p.max_speed = c.max_speed;
  p.max_steps = std::max(1, static_cast<int>(std::min(1e6, std::floor(step / time_weight))));
  if (!space.validator().lane_rules().empty()) p.lanes = &space.validator().lane_rules();
  return p;
}

namespace {

/// The lanes' rules (p.lanes) on a step whose known end lies at `at` with velocity `known`, its other
/// end proposed at velocity v: v turned into the lane's direction at `at` and shortened to v_max and
/// the speed bound of the lanes the step's chord touches (from `at` by dir (known + v) / 2: dir +1 for
/// a step after the known end, -1 for one before it); returns the change v - known, shortened to
/// max_accel (direction kept).
Vec2 lane_aware_change(Vec2 at, Vec2 known, Vec2 v, double dir, const PmSteerParams& p) {
  if (norm(v) > 0.0) v = p.lanes->steer_direction(at, v);
  double limit = p.max_speed > 0.0 ? p.max_speed : std::numeric_limits<double>::infinity();
  limit = std::min(limit, p.lanes->speed_bound(at, at + (known + v) * (0.5 * dir)));
  if (const double n = norm(v); n > limit) v = v * (limit / n);
  Vec2 d = v - known;
  if (const double n = norm(d); n > p.max_accel) d = d * (p.max_accel / n);
  return d;
}

}  // namespace

PmState pm_step(const PmState& from, Vec2 a, const PmSteerParams& p) {
  if (!p.lanes) return pm_step(from, a, p.max_speed);
  return pm_step(from, lane_aware_change(from.s.xy(), from.v, from.v + a, 1.0, p), p.max_speed);
}

PmState pm_step(const PmState& from, Vec2 a, double max_speed) {
  Vec2 v = from.v + a;
  if (max_speed > 0.0) {
    const double n = norm(v);
    if (n > max_speed) v = v * (max_speed / n);
  }
  const Vec2 p = from.s.xy() + (from.v + v) * 0.5;
  return {{p.x, p.y, from.s.t + 1.0}, v};
}

Vec2 pm_aim(Vec2 p, Vec2 v, Vec2 q, int steps, double max_accel) {
  const double k = steps;
  Vec2 a = (q - p - v * k) * (2.0 / (k * k));
  const double n = norm(a);
  if (n > max_accel) a = a * (max_accel / n);
  return a;
}

bool pm_in_goal(const PlanningSpace& space, const PmState& x) {
  const PlanningProblem& problem = space.problem();
  const Constraints& c = space.constraints();
  const double mps = norm(x.v) / space.scenario().dt, orientation = pm_orientation(x.v);
  for (const GoalState& g : problem.goals) {
    if (!g.reached(x.s)) continue;
    if (c.goal_velocity && !g.speed_ok(mps)) continue;
    if (c.goal_orientation && !g.heading_ok(orientation)) continue;
    return true;
  }
  return false;
}

std::optional<std::vector<PmState>> pm_bridge(const PmState& from, const PmState& to, const PmSteerParams& p) {
  const double vmax = p.max_speed > 0.0 ? p.max_speed : std::numeric_limits<double>::infinity();
  const double span = std::round(to.s.t - from.s.t);
  if (!(span >= 2.0) || span > 100000.0) return std::nullopt;
  const int steps = static_cast<int>(span);
  const PmConnection k = pm_connect(from.s.xy(), from.v, to.s.xy(), to.v, steps);
  if (norm(k.a1) > p.max_accel || norm(k.a2) > p.max_accel) return std::nullopt;
  std::vector<PmState> out;
  out.reserve(static_cast<std::size_t>(steps));
  PmState x = from;
  for (int i = 0; i < steps; ++i) {
    const PmState prev = x;
    x = pm_step(x, i < k.first ? k.a1 : k.a2, 0.0);
    if (norm(x.v) > vmax ||
        (p.lanes && std::max(norm(prev.v), norm(x.v)) > p.lanes->speed_bound(prev.s.xy(), x.s.xy())))
      return std::nullopt;
    out.push_back(x);
  }
  // Land exactly on the aimed state (the steps' rounding; the validator's tolerance covers the last step).
  out.back() = to;
  return out;
}

PmState pm_step_back(const PmState& to, Vec2 a, const PmSteerParams& p) {
  const Vec2 at = to.s.xy();
  const double vmax = p.max_speed > 0.0 ? p.max_speed : std::numeric_limits<double>::infinity();
  Vec2 v = to.v - a;
  if (p.lanes) v = to.v + lane_aware_change(at, to.v, v, -1.0, p);
  if (const double n = norm(v); n > vmax) v = v * (vmax / n);
  const Vec2 q = at - (to.v + v) * 0.5;
  return {{q.x, q.y, to.s.t - 1.0}, v};
}

std::optional<PmState> pm_sample_goal_state(const PlanningSpace& space, std::mt19937_64& rng, const PmSteerParams& p,
                                            int attempts) {
  const PlanningProblem& problem = space.problem();
  const Constraints& c = space.constraints();
  const double dt = space.scenario().dt, t0 = space.t0();
  const double vmax = p.max_speed > 0.0 ? p.max_speed : std::numeric_limits<double>::infinity();
  const double v_start = norm(initial_velocity_vector(problem, dt));
  for (int i = 0; i < attempts; ++i) {
    StateXYT s = space.sample_goal(rng);
    s.t = t0 + std::round(s.t - t0);
    const std::optional<std::size_t> g = problem.goal_reached(s);
    if (!g || s.t < t0 + 2.0 || s.t > space.t_max()) continue;
    const GoalState* goal = &problem.goals[*g];
    double speed = 0.0;
    if (c.goal_velocity && goal->velocity)
      speed = (goal->velocity->lo + (goal->velocity->hi - goal->velocity->lo) * unit_uniform(rng)) * dt;
    else
      speed = (v_start > 0.0 ? 1.5 * v_start : 0.5 * std::min(vmax, 1e3)) * unit_uniform(rng);
    double heading = 0.0;
    if (c.goal_orientation && goal->orientation) {
      heading = goal->orientation->lo + (goal->orientation->hi - goal->orientation->lo) * unit_uniform(rng);
    } else {
      const Vec2 d = s.xy() - problem.initial.xy();
      Vec2 u = norm(d) > 0.0 ? d
                             : Vec2{std::cos(problem.initial_orientation.value_or(0.0)),
                                    std::sin(problem.initial_orientation.value_or(0.0))};
      if (p.lanes) u = p.lanes->steer_direction(s.xy(), u);
      heading = std::atan2(u.y, u.x);
    }
    double limit = vmax;
    if (p.lanes) limit = std::min(limit, p.lanes->speed_bound(s.xy(), s.xy()));
    speed = std::min(speed, limit);
    const PmState x{s, {speed * std::cos(heading), speed * std::sin(heading)}};
    if (!pm_in_goal(space, x) || space.validator().check_pm_state(s, heading)) continue;
    return x;
  }
  return std::nullopt;
}

std::optional<std::vector<PmState>> pm_goal_connection(const PlanningSpace& space, const PmState& from,
                                                       const PmSteerParams& p) {
  const auto& goals = space.problem().goals;
  const Constraints& c = space.constraints();
  const double dt = space.scenario().dt;
  const double vmax = p.max_speed > 0.0 ? p.max_speed : std::numeric_limits<double>::infinity();
  for (std::size_t g = 0; g < goals.size(); ++g) {
    const GoalState& goal = goals[g];
    const Vec2 q = space.goal_target(g, from.s.xy());
    const Vec2 d = q - from.s.xy();
    // The arrival velocity: a speed the goal accepts, along a heading it accepts.
    double speed = norm(from.v);
    if (c.goal_velocity && goal.velocity)
      speed = std::clamp(0.5 * (goal.velocity->lo + goal.velocity->hi) * dt, goal.velocity->lo * dt,
                         goal.velocity->hi * dt);
    speed = std::min(speed, vmax);
    double heading = norm(d) > 0.0 ? std::atan2(d.y, d.x) : pm_orientation(from.v);
    if (c.goal_orientation && goal.orientation) heading = 0.5 * (goal.orientation->lo + goal.orientation->hi);
    const Vec2 v1{speed * std::cos(heading), speed * std::sin(heading)};
    // Arrival times: about the time at the mean of the two speeds, and a few around it, in the window.
    const double lo = std::max(goal.time.lo, from.s.t + 2.0), hi = std::min(goal.time.hi, space.t_max());
    if (lo > hi) continue;
    const double mean = 0.5 * (norm(from.v) + speed);
    const double guess = from.s.t + (mean > 0.0 ? norm(d) / mean : 2.0);
    const std::array<double, 4> candidates{guess, guess * 0.75 + from.s.t * 0.25, guess * 1.5 - from.s.t * 0.5, lo};
    for (double tc : candidates) {
      const double t1 = std::clamp(std::ceil(tc), std::ceil(lo), std::floor(hi));
      if (t1 < lo || t1 > hi) continue;
      const PmState end{{q.x, q.y, t1}, v1};
      auto out = pm_bridge(from, end, p);
      if (out && pm_in_goal(space, out->back())) return out;
    }
  }
  return std::nullopt;
}

}  // namespace mortonplan
