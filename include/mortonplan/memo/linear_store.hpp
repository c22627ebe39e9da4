#pragma once
// The paper's software Morton store: a fixed number of lines scanned sequentially.
// Semantics: memo_store.hpp.

#include <optional>
#include <vector>

#include "mortonplan/memo/memo_store.hpp"

namespace mortonplan {

class LinearStore {
 public:
  explicit LinearStore(const MemoConfig& config);
  std::optional<std::uint32_t> nearest(std::uint64_t cell);
  CollisionState collision(std::uint64_t cell);
  void update(std::uint64_t cell, std::uint32_t node, CollisionState state);
  void invalidate(std::uint64_t cell);
  void clear();
  MemoStats stats() const;
  // (implementation-defined private members)
};

}  // namespace mortonplan
