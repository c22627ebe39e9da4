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

/// The parameter span [*lo, *hi] of a + u (b - a), u in [0, 1], inside the closed convex polygon
/// v[0..N) whose vertices turn the way `orient` says (+1 counter-clockwise, -1 clockwise): clipped
/// against each edge's half-plane (Cyrus-Beck). False when the span is empty.
template <int N>
bool convex_span(const Vec2 (&v)[N], double orient, Vec2 a, Vec2 b, double* lo, double* hi) {
  const Vec2 d = b - a;
  double l = 0.0, h = 1.0;
  for (int k = 0; k < N; ++k) {
    const Vec2 e = v[(k + 1) % N] - v[k];
    const double c0 = cross(e, a - v[k]) * orient, c1 = cross(e, d) * orient;  // inside: c0 + u c1 >= 0
    if (c1 == 0.0) {
      if (c0 < 0.0) return false;
    } else if (c1 > 0.0) {
      l = std::max(l, -c0 / c1);
    } else {
      h = std::min(h, -c0 / c1);
    }
    if (l > h) return false;
  }
  *lo = l;
  *hi = h;
  return true;
}

}  // namespace mortonplan::detail
