#pragma once
// The criteria by which CommonRoad's solution checker (commonroad_dc.feasibility, and the benchmark's
// acceptance of a submission) judges a point-mass (PM) solution trajectory, applied to the states of
// a solution file (docs/commonroad.md, "What the solution files satisfy"). `validate SCENARIO
// SOLUTION.xml` and `plan --solution` report the first criterion that fails.
//
// Units: positions in map units (metres), velocities in m/s, times in time steps; the scenario's dt
// [s per step] converts.

#include <cstddef>
#include <optional>
#include <span>
#include <string>

#include "mortonplan/collision/motion_validator.hpp"
#include "mortonplan/core/planning_problem.hpp"

namespace mortonplan {

/// The tolerances of the criteria, as CommonRoad's checker applies them.
struct SolutionTolerances {
  double position = 0.1;     ///< the first state from the initial position [m]
  double orientation = 0.1;  ///< its heading atan2(vy, vx) from the initial orientation [rad] (when moving)
  double velocity = 2.0;     ///< its speed from the initial velocity [m/s]
  double step = 0.02;        ///< a simulated step from the next state, per coordinate [m, m/s]
};

struct SolutionVerdict {
  bool accepted = false;
  std::optional<std::size_t> state;  ///< the state (its index in the trajectory) a failed criterion names
  std::optional<std::size_t> goal;   ///< accepted: the goal alternative the first state in a goal reaches
  /// "accepted (goal 0 at state 41)" or the first failure, e.g. "step 17 -> 18: needs |a| = 23.4 m/s^2
  /// > 11.5".
  std::string reason;
};

/// The criteria, in order, for the trajectory `path` (x, y, t = time step, one state per step) with
/// velocities `velocity` [m/s] planned for `problem`, with the vehicle of validator.constraints()
/// (point_mass: its a_max, body and speed limit; max_accel, vehicle_length and vehicle_width must be
/// set): (1) the first state at the initial time step, within tolerances.position of the initial
/// position, its speed within tolerances.velocity of the initial velocity and, when the vehicle
/// moves (initial velocity or the state's speed above 0.1 m/s), its heading within
/// tolerances.orientation of the initial orientation; (2) for every consecutive pair, some constant
/// input a with |a| <= a_max whose simulation over dt (x1 = x0 + v0 dt + a dt^2 / 2, v1 = v0 + a dt)
/// reproduces the next state's position and velocity within tolerances.step per coordinate (decided
/// exactly: the inputs that meet both tolerances form a box, which must meet the disc |a| <= a_max);
/// (3) |v| <= v_max at every state when the vehicle has one; (4) some state lies in a goal state: its
/// time step, position, speed |v| and orientation atan2(vy, vx) (the last two under the goal rules of
/// the constraints); (5) no state collides: the vehicle's cover discs (constraints.radius at
/// pm_cover_offset along the heading, core/vehicle.hpp; the one disc without the point mass, plus the
/// clearance) against the obstacles at that step; (6) with road keeping, the vehicle's rectangle (heading atan2(vy,
/// vx), the last heading moved in while at rest) inside the drivable area at every state.
SolutionVerdict check_solution_criteria(const MotionValidator& validator, const PlanningProblem& problem,
                                        std::span<const StateXYT> path, std::span<const Vec2> velocity,
                                        const SolutionTolerances& tolerances = {});

}  // namespace mortonplan
