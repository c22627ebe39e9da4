#pragma once
// Validity of a whole path for a planning problem (docs/semantics.md).

#include <cstddef>
#include <optional>
#include <span>
#include <string>

#include "mortonplan/collision/motion_validator.hpp"

namespace mortonplan {

struct ValidationReport {
  bool valid = false;
  std::optional<std::size_t> waypoint;  ///< index of the offending waypoint (start of the bad motion)
  std::optional<Violation> violation;
  std::optional<std::size_t> goal_index;  ///< goal alternative reached when valid
  /// One line: "valid" or e.g. "waypoint 12 -> 13: collision with obstacle 438 at t=41.25".
  std::string reason;
};

/// Checks start, every motion, and that the last waypoint reaches one of the goals.
ValidationReport validate_path(const MotionValidator& validator, const PlanningProblem& problem,
                               std::span<const StateXYT> path);

/// With the point-mass model (Constraints::point_mass; docs/semantics.md, "Vehicle dynamics"): a
/// trajectory of states one time step apart with their velocities [map units per time step]. Checks
/// the start (the initial position and time, and velocity = initial_velocity_vector within 1e-9 map
/// units per step), the first state, every step (MotionValidator::check_pm_step; the rectangle's heading
/// at rest is the last heading it moved in, the initial orientation before it moves), and that the
/// last state lies in a goal: its position and time, and under the goal rules its speed |v| and its
/// orientation atan2(vy, vx), as CommonRoad judges a PM state. `waypoint` names the offending state.
ValidationReport validate_trajectory(const MotionValidator& validator, const PlanningProblem& problem,
                                     std::span<const StateXYT> path, std::span<const Vec2> velocity);

}  // namespace mortonplan
