#pragma once
// A node of a planner's search tree: its state and its parent's index. Trees are vectors of nodes
// linked by index (a child's index is larger than its parent's).

#include <cstdint>
#include <span>

#include "mortonplan/core/state.hpp"

namespace mortonplan {

/// A tree node: its state and the index of its parent (kNoParent for the root).
struct TreeNode {
  static constexpr std::uint32_t kNoParent = 0xffffffffu;
  StateXYT state;
  std::uint32_t parent = kNoParent;
};

/// Root-to-leaf path through parent links.
Path extract_path(std::span<const TreeNode> nodes, std::uint32_t leaf);

}  // namespace mortonplan
