#pragma once
// A bounded set-associative Morton store: the cell hashes to a set of `ways` lines, so lookups cost
// O(ways), independent of the capacity. sets = lines / ways (rounded down; the remaining
// lines % ways lines are unused, stats().capacity = sets * ways); set index =
// detail::memo_set_index(cell, sets) (a bit mixer, so masked cells with zero low bits spread).
// Replacement (Lru / Fifo / Random) within the set, rules in detail/memo_lines.hpp; one rng for
// the whole store. Semantics: memo_store.hpp. Allocation-free after construction. Thread safety: none.

#include <optional>
#include <span>
#include <vector>

#include "mortonplan/memo/detail/memo_lines.hpp"
#include "mortonplan/memo/memo_store.hpp"

namespace mortonplan {

class HashedStore {
 public:
  /// Throws InputError when entries_per_line or entry_bytes is 0, the config gives 0 lines,
  /// ways == 0 or ways > lines.
  explicit HashedStore(const MemoConfig& config);
  std::optional<std::uint32_t> nearest(std::uint64_t cell);
  /// All node entries of the cell's line, newest first (see MemoStore).
  std::size_t nodes(std::uint64_t cell, std::span<std::uint32_t> out);
  CollisionState collision(std::uint64_t cell);
  void update(std::uint64_t cell, std::uint32_t node, CollisionState state);
  void invalidate(std::uint64_t cell);
  /// Empties the store and returns it to its just-constructed state (stats, LRU clock and rng too).
  void clear();
  MemoStats stats() const;
  std::size_t sets() const { return sets_; }

 private:
  std::size_t sets_;
  std::size_t ways_;
  detail::MemoLines lines_;
};

}  // namespace mortonplan
