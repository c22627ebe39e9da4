#pragma once
// Exact nearest-neighbour index on nanoflann's dynamic kd-tree over (x, y, w*t), with the
// forward-time filter applied inside the search (a result set that only accepts points with
// t < query t), so pruning stays exact.
// Not thread-safe for writes; const queries may run concurrently.

#include <memory>
#include <vector>

#include "mortonplan/nn/nearest_index.hpp"

namespace mortonplan {

class KdTreeIndex {
 public:
  /// time_weight: w of the metric. time_split_scale: the tree stores s*t as its third coordinate,
  /// which only changes how often nanoflann cuts along time (it cuts the widest dimension); pick
  /// s so that the time range is about as wide as the map (<= 0: s = w). Distances are unaffected.
  explicit KdTreeIndex(double time_weight, double time_split_scale = 0.0);
  ~KdTreeIndex();
  KdTreeIndex(KdTreeIndex&&) noexcept;
  KdTreeIndex& operator=(KdTreeIndex&&) noexcept;

  std::uint32_t add(const StateXYT& s);
  void remove(std::uint32_t i);
  std::size_t size() const;
  /// Exact nearest point with t < q.t (ties: any of the tied points).
  std::optional<NearestResult> nearest_before(const StateXYT& q) const;
  /// From now on a second tree over the same points answers within() (built from the points so
  /// far; later insertions go to both). Without it, within() is an error (assert) .
  void enable_range_queries();
  /// Every point not removed with distance2_xyt <= r * r (RangeIndex), distance2 as nearest_before's.
  void within(const StateXYT& q, double r, std::vector<NearestResult>& out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

static_assert(RangeIndex<KdTreeIndex>);

}  // namespace mortonplan
