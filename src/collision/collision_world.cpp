// CollisionWorld's queries (docs/collision.md); its internals in collision_world_impl.hpp, its
// construction in collision_world_build.cpp.
#include <cassert>
#include <cmath>
#include <optional>

#include "collision_world_impl.hpp"

namespace mortonplan {

CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

double CollisionWorld::radius() const { return impl_->radius; }
std::size_t CollisionWorld::piece_count() const { return impl_->pieces.size(); }
CollisionBackend CollisionWorld::backend() const { return impl_->backend; }

std::optional<CollisionHit> CollisionWorld::check_state(const StateXYT& s) const {
  const Impl& m = *impl_;
  assert(std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.t));
  if (m.backend != CollisionBackend::Bvh) [[unlikely]]
    return m.backend == CollisionBackend::Fcl ? m.fcl_check_state(s) : check_state_brute_force(s);
  Aabb3 q;
  q.xy.expand(s.xy());
  q.t0 = q.t1 = s.t;
  std::optional<CollisionHit> hit;
  m.visit_pieces(q, [&](std::uint32_t slot) {
    const Piece& pc = m.pieces[slot];
    if (!pc.box.xy.contains(s.xy()) || !m.state_hits(pc, s)) return false;
    hit = CollisionHit{pc.id, s.t};
    return true;
  });
  return hit;
}

std::optional<CollisionHit> CollisionWorld::check_motion(const StateXYT& a, const StateXYT& b) const {
  const Impl& m = *impl_;
  assert(a.t <= b.t);
  assert(std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(b.x) && std::isfinite(b.y));
  if (m.backend != CollisionBackend::Bvh) [[unlikely]]
    return m.backend == CollisionBackend::Fcl ? m.fcl_check_motion(a, b) : m.brute_check_motion(a, b);
  const Aabb3 q = motion_box(a, b);
  std::optional<CollisionHit> hit;
  m.visit_pieces(q, [&](std::uint32_t slot) {
    const Piece& pc = m.pieces[slot];
    if (!pc.box.overlaps(q)) return false;
    double t = a.t;
    if (!m.motion_hits(pc, a, b, &t)) return false;
    hit = CollisionHit{pc.id, t};
    return true;
  });
  return hit;
}

std::optional<CollisionHit> CollisionWorld::earliest_contact(const StateXYT& a, const StateXYT& b) const {
  const Impl& m = *impl_;
  assert(a.t <= b.t);
  if (m.backend != CollisionBackend::Bvh) [[unlikely]]
    return m.backend == CollisionBackend::Fcl ? m.fcl_earliest_contact(a, b) : earliest_contact_brute_force(a, b);
  const Aabb3 q = motion_box(a, b);
  std::optional<CollisionHit> best;
  m.visit_pieces(q, [&](std::uint32_t slot) {
    const Piece& pc = m.pieces[slot];
    double t = a.t;
    if (pc.box.overlaps(q) && m.motion_hits(pc, a, b, &t)) keep_earliest(best, pc.id, t);
    return false;
  });
  return best;
}

std::optional<CollisionHit> CollisionWorld::check_state_brute_force(const StateXYT& s) const {
  for (const Piece& pc : impl_->pieces)
    if (impl_->state_hits(pc, s)) return CollisionHit{pc.id, s.t};
  return std::nullopt;
}

std::optional<CollisionHit> CollisionWorld::earliest_contact_brute_force(const StateXYT& a, const StateXYT& b) const {
  assert(a.t <= b.t);
  std::optional<CollisionHit> best;
  for (const Piece& pc : impl_->pieces) {
    double t = a.t;
    if (impl_->motion_hits(pc, a, b, &t)) keep_earliest(best, pc.id, t);
  }
  return best;
}

}  // namespace mortonplan
