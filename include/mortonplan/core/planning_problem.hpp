#pragma once
// Planning problem: initial state and alternative goal states.

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "mortonplan/core/shape.hpp"
#include "mortonplan/core/state.hpp"

namespace mortonplan {

/// One goal state; a path ends in the goal when its last waypoint satisfies position and time, and,
/// under the goal rules (Constraints::goal_velocity / goal_orientation), when its arrival's speed and
/// heading lie in the velocity and orientation intervals (docs/semantics.md, "Goal speed and heading").
struct GoalState {
  /// World-frame goal region given as shapes; empty together with lanelet_ids = anywhere.
  ShapeSet position;
  /// Goal lanelets (CommonRoad <lanelet ref>); their polygons are appended to `position`
  /// by the reader, ids kept for output.
  std::vector<std::int64_t> lanelet_ids;
  Interval time;                        ///< [time steps]
  std::optional<Interval> velocity;     ///< [m/s]
  std::optional<Interval> orientation;  ///< [rad], any real bounds (compared modulo 2 pi)

  bool has_position() const { return !position.empty(); }
  /// Position and time test of a state.
  bool reached(const StateXYT& s) const;
  /// Whether a speed [m/s] lies in the velocity interval (true without one).
  bool speed_ok(double mps) const { return !velocity || velocity->contains(mps); }
  /// Whether a heading [rad] lies in the orientation interval modulo 2 pi (true without one).
  bool heading_ok(double rad) const;
  bool operator==(const GoalState&) const = default;
};

/// How a path arrives (docs/semantics.md, "Goal speed and heading"): the planar speed of its last
/// motion [map units per time step] (0 for a path of one state), and the heading [rad, atan2] of its
/// last motion that moves in the plane (nullopt when none does).
struct Arrival {
  double speed = 0.0;
  std::optional<double> heading;
};
Arrival arrival_of(std::span<const StateXYT> path);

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
