#pragma once
// An independent second judge of a path (internal to the eval area, used by `stress`): dense
// sampling in time, with its own geometry written from docs/semantics.md and the Scenario's plain
// data. It shares no code with the collision area (no CollisionWorld, no MotionValidator, no
// core/shape.cpp distance or pose interpolation), so a bug there cannot hide a bad path here.
//
// Sampling can only show a violation, never prove its absence. What it guarantees: between two
// consecutive samples of a motion, no point of the vehicle or of an obstacle moves by more than
// `resolution` [map units] relative to the other (the sample count is chosen from the motion's own
// length and the largest speed of any obstacle point, rotation included), and every integer time
// step a motion crosses and both its ends are samples. So a collision whose penetration depth
// exceeds resolution / 2 at some instant is always caught; one that only grazes (shallower than
// that, or only touching, which the exact semantics count as a collision) may be missed.
// Thread safety: reentrant.

#include <cstddef>
#include <span>
#include <string>

#include "mortonplan/core/constraints.hpp"
#include "mortonplan/core/scenario.hpp"

namespace mortonplan::detail {

struct DenseCheckOptions {
  /// Largest relative displacement between consecutive samples [map units]; 0 = 1e-3 x the extent
  /// of the map (lanelet bounds, explicit bounds and the path itself).
  double resolution = 0.0;
  /// Upper bound on the samples of one motion (beyond it the guarantee above is weakened, and the
  /// verdict says so in `capped`).
  std::size_t max_samples_per_motion = 20000;
  /// A penetration, overshoot or miss at most this deep is not reported [map units, time steps]:
  /// the two judges round differently, and touching is not what sampling is for.
  double tolerance = 1e-9;
  /// Road keeping tolerance [map units]: the semantics close lanelet seams shorter than 1e-4.
  double road_tolerance = 1e-4;
};

struct DenseVerdict {
  bool ok = true;
  /// The first violation found, one line, e.g. "waypoint 3 -> 4: obstacle 7 at t=4.25 (penetration
  /// 0.31)"; empty when ok.
  std::string reason;
  std::size_t samples = 0;  ///< instants examined
  bool capped = false;      ///< some motion hit max_samples_per_motion
};

/// Judges `path` for `problem` of `scenario` under `constraints`: start, strictly increasing t,
/// maximum speed, bounds and road keeping (point in lanelet polygons at every sample), collisions
/// at every sample (disc of the constraint's radius against each obstacle's shape at that instant),
/// and the last waypoint in a goal region.
DenseVerdict dense_check_path(const Scenario& scenario, const PlanningProblem& problem, const Constraints& constraints,
                              std::span<const StateXYT> path, const DenseCheckOptions& options = {});

/// Signed distance from p to a world-frame shape [map units]: negative inside (minus the depth),
/// 0 on the boundary. Exposed for the tests.
double dense_signed_distance(const Shape& world_shape, Vec2 p);
/// The world-frame shapes of `obstacle` at time t [time steps] (docs/semantics.md: interpolated
/// pose, occupancy-set unions at and between steps); empty when it does not exist at t.
ShapeSet dense_footprint(const Obstacle& obstacle, double t);

}  // namespace mortonplan::detail
