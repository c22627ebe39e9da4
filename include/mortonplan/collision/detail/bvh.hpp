#pragma once
// Bounding-volume hierarchy over space-time boxes (Aabb3): median split on the longest centroid
// axis, nodes in one flat array (depth-first order), iterative traversal with a fixed stack, no
// allocation per query. Planar users set t0 = t1 = 0 on every box.
// Thread safety: build once; const visit() may run concurrently.

#include <algorithm>
#include <array>
#include <cassert>
#include <cstdint>
#include <span>
#include <vector>

#include "mortonplan/core/aabb.hpp"
#include "mortonplan/core/deadline.hpp"

namespace mortonplan::detail {

class Bvh {
 public:
  struct Node {
    Aabb3 box;
    std::uint32_t first = 0;  ///< leaf: first slot; inner: index of the right child (left = this + 1)
    std::uint32_t count = 0;  ///< leaf: number of slots (> 0); inner: 0
  };

  Bvh() = default;
  /// Builds over `boxes`; slot i of the hierarchy holds item order()[i]. With a deadline, checks it
  /// before splitting every range of at least kDeadlineItems items (throws TimeLimitReached).
  explicit Bvh(std::span<const Aabb3> boxes, std::uint32_t leaf_size = 4, const Deadline* deadline = nullptr)
      : leaf_size_(std::max(1u, leaf_size)) {
    order_.resize(boxes.size());
    for (std::uint32_t i = 0; i < order_.size(); ++i) order_[i] = i;
    if (boxes.empty()) return;
    std::vector<Centroid> c(boxes.size());
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      c[i] = {{(boxes[i].xy.lo.x + boxes[i].xy.hi.x) * 0.5, (boxes[i].xy.lo.y + boxes[i].xy.hi.y) * 0.5,
               (clamp_t(boxes[i].t0) + clamp_t(boxes[i].t1)) * 0.5}};
    }
    nodes_.reserve(2 * boxes.size() / leaf_size_ + 2);
    build(boxes, c, 0, static_cast<std::uint32_t>(boxes.size()), deadline);
  }

  /// Item index held by each slot.
  const std::vector<std::uint32_t>& order() const { return order_; }
  std::size_t node_count() const { return nodes_.size(); }

  /// Calls f(slot) for every slot whose leaf box overlaps q (closed boxes), until f returns true.
  /// Returns true when stopped by f.
  template <class F>
  bool visit(const Aabb3& q, F&& f) const {
    if (nodes_.empty()) return false;
    std::array<std::uint32_t, 96> stack;
    std::size_t top = 0;
    std::uint32_t n = 0;
    for (;;) {
      const Node& node = nodes_[n];
      if (node.box.overlaps(q)) {
        if (node.count > 0) {
          for (std::uint32_t s = node.first; s < node.first + node.count; ++s)
            if (f(s)) return true;
        } else {
          assert(top < stack.size());
          stack[top++] = node.first;
          n = n + 1;
          continue;
        }
      }
      if (top == 0) return false;
      n = stack[--top];
    }
  }

 private:
  static constexpr std::uint32_t kDeadlineItems = 4096;
  struct Centroid {
    std::array<double, 3> v;
  };
  static double clamp_t(double t) { return std::clamp(t, -1e12, 1e12); }

  // A node's box is the union of its children's (exact: min/max), so each item's box is read once,
  // at its leaf; the split axis comes from the spread of the centroids.
  std::uint32_t build(std::span<const Aabb3> boxes, std::vector<Centroid>& c, std::uint32_t begin, std::uint32_t end,
                      const Deadline* deadline) {
    // A split costs O(end - begin); 4096 items take about 0.2 ms, so checks are at most that apart
    // plus the small subtrees built in between.
    if (deadline != nullptr && end - begin >= kDeadlineItems) deadline->check("the collision world's BVH build");
    const auto index = static_cast<std::uint32_t>(nodes_.size());
    nodes_.emplace_back();
    if (end - begin <= leaf_size_) {
      Aabb3 box;
      for (std::uint32_t i = begin; i < end; ++i) box.expand(boxes[order_[i]]);
      nodes_[index].box = box;
      nodes_[index].first = begin;
      nodes_[index].count = end - begin;
      return index;
    }
    std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (std::uint32_t i = begin; i < end; ++i) {
      const Centroid& ci = c[order_[i]];
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], ci.v[k]);
        hi[k] = std::max(hi[k], ci.v[k]);
      }
    }
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (hi[k] - lo[k] > hi[axis] - lo[axis]) axis = k;
    const std::uint32_t mid = begin + (end - begin) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                     [&](std::uint32_t a, std::uint32_t b) { return c[a].v[axis] < c[b].v[axis]; });
    build(boxes, c, begin, mid, deadline);
    const std::uint32_t right = build(boxes, c, mid, end, deadline);
    Aabb3 box = nodes_[index + 1].box;
    box.expand(nodes_[right].box);
    nodes_[index].box = box;
    nodes_[index].first = right;
    nodes_[index].count = 0;
    return index;
  }

  std::uint32_t leaf_size_ = 4;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> order_;
};

}  // namespace mortonplan::detail
