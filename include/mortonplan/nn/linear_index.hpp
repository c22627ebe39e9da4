#pragma once
// Linear-scan nearest index: the obviously correct oracle for the kd-tree, and fast for tiny trees.
// Not thread-safe for writes; const queries may run concurrently.

#include <vector>

#include "mortonplan/nn/nearest_index.hpp"

namespace mortonplan {

class LinearIndex {
 public:
  /// The second argument (KdTreeIndex's split scale) has no meaning for a scan and is ignored.
  explicit LinearIndex(double time_weight, double = 0.0) : w_(time_weight) {}

  std::uint32_t add(const StateXYT& s) {
    points_.push_back(s);
    removed_.push_back(false);
    return static_cast<std::uint32_t>(points_.size() - 1);
  }
  void remove(std::uint32_t i) { removed_.at(i) = true; }
  std::size_t size() const { return points_.size(); }

  /// Nearest point with t < q.t; ties go to the lowest index.
  std::optional<NearestResult> nearest_before(const StateXYT& q) const {
    std::optional<NearestResult> best;
    for (std::uint32_t i = 0; i < points_.size(); ++i) {
      if (removed_[i] || !(points_[i].t < q.t)) continue;
      const double d2 = distance2_xyt(points_[i], q, w_);
      if (!best || d2 < best->distance2) best = NearestResult{i, d2};
    }
    return best;
  }
  void enable_range_queries() {}
  /// Every point not removed with distance2 <= r * r, in index order.
  void within(const StateXYT& q, double r, std::vector<NearestResult>& out) const {
    for (std::uint32_t i = 0; i < points_.size(); ++i) {
      if (removed_[i]) continue;
      const double d2 = distance2_xyt(points_[i], q, w_);
      if (d2 <= r * r) out.push_back({i, d2});
    }
  }

 private:
  double w_;
  std::vector<StateXYT> points_;
  std::vector<bool> removed_;
};

static_assert(RangeIndex<LinearIndex>);

}  // namespace mortonplan
