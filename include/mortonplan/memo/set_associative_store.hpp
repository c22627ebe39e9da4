#pragma once
// The software Morton store: a fixed array of config.lines() lines grouped into sets; a cell's line
// lives in one set, and every operation scans that set's tags. Two configurations (SetLayout):
//   Linear - the paper's software store: one set of all lines, so every operation is a sequential
//            scan of all tags, O(lines) (the paper's point: its cost grows with the capacity);
//            config.ways is ignored; stats().capacity = lines;
//   Hashed - sets of config.ways lines; the set is detail::memo_set_index(cell, sets) (a bit mixer,
//            so masked cells with zero low bits spread), so an operation costs O(ways), independent
//            of the capacity. sets = lines / ways, rounded down: the lines % ways lines left over are
//            unused and stats().capacity = sets * ways. Hashed with ways == lines is one set and
//            behaves exactly like Linear.
// With one set no set index is computed. Replacement (Lru / Fifo / Random) within the set, one rng
// for the whole store; the exact placement rules are in detail/memo_lines.hpp. Semantics:
// memo_store.hpp. Allocation-free after construction. Thread safety: none.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "mortonplan/memo/detail/memo_lines.hpp"
#include "mortonplan/memo/memo_store.hpp"

namespace mortonplan {

/// The two configurations of SetAssociativeStore (the planner's `--store linear | hashed`).
enum class SetLayout : std::uint8_t {
  Linear,  ///< one set of all lines: a sequential tag scan (the paper's software store)
  Hashed,  ///< sets of `ways` lines chosen by a bit mixer
};

/// "linear" | "hashed".
std::string_view to_string(SetLayout layout);

class SetAssociativeStore {
 public:
  /// Throws ConfigError naming the field when entries_per_line or entry_bytes is 0, the config gives
  /// 0 lines, entries_per_line > 2^32 - 1 or replacement is not a policy; Hashed also when ways == 0,
  /// ways > lines or lines / ways > 2^32.
  SetAssociativeStore(const MemoConfig& config, SetLayout layout);
  /// The constructor's checks alone (allocates nothing): throws the ConfigError it would throw.
  static void check(const MemoConfig& config, SetLayout layout);

  std::optional<std::uint32_t> nearest(std::uint64_t cell);
  /// All node entries of the cell's line, newest first (see MemoStore).
  std::size_t nodes(std::uint64_t cell, std::span<std::uint32_t> out);
  CollisionState collision(std::uint64_t cell);
  void update(std::uint64_t cell, std::uint32_t node, CollisionState state);
  void invalidate(std::uint64_t cell);
  /// Empties the store and returns it to its just-constructed state (stats, LRU clock and rng too).
  void clear();
  MemoStats stats() const;

  SetLayout layout() const { return layout_; }
  /// Number of sets: 1 for Linear, lines / ways for Hashed.
  std::size_t sets() const { return sets_; }
  /// Lines per set: all lines for Linear, config.ways for Hashed.
  std::size_t ways() const { return ways_; }

 private:
  inline std::size_t set_begin(std::uint64_t cell) const;  // first slot of the cell's set

  SetLayout layout_;
  std::size_t sets_;
  std::size_t ways_;
  detail::MemoLines lines_;
};

static_assert(MemoStore<SetAssociativeStore>);

}  // namespace mortonplan
