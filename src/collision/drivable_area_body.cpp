// DrivableArea's vehicle bodies: contains_rectangle (a rectangle sliced into chords tested as
// segments) and contains_pm_step (the sweep of a point-mass step bounded by convex hulls of
// rectangles or octagons, bisected in time), on the convex-polygon test convex_cover.
// Construction and point / segment containment: drivable_area.cpp.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "drivable_area_impl.hpp"
#include "mortonplan/collision/drivable_area.hpp"
#include "mortonplan/core/error.hpp"

namespace mortonplan {
namespace detail::drivable_area {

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

/// Per-thread scratch buffers of the body tests, reused across queries (no allocation once warm).
struct BodyScratch {
  std::vector<double> cuts;           ///< convex_cover: slicing positions
  std::vector<std::uint64_t> edges;   ///< convex_cover: (polygon slot, edge) keys
  std::vector<ClipSeg> clipped;       ///< convex_cover: union edges clipped to the polygon
  std::vector<PmInterval> intervals;  ///< contains_pm_step: the bisection's stack
};

}  // namespace detail::drivable_area

namespace {

BodyScratch& body_scratch() {
  thread_local BodyScratch s;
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

/// The unit direction of the longest edge of the convex polygon k[0..n) (the first, on a tie).
Vec2 longest_edge_direction(const Vec2* k, std::size_t n) {
  std::size_t longest = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (norm2(k[(i + 1) % n] - k[i]) > norm2(k[(longest + 1) % n] - k[longest])) longest = i;
  const Vec2 e = k[(longest + 1) % n] - k[longest];
  return e / norm(e);
}

/// Clips e0 + t d, t in [0, 1], to the convex polygon k[0..n) (Cyrus-Beck; inside every edge's
/// left half-plane): its parameter range [lo, hi]; false when empty.
bool clip_to_convex(const Vec2* k, std::size_t n, Vec2 e0, Vec2 d, double& lo, double& hi) {
  lo = 0.0;
  hi = 1.0;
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
  return !empty;
}

/// Appends to `cuts` the positions along u of the crossings of the clipped edges with each other
/// (touching ends are cuts already); sorts `clipped` by lo.
void add_crossing_cuts(Vec2 u, std::vector<ClipSeg>& clipped, std::vector<double>& cuts) {
  std::sort(clipped.begin(), clipped.end(), [](const ClipSeg& x, const ClipSeg& y) { return x.lo < y.lo; });
  for (std::size_t i = 0; i < clipped.size(); ++i) {
    const ClipSeg& si = clipped[i];
    const Vec2 di = si.b - si.a;
    for (std::size_t j = i + 1; j < clipped.size() && clipped[j].lo <= si.hi; ++j) {
      const ClipSeg& sj = clipped[j];
      const Vec2 dj = sj.b - sj.a, ab = sj.a - si.a;
      const double den = cross(di, dj);
      if (den == 0.0) continue;  // parallel: where they overlap, their ends are cuts
      const double ti = cross(ab, dj) / den, tj = cross(ab, di) / den;
      constexpr double kSlack = 1e-9;  // a crossing found near an end only adds a cut
      if (ti >= -kSlack && ti <= 1.0 + kSlack && tj >= -kSlack && tj <= 1.0 + kSlack)
        cuts.push_back(dot(si.a + di * ti, u));
    }
  }
}

/// The chord c0-c1 of the convex polygon k[0..n) across u (w: u turned left) at position t along u;
/// false where k's width there is none.
bool chord_at(const Vec2* k, std::size_t n, Vec2 u, Vec2 w, double t, Vec2& c0, Vec2& c1) {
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
}

}  // namespace

bool DrivableArea::Impl::convex_held_by_one(const Vec2* k, std::size_t n, const Aabb3& q) const {
  if (!pieces.empty() && piece_bvh.visit(q, [&](std::uint32_t slot) {
        for (std::size_t i = 0; i < n; ++i)
          if (!piece_contains(pieces[slot], k[i])) return false;
        return true;
      }))
    return true;
  return bvh.visit(q, [&](std::uint32_t slot) {
    const Poly& p = polys[slot];
    if (!p.convex) return false;
    for (std::size_t i = 0; i < n; ++i)
      if (!poly_contains(p, k[i])) return false;
    return true;
  });
}

void DrivableArea::Impl::clip_union_edges(const Vec2* k, std::size_t n, Vec2 u, const Aabb3& q, BodyScratch& sc) const {
  const Aabb2& box = q.xy;
  sc.edges.clear();
  bvh.visit(q, [&](std::uint32_t slot) {
    const Poly& p = polys[slot];
    if (!p.box.overlaps(box)) return false;
    const double r0 = along(box.lo, p.axis), r1 = along(box.hi, p.axis);
    for_edges(p, r0, r1, [&](std::uint32_t e) { sc.edges.push_back((std::uint64_t{slot} << 32) | e); });
    return false;
  });
  std::sort(sc.edges.begin(), sc.edges.end());
  sc.edges.erase(std::unique(sc.edges.begin(), sc.edges.end()), sc.edges.end());
  sc.clipped.clear();
  for (const std::uint64_t key : sc.edges) {
    const Poly& p = polys[key >> 32];
    const auto ek = static_cast<std::uint32_t>(key & 0xffffffffu);
    const Vec2* v = verts.data() + p.v0;
    const Vec2 e0 = v[ek == 0 ? p.nv - 1 : ek - 1], e1 = v[ek], d = e1 - e0;
    if (std::max(e0.x, e1.x) < box.lo.x || std::min(e0.x, e1.x) > box.hi.x || std::max(e0.y, e1.y) < box.lo.y ||
        std::min(e0.y, e1.y) > box.hi.y)
      continue;
    double lo, hi;
    if (!clip_to_convex(k, n, e0, d, lo, hi)) continue;
    const Vec2 a = e0 + d * lo, b = e0 + d * hi;
    const double ta = dot(a, u), tb = dot(b, u);
    sc.cuts.push_back(ta);
    sc.cuts.push_back(tb);
    sc.clipped.push_back({a, b, std::min(ta, tb), std::max(ta, tb)});
  }
}

Cover DrivableArea::Impl::convex_cover(const DrivableArea& area, const Vec2* k, std::size_t n, const Vec2* axis,
                                       bool want_exact) const {
  Aabb3 q;
  for (std::size_t i = 0; i < n; ++i) q.xy.expand(k[i]);
  q.t0 = q.t1 = 0.0;
  if (convex_held_by_one(k, n, q)) return Cover::Exact;
  for (std::size_t i = 0; i < n; ++i)
    if (!area.contains(k[i])) return Cover::Out;
  const Vec2 u = axis ? *axis : longest_edge_direction(k, n);
  const Vec2 w{-u.y, u.x};
  BodyScratch& sc = body_scratch();
  sc.cuts.clear();
  for (std::size_t i = 0; i < n; ++i) sc.cuts.push_back(dot(k[i], u));
  clip_union_edges(k, n, u, q, sc);
  add_crossing_cuts(u, sc.clipped, sc.cuts);
  std::sort(sc.cuts.begin(), sc.cuts.end());
  Cover result = Cover::Exact;
  for (std::size_t i = 0; i + 1 < sc.cuts.size(); ++i) {
    const double lo = sc.cuts[i], hi = sc.cuts[i + 1], mid = 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi)) continue;  // equal cuts, or a slice one rounding step wide
    Vec2 c0, c1;
    if (!chord_at(k, n, u, w, mid, c0, c1)) continue;
    const Cover c = segment_cover(area, c0, c1, want_exact);
    if (c == Cover::Out) return Cover::Out;
    if (c == Cover::Gapped) result = Cover::Gapped;
  }
  return result;
}

bool DrivableArea::Impl::convex_inside(const DrivableArea& area, const Vec2* k, std::size_t n) const {
  return convex_cover(area, k, n, nullptr, false) != Cover::Out;
}

Cover DrivableArea::Impl::hull_cover(const DrivableArea& area, const Vec2* h, std::size_t n, const Vec2* axis,
                                     bool want_exact) const {
  if (n == 0) return Cover::Out;
  if (n == 1) return area.contains(h[0]) ? Cover::Exact : Cover::Out;
  if (n == 2) return segment_cover(area, h[0], h[1], want_exact);
  return convex_cover(area, h, n, axis, want_exact);
}

bool DrivableArea::Impl::body_inside(const DrivableArea& area, Vec2 c, Vec2 dir, double hl, double hw) const {
  if (hl == 0.0 && hw == 0.0) return area.contains(c);
  if (hl == 0.0 || hw == 0.0) {
    const Vec2 half = hl == 0.0 ? Vec2{-dir.y, dir.x} * hw : dir * hl;
    return area.contains_segment(c - half, c + half);
  }
  Vec2 r[4];
  rect_corners(c, dir, hl, hw, r);
  return convex_inside(area, r, 4);
}

bool DrivableArea::Impl::hull2_inside(const DrivableArea& area, Vec2 ca, Vec2 da, Vec2 cb, Vec2 db, double hl,
                                      double hw, Vec2 axis) const {
  Vec2 pts[8], h[16];
  rect_corners(ca, da, hl, hw, pts);
  rect_corners(cb, db, hl, hw, pts + 4);
  return hull_cover(area, h, convex_hull(pts, 8, h), &axis, false) != Cover::Out;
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
  std::vector<PmInterval>& stack = body_scratch().intervals;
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
