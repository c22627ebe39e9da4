#include "mortonplan/collision/drivable_area.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "mortonplan/collision/detail/bvh.hpp"
#include "mortonplan/collision/detail/geometry.hpp"
#include "mortonplan/core/error.hpp"

namespace mortonplan {
namespace {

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

// Convex and simple: every turn has the same sign (collinear vertices allowed) and the boundary
// turns once in total (a pentagram turns twice).
bool is_convex(const std::vector<Vec2>& v) {
  const std::size_t n = v.size();
  int sign = 0;
  double turning = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 e0 = v[(i + 1) % n] - v[i], e1 = v[(i + 2) % n] - v[(i + 1) % n];
    const double c = cross(e0, e1);
    if (norm2(e0) == 0.0 || norm2(e1) == 0.0) return false;
    if (c != 0.0) {
      const int s = c > 0.0 ? 1 : -1;
      if (sign != 0 && s != sign) return false;
      sign = s;
    }
    turning += std::atan2(c, dot(e0, e1));
  }
  return sign != 0 && std::abs(std::abs(turning) - 2.0 * M_PI) < 1e-6;
}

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

/// No two non-adjacent edges touch or cross (O(n^2), construction only); repeated consecutive
/// vertices (zero-length edges, common in CommonRoad bounds) are dropped first. Pieces rely on it.
bool is_simple(const Vec2* in, std::size_t count) {
  std::vector<Vec2> v;
  for (std::size_t i = 0; i < count; ++i)
    if (v.empty() || !(in[i] == v.back())) v.push_back(in[i]);
  while (v.size() > 1 && v.front() == v.back()) v.pop_back();
  const std::size_t n = v.size();
  if (n < 3) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = v[i], b = v[(i + 1) % n];
    Aabb2 ea;
    ea.expand(a);
    ea.expand(b);
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
      const Vec2 c = v[j], d = v[(j + 1) % n];
      Aabb2 eb;
      eb.expand(c);
      eb.expand(d);
      if (!ea.overlaps(eb)) continue;
      if (detail::segment_segment_d2(a, b, c, d) == 0.0) return false;
    }
  }
  return true;
}

/// A union edge clipped to a convex query polygon: a-b, its extent [lo, hi] along the slicing axis.
struct ClipSeg {
  Vec2 a, b;
  double lo, hi;
};

/// A sub-interval [sa, sb] of a point-mass step with its end positions and velocities.
struct PmInterval {
  double sa, sb;
  Vec2 pa, pb, va, vb;
  int depth;
};

/// Per-thread scratch buffers, reused across queries (no allocation once warm).
struct Scratch {
  std::vector<double> params;
  std::vector<Span> spans;
  std::vector<double> cuts;           ///< convex_inside: slicing positions
  std::vector<std::uint64_t> edges;   ///< convex_inside: (polygon slot, edge) keys
  std::vector<ClipSeg> clipped;       ///< convex_inside: union edges clipped to the polygon
  std::vector<PmInterval> intervals;  ///< contains_pm_step: the bisection's stack
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

/// contains_pm_step refuses a failing sub-interval instead of splitting it once its convex bound
/// exceeds the body's sweep by at most this much [map units].
constexpr double kPmMargin = 1e-3;
/// contains_pm_step's budget: convex tests per step and bisection depth.
constexpr int kPmMaxTests = 128;
constexpr int kPmMaxDepth = 24;

/// Throws InputError unless the vehicle's length and width [map units] are finite and >= 0.
void check_body(const char* what, double length, double width) {
  if (std::isfinite(length) && std::isfinite(width) && length >= 0.0 && width >= 0.0) return;
  throw InputError(std::string("drivable area: ") + what + ": vehicle length " + std::to_string(length) +
                   " and width " + std::to_string(width) + ": expected finite values >= 0");
}

bool finite(Vec2 v) { return std::isfinite(v.x) && std::isfinite(v.y); }

/// The real cross product of a and b is exactly 0: each product is its rounding plus an exact fma
/// remainder, a pair that determines the real product uniquely (no underflow assumed).
bool cross_is_zero(Vec2 a, Vec2 b) {
  const double p = a.x * b.y, q = a.y * b.x;
  return p == q && std::fma(a.x, b.y, -p) == std::fma(a.y, b.x, -q);
}

/// The corners, counter-clockwise, of the rectangle at centre c with unit heading `dir` and half
/// length hl, half width hw.
void rect_corners(Vec2 c, Vec2 dir, double hl, double hw, Vec2* out) {
  const Vec2 f = dir * hl, l = Vec2{-dir.y, dir.x} * hw;
  out[0] = c - f - l;
  out[1] = c + f - l;
  out[2] = c + f + l;
  out[3] = c - f + l;
}

/// The regular octagon around c whose inscribed circle has radius r.
void octagon(Vec2 c, double r, Vec2* out) {
  const double R = r / std::cos(M_PI / 8.0);
  for (int j = 0; j < 8; ++j) out[j] = c + Vec2{std::cos(j * M_PI / 4.0), std::sin(j * M_PI / 4.0)} * R;
}

/// Andrew's monotone chain: the convex hull of pts[0..n) (reordered) counter-clockwise, without
/// collinear vertices, into out (room for 2 n points); returns its size (1 or 2 when it is a point
/// or a segment).
std::size_t convex_hull(Vec2* pts, std::size_t n, Vec2* out) {
  std::sort(pts, pts + n, [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  n = static_cast<std::size_t>(std::unique(pts, pts + n) - pts);
  if (n < 3) {
    std::copy(pts, pts + n, out);
    return n;
  }
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (k >= 2 && cross(out[k - 1] - out[k - 2], pts[i] - out[k - 2]) <= 0.0) --k;
    out[k++] = pts[i];
  }
  for (std::size_t i = n - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(out[k - 1] - out[k - 2], pts[i] - out[k - 2]) <= 0.0) --k;
    out[k++] = pts[i];
  }
  return k - 1;
}

}  // namespace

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
  bool poly_covers_segment(const Poly& p, Vec2 a, Vec2 b) const {
    std::vector<double> params;
    std::vector<Span> spans;
    covered_spans(p, a, b, params, spans);
    std::sort(spans.begin(), spans.end(), [](const Span& x, const Span& y) { return x.lo < y.lo; });
    double covered = 0.0;
    for (const Span& sp : spans) {
      if (sp.lo > covered) return false;
      covered = std::max(covered, sp.hi);
    }
    return covered >= 1.0;
  }

  /// The convex quads [r_i, r_i+1, l_i+1, l_i] of a lanelet whose bounds have equal point counts and
  /// whose polygon p is simple, each kept only if all four of its edges lie in p: then the whole
  /// quad does (a self-intersecting polygon could reach into a quad through a bound edge). Two edges are edges of p
  /// itself; the "rungs" r_i-l_i are checked once each.
  void add_pieces(const Lanelet& l, const Poly& p, std::vector<Piece>& out) const {
    const auto& r = l.right_bound;
    const auto& lb = l.left_bound;
    if (r.size() != lb.size() || r.size() < 2 || !is_simple(verts.data() + p.v0, p.nv)) return;
    std::vector<unsigned char> rung(r.size());
    for (std::size_t i = 0; i < r.size(); ++i) rung[i] = poly_covers_segment(p, r[i], lb[i]) ? 1 : 0;
    for (std::size_t i = 0; i + 1 < r.size(); ++i) {
      if (!rung[i] || !rung[i + 1]) continue;
      const std::vector<Vec2> quad{r[i], r[i + 1], lb[i + 1], lb[i]};
      if (!is_convex(quad)) continue;
      Piece pc;
      double area2 = 0.0;
      for (int k = 0; k < 4; ++k) {
        pc.v[k] = quad[k];
        pc.box.expand(quad[k]);
        area2 += cross(quad[k], quad[(k + 1) % 4]);
      }
      pc.orient = area2 > 0.0 ? 1.0 : -1.0;
      out.push_back(pc);
    }
  }

  static double along(Vec2 v, int axis) { return axis == 0 ? v.x : v.y; }
  static double across(Vec2 v, int axis) { return axis == 0 ? v.y : v.x; }

  /// Builds p's edge slabs (construction only).
  void build_slabs(Poly& p) {
    const Vec2* v = verts.data() + p.v0;
    p.axis = p.box.size().x >= p.box.size().y ? 0 : 1;
    p.slabs = std::max<std::uint32_t>(1, p.nv / 8);
    p.off0 = static_cast<std::uint32_t>(slab_offsets.size());
    const double lo = along(p.box.lo, p.axis), w = (along(p.box.hi, p.axis) - lo) / p.slabs;
    std::vector<std::vector<std::uint32_t>> lists(p.slabs);
    for (std::uint32_t k = 0, j = p.nv - 1; k < p.nv; j = k++) {
      const double a = along(v[j], p.axis), b = along(v[k], p.axis);
      const auto [s0, s1] = slab_range(p, std::min(a, b), std::max(a, b), lo, w);
      for (std::uint32_t i = s0; i <= s1; ++i) lists[i].push_back(k);
    }
    for (const auto& l : lists) {
      slab_offsets.push_back(static_cast<std::uint32_t>(slab_edges.size()));
      slab_edges.insert(slab_edges.end(), l.begin(), l.end());
    }
    slab_offsets.push_back(static_cast<std::uint32_t>(slab_edges.size()));
  }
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
  Cover convex_cover(const DrivableArea& area, const Vec2* k, std::size_t n, const Vec2* axis, bool want_exact) const {
    Aabb3 q;
    for (std::size_t i = 0; i < n; ++i) q.xy.expand(k[i]);
    q.t0 = q.t1 = 0.0;
    // Fast paths: a convex piece or convex polygon holding every vertex holds k.
    if (!pieces.empty() && piece_bvh.visit(q, [&](std::uint32_t slot) {
          for (std::size_t i = 0; i < n; ++i)
            if (!piece_contains(pieces[slot], k[i])) return false;
          return true;
        }))
      return Cover::Exact;
    if (bvh.visit(q, [&](std::uint32_t slot) {
          const Poly& p = polys[slot];
          if (!p.convex) return false;
          for (std::size_t i = 0; i < n; ++i)
            if (!poly_contains(p, k[i])) return false;
          return true;
        }))
      return Cover::Exact;
    for (std::size_t i = 0; i < n; ++i)
      if (!area.contains(k[i])) return Cover::Out;
    Vec2 u;
    if (axis) {
      u = *axis;
    } else {
      std::size_t longest = 0;
      for (std::size_t i = 1; i < n; ++i)
        if (norm2(k[(i + 1) % n] - k[i]) > norm2(k[(longest + 1) % n] - k[longest])) longest = i;
      const Vec2 e = k[(longest + 1) % n] - k[longest];
      u = e / norm(e);
    }
    const Vec2 w{-u.y, u.x};
    Scratch& sc = scratch();
    sc.cuts.clear();
    sc.edges.clear();
    sc.clipped.clear();
    for (std::size_t i = 0; i < n; ++i) sc.cuts.push_back(dot(k[i], u));
    const Aabb2& box = q.xy;
    bvh.visit(q, [&](std::uint32_t slot) {
      const Poly& p = polys[slot];
      if (!p.box.overlaps(box)) return false;
      const double r0 = along(box.lo, p.axis), r1 = along(box.hi, p.axis);
      for_edges(p, r0, r1, [&](std::uint32_t e) { sc.edges.push_back((std::uint64_t{slot} << 32) | e); });
      return false;
    });
    std::sort(sc.edges.begin(), sc.edges.end());
    sc.edges.erase(std::unique(sc.edges.begin(), sc.edges.end()), sc.edges.end());
    for (const std::uint64_t key : sc.edges) {
      const Poly& p = polys[key >> 32];
      const auto ek = static_cast<std::uint32_t>(key & 0xffffffffu);
      const Vec2* v = verts.data() + p.v0;
      const Vec2 e0 = v[ek == 0 ? p.nv - 1 : ek - 1], e1 = v[ek], d = e1 - e0;
      if (std::max(e0.x, e1.x) < box.lo.x || std::min(e0.x, e1.x) > box.hi.x || std::max(e0.y, e1.y) < box.lo.y ||
          std::min(e0.y, e1.y) > box.hi.y)
        continue;
      // Clip to k (Cyrus-Beck; inside every edge's left half-plane).
      double lo = 0.0, hi = 1.0;
      bool empty = false;
      for (std::size_t j = 0; j < n && !empty; ++j) {
        const Vec2 kj = k[j], ke = k[(j + 1) % n] - kj;
        const double c0 = cross(ke, e0 - kj), c1 = cross(ke, d);  // inside: c0 + t c1 >= 0
        if (c1 == 0.0) {
          empty = c0 < 0.0;
        } else if (c1 > 0.0) {
          lo = std::max(lo, -c0 / c1);
        } else {
          hi = std::min(hi, -c0 / c1);
        }
        empty = empty || lo > hi;
      }
      if (empty) continue;
      const Vec2 a = e0 + d * lo, b = e0 + d * hi;
      const double ta = dot(a, u), tb = dot(b, u);
      sc.cuts.push_back(ta);
      sc.cuts.push_back(tb);
      sc.clipped.push_back({a, b, std::min(ta, tb), std::max(ta, tb)});
    }
    // Crossings of the clipped edges with each other (touching ends are cuts already).
    std::sort(sc.clipped.begin(), sc.clipped.end(), [](const ClipSeg& x, const ClipSeg& y) { return x.lo < y.lo; });
    for (std::size_t i = 0; i < sc.clipped.size(); ++i) {
      const ClipSeg& si = sc.clipped[i];
      const Vec2 di = si.b - si.a;
      for (std::size_t j = i + 1; j < sc.clipped.size() && sc.clipped[j].lo <= si.hi; ++j) {
        const ClipSeg& sj = sc.clipped[j];
        const Vec2 dj = sj.b - sj.a, ab = sj.a - si.a;
        const double den = cross(di, dj);
        if (den == 0.0) continue;  // parallel: where they overlap, their ends are cuts
        const double ti = cross(ab, dj) / den, tj = cross(ab, di) / den;
        constexpr double kSlack = 1e-9;  // a crossing found near an end only adds a cut
        if (ti >= -kSlack && ti <= 1.0 + kSlack && tj >= -kSlack && tj <= 1.0 + kSlack)
          sc.cuts.push_back(dot(si.a + di * ti, u));
      }
    }
    std::sort(sc.cuts.begin(), sc.cuts.end());
    // The chord of k across u at position t (false where k's width there is none).
    auto chord = [&](double t, Vec2& c0, Vec2& c1) {
      double wmin = std::numeric_limits<double>::infinity(), wmax = -wmin;
      for (std::size_t j = 0; j < n; ++j) {
        const Vec2 ka = k[j], kb = k[(j + 1) % n];
        const double ta = dot(ka, u), tb = dot(kb, u);
        if ((ta < t) == (tb < t)) continue;
        const Vec2 x = ka + (kb - ka) * ((t - ta) / (tb - ta));
        const double s = dot(x, w);
        if (s < wmin) wmin = s, c0 = x;
        if (s > wmax) wmax = s, c1 = x;
      }
      return wmin <= wmax;
    };
    Cover result = Cover::Exact;
    for (std::size_t i = 0; i + 1 < sc.cuts.size(); ++i) {
      const double lo = sc.cuts[i], hi = sc.cuts[i + 1], mid = 0.5 * (lo + hi);
      if (!(mid > lo && mid < hi)) continue;  // equal cuts, or a slice one rounding step wide
      Vec2 c0, c1;
      if (!chord(mid, c0, c1)) continue;
      const Cover c = segment_cover(area, c0, c1, want_exact);
      if (c == Cover::Out) return Cover::Out;
      if (c == Cover::Gapped) result = Cover::Gapped;
    }
    return result;
  }
  bool convex_inside(const DrivableArea& area, const Vec2* k, std::size_t n) const {
    return convex_cover(area, k, n, nullptr, false) != Cover::Out;
  }

  /// convex_cover for the hull h[0..n) from convex_hull, a point or a segment included.
  Cover hull_cover(const DrivableArea& area, const Vec2* h, std::size_t n, const Vec2* axis, bool want_exact) const {
    if (n == 0) return Cover::Out;
    if (n == 1) return area.contains(h[0]) ? Cover::Exact : Cover::Out;
    if (n == 2) return segment_cover(area, h[0], h[1], want_exact);
    return convex_cover(area, h, n, axis, want_exact);
  }

  /// The rectangle at centre c, unit heading dir, half length hl, half width hw lies in the union.
  bool body_inside(const DrivableArea& area, Vec2 c, Vec2 dir, double hl, double hw) const {
    if (hl == 0.0 && hw == 0.0) return area.contains(c);
    if (hl == 0.0 || hw == 0.0) {
      const Vec2 half = hl == 0.0 ? Vec2{-dir.y, dir.x} * hw : dir * hl;
      return area.contains_segment(c - half, c + half);
    }
    Vec2 r[4];
    rect_corners(c, dir, hl, hw, r);
    return convex_inside(area, r, 4);
  }

  /// The hull of the rectangles (half sizes hl, hw) at ca heading da and at cb heading db lies in
  /// the union: for a translation along a-b, the exact sweep. Sliced across `axis` (the rectangles'
  /// own slicing direction, so that the gap rule is measured along their chords' direction).
  bool hull2_inside(const DrivableArea& area, Vec2 ca, Vec2 da, Vec2 cb, Vec2 db, double hl, double hw,
                    Vec2 axis) const {
    Vec2 pts[8], h[16];
    rect_corners(ca, da, hl, hw, pts);
    rect_corners(cb, db, hl, hw, pts + 4);
    return hull_cover(area, h, convex_hull(pts, 8, h), &axis, false) != Cover::Out;
  }

  /// How the segment a-b lies in the union (contains_segment's rules: it is inside unless Out).
  /// With `want_exact` the answer tells Exact from Gapped; without it an inside answer may be either.
  Cover segment_cover(const DrivableArea& area, Vec2 a, Vec2 b, bool want_exact) const {
    const double len = norm(b - a);
    if (len <= kGapTol) {
      if (!(area.contains(a) || area.contains(b) || area.contains(lerp(a, b, 0.5)))) return Cover::Out;
      if (len == 0.0) return Cover::Exact;
      if (!want_exact) return Cover::Gapped;
    }
    Aabb3 q;
    q.xy.expand(a);
    q.xy.expand(b);
    q.t0 = q.t1 = 0.0;
    // Fast paths: one convex piece, or one convex polygon, holding both endpoints holds the segment.
    if (!pieces.empty() && piece_bvh.visit(q, [&](std::uint32_t slot) {
          const Piece& pc = pieces[slot];
          return piece_contains(pc, a) && piece_contains(pc, b);
        }))
      return Cover::Exact;
    if (bvh.visit(q, [&](std::uint32_t slot) {
          const Poly& p = polys[slot];
          return p.convex && poly_contains(p, a) && poly_contains(p, b);
        }))
      return Cover::Exact;
    Scratch& sc = scratch();
    const double gap = kGapTol / len, tiny = kExactGap / len;
    // The union of uncovered stretches shrinks from pieces to polygons (pieces lie inside them), so
    // pieces covering the segment up to the gap tolerance settle it; otherwise the polygons decide.
    auto covered_by = [&](std::vector<Span>& spans, double g) {
      std::sort(spans.begin(), spans.end(), [](const Span& x, const Span& y) { return x.lo < y.lo; });
      double covered = 0.0;
      for (const Span& sp : spans) {
        if (sp.lo > covered + g) return false;
        covered = std::max(covered, sp.hi);
        if (covered >= 1.0) return true;
      }
      return covered >= 1.0 - g;
    };
    if (!pieces.empty() && len > kGapTol) {
      sc.spans.clear();
      piece_bvh.visit(q, [&](std::uint32_t slot) {
        Span sp;
        if (piece_span(pieces[slot], a, b, sp)) sc.spans.push_back(sp);
        return false;
      });
      if (covered_by(sc.spans, gap)) {
        if (covered_by(sc.spans, tiny)) return Cover::Exact;
        if (!want_exact) return Cover::Gapped;
      }
    }
    sc.spans.clear();
    bvh.visit(q, [&](std::uint32_t slot) {
      covered_spans(polys[slot], a, b, sc.params, sc.spans);
      return false;
    });
    if (covered_by(sc.spans, tiny)) return Cover::Exact;
    if (len <= kGapTol) return Cover::Gapped;  // inside by the three points above
    return covered_by(sc.spans, gap) ? Cover::Gapped : Cover::Out;
  }

  /// Appends to `out` the parameter spans of [a, b] lying in polygon p (closed).
  void covered_spans(const Poly& p, Vec2 a, Vec2 b, std::vector<double>& params, std::vector<Span>& out) const {
    const Vec2* v = verts.data() + p.v0;
    const Vec2 d = b - a;
    params.clear();
    params.push_back(0.0);
    params.push_back(1.0);
    // An edge whose box stays clear of the segment's (inflated far beyond the tolerances below)
    // can neither cross it nor have a vertex on it.
    const double lo_x = std::min(a.x, b.x) - 1e-6, hi_x = std::max(a.x, b.x) + 1e-6;
    const double lo_y = std::min(a.y, b.y) - 1e-6, hi_y = std::max(a.y, b.y) + 1e-6;
    const double r0 = p.axis == 0 ? lo_x : lo_y, r1 = p.axis == 0 ? hi_x : hi_y;
    for_edges(p, r0, r1, [&](std::uint32_t k) {
      const Vec2 e0 = v[k == 0 ? p.nv - 1 : k - 1], e1 = v[k], e = e1 - e0;
      if ((e0.x < lo_x && e1.x < lo_x) || (e0.x > hi_x && e1.x > hi_x) || (e0.y < lo_y && e1.y < lo_y) ||
          (e0.y > hi_y && e1.y > hi_y))
        return;
      const double den = cross(d, e);
      if (den != 0.0) {
        const double u = cross(e0 - a, e) / den;
        const double w = cross(e0 - a, d) / den;
        if (u > 0.0 && u < 1.0 && w >= -1e-12 && w <= 1.0 + 1e-12) params.push_back(u);
      }
      // Vertices on (or next to) the segment, and overlapping collinear edges, split it too.
      double s;
      if (detail::point_segment_d2(e0, a, b, &s) <= kBoundaryTol * kBoundaryTol && s > 0.0 && s < 1.0)
        params.push_back(s);
    });
    std::sort(params.begin(), params.end());
    const std::size_t first = out.size();  // merge only this polygon's adjacent spans
    for (std::size_t i = 0; i + 1 < params.size(); ++i) {
      const double lo = params[i], hi = params[i + 1];
      if (hi <= lo) continue;
      if (poly_contains(p, lerp(a, b, 0.5 * (lo + hi)))) {
        if (out.size() > first && out.back().hi >= lo) {
          out.back().hi = std::max(out.back().hi, hi);
        } else {
          out.push_back({lo, hi});
        }
      }
    }
  }
};

DrivableArea::DrivableArea(std::span<const Lanelet> lanelets, Pieces pieces, const Deadline& deadline)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  std::vector<Poly> polys;
  std::vector<Piece> piece_list;
  std::vector<Aabb3> boxes;
  for (const Lanelet& l : lanelets) {
    deadline.check("the drivable area build");
    const Polygon poly = l.polygon();
    if (poly.vertices.size() < 3) continue;
    Poly p;
    p.v0 = static_cast<std::uint32_t>(m.verts.size());
    p.nv = static_cast<std::uint32_t>(poly.vertices.size());
    p.convex = is_convex(poly.vertices);
    for (Vec2 q : poly.vertices) {
      m.verts.push_back(q);
      p.box.expand(q);
    }
    m.build_slabs(p);
    m.bounds.expand(p.box);
    polys.push_back(p);
    Aabb3 b;
    b.xy = p.box.inflated(kGapTol);
    b.t0 = b.t1 = 0.0;
    boxes.push_back(b);
    // Long curved lanelets are non-convex polygons of many vertices, slow to test a segment
    // against; their convex pieces answer most segments at once.
    if (pieces == Pieces::Use && !p.convex) m.add_pieces(l, p, piece_list);
  }
  m.bvh = detail::Bvh(boxes, 2, &deadline);
  for (std::uint32_t i : m.bvh.order()) m.polys.push_back(polys[i]);
  std::vector<Aabb3> piece_boxes;
  for (const Piece& pc : piece_list) {
    Aabb3 b;
    b.xy = pc.box;
    b.t0 = b.t1 = 0.0;
    piece_boxes.push_back(b);
  }
  m.piece_bvh = detail::Bvh(piece_boxes, 2, &deadline);
  for (std::uint32_t i : m.piece_bvh.order()) m.pieces.push_back(piece_list[i]);
}

DrivableArea::~DrivableArea() = default;
DrivableArea::DrivableArea(DrivableArea&&) noexcept = default;
DrivableArea& DrivableArea::operator=(DrivableArea&&) noexcept = default;

bool DrivableArea::empty() const { return impl_->polys.empty(); }
std::size_t DrivableArea::piece_count() const { return impl_->pieces.size(); }
Aabb2 DrivableArea::bounds() const { return impl_->bounds; }

bool DrivableArea::contains(Vec2 p) const {
  const Impl& m = *impl_;
  Aabb3 q;
  q.xy.expand(p);
  q.t0 = q.t1 = 0.0;
  return m.bvh.visit(q, [&](std::uint32_t slot) { return m.poly_contains(m.polys[slot], p); });
}

bool DrivableArea::contains_segment(Vec2 a, Vec2 b) const {
  return impl_->segment_cover(*this, a, b, false) != Cover::Out;
}

bool DrivableArea::contains_rectangle(Vec2 c, double heading, double length, double width) const {
  check_body("contains_rectangle", length, width);
  if (!finite(c) || !std::isfinite(heading)) return false;
  return impl_->body_inside(*this, c, {std::cos(heading), std::sin(heading)}, 0.5 * length, 0.5 * width);
}

// Every rectangle tested is tested as contains_rectangle tests it (body_inside, the heading's unit
// vector taken from atan2(v)): the step's ends, the rest instant and every bisection instant, so an
// accepted step has them all accepted by contains_rectangle. The 1e-4 gap rule is measured along
// the chords a convex test slices its polygon into, so which seam (a sliver between lanelets) it
// closes depends on the seam's angle to them: the rectangle bounds of the sweep (hulls) are therefore
// sliced across the body's own slicing axis at the sub-interval's middle heading, as
// contains_rectangle slices the body, and an octagon bound (the heading turning fast, no one axis)
// settles a sub-interval only when inside without the gap rule. Sliced across their own longest
// edge, hulls closed a seam that crossed the body's chords too shallowly for contains_rectangle to
// close (USA_US101-1_1_T-1, a 6e-5 sliver between lanelets 538 and 540).
//
// Bisection over s. On a sub-interval [sa, sb] (h = sb - sa) where v != 0, every body point
// q(s) = p(s) + Rot(theta(s)) d (|d| <= dmax, the half diagonal) lies within e of the linear
// interpolation of its end positions, which lies in the hull of the two end rectangles, so the sweep
// lies in the hull of the end rectangles grown by e on every side. Two bounds for e:
//   e_lin = |a| h^2 / 8 + 2 dmax sin(dtheta / 2)   (centre's chord error; the rotation's chord, the
//           heading monotone with dtheta < pi since v(s) is linear and misses 0),
//   e_quad = h^2 / 8 max |q''|, |q''| <= |a| + dmax (theta'^2 + |theta''|), where with the constant
//           c = cross(v, a): theta' = c / |v|^2, |theta''| = 2 |c| |v.a| / |v|^4 <= 2 |c| |a| / |v|^3,
//           bounded with the least |v| on the sub-interval.
// Where e is large (fast turns) the body lies instead in the hull of the centre's chord grown by
// dmax + |a| h^2 / 8 (an octagon around each end): valid at any heading. The hull exceeds the sweep by
// at most e_lin (a hull point (1 - l) x_a + l x_b is that close to the body at s = sa + l h), the
// growth by sqrt(2) e (squares, not discs), so a sub-interval that fails with
// e_lin + sqrt(2) e <= kPmMargin has its body within kPmMargin of the complement at some instant.
bool DrivableArea::contains_pm_step(Vec2 p0, Vec2 v0, Vec2 p1, Vec2 v1, double rest_heading, double length,
                                    double width) const {
  check_body("contains_pm_step", length, width);
  if (!finite(p0) || !finite(v0) || !finite(p1) || !finite(v1) || !std::isfinite(rest_heading)) return false;
  const Impl& m = *impl_;
  const double hl = 0.5 * length, hw = 0.5 * width, dmax = std::hypot(hl, hw);
  const Vec2 a = v1 - v0;
  const Vec2 lin = p1 - p0 - a * 0.5;  // v0 up to rounding; puts p(1) on p1
  auto pos = [&](double s) { return s >= 1.0 ? p1 : p0 + lin * s + a * (0.5 * s * s); };
  auto unit = [](Vec2 v) { return v / norm(v); };
  const Vec2 rest{std::cos(rest_heading), std::sin(rest_heading)};
  const Vec2 zero{};
  // The rectangle at centre c, velocity v != 0, exactly as contains_rectangle(c, atan2(v)) tests it.
  auto body_at = [&](Vec2 c, Vec2 v) {
    if (!(norm2(v) > 0.0)) return false;  // only by rounding; refuse
    const double h = std::atan2(v.y, v.x);
    return m.body_inside(*this, c, {std::cos(h), std::sin(h)}, hl, hw);
  };
  // The direction contains_rectangle slices a rectangle of unit heading d across (its longest edge).
  auto slice_axis = [&](Vec2 d) { return hl >= hw ? d : Vec2{-d.y, d.x}; };

  if (cross_is_zero(v0, v1)) {
    // Straight: the centre moves along one line, monotone between the instants where v = 0, at one
    // heading (its opposite is the same rectangle), so each monotone part sweeps exactly the hull of
    // its end rectangles; an instant with v = 0 adds the rectangle at rest_heading.
    if (v0 == zero && v1 == zero)  // p1 = p0 up to rounding
      return m.body_inside(*this, p0, rest, hl, hw) && m.body_inside(*this, p1, rest, hl, hw) &&
             m.hull2_inside(*this, p0, rest, p1, rest, hl, hw, slice_axis(rest));
    if (v0 == zero || v1 == zero) {
      const Vec2 dir = unit(v0 == zero ? v1 : v0);
      return m.body_inside(*this, v0 == zero ? p0 : p1, rest, hl, hw) &&
             body_at(v0 == zero ? p1 : p0, v0 == zero ? v1 : v0) &&
             m.hull2_inside(*this, p0, dir, p1, dir, hl, hw, slice_axis(dir));
    }
    const Vec2 dir = unit(v0);
    if (!body_at(p0, v0) || !body_at(p1, v1)) return false;
    if (dot(v0, v1) > 0.0) return m.hull2_inside(*this, p0, dir, p1, dir, hl, hw, slice_axis(dir));
    const double n0 = norm(v0), s_stop = n0 / (n0 + norm(v1));
    const Vec2 ps = pos(s_stop);
    return m.body_inside(*this, ps, rest, hl, hw) && m.hull2_inside(*this, p0, dir, ps, dir, hl, hw, slice_axis(dir)) &&
           m.hull2_inside(*this, ps, dir, p1, dir, hl, hw, slice_axis(dir));
  }

  // v(s) = (1 - s) v0 + s v1 with v0, v1 not parallel: never 0, the heading continuous and monotone.
  if (!body_at(p0, v0) || !body_at(p1, v1)) return false;
  const double amag = norm(a), c = std::abs(cross(v0, v1));
  std::vector<PmInterval>& stack = scratch().intervals;
  stack.clear();
  stack.push_back({0.0, 1.0, p0, p1, v0, v1, 0});
  int tests = 0;
  while (!stack.empty()) {
    const PmInterval iv = stack.back();
    stack.pop_back();
    const double h = iv.sb - iv.sa, ec = amag * h * h / 8.0;
    const double dtheta = std::atan2(std::abs(cross(iv.va, iv.vb)), dot(iv.va, iv.vb));
    const double e_lin = ec + 2.0 * dmax * std::sin(0.5 * dtheta);
    double e = e_lin;
    const double vmin = std::sqrt(detail::point_segment_d2(zero, iv.va, iv.vb));
    if (vmin > 0.0) {
      const double v2 = vmin * vmin;
      e = std::min(e, h * h / 8.0 * (amag + dmax * (c * c / (v2 * v2) + 2.0 * c * amag / (v2 * vmin))));
    }
    const Vec2 vmid = iv.va + iv.vb;  // the heading halfway through (dtheta < pi)
    const bool rect_mode = e <= 0.5 * dmax && norm2(iv.va) > 0.0 && norm2(iv.vb) > 0.0 && norm2(vmid) > 0.0;
    Vec2 pts[16], hull[32];
    std::size_t np = 0;
    Vec2 axis{};
    if (rect_mode) {
      rect_corners(iv.pa, unit(iv.va), hl + e, hw + e, pts);
      rect_corners(iv.pb, unit(iv.vb), hl + e, hw + e, pts + 4);
      np = 8;
      axis = slice_axis(unit(vmid));
    } else {
      octagon(iv.pa, dmax + ec, pts);
      octagon(iv.pb, dmax + ec, pts + 8);
      np = 16;
    }
    ++tests;
    // An octagon bound, sliced across no direction of the body's, settles the sub-interval only when
    // inside without the gap rule; a rectangle bound, sliced across the body's axis, with it.
    const Cover cover = m.hull_cover(*this, hull, convex_hull(pts, np, hull), rect_mode ? &axis : nullptr, !rect_mode);
    if (cover == Cover::Exact || (cover == Cover::Gapped && rect_mode)) continue;
    if (cover == Cover::Out && rect_mode && e_lin + std::sqrt(2.0) * e <= kPmMargin) return false;
    if (iv.depth >= kPmMaxDepth || tests >= kPmMaxTests) return false;
    const double sm = 0.5 * (iv.sa + iv.sb);
    const Vec2 pm = pos(sm), vm = v0 + a * sm;
    if (!body_at(pm, vm)) return false;  // the body leaves at sm
    stack.push_back({sm, iv.sb, pm, iv.pb, vm, iv.vb, iv.depth + 1});
    stack.push_back({iv.sa, sm, iv.pa, pm, iv.va, vm, iv.depth + 1});
  }
  return true;
}

}  // namespace mortonplan
