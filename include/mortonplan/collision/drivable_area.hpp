#pragma once
// The drivable area: the union of lanelet polygons, with exact point and segment containment.
// Thread safety: const methods may be called concurrently.

#include <memory>
#include <span>

#include "mortonplan/core/aabb.hpp"
#include "mortonplan/core/deadline.hpp"
#include "mortonplan/core/lanelet.hpp"

namespace mortonplan {

class DrivableArea {
 public:
  /// Whether to precompute convex pieces (the quads between consecutive bound points, kept only
  /// when verified inside their lanelet) as a fast path; the answers are the same either way.
  enum class Pieces { Use, None };
  /// Checks `deadline` once per lanelet and during its BVH builds (throws TimeLimitReached).
  explicit DrivableArea(std::span<const Lanelet> lanelets, Pieces pieces = Pieces::Use,
                        const Deadline& deadline = Deadline());
  ~DrivableArea();
  DrivableArea(DrivableArea&&) noexcept;
  DrivableArea& operator=(DrivableArea&&) noexcept;

  bool empty() const;
  /// Convex pieces precomputed for the fast paths (0 with Pieces::None).
  std::size_t piece_count() const;
  Aabb2 bounds() const;
  /// Point in the closed union of polygons.
  bool contains(Vec2 p) const;
  /// Every point of the segment a-b lies in the union (gaps between neighbouring lanelets
  /// shorter than 1e-4 map units are closed; docs/semantics.md).
  bool contains_segment(Vec2 a, Vec2 b) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mortonplan
