#pragma once
// Small exact planar primitives shared by the collision world and the drivable area.
// All functions are pure and allocation-free.

#include <algorithm>
#include <cstddef>

#include "mortonplan/core/vec2.hpp"

namespace mortonplan::detail {

/// Squared distance from p to the segment [a, b]; *s (if given) receives the closest parameter in [0, 1].
inline double point_segment_d2(Vec2 p, Vec2 a, Vec2 b, double* s = nullptr) {
  const Vec2 ab = b - a;
  const double l2 = norm2(ab);
  double u = l2 > 0.0 ? dot(p - a, ab) / l2 : 0.0;
  u = std::clamp(u, 0.0, 1.0);
  if (s) *s = u;
  return norm2(p - (a + ab * u));
}

/// Squared distance between segments [p, q] and [a, b] (0 when they intersect).
inline double segment_segment_d2(Vec2 p, Vec2 q, Vec2 a, Vec2 b) {
  const Vec2 d = q - p, e = b - a;
  const double o1 = cross(d, a - p), o2 = cross(d, b - p);
  const double o3 = cross(e, p - a), o4 = cross(e, q - a);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) return 0.0;
  return std::min(std::min(point_segment_d2(p, a, b), point_segment_d2(q, a, b)),
                  std::min(point_segment_d2(a, p, q), point_segment_d2(b, p, q)));
}

/// Crossing-number parity test (interior; the boundary is classified arbitrarily, callers add a
/// distance test for closed containment).
inline bool point_in_polygon_parity(const Vec2* v, std::size_t n, Vec2 p) {
  bool inside = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2 a = v[j], b = v[i];
    if ((b.y > p.y) != (a.y > p.y)) {
      const double x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (p.x < x) inside = !inside;
    }
  }
  return inside;
}

/// Squared distance from p to the boundary of the polygon v[0..n).

}  // namespace mortonplan::detail
