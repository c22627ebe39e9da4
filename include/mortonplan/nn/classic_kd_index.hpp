#pragma once
// Paper-style nearest-neighbour index (`nn=classic`): an unbalanced kd-tree of heap-allocated nodes,
// built by inserting the points in arrival order and never rebalanced, searched with
// hyper-rectangle pruning — the kind of index of the C "kdtree" library (J. Tsiombikas) behind the
// baseline of Luo & Suh. Built on libkdtree++ (Debian libkdtree++-dev) over (x, y, w*t); the
// forward-time rule (t < query t) and removals are a predicate that the search applies to each node
// it visits (find_nearest_if), so the result is the exact nearest earlier point. docs/planners.md
// compares it with the C library.
// Not thread-safe for writes; const queries may run concurrently.

#include <cstdint>
#include <optional>
#include <vector>

#include "mortonplan/nn/detail/classic_kd_tree.hpp"
#include "mortonplan/nn/nearest_index.hpp"

namespace mortonplan {

class ClassicKdIndex {
 public:
  /// time_weight: w of the metric. time_split_scale is ignored: the tree cuts x, y, t in turn by
  /// depth (not the widest dimension, as KdTreeIndex's nanoflann does), so scaling a coordinate would
  /// not change which dimension a node cuts; it is accepted for the NearestIndex constructor shape.
  explicit ClassicKdIndex(double time_weight, double time_split_scale = 0.0);

  std::uint32_t add(const StateXYT& s);
  void remove(std::uint32_t i);
  std::size_t size() const;
  /// Exact nearest point with t < q.t, distance2 = distance2_xyt of the stored state (ties, and
  /// near-ties within the rounding of the scaled time coordinate: any of the tied points).
  std::optional<NearestResult> nearest_before(const StateXYT& q) const;
  void enable_range_queries() {}
  /// Every point not removed with distance2_xyt <= r * r (RangeIndex): libkdtree++'s box search
  /// (find_within_range, widened by a hair for the scaled time's rounding), then the metric.
  void within(const StateXYT& q, double r, std::vector<NearestResult>& out) const;

 private:
  double w_;
  std::vector<StateXYT> states_;  // by index, for the reported distance
  detail::ClassicKdTree tree_;
};

static_assert(RangeIndex<ClassicKdIndex>);

}  // namespace mortonplan
