#pragma once
// The paper's software Morton store: a fixed number of lines (config.lines()) whose tags are scanned
// sequentially on every operation, so each costs O(lines) (the paper's point: the software store's cost
// grows with its capacity). Replacement over the whole store (Lru / Fifo / Random, see
// detail/memo_lines.hpp for the exact placement rules). config.ways is ignored.
// Semantics: memo_store.hpp. Allocation-free after construction. Thread safety: none.

#include <optional>
#include <span>
#include <vector>

#include "mortonplan/memo/detail/memo_lines.hpp"
#include "mortonplan/memo/memo_store.hpp"

namespace mortonplan {

class LinearStore {
 public:
  /// Throws InputError when entries_per_line or entry_bytes is 0 or the config gives 0 lines.
  explicit LinearStore(const MemoConfig& config);
  std::optional<std::uint32_t> nearest(std::uint64_t cell);
  /// All node entries of the cell's line, newest first (see MemoStore).
  std::size_t nodes(std::uint64_t cell, std::span<std::uint32_t> out);
  CollisionState collision(std::uint64_t cell);
  void update(std::uint64_t cell, std::uint32_t node, CollisionState state);
  void invalidate(std::uint64_t cell);
  /// Empties the store and returns it to its just-constructed state (stats, LRU clock and rng too).
  void clear();
  MemoStats stats() const;

 private:
  detail::MemoLines lines_;
};

}  // namespace mortonplan
