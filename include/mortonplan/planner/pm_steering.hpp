#pragma once
// Steering of the point-mass vehicle model (Constraints::point_mass; core/vehicle.hpp): piecewise-
// constant acceleration on the scenario's time-step grid, so that every tree edge is one step of
// constant input and the validator's per-step check (MotionValidator::check_pm_step) is exact.
// docs/planners.md, "Vehicle dynamics", says why this model.
//
// Units: positions in map units, t in time steps, velocities in map units per step, accelerations in
// map units per step^2.

#include <optional>
#include <random>
#include <vector>

#include "mortonplan/core/state.hpp"
#include "mortonplan/core/vec2.hpp"
#include "mortonplan/planner/planning_space.hpp"

namespace mortonplan {

/// A point-mass state: position and time, and velocity.
struct PmState {
  StateXYT s;
  Vec2 v;
};

struct PmSteerParams {
  double max_accel = 0.0;  ///< [map units per step^2]
  double max_speed = 0.0;  ///< [map units per step]; 0 = unlimited
  int max_steps = 1;       ///< the most time steps one extension takes
  /// The lanes' rules when some bind, else null: a step's new velocity is turned into the lane's
  /// direction (LaneRules::steer_direction) and kept within the speed limits of the lanes it touches.
  const LaneRules* lanes = nullptr;
};

/// The point-mass steering of a search in `space` whose steering step is `step` in the (x, y, w*t)
/// metric: an extension takes at most max(1, floor(step / time_weight)) time steps.
PmSteerParams pm_steer_params_for(const PlanningSpace& space, double step, double time_weight);

/// One time step of acceleration `a` from `from`; the new velocity is projected onto the speed disc
/// when it would leave it (the projection of a point onto a convex set that holds from.v moves it no
/// farther from from.v, so the step's |a| does not grow).
PmState pm_step(const PmState& from, Vec2 a, double max_speed);
/// The same with the lanes' rules of `p` (PmSteerParams::lanes): the new velocity turned into the
/// lane's direction and shortened to the speed limit of the lanes its step touches, the acceleration
/// that gives it then shortened to max_accel again (so the step may still break a rule, which the
/// validator then refuses).
PmState pm_step(const PmState& from, Vec2 a, const PmSteerParams& p);

/// The time reversal of pm_step: the state one time step before `to` from which the constant
/// acceleration `a` reaches it (velocity to.v - a, then position to.xy - (v + to.v) / 2). Its velocity is
/// projected onto the speed disc, and with the lanes' rules turned into the lane's direction at to's
/// position and shortened to the speed limit of the lanes the step touches, the acceleration then
/// shortened to max_accel again (as pm_step; the validator decides the step).
PmState pm_step_back(const PmState& to, Vec2 a, const PmSteerParams& p);

/// The constant acceleration that would take (p, v) to q in `steps` steps (>= 1), shortened to
/// |a| <= max_accel (direction kept).
Vec2 pm_aim(Vec2 p, Vec2 v, Vec2 q, int steps, double max_accel);

/// Whether a point-mass state lies in a goal that accepts it: position and time, and under the goal
/// rules its speed |v| and orientation atan2(vy, vx) (validate_trajectory's test).
bool pm_in_goal(const PlanningSpace& space, const PmState& x);

/// The states after `from` of the two constant-acceleration pieces of pm_connect (core/vehicle.hpp)
/// that reach `to` exactly, one per time step (to.s.t - from.s.t rounded, at least 2 steps), the last
/// state being `to` itself; nullopt when a piece needs |a| > max_accel or a state leaves the speed
/// limit (and the lanes' speed bounds). Only the dynamics are checked here: the caller checks each step.
std::optional<std::vector<PmState>> pm_bridge(const PmState& from, const PmState& to, const PmSteerParams& p);

/// A goal state for a backward tree's root, sampled (up to `attempts` tries): a time step of a goal's
/// window (PlanningSpace::sample_goal, rounded onto the grid, at least 2 steps after the start), a speed
/// the goal accepts (uniform in its velocity interval; else uniform in [0, 1.5] times the initial speed,
/// or in [0, max_speed / 2] from rest) and a heading it accepts (uniform in its orientation interval;
/// else toward the goal from the start, turned into the lane's direction), below the speed limits;
/// kept when pm_in_goal accepts it and the body there is valid (MotionValidator::check_pm_state).
std::optional<PmState> pm_sample_goal_state(const PlanningSpace& space, std::mt19937_64& rng, const PmSteerParams& p,
                                            int attempts);

/// A motion from `from` into a goal, as the states after it (one per time step; the last in a goal,
/// pm_in_goal), or nullopt: for each goal alternative, the goal point nearest to `from`, an arrival
/// velocity the goal accepts (the middle of its velocity interval, along the middle of its
/// orientation interval or else toward the point) and a few arrival times in its window; the two
/// constant-acceleration pieces of pm_connect (core/vehicle.hpp) that reach it exactly, when both keep
/// |a| <= max_accel and the speed limit. Only the dynamics are checked here: the caller checks each step.
std::optional<std::vector<PmState>> pm_goal_connection(const PlanningSpace& space, const PmState& from,
                                                       const PmSteerParams& p);

}  // namespace mortonplan
