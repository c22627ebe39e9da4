#pragma once
// The Morton store of Luo & Suh: a small, bounded memo from a Morton cell (a masked Morton code)
// to recent tree nodes and their collision state. One interface, several implementations:
//   SetAssociativeStore (set_associative_store.hpp), the software store, in two configurations:
//     linear - the paper's software store: one set of all lines, scanned sequentially (O(lines));
//     hashed - sets of `ways` lines, the set chosen by a bit mixer: O(ways), independent of capacity;
//   CamStore - the paper's hardware store: a modelled content-addressable memory (cam_store.hpp).
// Planners are templates over the MemoStore concept (compile-time hot path); the store is picked
// at run time by name through the planner's parameters.
//
// Line semantics (shared by every store, matching the paper's CAM):
//  - a line's tag is a cell; it holds up to `entries_per_line` entries, each a node index with a
//    collision state (kNoNode for a state recorded without a node);
//  - nearest(cell): the most recently written node of the cell's line, or nullopt (miss, or a line
//    with no node entries);
//  - nodes(cell, out): every node entry of the line, newest first, into out (the planner then
//    picks the best one); counted as an NN lookup like nearest();
//  - collision(cell): COLLISION if any entry says so, NO_COLLISION if all do, MISS on a miss;
//  - update(cell, node, state): a write; a miss allocates a line, evicting one per the replacement
//    policy when the store (or the set) is full; a full line replaces its oldest entry;
//  - invalidate(cell): drops the line;
//  - reads and writes both count as references for LRU; a read miss changes nothing.
// Thread safety: none; one store per planning run.

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "mortonplan/core/choice.hpp"

namespace mortonplan {

enum class CollisionState : std::uint8_t { NoCollision = 0, Collision = 1, Miss = 2 };

inline constexpr std::uint32_t kNoNode = 0xffffffffu;

enum class Replacement : std::uint8_t { Lru, Fifo, Random };

inline constexpr std::array<Choice<Replacement>, 3> kReplacementChoices{
    {{"lru", Replacement::Lru}, {"fifo", Replacement::Fifo}, {"random", Replacement::Random}}};

std::string_view to_string(Replacement r);

/// The line rule of collision(): Collision if any of the line's n entries says so, NoCollision if
/// all of them say NoCollision, Miss otherwise (an entry written with Miss means "unknown").
/// state_of(k), k < n, is entry k's state; the order does not matter.
template <class StateOf>
constexpr CollisionState combine_line_states(std::size_t n, StateOf&& state_of) {
  bool all_free = true;
  for (std::size_t k = 0; k < n; ++k) {
    const CollisionState st = state_of(k);
    if (st == CollisionState::Collision) return CollisionState::Collision;
    all_free = all_free && st == CollisionState::NoCollision;
  }
  return all_free ? CollisionState::NoCollision : CollisionState::Miss;
}

/// The organisation every store shares: capacity, line shape, replacement. A store rejects a config
/// it cannot build with a ConfigError naming the field (config_error.hpp).
struct MemoConfig {
  std::size_t capacity_bytes = 32 * 1024;  ///< paper: 32 KB
  std::size_t entries_per_line = 8;        ///< paper: eight 8-byte node addresses per 64-byte line
  std::size_t entry_bytes = 8;             ///< bytes per node entry (the CAM requires 8: its entry word)
  std::size_t ways = 8;                    ///< the hashed set-associative store only: lines per set
  Replacement replacement = Replacement::Lru;
  std::uint64_t seed = 1;  ///< Random replacement only

  /// capacity_bytes / (entries_per_line * entry_bytes); paper: 512 lines. 0 when a line has 0 bytes.
  std::size_t lines() const {
    const std::size_t line_bytes = entries_per_line * entry_bytes;
    return line_bytes == 0 ? 0 : capacity_bytes / line_bytes;
  }
};

struct MemoStats {
  std::uint64_t nn_lookups = 0;   ///< nearest() calls
  std::uint64_t nn_hits = 0;      ///< nearest() that returned a node
  std::uint64_t col_lookups = 0;  ///< collision() calls
  std::uint64_t col_hits = 0;     ///< collision() that did not return Miss
  std::uint64_t updates = 0;
  std::uint64_t evictions = 0;      ///< lines evicted to make room
  std::uint64_t invalidations = 0;  ///< lines dropped by invalidate()
  std::size_t occupancy = 0;        ///< lines in use now
  std::size_t capacity = 0;         ///< lines in all
};

template <class S>
concept MemoStore = requires(S s, const S cs, std::uint64_t cell, std::uint32_t node, CollisionState st,
                             std::span<std::uint32_t> out) {
  { s.nearest(cell) } -> std::same_as<std::optional<std::uint32_t>>;
  { s.nodes(cell, out) } -> std::same_as<std::size_t>;
  { s.collision(cell) } -> std::same_as<CollisionState>;
  {s.update(cell, node, st)};
  {s.invalidate(cell)};
  {s.clear()};
  { cs.stats() } -> std::same_as<MemoStats>;
};

}  // namespace mortonplan
