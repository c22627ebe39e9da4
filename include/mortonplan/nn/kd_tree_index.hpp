#pragma once
// Exact nearest-neighbour index on nanoflann's dynamic kd-tree over (x, y, w*t), with the
// forward-time filter applied inside the search (a result set that only accepts points with
// t < query t), so pruning stays exact.
// Not thread-safe for writes; const queries may run concurrently.

#include <memory>
#include <vector>

#include "mortonplan/core/deadline.hpp"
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
  /// nanoflann's dynamic tree rebuilds a sub-tree of 2^k points whenever its count reaches a
  /// multiple of 2^k: O(n log n) at once (5 ms at 65 536 points on a 2-core EPYC VM). With a
  /// deadline (kept by pointer: it must outlive the index), an insertion batch that would rebuild
  /// 4096 points or more is put off while, at the cost per point of the last such rebuild, it would
  /// end after the deadline. Put-off points are scanned linearly by every query, so answers stay
  /// exact; the planner stops at its next deadline check.
  void set_deadline(const Deadline* deadline);
  /// Room for n points without reallocating: growing a vector of 65 536 points copies it into fresh
  /// memory at once (10 ms of page faults measured on a 2-core EPYC VM); reserved pages are faulted
  /// in one by one as points arrive.
  void reserve(std::size_t n);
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
