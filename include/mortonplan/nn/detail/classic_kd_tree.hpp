#pragma once
// The libkdtree++ part of ClassicKdIndex (nn/classic_kd_index.hpp), behind a pimpl. libkdtree++
// 0.7.1 does not compile as C++20 (its allocator calls std::allocator::destroy, removed in C++20),
// so its one translation unit (src/nn/detail/classic_kd_tree.cpp) is compiled as C++17, and this
// header, which both standards see, uses the standard library only (the project's own types, e.g.
// StateXYT with its defaulted operator==, are C++20). Internal.
// Not thread-safe for writes; const queries may run concurrently.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace mortonplan::detail {

/// libkdtree++'s KDTree<3> of heap-allocated nodes, one per point: its coordinates (x, y, w*t)
/// [map units], its unscaled time t [time steps] and its insertion index. Points are inserted one by
/// one in arrival order and the tree is never rebalanced (the unbalanced tree of the C library the
/// paper's baseline used); a removed point stays in the tree, flagged.
class ClassicKdTree {
 public:
  ClassicKdTree();
  ~ClassicKdTree();
  ClassicKdTree(ClassicKdTree&&) noexcept;
  ClassicKdTree& operator=(ClassicKdTree&&) noexcept;

  /// Inserts point number size() at (x, y, wt), wt = w*t, with time t.
  void insert(double x, double y, double wt, double t);
  /// Later queries skip point i (i < size()).
  void remove(std::uint32_t i);
  std::size_t size() const;
  /// The point nearest to (x, y, wt) in the tree's Euclidean metric among those with t < t_query
  /// that are not removed (libkdtree++'s find_nearest_if, the predicate applied during the search);
  /// nullopt when there is none. Points within rounding of the same distance: any of them.
  std::optional<std::uint32_t> nearest_before(double x, double y, double wt, double t_query) const;
  /// Appends to out every point not removed whose coordinates each lie within `range` of (x, y, wt)
  /// (libkdtree++'s find_within_range: a box; the caller filters by distance).
  void within_box(double x, double y, double wt, double range, std::vector<std::uint32_t>& out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mortonplan::detail
