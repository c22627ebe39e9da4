#pragma once
// The broad phase of the `fcl` collision backend: FCL's fcl::DynamicAABBTreeCollisionManager<double>
// over space-time boxes (x, y, t), one fcl::Box collision object per box. FCL stays behind the
// pimpl: no FCL type is visible here (the library is linked privately, src/collision only).
//
// Contract: visit(q, f) calls f(i) for every item i whose box overlaps q (closed boxes, touching
// counts), and possibly for a few more (the boxes given to FCL are inflated outward by
// 1e-9 * (1 + max |coordinate|) on every axis, the query box as well, so that FCL's centre +- half
// side arithmetic can never shrink a box below the exact one; callers re-test the exact box).
// Every coordinate is clamped into [-1e100, 1e100] (FCL's tree build breaks on boxes whose squared
// diagonal is infinite), and time into [t_lo, t_hi] = [earliest finite box time - 1, latest + 1] on both sides
// (clamping is monotone, so it never separates overlapping intervals): infinite boxes (static
// obstacles) become finite ones FCL can hold, and no box dominates the tree's longest-axis splits.
// Building checks a Deadline: while the FCL objects are made (every 1024 boxes), and once before
// FCL's bulk tree build, which cannot be interrupted and therefore starts only when its predicted
// time fits before the deadline (predicted_fcl_build_ms; docs/collision.md, "Set-up and deadlines").
// Thread safety: build once; const visit() may run concurrently (FCL's collide() is a const
// traversal; each call builds its own query object on the stack).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <type_traits>

#include "mortonplan/core/aabb.hpp"
#include "mortonplan/core/deadline.hpp"

namespace mortonplan::detail {

/// Predicted wall time [ms] of FCL's bulk build (DynamicAABBTreeCollisionManager::registerObjects,
/// a top-down tree) over n objects: kFclBuildNsPerObjectLevel * n * log2(n), the rate measured on
/// the development machine (2-core AMD EPYC VM) from 1 000 to 50 000 boxes. A machine k times slower
/// builds k times longer than predicted.
inline constexpr double kFclBuildNsPerObjectLevel = 45.0;
double predicted_fcl_build_ms(std::size_t n);

class FclBroadPhase {
 public:
  /// Empty; allocates nothing (the other backends keep one of these unused).
  FclBroadPhase();
  /// Registers boxes[i] as item i (boxes that are empty are left out). Throws TimeLimitReached
  /// ("time limit reached during the collision world build (FCL ...)") when `deadline` passes while
  /// the objects are made, or when the bulk build is predicted to end after it.
  explicit FclBroadPhase(std::span<const Aabb3> boxes, const Deadline& deadline = Deadline());
  ~FclBroadPhase();
  FclBroadPhase(FclBroadPhase&&) noexcept;
  FclBroadPhase& operator=(FclBroadPhase&&) noexcept;

  /// Calls f(item) for the candidates of q (see above) in FCL's traversal order, until f returns
  /// true. Returns true when stopped by f.
  template <class F>
  bool visit(const Aabb3& q, F&& f) const {
    using Fn = std::remove_reference_t<F>;
    auto thunk = [](void* ctx, std::uint32_t item) -> bool { return (*static_cast<Fn*>(ctx))(item); };
    return visit_raw(q, thunk, const_cast<void*>(static_cast<const void*>(std::addressof(f))));
  }

  /// Items registered with FCL.
  std::size_t size() const;

 private:
  bool visit_raw(const Aabb3& q, bool (*f)(void*, std::uint32_t), void* ctx) const;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mortonplan::detail
