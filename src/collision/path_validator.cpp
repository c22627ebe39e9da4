#include "mortonplan/collision/path_validator.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "mortonplan/core/vehicle.hpp"

namespace mortonplan {
namespace {

constexpr double kStartTol = 1e-9;

// Kept here rather than in core/text.hpp: the planner runs this inside run_planner, whose
// instruction count is what `mortonplan profile` reports, so it stays as it was measured.
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
std::string state_text(const StateXYT& s) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g, t=%.6g)", s.x, s.y, s.t);
  return buf;
}

std::string vel_text(Vec2 v, double dt) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g)", v.x / dt, v.y / dt);
  return buf;
}

ValidationReport fail(std::optional<std::size_t> waypoint, Violation v, std::string reason) {
  ValidationReport r;
  r.valid = false;
  r.waypoint = waypoint;
  r.violation = std::move(v);
  r.reason = std::move(reason);
  return r;
}

/// The verdict on where a path ends: valid when it has no goal or its last state reaches one whose
/// `refused(goal)` is "" (why an alternative the last state reaches refuses the arrival); else
/// GoalNotReached naming, per alternative, the time, the region or the refusal. `noun` names the
/// last state in the message ("last waypoint", "last state").
template <class Refused>
ValidationReport goal_verdict(const PlanningProblem& problem, std::span<const StateXYT> path, const char* noun,
                              Refused&& refused) {
  const StateXYT& last = path.back();
  const std::size_t li = path.size() - 1;
  ValidationReport ok;
  ok.valid = true;
  if (problem.goals.empty()) {
    ok.reason = "valid (no goal)";
    return ok;
  }
  std::string why;
  for (std::size_t g = 0; g < problem.goals.size(); ++g) {
    const GoalState& goal = problem.goals[g];
    const std::string r = !goal.time.contains(last.t)
                              ? "t=" + num(last.t) + " not in [" + num(goal.time.lo) + ", " + num(goal.time.hi) + "]"
                          : !goal.reached(last) ? std::string("outside the goal region")
                                                : refused(goal);
    if (r.empty()) {
      ok.goal_index = g;
      ok.reason = "valid (goal " + std::to_string(g) + ")";
      return ok;
    }
    why += (g ? "; goal " : "goal ") + std::to_string(g) + ": " + r;
  }
  std::string d =
      std::string(noun) + " " + std::to_string(li) + " " + state_text(last) + " reaches no goal (" + why + ")";
  return fail(li, {ViolationKind::GoalNotReached, std::nullopt, last.t, d}, d);
}

}  // namespace

ValidationReport validate_path(const MotionValidator& validator, const PlanningProblem& problem,
                               std::span<const StateXYT> path) {
  if (path.empty())
    return fail(std::nullopt, {ViolationKind::Empty, std::nullopt, std::nullopt, "empty path"}, "empty path");
  const StateXYT& s0 = path.front();
  const StateXYT& init = problem.initial;
  if (std::abs(s0.x - init.x) > kStartTol || std::abs(s0.y - init.y) > kStartTol ||
      std::abs(s0.t - init.t) > kStartTol) {
    std::string d = "waypoint 0 " + state_text(s0) + " is not the initial state " + state_text(init);
    return fail(0, {ViolationKind::NotAtStart, std::nullopt, s0.t, d}, d);
  }
  if (auto v = validator.check_state(s0)) {
    std::string reason = "waypoint 0: " + v->detail;
    return fail(0, std::move(*v), std::move(reason));
  }
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    auto v = validator.check_motion(path[i], path[i + 1]);
    if (!v) continue;
    if (v->kind == ViolationKind::Collision) {
      // Report the earliest contact along the motion (check_motion stops at the first piece found).
      if (const auto hit = validator.collision().earliest_contact(path[i], path[i + 1]))
        *v = validator.collision_violation(*hit);
    }
    std::string reason = "waypoint " + std::to_string(i) + " -> " + std::to_string(i + 1) + ": " + v->detail;
    return fail(i, std::move(*v), std::move(reason));
  }
  const Constraints& c = validator.constraints();
  const Arrival arrival = arrival_of(path);
  const double mps = arrival.speed / validator.scenario().dt;
  const std::optional<double> heading = arrival.heading ? arrival.heading : problem.initial_orientation;
  return goal_verdict(problem, path, "last waypoint", [&](const GoalState& goal) -> std::string {
    if (c.goal_velocity && !goal.speed_ok(mps))
      return "arrives at " + num(mps) + " m/s, not in [" + num(goal.velocity->lo) + ", " + num(goal.velocity->hi) +
             "] m/s";
    if (c.goal_orientation && goal.orientation && !(heading && goal.heading_ok(*heading)))
      return (heading ? "arrives heading " + num(*heading) + " rad" : std::string("arrives with no heading")) +
             ", not in [" + num(goal.orientation->lo) + ", " + num(goal.orientation->hi) + "] rad";
    return "";
  });
}

ValidationReport validate_trajectory(const MotionValidator& validator, const PlanningProblem& problem,
                                     std::span<const StateXYT> path, std::span<const Vec2> velocity) {
  if (path.empty())
    return fail(std::nullopt, {ViolationKind::Empty, std::nullopt, std::nullopt, "empty path"}, "empty path");
  if (velocity.size() != path.size()) {
    std::string d = std::to_string(velocity.size()) + " velocities for " + std::to_string(path.size()) + " states";
    return fail(std::nullopt, {ViolationKind::NotAStep, std::nullopt, std::nullopt, d}, d);
  }
  const double dt = validator.scenario().dt;
  const StateXYT& s0 = path.front();
  const StateXYT& init = problem.initial;
  if (std::abs(s0.x - init.x) > kStartTol || std::abs(s0.y - init.y) > kStartTol ||
      std::abs(s0.t - init.t) > kStartTol) {
    std::string d = "state 0 " + state_text(s0) + " is not the initial state " + state_text(init);
    return fail(0, {ViolationKind::NotAtStart, std::nullopt, s0.t, d}, d);
  }
  const Vec2 v0 = initial_velocity_vector(problem, dt);
  if (norm(velocity[0] - v0) > kStartTol) {
    std::string d = "state 0's velocity " + vel_text(velocity[0], dt) + " m/s is not the initial velocity " +
                    vel_text(v0, dt) + " m/s";
    return fail(0, {ViolationKind::NotAtStart, std::nullopt, s0.t, d}, d);
  }
  double heading = pm_heading(velocity[0], problem.initial_orientation.value_or(0.0));
  if (auto v = validator.check_pm_state(s0, heading)) {
    std::string reason = "state 0: " + v->detail;
    return fail(0, std::move(*v), std::move(reason));
  }
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    if (auto v = validator.check_pm_step(path[i], velocity[i], path[i + 1], velocity[i + 1], heading)) {
      std::string reason = "state " + std::to_string(i) + " -> " + std::to_string(i + 1) + ": " + v->detail;
      return fail(i, std::move(*v), std::move(reason));
    }
    heading = pm_heading(velocity[i + 1], heading);
  }
  const Constraints& c = validator.constraints();
  const double mps = norm(velocity.back()) / dt, orientation = pm_orientation(velocity.back());
  return goal_verdict(problem, path, "last state", [&](const GoalState& goal) -> std::string {
    if (c.goal_velocity && !goal.speed_ok(mps))
      return "speed " + num(mps) + " m/s, not in [" + num(goal.velocity->lo) + ", " + num(goal.velocity->hi) + "] m/s";
    if (c.goal_orientation && !goal.heading_ok(orientation))
      return "orientation " + num(orientation) + " rad, not in [" + num(goal.orientation->lo) + ", " +
             num(goal.orientation->hi) + "] rad";
    return "";
  });
}

}  // namespace mortonplan
