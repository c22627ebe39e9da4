#include "mortonplan/collision/detail/fcl_broad_phase.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision_object.h>

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

namespace mortonplan::detail {
namespace {

using Object = fcl::CollisionObject<double>;

/// Outward margin of a box side whose ends lie at lo and hi [map units or time steps]: far above
/// the rounding of FCL's centre +- side / 2 (a few ulps of max(|lo|, |hi|)).
double margin(double lo, double hi) { return 1e-9 * (1.0 + std::max(std::abs(lo), std::abs(hi))); }

/// FCL's tree build compares the squared diagonals of merged boxes: a box side above about 1e154
/// makes them infinite, no comparison succeeds, and its bottom-up merge dereferences a null node
/// (found by fuzz_plan: an obstacle 1.4e308 wide). Every coordinate is clamped into [-kCoordinateClamp,
/// kCoordinateClamp] first: monotone, so boxes that overlap still do (callers re-test the exact box).
constexpr double kCoordinateClamp = 1e100;
double clamped(double v) { return std::clamp(v, -kCoordinateClamp, kCoordinateClamp); }

/// Centre and side lengths of the inflated box (x, y, t), t clamped into [t_lo, t_hi], every
/// coordinate into [-kCoordinateClamp, kCoordinateClamp].
void fcl_box(const Aabb3& b, double t_lo, double t_hi, fcl::Vector3d& centre, fcl::Vector3d& side) {
  const double lo[3] = {clamped(b.xy.lo.x), clamped(b.xy.lo.y), clamped(std::clamp(b.t0, t_lo, t_hi))};
  const double hi[3] = {clamped(b.xy.hi.x), clamped(b.xy.hi.y), clamped(std::clamp(b.t1, t_lo, t_hi))};
  for (int k = 0; k < 3; ++k) {
    const double m = margin(lo[k], hi[k]);
    const double l = lo[k] - m, h = hi[k] + m;
    centre[k] = 0.5 * (l + h);
    side[k] = h - l;
  }
}

struct Visit {
  bool (*f)(void*, std::uint32_t);
  void* ctx;
  bool stopped = false;
};

/// FCL's broad-phase callback: o1 is the registered object, o2 the query. Returning true stops
/// the traversal. FCL's own narrow phase (fcl::collide on the two boxes) is not run: the boxes
/// are only bounds, the caller decides the candidate.
bool on_candidate(Object* o1, Object* /*query*/, void* data) {
  auto* v = static_cast<Visit*>(data);
  const auto item = static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(o1->getUserData()));
  if (v->f(v->ctx, item)) v->stopped = true;
  return v->stopped;
}

}  // namespace

struct FclBroadPhase::Impl {
  double t_lo = -1.0, t_hi = 1.0;  ///< time clamp [time steps]
  std::vector<std::unique_ptr<Object>> objects;
  fcl::DynamicAABBTreeCollisionManager<double> manager;
};

double predicted_fcl_build_ms(std::size_t n) {
  if (n < 2) return 0.0;
  const double objects = static_cast<double>(n);
  return kFclBuildNsPerObjectLevel * 1e-6 * objects * std::log2(objects);
}

FclBroadPhase::FclBroadPhase() = default;

FclBroadPhase::FclBroadPhase(std::span<const Aabb3> boxes, const Deadline& deadline) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  double lo = 0.0, hi = 0.0;
  for (const Aabb3& b : boxes) {
    if (b.empty()) continue;
    if (std::isfinite(b.t0)) lo = std::min(lo, b.t0), hi = std::max(hi, b.t0);
    if (std::isfinite(b.t1)) lo = std::min(lo, b.t1), hi = std::max(hi, b.t1);
  }
  m.t_lo = lo - 1.0;
  m.t_hi = hi + 1.0;
  std::vector<Object*> raw;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    if ((i & 1023u) == 1023u) deadline.check("the collision world build (FCL objects)");
    if (boxes[i].empty()) continue;
    fcl::Vector3d centre, side;
    fcl_box(boxes[i], m.t_lo, m.t_hi, centre, side);
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    tf.translation() = centre;
    auto obj = std::make_unique<Object>(std::make_shared<fcl::Box<double>>(side), tf);
    obj->setUserData(reinterpret_cast<void*>(static_cast<std::uintptr_t>(i)));
    raw.push_back(obj.get());
    m.objects.push_back(std::move(obj));
  }
  // The bulk build runs to its end once started: start it only when it is predicted to end in time,
  // so that a run whose set-up cannot fit answers "time limit reached" at once instead of late.
  if (deadline.bounded()) {
    const double predicted_ms = predicted_fcl_build_ms(raw.size());
    const auto left = deadline.end() - Deadline::Clock::now();
    if (std::chrono::duration<double, std::milli>(left).count() < predicted_ms)
      throw TimeLimitReached("time limit reached during the collision world build (FCL's tree of " +
                             std::to_string(raw.size()) + " boxes, predicted " + std::to_string(predicted_ms) +
                             " ms, does not fit)");
  }
  m.manager.registerObjects(raw);
  m.manager.setup();
}

FclBroadPhase::~FclBroadPhase() = default;
FclBroadPhase::FclBroadPhase(FclBroadPhase&&) noexcept = default;
FclBroadPhase& FclBroadPhase::operator=(FclBroadPhase&&) noexcept = default;

std::size_t FclBroadPhase::size() const { return impl_ ? impl_->objects.size() : 0; }

bool FclBroadPhase::visit_raw(const Aabb3& q, bool (*f)(void*, std::uint32_t), void* ctx) const {
  if (!impl_ || impl_->objects.empty() || q.empty()) return false;
  const Impl& m = *impl_;
  fcl::Vector3d centre, side;
  fcl_box(q, m.t_lo, m.t_hi, centre, side);
  // The query geometry lives on this stack frame: a non-owning shared_ptr (aliasing an empty
  // owner) hands it to the object without an allocation.
  fcl::Box<double> box(side);
  const std::shared_ptr<fcl::CollisionGeometry<double>> geom(std::shared_ptr<void>(), &box);
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.translation() = centre;
  Object query(geom, tf);
  Visit v{f, ctx};
  m.manager.collide(&query, &v, &on_candidate);
  return v.stopped;
}

}  // namespace mortonplan::detail
