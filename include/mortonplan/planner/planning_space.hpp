#pragma once
// What every planner derives from a request: the sampling box in (x, y, t), the goal sampler, the
// time metric, and the shared MotionValidator: the one the request lends (PlanRequest::validator),
// else its own, built with the request's `collision` parameter as backend (bvh when it has none).
//
// Sampling box: Scenario::bounds when set; else the drivable area's bounding box when road
// keeping is on; else the box around start, goals, lanelets and obstacles. Time: [t0, t_max],
// t0 the initial time, t_max the latest goal time.

#include <memory>
#include <optional>
#include <random>
#include <span>

#include "mortonplan/collision/motion_validator.hpp"
#include "mortonplan/core/aabb.hpp"
#include "mortonplan/core/deadline.hpp"
#include "mortonplan/planner/planner.hpp"

namespace mortonplan {

/// *request.validator (not null), after checking that it was built for request.scenario (the same
/// object), request.constraints and the backend of the request's `collision` parameter. Throws
/// InputError "plan request: the validator it lends was built for ..." otherwise.
const MotionValidator& lent_validator(const PlanRequest& request);

class PlanningSpace {
 public:
  /// Throws InputError when the problem index is out of range, the problem has no goal, or the
  /// request lends a validator (PlanRequest::validator) built for another scenario, other
  /// constraints or another collision backend; TimeLimitReached when `deadline` passes while its own
  /// validator's collision world and drivable area are built.
  explicit PlanningSpace(const PlanRequest& request, const Deadline& deadline = Deadline());

  const Scenario& scenario() const { return *scenario_; }
  const PlanningProblem& problem() const { return *problem_; }
  const MotionValidator& validator() const { return *validator_; }
  const Constraints& constraints() const { return validator_->constraints(); }
  const Aabb2& sampling_box() const { return box_; }
  /// The run's deadline (given at construction): what the search's own set-up steps check.
  const Deadline& deadline() const { return deadline_; }
  double t0() const { return problem_->initial.t; }
  double t_max() const { return t_max_; }

  /// Uniform state in sampling_box() x [t0, t_max].
  StateXYT sample_uniform(std::mt19937_64& rng) const;
  /// A state in one goal region (alternative picked uniformly): position uniform in the region's
  /// bounding box, rejected until inside (falls back to the region's centre); t uniform in the goal
  /// time interval clipped to [t0, t_max].
  StateXYT sample_goal(std::mt19937_64& rng) const;
  /// A point of goal `g` closest to p (p itself when inside; for shapes without a closed form, the
  /// centre of the nearest shape).
  Vec2 goal_target(std::size_t g, Vec2 p) const;
  /// A point of goal `g`'s region on the ray from p in direction `heading` [rad] within `reach`
  /// [map units] of p, near where the ray enters it (p + reach / 4 along the ray when p is inside), or
  /// nullopt when the ray misses it (found by sampling 16 points, then bisection).
  std::optional<Vec2> goal_along(std::size_t g, Vec2 p, double heading, double reach) const;

  /// Whether a path whose last motion is prev -> last ends in a goal that accepts its arrival under
  /// the constraints' goal rules (GoalState::reached, and with goal_velocity / goal_orientation the
  /// speed and heading of this motion, as validate_path computes them; a motion that does not move in
  /// the plane is refused by an orientation interval, since its heading is an earlier motion's).
  bool arrives(const StateXYT& prev, const StateXYT& last) const;
  /// The same for a path ending in the states `tail` (in path order; its heading is that of the
  /// tail's last motion that moves, so a tail that ends by waiting needs the motion before the wait).
  bool arrives(std::span<const StateXYT> tail) const;
  /// For a goal that accepts a stop (goal_velocity on, 0 in its velocity interval): when `last`
  /// lies in its region, the motion prev -> last moves in a heading it accepts, and its time window
  /// is open after last.t, the state that waits at last.xy until max(window start, last.t + 1 step)
  /// (capped at the window's end); a path ...prev, last, wait then arrives at speed 0. nullopt
  /// otherwise. The caller checks the waiting motion.
  std::optional<StateXYT> stop_in_goal(const StateXYT& prev, const StateXYT& last) const;
  /// How a path whose last motion is prev -> last can end in a goal: nullopt when it neither
  /// arrives (arrives()) nor can stop there (stop_in_goal()); else `wait` is empty when it arrives
  /// as it is, or holds the waiting state to append (the caller checks that motion).
  struct GoalEnding {
    std::optional<StateXYT> wait;
  };
  std::optional<GoalEnding> goal_ending(const StateXYT& prev, const StateXYT& last) const {
    if (arrives(prev, last)) return GoalEnding{};
    if (auto w = stop_in_goal(prev, last)) return GoalEnding{w};
    return std::nullopt;
  }
  /// The same for a path that is only the initial state (its heading: the initial orientation).
  bool start_arrives() const;
  /// Whether goal g accepts an arrival (speed [map units per time step], heading) under the goal rules.
  bool accepts_arrival(std::size_t g, double speed, std::optional<double> heading) const;

 private:
  const Scenario* scenario_;
  const PlanningProblem* problem_;
  Deadline deadline_;
  std::unique_ptr<const MotionValidator> own_;  ///< built here unless the request lends one
  const MotionValidator* validator_;            ///< own_, or the request's
  Aabb2 box_;
  double t_max_;
};

namespace detail {
/// Gives a nearest-neighbour index that can put off costly rebuilds (KdTreeIndex::set_deadline)
/// the run's deadline; other indices have nothing to put off.
template <class NN>
void watch_deadline(NN& index, const PlanningSpace& space) {
  if constexpr (requires { index.set_deadline(&space.deadline()); }) index.set_deadline(&space.deadline());
}
}  // namespace detail

}  // namespace mortonplan
