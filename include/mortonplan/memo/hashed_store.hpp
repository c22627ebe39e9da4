#pragma once
// A bounded set-associative Morton store: the cell hashes to a set of `ways` lines, so lookups cost
// O(ways), independent of the capacity. Semantics: memo_store.hpp.

#include <optional>
#include <vector>

#include "mortonplan/memo/memo_store.hpp"

namespace mortonplan {

class HashedStore {
 public:
  explicit HashedStore(const MemoConfig& config);
  std::optional<std::uint32_t> nearest(std::uint64_t cell);
  CollisionState collision(std::uint64_t cell);
  void update(std::uint64_t cell, std::uint32_t node, CollisionState state);
  void invalidate(std::uint64_t cell);
  void clear();
  MemoStats stats() const;
};

}  // namespace mortonplan
