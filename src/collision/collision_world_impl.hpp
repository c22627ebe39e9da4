#pragma once
// The collision world's internals (private to src/collision): the pieces and primitives, their
// narrow-phase tests and the world's Impl, shared by collision_world.cpp (the queries) and
// collision_world_build.cpp (the construction). Not installed.

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "mortonplan/collision/collision_world.hpp"
#include "mortonplan/collision/detail/bvh.hpp"
#include "mortonplan/collision/detail/fcl_broad_phase.hpp"
#include "mortonplan/collision/detail/geometry.hpp"
#include "mortonplan/core/error.hpp"

namespace mortonplan {
namespace detail::collision_world {

using detail::point_in_polygon_parity;
using detail::point_segment_d2;
using detail::segment_segment_d2;

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Contact tolerance [map units]: distances <= r + kContactEps count as contact (conservative
/// against rounding in the frame transforms).
constexpr double kContactEps = 1e-9;
/// Rotation refinement stops (answering "collision") once the rotation bound is below this [map units].
constexpr double kRotationTol = 1e-9;
constexpr int kMaxRotationDepth = 60;
/// Sub-intervals one rotating-piece test may examine before it answers "collision" (conservative).
/// Bisection of a motion that grazes a rotating body along its whole length keeps both halves at
/// every level, 2^depth sub-intervals: found by fuzz_plan as a single motion check that ran for
/// minutes. 1024 sub-intervals cost about 1 ms.
constexpr int kMaxRotationIntervals = 1024;
/// Pieces per BVH item (see Impl::chunk_first).
constexpr std::uint32_t kChunkPieces = 4;

/// One convex-or-not primitive of a shape, in its piece's local frame.
struct Prim {
  Aabb2 box;  ///< local bounds (circle: centre +- R)
  Vec2 c;     ///< circle centre
  double R = 0.0;
  double rmax = 0.0;             ///< max distance from the local origin [map units]
  std::uint32_t v0 = 0, nv = 0;  ///< polygon vertices [v0, v0 + nv) in verts; nv == 0: circle
};

/// A space-time piece: an obstacle over a closed time interval in which its reference point moves
/// linearly and its orientation changes linearly.
struct Piece {
  Aabb3 box;                     ///< conservative space-time bounds, inflated by the vehicle radius
  double t0, t1;                 ///< closed existence interval of the piece [time steps]
  double tref;                   ///< time of p0 / th0 (0 for static pieces)
  Vec2 p0, dp;                   ///< reference point at tref [map units] and its velocity [map units per step]
  double th0, w;                 ///< orientation at tref [rad] and angular rate [rad per step]
  double c0, s0;                 ///< cos/sin of th0 (used when w == 0)
  double rmax;                   ///< max distance of the shape from the reference point [map units]
  std::uint32_t a0, a1, b0, b1;  ///< prim ranges [a0, a1) and [b0, b1)
  std::int64_t id;
};

inline Vec2 to_frame(double c, double s, Vec2 v) { return {c * v.x + s * v.y, -s * v.x + c * v.y}; }

// The space-time box of the segment a -> b.
inline Aabb3 motion_box(const StateXYT& a, const StateXYT& b) {
  Aabb3 q;
  q.xy.expand(a.xy());
  q.xy.expand(b.xy());
  q.t0 = a.t;
  q.t1 = b.t;
  return q;
}

inline void keep_earliest(std::optional<CollisionHit>& best, std::int64_t id, double t) {
  if (!best || t < best->t || (t == best->t && id < best->obstacle_id)) best = CollisionHit{id, t};
}

}  // namespace detail::collision_world

using namespace detail::collision_world;  // NOLINT: the internals of this area's two units

struct CollisionWorld::Impl {
  double radius = 0.0;
  double rr = 0.0;            ///< radius + kContactEps
  std::vector<Piece> pieces;  ///< grouped by chunk, chunks in BVH slot order
  std::vector<Prim> prims;
  std::vector<Vec2> verts;
  CollisionBackend backend = CollisionBackend::Bvh;
  /// Chunk c holds pieces [chunk_first[c], chunk_first[c + 1]): up to kChunkPieces consecutive
  /// pieces of one obstacle, i.e. one shape over consecutive time steps, so a chunk's box stays
  /// tight while the BVH has a fraction of the items to sort (its build is most of the set-up
  /// every planning run pays).
  std::vector<std::uint32_t> chunk_first;
  detail::Bvh bvh;  ///< over the chunks' boxes (built for every backend: it fixes the order)

  /// Calls f(piece index) for the pieces of every chunk whose box overlaps q, until f returns true.
  template <class F>
  bool visit_pieces(const Aabb3& q, F&& f) const {
    return bvh.visit(q, [&](std::uint32_t c) {
      for (std::uint32_t i = chunk_first[c]; i < chunk_first[c + 1]; ++i)
        if (f(i)) return true;
      return false;
    });
  }
  detail::FclBroadPhase fcl;  ///< Fcl only: FCL's manager over the same boxes, item i = slot i

  // ---- the build (CollisionWorld's constructor, in this order) --------------------------------
  /// Reserves room for every piece, primitive and vertex; returns, per obstacle, the steps where
  /// an occupancy set's runs of equal sets begin (empty for the other obstacles).
  std::vector<std::vector<std::size_t>> reserve_for(const Scenario& scenario, const Deadline& deadline);
  /// Adds the pieces of one obstacle (`run_starts`: its occupancy runs, from reserve_for).
  void add_obstacle(const Obstacle& o, const std::vector<std::size_t>& run_starts, const Deadline& deadline);
  /// Groups the pieces into chunks, builds the BVH over them (and FCL's manager with `backend` fcl)
  /// and sorts the pieces into the BVH's slot order.
  void index_pieces(CollisionBackend backend, const Deadline& deadline);

  // ---- construction ------------------------------------------------------------------------
  /// Appends the prims of `set` (in the frame they are given in); returns [begin, end).
  std::pair<std::uint32_t, std::uint32_t> add_set(const ShapeSet& set) {
    const auto begin = static_cast<std::uint32_t>(prims.size());
    for (const Shape& sh : set) {
      Prim p;
      if (const auto* c = std::get_if<Circle>(&sh)) {
        p.c = c->center;
        p.R = std::max(c->radius, 0.0);
        p.box.expand(p.c - Vec2{p.R, p.R});
        p.box.expand(p.c + Vec2{p.R, p.R});
        p.rmax = norm(p.c) + p.R;
      } else {
        std::vector<Vec2> v =
            std::holds_alternative<Rectangle>(sh) ? corners(std::get<Rectangle>(sh)) : std::get<Polygon>(sh).vertices;
        if (v.empty()) continue;
        p.v0 = static_cast<std::uint32_t>(verts.size());
        p.nv = static_cast<std::uint32_t>(v.size());
        for (Vec2 q : v) {
          verts.push_back(q);
          p.box.expand(q);
          p.rmax = std::max(p.rmax, norm(q));
        }
      }
      prims.push_back(p);
    }
    return {begin, static_cast<std::uint32_t>(prims.size())};
  }

  double rmax_of(std::uint32_t b, std::uint32_t e) const {
    double m = 0.0;
    for (std::uint32_t i = b; i < e; ++i) m = std::max(m, prims[i].rmax);
    return m;
  }

  /// A shape's placement-independent part at one orientation: (cos, sin) and the bounds of its
  /// polygon vertices rotated about the local origin. Consecutive pieces of an obstacle mostly
  /// share it, so the set-up that every planning run pays computes it once per orientation.
  struct Orientation {
    double th = std::numeric_limits<double>::quiet_NaN();
    std::uint32_t a0 = 0, a1 = 0, b0 = 0, b1 = 0;
    double c = 1.0, s = 0.0;
    Aabb2 vertices;
  };
  std::array<Orientation, 2> orientation_cache;  ///< construction only: the last two orientations

  const Orientation& orientation(const Piece& pc, double th) {
    for (const Orientation& o : orientation_cache)
      if (o.th == th && o.a0 == pc.a0 && o.a1 == pc.a1 && o.b0 == pc.b0 && o.b1 == pc.b1) return o;
    Orientation& o = orientation_cache[1];
    orientation_cache[1] = orientation_cache[0];
    o.th = th;
    o.a0 = pc.a0, o.a1 = pc.a1, o.b0 = pc.b0, o.b1 = pc.b1;
    o.c = std::cos(th);
    o.s = std::sin(th);
    o.vertices = Aabb2{};
    for (const auto& [b, e] : {std::pair{pc.a0, pc.a1}, std::pair{pc.b0, pc.b1}})
      for (std::uint32_t i = b; i < e; ++i)
        for (std::uint32_t k = 0; k < prims[i].nv; ++k) o.vertices.expand(rotate(verts[prims[i].v0 + k], o.c, o.s));
    std::swap(orientation_cache[0], orientation_cache[1]);  // the new one first
    return orientation_cache[0];
  }

  /// Expands `box` by the prims of the piece at orientation o placed at each of the positions.
  /// Placing the rotated vertex bounds equals placing every vertex (rounding is monotonic).
  void expand_world_box(Aabb2& box, const Piece& pc, const Orientation& o,
                        std::initializer_list<Vec2> positions) const {
    for (Vec2 pos : positions)
      if (!o.vertices.empty()) {
        box.expand(pos + o.vertices.lo);
        box.expand(pos + o.vertices.hi);
      }
    for (const auto& [b, e] : {std::pair{pc.a0, pc.a1}, std::pair{pc.b0, pc.b1}})
      for (std::uint32_t i = b; i < e; ++i) {
        const Prim& p = prims[i];
        if (p.nv != 0) continue;
        const Vec2 rc = rotate(p.c, o.c, o.s);
        for (Vec2 pos : positions) {
          box.expand(pos + rc - Vec2{p.R, p.R});
          box.expand(pos + rc + Vec2{p.R, p.R});
        }
      }
  }

  void finish_piece(Piece& pc) {
    pc.rmax = std::max(rmax_of(pc.a0, pc.a1), rmax_of(pc.b0, pc.b1));
    // Bounds: the shape at both end orientations placed at both end positions, then the rotation
    // bound (every point is within |w| * len / 2 * rmax of one of those placements).
    const bool infinite = !std::isfinite(pc.t0) || !std::isfinite(pc.t1);
    const double len = infinite ? 0.0 : pc.t1 - pc.t0;
    const double ta = infinite ? pc.tref : pc.t0, tb = infinite ? pc.tref : pc.t1;
    const Vec2 pos_a = pc.p0 + pc.dp * (ta - pc.tref), pos_b = pc.p0 + pc.dp * (tb - pc.tref);
    Aabb2 box;
    const double th_a = pc.th0 + pc.w * (ta - pc.tref), th_b = pc.th0 + pc.w * (tb - pc.tref);
    for (int k = 0; k < (th_a == th_b ? 1 : 2); ++k)
      expand_world_box(box, pc, orientation(pc, k == 0 ? th_a : th_b), {pos_a, pos_b});
    const Orientation& o0 = orientation(pc, pc.th0);
    pc.c0 = o0.c;
    pc.s0 = o0.s;
    const double rot = std::abs(pc.w) * len * 0.5 * pc.rmax;
    const double scale =
        1.0 + std::max({std::abs(box.lo.x), std::abs(box.lo.y), std::abs(box.hi.x), std::abs(box.hi.y)});
    pc.box.xy = box.inflated(radius + rot + 1e-9 * scale + kContactEps);
    pc.box.t0 = pc.t0;
    pc.box.t1 = pc.t1;
    if (!box.empty()) pieces.push_back(pc);
  }

  // ---- narrow phase ------------------------------------------------------------------------
  /// Does the segment [p, q] (local frame) come within rr of prims of the piece?
  bool segment_hits(const Piece& pc, Vec2 p, Vec2 q, double r) const {
    Aabb2 sb;
    sb.expand(p);
    sb.expand(q);
    sb = sb.inflated(r);
    const double r2 = r * r;
    auto range = [&](std::uint32_t b, std::uint32_t e) {
      for (std::uint32_t i = b; i < e; ++i) {
        const Prim& pr = prims[i];
        if (!pr.box.overlaps(sb)) continue;
        if (pr.nv == 0) {
          const double rad = pr.R + r;
          if (point_segment_d2(pr.c, p, q) <= rad * rad) return true;
          continue;
        }
        const Vec2* v = verts.data() + pr.v0;
        if (point_in_polygon_parity(v, pr.nv, p)) return true;
        for (std::uint32_t k = 0, j = pr.nv - 1; k < pr.nv; j = k++)
          if (segment_segment_d2(p, q, v[j], v[k]) <= r2) return true;
      }
      return false;
    };
    return range(pc.a0, pc.a1) || range(pc.b0, pc.b1);
  }

  /// Is the point p (local frame) within r of prims of the piece?
  bool point_hits(const Piece& pc, Vec2 p, double r) const {
    const double r2 = r * r;
    auto range = [&](std::uint32_t b, std::uint32_t e) {
      for (std::uint32_t i = b; i < e; ++i) {
        const Prim& pr = prims[i];
        if (!pr.box.inflated(r).contains(p)) continue;
        if (pr.nv == 0) {
          const double rad = pr.R + r;
          if (norm2(p - pr.c) <= rad * rad) return true;
          continue;
        }
        const Vec2* v = verts.data() + pr.v0;
        if (point_in_polygon_parity(v, pr.nv, p)) return true;
        for (std::uint32_t k = 0, j = pr.nv - 1; k < pr.nv; j = k++)
          if (point_segment_d2(p, v[j], v[k]) <= r2) return true;
      }
      return false;
    };
    return range(pc.a0, pc.a1) || range(pc.b0, pc.b1);
  }

  /// First u in [0, 1] where dist(p + (q - p) u, edge [a, b]) <= r, given that the segments come
  /// within r. The distance is convex in u: bisection between u = 0 and the minimiser.
  static double first_edge_contact(Vec2 p, Vec2 q, Vec2 a, Vec2 b, double r2) {
    auto g = [&](double u) { return point_segment_d2(lerp(p, q, u), a, b); };
    if (g(0.0) <= r2) return 0.0;
    // Minimiser candidates: u = 1, the projections of a and b, the crossing parameter.
    double best_u = 1.0, best = g(1.0);
    auto consider = [&](double u) {
      const double v = g(u);
      if (v < best) best = v, best_u = u;
    };
    double s;
    point_segment_d2(a, p, q, &s);
    consider(s);
    point_segment_d2(b, p, q, &s);
    consider(s);
    const Vec2 d = q - p, e = b - a;
    const double den = cross(d, e);
    if (den != 0.0) {
      const double u = cross(a - p, e) / den;
      if (u >= 0.0 && u <= 1.0) consider(u);
    }
    if (best > r2) return best_u;  // rounding disagreement with the decision: closest approach
    double lo = 0.0, hi = best_u;  // g(lo) > r2 >= g(hi), g decreasing on [lo, hi]
    for (int it = 0; it < 64 && hi - lo > 1e-15; ++it) {
      const double m = 0.5 * (lo + hi);
      (g(m) <= r2 ? hi : lo) = m;
    }
    return hi;
  }

  /// Earliest u in [0, 1] at which the local segment point is within r of the piece's prims
  /// (assumes segment_hits(pc, p, q, r)).
  double first_contact(const Piece& pc, Vec2 p, Vec2 q, double r) const {
    const double r2 = r * r;
    double best = 2.0;
    auto range = [&](std::uint32_t b, std::uint32_t e) {
      for (std::uint32_t i = b; i < e; ++i) {
        const Prim& pr = prims[i];
        if (pr.nv == 0) {
          const double rad = pr.R + r;
          double s;
          if (point_segment_d2(pr.c, p, q, &s) > rad * rad) continue;
          const Vec2 m = p - pr.c, d = q - p;
          const double A = norm2(d), B = 2.0 * dot(m, d), C = norm2(m) - rad * rad;
          double u = s;  // closest approach as a fallback
          if (C <= 0.0) {
            u = 0.0;
          } else if (A > 0.0) {
            const double disc = B * B - 4.0 * A * C;
            if (disc >= 0.0) {
              const double root = (-B - std::sqrt(disc)) / (2.0 * A);
              if (root >= 0.0 && root <= s) u = root;
            }
          }
          best = std::min(best, u);
          continue;
        }
        const Vec2* v = verts.data() + pr.v0;
        if (point_in_polygon_parity(v, pr.nv, p)) {
          best = 0.0;
          return;
        }
        for (std::uint32_t k = 0, j = pr.nv - 1; k < pr.nv; j = k++)
          if (segment_segment_d2(p, q, v[j], v[k]) <= r2)
            best = std::min(best, first_edge_contact(p, q, v[j], v[k], r2));
      }
    };
    range(pc.a0, pc.a1);
    if (best > 0.0) range(pc.b0, pc.b1);
    return best > 1.0 ? 0.0 : best;
  }

  Vec2 ref_at(const Piece& pc, double t) const { return pc.p0 + pc.dp * (t - pc.tref); }

  /// Exact instant test of a world point against the piece at time t (t inside the piece).
  bool point_hits_at(const Piece& pc, Vec2 v, double t) const {
    double c = pc.c0, s = pc.s0;
    if (pc.w != 0.0) {
      const double th = pc.th0 + pc.w * (t - pc.tref);
      c = std::cos(th);
      s = std::sin(th);
    }
    return point_hits(pc, to_frame(c, s, v - ref_at(pc, t)), rr);
  }

  /// Rotating piece over the sub-interval [s0, s1] of [ta, tb]; the vehicle moves va -> vb on [ta, tb].
  bool rotating_hits(const Piece& pc, double ta, double tb, Vec2 va, Vec2 vb, double s0, double s1, int depth,
                     int& budget, double* t_hit) const {
    auto veh = [&](double t) { return t == tb ? vb : lerp(va, vb, (t - ta) / (tb - ta)); };
    const double tm = 0.5 * (s0 + s1);
    const double th = pc.th0 + pc.w * (tm - pc.tref);
    const double c = std::cos(th), s = std::sin(th);
    const double delta = std::abs(pc.w) * (s1 - s0) * 0.5 * pc.rmax;
    const Vec2 q0 = to_frame(c, s, veh(s0) - ref_at(pc, s0));
    const Vec2 q1 = to_frame(c, s, veh(s1) - ref_at(pc, s1));
    if (!segment_hits(pc, q0, q1, rr + delta)) return false;
    for (double t : {s0, tm, s1}) {
      if (point_hits_at(pc, veh(t), t)) {
        if (t_hit) *t_hit = t;
        return true;
      }
    }
    if (delta <= kRotationTol || depth >= kMaxRotationDepth || --budget <= 0 || !(tm > s0 && tm < s1)) {
      if (t_hit) *t_hit = tm;  // conservative: cannot separate within the tolerance (or the budget)
      return true;
    }
    return rotating_hits(pc, ta, tb, va, vb, s0, tm, depth + 1, budget, t_hit) ||
           rotating_hits(pc, ta, tb, va, vb, tm, s1, depth + 1, budget, t_hit);
  }

  /// Narrow phase of one piece against the motion a -> b (a.t <= b.t). t_hit: contact time when wanted.
  bool motion_hits(const Piece& pc, const StateXYT& a, const StateXYT& b, double* t_hit) const {
    double ta, tb;
    Vec2 va, vb;
    const double dt = b.t - a.t;
    if (dt > 0.0) {
      ta = std::max(a.t, pc.t0);
      tb = std::min(b.t, pc.t1);
      if (ta > tb) return false;
      va = ta == a.t ? a.xy() : lerp(a.xy(), b.xy(), (ta - a.t) / dt);
      vb = tb == b.t ? b.xy() : lerp(a.xy(), b.xy(), (tb - a.t) / dt);
    } else {
      if (a.t < pc.t0 || a.t > pc.t1) return false;
      ta = tb = a.t;
      va = a.xy();
      vb = b.xy();
    }
    if (pc.w == 0.0 || ta == tb) {
      double c = pc.c0, s = pc.s0;
      if (pc.w != 0.0) {
        const double th = pc.th0 + pc.w * (ta - pc.tref);
        c = std::cos(th);
        s = std::sin(th);
      }
      const Vec2 qa = to_frame(c, s, va - ref_at(pc, ta));
      const Vec2 qb = to_frame(c, s, vb - ref_at(pc, tb));
      if (!segment_hits(pc, qa, qb, rr)) return false;
      if (t_hit) *t_hit = ta + (tb - ta) * first_contact(pc, qa, qb, rr);
      return true;
    }
    int budget = kMaxRotationIntervals;
    return rotating_hits(pc, ta, tb, va, vb, ta, tb, 0, budget, t_hit);
  }

  bool state_hits(const Piece& pc, const StateXYT& s) const {
    if (s.t < pc.t0 || s.t > pc.t1) return false;
    return point_hits_at(pc, s.xy(), s.t);
  }

  // ---- the other backends (out of line: the default bvh path above stays as it was) ----------
  // fcl: FCL's manager proposes the candidates (a superset of the exact box overlaps, see
  // detail/fcl_broad_phase.hpp); each is decided exactly as with bvh: the piece's own box, then its
  // narrow phase. brute: every piece's narrow phase, no box test.
  [[gnu::noinline]] std::optional<CollisionHit> fcl_check_state(const StateXYT& s) const {
    Aabb3 q;
    q.xy.expand(s.xy());
    q.t0 = q.t1 = s.t;
    std::optional<CollisionHit> hit;
    fcl.visit(q, [&](std::uint32_t slot) {
      const Piece& pc = pieces[slot];
      if (!pc.box.xy.contains(s.xy()) || !state_hits(pc, s)) return false;
      hit = CollisionHit{pc.id, s.t};
      return true;
    });
    return hit;
  }

  [[gnu::noinline]] std::optional<CollisionHit> fcl_check_motion(const StateXYT& a, const StateXYT& b) const {
    const Aabb3 q = motion_box(a, b);
    std::optional<CollisionHit> hit;
    fcl.visit(q, [&](std::uint32_t slot) {
      const Piece& pc = pieces[slot];
      if (!pc.box.overlaps(q)) return false;
      double t = a.t;
      if (!motion_hits(pc, a, b, &t)) return false;
      hit = CollisionHit{pc.id, t};
      return true;
    });
    return hit;
  }

  [[gnu::noinline]] std::optional<CollisionHit> fcl_earliest_contact(const StateXYT& a, const StateXYT& b) const {
    const Aabb3 q = motion_box(a, b);
    std::optional<CollisionHit> best;
    fcl.visit(q, [&](std::uint32_t slot) {
      const Piece& pc = pieces[slot];
      double t = a.t;
      if (pc.box.overlaps(q) && motion_hits(pc, a, b, &t)) keep_earliest(best, pc.id, t);
      return false;
    });
    return best;
  }

  [[gnu::noinline]] std::optional<CollisionHit> brute_check_motion(const StateXYT& a, const StateXYT& b) const {
    for (const Piece& pc : pieces) {
      double t = a.t;
      if (motion_hits(pc, a, b, &t)) return CollisionHit{pc.id, t};
    }
    return std::nullopt;
  }
};

}  // namespace mortonplan
