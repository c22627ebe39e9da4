#pragma once
// Axis-aligned boxes in the plane and in space-time (x, y, t).

#include <algorithm>
#include <limits>

#include "mortonplan/core/vec2.hpp"

namespace mortonplan {

/// Axis-aligned rectangle [lo.x, hi.x] x [lo.y, hi.y]. Default-constructed boxes are empty
/// (lo = +inf, hi = -inf) so that expand() works as a running union.
struct Aabb2 {
  Vec2 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  Vec2 hi{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};

  bool empty() const { return lo.x > hi.x || lo.y > hi.y; }
  void expand(Vec2 p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  }
  void expand(const Aabb2& b) {
    if (b.empty()) return;
    expand(b.lo);
    expand(b.hi);
  }
  /// Grows the box by margin on every side.
  Aabb2 inflated(double margin) const { return {lo - Vec2{margin, margin}, hi + Vec2{margin, margin}}; }
  bool contains(Vec2 p) const { return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y; }
  bool overlaps(const Aabb2& b) const { return lo.x <= b.hi.x && b.lo.x <= hi.x && lo.y <= b.hi.y && b.lo.y <= hi.y; }
  Vec2 center() const { return (lo + hi) * 0.5; }
  Vec2 size() const { return hi - lo; }
  bool operator==(const Aabb2&) const = default;
};

/// Space-time box: a plane box times a closed time interval [t0, t1] [time steps].
struct Aabb3 {
  Aabb2 xy;
  double t0 = std::numeric_limits<double>::infinity();
  double t1 = -std::numeric_limits<double>::infinity();

  bool empty() const { return xy.empty() || t0 > t1; }
  void expand(const Aabb3& b) {
    if (b.empty()) return;
    xy.expand(b.xy);
    t0 = std::min(t0, b.t0);
    t1 = std::max(t1, b.t1);
  }
  bool overlaps(const Aabb3& b) const { return xy.overlaps(b.xy) && t0 <= b.t1 && b.t0 <= t1; }
};

}  // namespace mortonplan
