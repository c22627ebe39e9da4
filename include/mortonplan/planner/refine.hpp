#pragma once
// Path refinement by shortcutting, usable on the output of any planner (docs/refine.md).
//
// Contract: refine_path keeps the first and the last waypoint bit for bit (so the start and the
// goal of a valid path stay satisfied), keeps the time of every waypoint it keeps, and only puts in
// motions that MotionValidator::check_motion accepts. Every motion of the result is either a motion
// of the input or a motion the validator accepted, so the result passes validate_path whenever
// the input does. Neither length_xy nor length_xyt(time_weight) of the result exceeds the input's
// (checked on the final result; the input is returned when that fails by rounding).
// Deterministic for (validator, path, options). Thread safety: reentrant; the validator is only
// used through its const methods.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "mortonplan/collision/motion_validator.hpp"
#include "mortonplan/core/deadline.hpp"
#include "mortonplan/core/state.hpp"
#include "mortonplan/core/vec2.hpp"

namespace mortonplan {

struct RefineOptions {
  /// Greedy passes before and after the random phase; each pass stops early once one changes nothing.
  std::size_t max_rounds = 4;
  /// Random shortcut attempts between two random points of the path (each costs up to 3 motion checks).
  std::size_t random_attempts = 200;
  /// Bisection steps when searching the farthest reachable point inside a segment; 0 = vertex-only
  /// shortcuts (both in the greedy pass and in the random phase).
  std::size_t interior_steps = 12;
  std::uint64_t seed = 1;
  /// w of the (x, y, w*t) objective [map units per time step]; a shortcut is taken only when it
  /// shortens length_xyt(w) and does not lengthen length_xy.
  double time_weight = 1.0;
  /// Once it passes, every further shortcut is refused without a check, so refine_path returns
  /// soon after with what it has (a valid path whenever the input is).
  Deadline deadline;
  /// Keep the path's arrival (its last motion's speed and the heading of its last motion that moves
  /// in the plane: what a goal's velocity and orientation ask of it): the waypoints from the start of
  /// that last moving motion on are kept as they are, and only the path up to it is refined.
  bool keep_arrival = false;
};

struct RefineStats {
  std::size_t checks = 0;     ///< MotionValidator::check_motion calls
  std::size_t shortcuts = 0;  ///< accepted replacements
  std::size_t waypoints_before = 0;
  std::size_t waypoints_after = 0;
  double length_xy_before = 0.0;  ///< [map units]
  double length_xy_after = 0.0;
  double length_xyt_before = 0.0;  ///< with RefineOptions::time_weight
  double length_xyt_after = 0.0;
  bool stopped_at_deadline = false;  ///< the deadline passed before refinement ended
};

/// Shortens `path` (see the contract above). Paths with fewer than 3 waypoints are returned as they are.
/// A sub-path i..j is replaced by the straight motion from i to j (or to a point inside a later
/// segment, at its interpolated time) only when check_motion accepts every new motion.
Path refine_path(const MotionValidator& validator, const Path& path, const RefineOptions& options = {},
                 RefineStats* stats = nullptr);

/// A point-mass trajectory (Constraints::point_mass: a state per time step, `velocity` per state [map
/// units per step]) shortened in place: up to options.random_attempts random pairs of states i < j
/// (j - i >= 2) whose states between are replaced by the two constant-acceleration pieces that join
/// them exactly (pm_connect, core/vehicle.hpp), taken only when every new step passes
/// MotionValidator::pm_step_fault and the planar length shrinks. The first and last states and
/// every state's time are kept, so the start, the arrival and the goal stay as they were; the result
/// passes validate_trajectory whenever the input does. Deterministic for (validator, input, options).
/// `initial_heading` [rad]: the rectangle's heading before the vehicle moves (the problem's initial
/// orientation).
void refine_trajectory(const MotionValidator& validator, Path& path, std::vector<Vec2>& velocity,
                       double initial_heading, const RefineOptions& options = {}, RefineStats* stats = nullptr);

}  // namespace mortonplan
