#pragma once
// Exact collision checking of a disc-shaped vehicle against the obstacles of a scenario, at an
// instant and along a linear space-time motion (continuous time, docs/semantics.md).
//
// The broad phase is chosen at construction (CollisionBackend: bvh, fcl, brute); the narrow phase
// is the same for all three, and so is every answer below (docs/collision.md).
//
// Thread safety: after construction every const method may be called concurrently.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>

#include "mortonplan/collision/collision_backend.hpp"
#include "mortonplan/core/deadline.hpp"
#include "mortonplan/core/scenario.hpp"
#include "mortonplan/core/state.hpp"

namespace mortonplan {

/// A contact: which obstacle, and a time [time steps] at which the disc touches it.
/// For a translating (or static, or occupancy) piece t is the earliest instant of contact with
/// that piece along the queried motion (distance <= r + 1e-9 there); for a rotating piece it is an
/// instant at which a contact was verified (or, at the refinement limit, an instant within 2e-9 map
/// units of contact). See docs/collision.md.
struct CollisionHit {
  std::int64_t obstacle_id = 0;
  double t = 0.0;
};

class CollisionWorld {
 public:
  /// Builds the broad phase over all obstacle pieces (one per obstacle and integer step
  /// interval, one per static obstacle): our BVH (Bvh), FCL's dynamic AABB tree (Fcl), or none
  /// (Brute: every query runs every piece's narrow phase). radius: vehicle disc radius [map units],
  /// >= 0 and finite (else throws InputError). Does not keep a reference to the scenario. Checks
  /// `deadline` every 1024 pieces and during the BVH build: throws TimeLimitReached once it passed.
  CollisionWorld(const Scenario& scenario, double radius, CollisionBackend backend = CollisionBackend::Bvh,
                 const Deadline& deadline = Deadline());
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;

  /// Exact: a hit iff the closed disc at s.xy() intersects an obstacle that exists at s.t.
  std::optional<CollisionHit> check_state(const StateXYT& s) const;
  /// Exact for translating shapes, conservative (never a false "free") for rotating pieces:
  /// a hit iff at some t in [a.t, b.t] the disc on the segment a->b intersects an obstacle
  /// existing at t. Requires a.t <= b.t. The hit is the first contact found, in the broad phase's
  /// order: which obstacle (of several) it names may differ between backends, the answer does not.
  std::optional<CollisionHit> check_motion(const StateXYT& a, const StateXYT& b) const;

  /// Like check_motion, but visits every candidate piece and returns the hit with the smallest t,
  /// ties to the smallest obstacle id (used for reports; slower on colliding motions). The same
  /// hit (id and t) with every backend.
  std::optional<CollisionHit> earliest_contact(const StateXYT& a, const StateXYT& b) const;

  /// Reference implementations without the broad phase (every piece's narrow phase is run), for
  /// tests and benchmarks, whatever the backend. Same answers as check_state / earliest_contact.
  std::optional<CollisionHit> check_state_brute_force(const StateXYT& s) const;
  std::optional<CollisionHit> earliest_contact_brute_force(const StateXYT& a, const StateXYT& b) const;

  bool state_free(const StateXYT& s) const { return !check_state(s); }
  bool motion_free(const StateXYT& a, const StateXYT& b) const { return !check_motion(a, b); }

  double radius() const;
  CollisionBackend backend() const;
  /// Number of space-time pieces in the broad phase.
  std::size_t piece_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mortonplan
