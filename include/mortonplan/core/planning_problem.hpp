#pragma once
// Planning problem: initial state and alternative goal states.

#include <cstdint>
#include <optional>
#include <vector>

#include "mortonplan/core/shape.hpp"
#include "mortonplan/core/state.hpp"

namespace mortonplan {

/// One goal state; a path ends in the goal when its last waypoint satisfies position and time.
/// Velocity and orientation intervals are read and shown, not enforced (docs/semantics.md).
struct GoalState {
  /// World-frame goal region given as shapes; empty together with lanelet_ids = anywhere.
  ShapeSet position;
  /// Goal lanelets (CommonRoad <lanelet ref>); their polygons are appended to `position`
  /// by the reader, ids kept for output.
  std::vector<std::int64_t> lanelet_ids;
  Interval time;                        ///< [time steps]
  std::optional<Interval> velocity;     ///< [m/s], informational
  std::optional<Interval> orientation;  ///< [rad], informational

  bool has_position() const { return !position.empty(); }
  /// Position and time test of a state.
  bool reached(const StateXYT& s) const;
  bool operator==(const GoalState&) const = default;
};

struct PlanningProblem {
  std::int64_t id = 0;
  StateXYT initial;                           ///< initial position and time [time steps]
  std::optional<double> initial_velocity;     ///< [m/s]
  std::optional<double> initial_orientation;  ///< [rad]
  std::vector<GoalState> goals;               ///< alternatives

  /// Index of the first goal reached by s, or nullopt.
  std::optional<std::size_t> goal_reached(const StateXYT& s) const;
  /// Latest goal time over all alternatives [time steps].
  double latest_goal_time() const;
  bool operator==(const PlanningProblem&) const = default;
};

}  // namespace mortonplan
