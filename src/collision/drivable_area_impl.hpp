#pragma once
// The drivable area's internals (private to src/collision): the polygons with their edge slabs,
// the convex pieces, and DrivableArea::Impl, shared by drivable_area.cpp (construction, point and
// segment containment) and drivable_area_body.cpp (the vehicle rectangle and the point-mass step).
// Not installed.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "mortonplan/collision/detail/bvh.hpp"
#include "mortonplan/collision/detail/geometry.hpp"
#include "mortonplan/collision/drivable_area.hpp"

namespace mortonplan {
namespace detail::drivable_area {

/// Points within this distance of a polygon boundary count as on it [map units].
constexpr double kBoundaryTol = 1e-9;
/// Uncovered stretches of a segment shorter than this are closed [map units] (docs/collision.md).
constexpr double kGapTol = 1e-4;
/// Uncovered stretches no longer than this count as no gap at all when a caller asks whether a
/// segment is covered exactly: their points lie within kBoundaryTol of a polygon (rounding between
/// neighbouring polygons' crossing parameters) [map units].
constexpr double kExactGap = 2.0 * kBoundaryTol;

/// How a segment or convex polygon lies in the union: not at all (some point outside, beyond the
/// gap rule), exactly (every point in the union up to kExactGap), or only with gaps shorter than
/// kGapTol closed along the chords tested.
enum class Cover { Out, Exact, Gapped };

struct Poly {
  std::uint32_t v0 = 0, nv = 0;
  Aabb2 box;
  bool convex = false;  ///< convex and simple: a segment is inside iff both its endpoints are
  // Edge slabs: the box is cut across `axis` into `slabs` equal slabs; slab i lists (from
  // slab_edges[s0 + slab_offsets[...]]) every edge whose extent along `axis` overlaps it, so a
  // query along a line or a short range of that axis visits only those edges.
  int axis = 0;
  std::uint32_t slabs = 1;
  std::uint32_t off0 = 0;  ///< first of slabs + 1 offsets in Impl::slab_offsets
};

/// A convex quadrilateral between consecutive points of a lanelet's bounds, verified at build time
/// to lie inside its lanelet's polygon: a segment with both endpoints in one piece is inside.
struct Piece {
  Vec2 v[4];
  Aabb2 box;
  double orient = 1.0;  ///< +1 counter-clockwise, -1 clockwise
};

struct Span {
  double lo, hi;
};

/// drivable_area_body.cpp's per-thread scratch buffers (defined there).
struct BodyScratch;

}  // namespace detail::drivable_area

using namespace detail::drivable_area;  // NOLINT: the internals of this area's two units

struct DrivableArea::Impl {
  std::vector<Vec2> verts;
  std::vector<std::uint32_t> slab_offsets;  ///< per polygon, slabs + 1 offsets into slab_edges
  std::vector<std::uint32_t> slab_edges;    ///< edge k = (v[k - 1], v[k]), k in [0, nv)
  std::vector<Poly> polys;                  ///< in BVH slot order
  detail::Bvh bvh;
  std::vector<Piece> pieces;  ///< in piece_bvh slot order
  detail::Bvh piece_bvh;
  Aabb2 bounds;

  /// q in the closed convex piece (on an edge counts).
  static bool piece_contains(const Piece& p, Vec2 q) {
    if (!p.box.contains(q)) return false;
    for (int k = 0; k < 4; ++k)
      if (cross(p.v[(k + 1) % 4] - p.v[k], q - p.v[k]) * p.orient < 0.0) return false;
    return true;
  }

  /// The parameter span of a + u (b - a), u in [0, 1], inside the convex piece; false when empty.
  static bool piece_span(const Piece& p, Vec2 a, Vec2 b, Span& out) {
    return detail::convex_span(p.v, p.orient, a, b, &out.lo, &out.hi);
  }

  /// Every point of a-b is covered by polygon p (no gap at all, unlike contains_segment's union).
  bool poly_covers_segment(const Poly& p, Vec2 a, Vec2 b) const;
  /// The convex quads [r_i, r_i+1, l_i+1, l_i] of a lanelet whose bounds have equal point counts and
  /// whose polygon p is simple, each kept only if all four of its edges lie in p: then the whole
  /// quad does (a self-intersecting polygon could reach into a quad through a bound edge). Two edges
  /// are edges of p itself; the "rungs" r_i-l_i are checked once each.
  void add_pieces(const Lanelet& l, const Poly& p, std::vector<Piece>& out) const;

  static double along(Vec2 v, int axis) { return axis == 0 ? v.x : v.y; }
  static double across(Vec2 v, int axis) { return axis == 0 ? v.y : v.x; }

  /// Builds p's edge slabs (construction only).
  void build_slabs(Poly& p);
  /// The slabs [s0, s1] overlapping [a, b] along p's axis (clamped to the box's slabs).
  static std::pair<std::uint32_t, std::uint32_t> slab_range(const Poly& p, double a, double b, double lo, double w) {
    auto idx = [&](double x) {
      if (!(w > 0.0)) return std::uint32_t{0};
      const double f = std::floor((x - lo) / w);
      return static_cast<std::uint32_t>(std::clamp(f, 0.0, double(p.slabs - 1)));
    };
    return {idx(a), idx(b)};
  }
  /// Calls f(k) for the edges (v[k - 1], v[k]) of every slab overlapping [a, b] along p's axis (an
  /// edge may come more than once); a range outside the box visits nothing.
  template <class F>
  void for_edges(const Poly& p, double a, double b, F&& f) const {
    const double lo = along(p.box.lo, p.axis), hi = along(p.box.hi, p.axis);
    if (b < lo || a > hi) return;
    const auto [s0, s1] = slab_range(p, a, b, lo, (hi - lo) / p.slabs);
    for (std::uint32_t i = s0; i <= s1; ++i)
      for (std::uint32_t e = slab_offsets[p.off0 + i]; e < slab_offsets[p.off0 + i + 1]; ++e) f(slab_edges[e]);
  }
  /// Crossing-number parity of q, with the ray cast across p's axis (the slab of q's line holds
  /// every edge the line crosses; each edge is counted once since one slab is visited).
  bool parity(const Poly& p, Vec2 q) const {
    const Vec2* v = verts.data() + p.v0;
    const int ax = p.axis;
    const double c = along(q, ax), o = across(q, ax);
    bool inside = false;
    for_edges(p, c, c, [&](std::uint32_t k) {
      const Vec2 e0 = v[k == 0 ? p.nv - 1 : k - 1], e1 = v[k];
      const double a0 = along(e0, ax), a1 = along(e1, ax);
      if ((a1 > c) != (a0 > c)) {
        const double x = across(e0, ax) + (c - a0) * (across(e1, ax) - across(e0, ax)) / (a1 - a0);
        if (o < x) inside = !inside;
      }
    });
    return inside;
  }
  /// q within tol of p's boundary.
  bool near_boundary(const Poly& p, Vec2 q, double tol) const {
    const Vec2* v = verts.data() + p.v0;
    bool near = false;
    const double c = along(q, p.axis);
    for_edges(p, c - tol, c + tol, [&](std::uint32_t k) {
      near = near || detail::point_segment_d2(q, v[k == 0 ? p.nv - 1 : k - 1], v[k]) <= tol * tol;
    });
    return near;
  }

  bool poly_contains(const Poly& p, Vec2 q) const {
    if (!p.box.inflated(kBoundaryTol).contains(q)) return false;
    return parity(p, q) || near_boundary(p, q, kBoundaryTol);
  }

  // ---- segments (drivable_area.cpp) ----

  /// How the segment a-b lies in the union (contains_segment's rules: it is inside unless Out).
  /// With `want_exact` the answer tells Exact from Gapped; without it an inside answer may be either.
  Cover segment_cover(const DrivableArea& area, Vec2 a, Vec2 b, bool want_exact) const;
  /// Appends to `out` the parameter spans of [a, b] lying in polygon p (closed).
  void covered_spans(const Poly& p, Vec2 a, Vec2 b, std::vector<double>& params, std::vector<Span>& out) const;

  // ---- convex polygons and vehicle bodies (drivable_area_body.cpp) ----

  /// The closed convex polygon k[0..n) (counter-clockwise, no collinear vertices, n >= 3) lies in the
  /// closed union, up to contains_segment's rules. Method: slice k across the direction u of its
  /// longest edge at every position along u where the arrangement of the union's edges inside k
  /// changes (k's vertices, union vertices inside k, union edges crossing k's boundary or each
  /// other inside k). Inside one slice the union's edges run from side to side without meeting, so
  /// every cell of the arrangement there (inside or outside every polygon as a whole, a hole
  /// included) crosses the slice's middle chord: k is inside iff every middle chord is (the union
  /// is closed, so the slicing lines and k's boundary follow).
  ///
  /// `axis` (a unit vector), when given, replaces the longest edge's direction as u. With
  /// `want_exact` the answer tells Exact from Gapped (every chord is tested); without it an inside
  /// answer may be either.
  Cover convex_cover(const DrivableArea& area, const Vec2* k, std::size_t n, const Vec2* axis, bool want_exact) const;
  /// convex_cover's fast paths: a convex piece or a convex polygon holding every vertex of k[0..n)
  /// (whose box is q) holds k.
  bool convex_held_by_one(const Vec2* k, std::size_t n, const Aabb3& q) const;
  /// convex_cover's union edges inside k[0..n) (whose box is q): every polygon edge near q clipped to
  /// k, into sc.clipped, with the positions of its clipped ends along u appended to sc.cuts.
  void clip_union_edges(const Vec2* k, std::size_t n, Vec2 u, const Aabb3& q, BodyScratch& sc) const;
  bool convex_inside(const DrivableArea& area, const Vec2* k, std::size_t n) const;
  /// convex_cover for the hull h[0..n) from convex_hull, a point or a segment included.
  Cover hull_cover(const DrivableArea& area, const Vec2* h, std::size_t n, const Vec2* axis, bool want_exact) const;
  /// The rectangle at centre c, unit heading dir, half length hl, half width hw lies in the union.
  bool body_inside(const DrivableArea& area, Vec2 c, Vec2 dir, double hl, double hw) const;
  /// The hull of the rectangles (half sizes hl, hw) at ca heading da and at cb heading db lies in
  /// the union: for a translation along a-b, the exact sweep. Sliced across `axis` (the rectangles'
  /// own slicing direction, so that the gap rule is measured along their chords' direction).
  bool hull2_inside(const DrivableArea& area, Vec2 ca, Vec2 da, Vec2 cb, Vec2 db, double hl, double hw,
                    Vec2 axis) const;
};

}  // namespace mortonplan
