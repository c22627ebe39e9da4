// DrivableArea: construction (polygons, edge slabs, convex pieces), point and segment containment.
// The vehicle rectangle and the point-mass step: drivable_area_body.cpp.

#include "mortonplan/collision/drivable_area.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "drivable_area_impl.hpp"
#include "mortonplan/collision/detail/bvh.hpp"
#include "mortonplan/collision/detail/geometry.hpp"

namespace mortonplan {
namespace {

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

/// segment_cover's per-thread scratch buffers, reused across queries (no allocation once warm).
struct SpanScratch {
  std::vector<double> params;
  std::vector<Span> spans;
};
SpanScratch& span_scratch() {
  thread_local SpanScratch s;
  return s;
}

}  // namespace

bool DrivableArea::Impl::poly_covers_segment(const Poly& p, Vec2 a, Vec2 b) const {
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

void DrivableArea::Impl::add_pieces(const Lanelet& l, const Poly& p, std::vector<Piece>& out) const {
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

void DrivableArea::Impl::build_slabs(Poly& p) {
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

Cover DrivableArea::Impl::segment_cover(const DrivableArea& area, Vec2 a, Vec2 b, bool want_exact) const {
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
  SpanScratch& sc = span_scratch();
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

void DrivableArea::Impl::covered_spans(const Poly& p, Vec2 a, Vec2 b, std::vector<double>& params,
                                       std::vector<Span>& out) const {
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

}  // namespace mortonplan
