#pragma once
// The drivable area: the union of lanelet polygons, with exact point and segment containment.
// Thread safety: const methods may be called concurrently.

#include <memory>
#include <span>

#include "mortonplan/core/aabb.hpp"
#include "mortonplan/core/deadline.hpp"
#include "mortonplan/core/lanelet.hpp"

namespace mortonplan {

class DrivableArea {
 public:
  /// Whether to precompute convex pieces (the quads between consecutive bound points, kept only
  /// when verified inside their lanelet) as a fast path; the answers are the same either way.
  enum class Pieces { Use, None };
  /// Checks `deadline` once per lanelet and during its BVH builds (throws TimeLimitReached).
  explicit DrivableArea(std::span<const Lanelet> lanelets, Pieces pieces = Pieces::Use,
                        const Deadline& deadline = Deadline());
  ~DrivableArea();
  DrivableArea(DrivableArea&&) noexcept;
  DrivableArea& operator=(DrivableArea&&) noexcept;

  bool empty() const;
  /// Convex pieces precomputed for the fast paths (0 with Pieces::None).
  std::size_t piece_count() const;
  Aabb2 bounds() const;
  /// Point in the closed union of polygons.
  bool contains(Vec2 p) const;
  /// Every point of the segment a-b lies in the union (gaps between neighbouring lanelets
  /// shorter than 1e-4 map units are closed; docs/semantics.md).
  bool contains_segment(Vec2 a, Vec2 b) const;

  /// The closed rectangle of a vehicle at centre `c`, heading `heading` [rad] (its length along the
  /// heading), `length` x `width` [map units], lies in the closed union: every point of it, so that a
  /// hole of the union under it, however small, refuses it. Exact up to contains_segment's rules (the
  /// 1e-9 boundary tolerance, gaps shorter than 1e-4 closed along the chords it tests) and rounding.
  /// The chords run across the rectangle's longest side (across the heading unless it is wider than
  /// long), so a seam narrower than 1e-4 between lanelets is closed or not by its angle to them: a
  /// 6e-5 sliver between neighbouring lanes refuses a car crossing it at under ~37 degrees to the
  /// chords, and a seam across the road (between successive lanelets) refuses a car heading along
  /// the road over it; a corner in a seam (a point outside) refuses it too.
  /// A zero length or width tests a segment, both zero the point c. False for a non-finite c or
  /// heading; throws InputError for a negative or non-finite length or width.
  bool contains_rectangle(Vec2 c, double heading, double length, double width) const;

  /// One point-mass step: the centre moves with constant acceleration from (p0, v0) to (p1, v1) over
  /// one time step (p(s) = p0 + v0 s + a s^2 / 2, v(s) = v0 + a s, a = v1 - v0, s in [0, 1]; callers
  /// guarantee p1 = p0 + (v0 + v1) / 2 up to rounding, and the position's linear term is taken so that
  /// p(1) = p1 exactly). Positions in map units, velocities in map units per step. The rectangle (as in
  /// contains_rectangle) has heading atan2(v(s)) while v(s) != 0 and `rest_heading` [rad] where
  /// v(s) = 0 (v0 = 0, v1 = 0, or v0 and v1 exactly opposite: then v passes through 0 once; heading
  /// and heading + pi are the same rectangle). True only if the rectangle lies in the closed union at
  /// every instant s in [0, 1]: never true for a step that leaves it at any instant (up to
  /// contains_rectangle's rules and rounding). Every rectangle it tests is tested as
  /// contains_rectangle(c, atan2(v)) (or rest_heading) tests it, among them both ends and the
  /// rest instant: true only if contains_rectangle accepts those. Between them the sweep is bounded
  /// by convex hulls sliced across the body's own axis (so the gap rule is measured along the body's
  /// chord direction, within half the heading's turn over a sub-interval); where the heading turns
  /// fast the bound (no one axis) must lie in the union without the gap rule. A step between
  /// accepted ends may still have an instant between them whose corner dips into a seam narrower
  /// than 1e-4, which contains_rectangle alone would refuse. Conservative: it may refuse a step that
  /// stays inside, but only when (a) at some instant the body comes closer than 1e-3 map units to the union's
  /// complement, or (b) the step needs more than 128 convex tests (bisections of [0, 1], at most 24
  /// deep): only where the heading turns fast (|v| small against |a|) while the body is near the
  /// boundary, e.g. a body spinning through v ~ 0 in a narrow lane. Straight steps (v0, v1 parallel or
  /// zero, judged on the exact cross product) are exact: no margin. False for a non-finite state or rest_heading;
  /// throws as contains_rectangle. No allocation once warm (per-thread scratch).
  bool contains_pm_step(Vec2 p0, Vec2 v0, Vec2 p1, Vec2 v1, double rest_heading, double length, double width) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mortonplan
