#include "mortonplan/collision/solution_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "mortonplan/core/text.hpp"
#include "mortonplan/core/vehicle.hpp"

namespace mortonplan {
namespace {

std::string num(double v) { return format_general(v, 6); }

SolutionVerdict refuse(std::size_t state, std::string reason) {
  return {false, state, std::nullopt, std::move(reason)};
}

/// The smallest |a| over the inputs whose simulation from (x0, v0) over dt meets (x1, v1) within
/// `tol` per coordinate: per axis the velocity asks a in [(v1 - v0 - tol) / dt, (v1 - v0 + tol) / dt]
/// and the position a in [2 (x1 - x0 - v0 dt - tol) / dt^2, 2 (x1 - x0 - v0 dt + tol) / dt^2]; their
/// intersection is a box, and the smallest norm over a box is its point nearest the origin. nullopt
/// when the box is empty (no constant input reproduces the state at all).
std::optional<double> least_input(Vec2 x0, Vec2 v0, Vec2 x1, Vec2 v1, double dt, double tol) {
  double a2 = 0.0;
  for (int axis = 0; axis < 2; ++axis) {
    const double p0 = axis ? x0.y : x0.x, p1 = axis ? x1.y : x1.x, u0 = axis ? v0.y : v0.x, u1 = axis ? v1.y : v1.x;
    const double lo = std::max((u1 - u0 - tol) / dt, 2.0 * (p1 - p0 - u0 * dt - tol) / (dt * dt));
    const double hi = std::min((u1 - u0 + tol) / dt, 2.0 * (p1 - p0 - u0 * dt + tol) / (dt * dt));
    if (lo > hi) return std::nullopt;
    const double nearest = std::clamp(0.0, lo, hi);
    a2 += nearest * nearest;
  }
  return std::sqrt(a2);
}

double angle_between(double a, double b) {
  const double d = std::remainder(a - b, 2.0 * std::numbers::pi);
  return std::abs(d);
}

/// A collision of the body's cover discs (core/vehicle.hpp) at state s, heading `heading` [rad].
std::optional<CollisionHit> body_collision(const CollisionWorld& world, const Constraints& c, const StateXYT& s,
                                           double heading) {
  if (!c.point_mass) return world.check_state(s);
  for (int k = 0; k < kPmCoverDiscs; ++k) {
    const double d = pm_cover_offset(k, c.vehicle_length);
    if (auto hit = world.check_state({s.x + d * std::cos(heading), s.y + d * std::sin(heading), s.t})) return hit;
  }
  return std::nullopt;
}

}  // namespace

SolutionVerdict check_solution_criteria(const MotionValidator& validator, const PlanningProblem& problem,
                                        std::span<const StateXYT> path, std::span<const Vec2> velocity,
                                        const SolutionTolerances& tol) {
  if (path.empty()) return {false, std::nullopt, std::nullopt, "no states"};
  if (velocity.size() != path.size())
    return {false, std::nullopt, std::nullopt,
            std::to_string(velocity.size()) + " velocities for " + std::to_string(path.size()) + " states"};
  const Constraints& c = validator.constraints();
  const double dt = validator.scenario().dt;
  // (1) the initial state.
  const StateXYT& s0 = path.front();
  if (s0.t != problem.initial.t)
    return refuse(0, "state 0: at time step " + num(s0.t) + ", not the initial time step " + num(problem.initial.t));
  if (const double d = norm(s0.xy() - problem.initial.xy()); d > tol.position)
    return refuse(0, "state 0: " + num(d) + " m from the initial position (at most " + num(tol.position) + ")");
  const double v_init = problem.initial_velocity.value_or(0.0), speed0 = norm(velocity[0]);
  if (std::abs(speed0 - v_init) > tol.velocity)
    return refuse(0, "state 0: speed " + num(speed0) + " m/s, the initial velocity is " + num(v_init) + " (at most " +
                         num(tol.velocity) + " apart)");
  if ((v_init > 0.1 || speed0 > 0.1) && problem.initial_orientation) {
    const double d = angle_between(pm_orientation(velocity[0]), *problem.initial_orientation);
    if (d > tol.orientation)
      return refuse(0, "state 0: heading " + num(pm_orientation(velocity[0])) + " rad, " + num(d) +
                           " from the initial orientation " + num(*problem.initial_orientation) + " (at most " +
                           num(tol.orientation) + ")");
  }
  // (2) and (3): every step's input, every state's speed.
  const double amax = c.max_accel / (dt * dt), vmax = c.max_speed / dt;  // [m/s^2], [m/s]
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (vmax > 0.0 && norm(velocity[i]) > vmax + 1e-9)
      return refuse(i,
                    "state " + std::to_string(i) + ": speed " + num(norm(velocity[i])) + " m/s > v_max " + num(vmax));
    if (i + 1 == path.size()) break;
    if (path[i + 1].t != path[i].t + 1.0)
      return refuse(i, "step " + std::to_string(i) + " -> " + std::to_string(i + 1) + ": time steps " + num(path[i].t) +
                           " -> " + num(path[i + 1].t) + " (one apart expected)");
    const auto a = least_input(path[i].xy(), velocity[i], path[i + 1].xy(), velocity[i + 1], dt, tol.step);
    if (!a)
      return refuse(i, "step " + std::to_string(i) + " -> " + std::to_string(i + 1) +
                           ": no constant input reproduces the next state within " + num(tol.step));
    if (*a > amax * (1.0 + 1e-12))
      return refuse(i, "step " + std::to_string(i) + " -> " + std::to_string(i + 1) + ": needs |a| = " + num(*a) +
                           " m/s^2 > " + num(amax));
  }
  // (4) some state in a goal.
  std::optional<std::size_t> in_goal, goal;
  for (std::size_t i = 0; i < path.size() && !in_goal; ++i) {
    const double mps = norm(velocity[i]), orientation = pm_orientation(velocity[i]);
    for (std::size_t g = 0; g < problem.goals.size(); ++g) {
      const GoalState& gs = problem.goals[g];
      if (!gs.reached(path[i]) || (c.goal_velocity && !gs.speed_ok(mps)) ||
          (c.goal_orientation && !gs.heading_ok(orientation)))
        continue;
      in_goal = i;
      goal = g;
      break;
    }
  }
  if (!problem.goals.empty() && !in_goal)
    return {false, std::nullopt, std::nullopt,
            "no state lies in a goal state (time step, position, speed and orientation)"};
  // (5) collisions and (6) the rectangle on the road, state by state. The states are judged with the
  // body's own discs: the validator's world grows them by the sweep margin its steps need.
  const CollisionWorld exact(validator.scenario(), c.radius + c.clearance);
  double heading = problem.initial_orientation.value_or(0.0);
  for (std::size_t i = 0; i < path.size(); ++i) {
    heading = pm_heading(velocity[i], heading);
    if (const auto hit = body_collision(exact, c, path[i], heading))
      return refuse(i, "state " + std::to_string(i) + ": collides with obstacle " + std::to_string(hit->obstacle_id) +
                           " at time step " + num(path[i].t));
    if (c.road_keeping && !validator.drivable_area().empty() &&
        !validator.drivable_area().contains_rectangle(path[i].xy(), heading, c.vehicle_length, c.vehicle_width))
      return refuse(i, "state " + std::to_string(i) + ": the vehicle's rectangle leaves the drivable area");
  }
  SolutionVerdict ok{true, in_goal, goal, ""};
  ok.reason = problem.goals.empty()
                  ? "accepted (no goal)"
                  : "accepted (goal " + std::to_string(*goal) + " at state " + std::to_string(*in_goal) + ")";
  return ok;
}

}  // namespace mortonplan
