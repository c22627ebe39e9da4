#pragma once
// The line logic of the software Morton store (SetAssociativeStore): a fixed array of `slots`
// lines, each with a tag (cell), up to `entries` (node, state) entries kept as a ring, a
// last-reference stamp (LRU) and an allocation stamp (FIFO). Every operation works on a slot range
// [begin, end), one set: the whole array in the linear configuration (a sequential tag scan), a set
// of `ways` slots in the hashed one.
//
// Placement rules (so that every store, and the test reference models, agree exactly):
//  - a write miss takes the lowest free slot of the range; when the range is full it evicts a victim:
//      Lru    - the slot with the oldest last reference (reads that find the line and writes count);
//      Fifo   - the slot with the oldest allocation;
//      Random - slot begin + rng() % (end - begin), rng = std::mt19937_64(seed), one draw per eviction;
//  - a full line overwrites its oldest entry;
//  - a read that finds the line is a reference even when it returns nullopt / Miss;
//  - an entry written with state Miss means "unknown": collision() answers Collision if any entry
//    says Collision, NoCollision if all entries say NoCollision, Miss otherwise.
// Allocation-free after construction. Thread safety: none.

#include <cassert>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include "mortonplan/core/splitmix64.hpp"
#include "mortonplan/memo/memo_store.hpp"

namespace mortonplan::detail {

inline constexpr std::size_t kNoSlot = std::numeric_limits<std::size_t>::max();

/// The set of `cell` among `sets` sets: splitmix64 (masked cells have zero low bits, so all bits
/// are mixed first), then the high 32 bits are mapped to [0, sets) by multiply-shift.
/// Requires 1 <= sets <= 2^32; one set gives 0.
constexpr std::size_t memo_set_index(std::uint64_t cell, std::size_t sets) {
  return static_cast<std::size_t>(((splitmix64(cell) >> 32) * static_cast<std::uint64_t>(sets)) >> 32);
}

class MemoLines {
 public:
  /// `slots` >= 1 lines of `entries` >= 1 entries (checked by the store).
  MemoLines(std::size_t slots, std::size_t entries, Replacement policy, std::uint64_t seed);

  std::size_t slots() const { return tags_.size(); }

  /// The slot holding `cell` in [b, e), or kNoSlot. A sequential scan of the tag array.
  std::size_t find(std::uint64_t cell, std::size_t b, std::size_t e) const {
    const std::uint64_t* t = tags_.data();
    if (cell != kFreeTag) {
      for (std::size_t i = b; i < e; ++i) {
        if (t[i] == cell) return i;
      }
      return kNoSlot;
    }
    for (std::size_t i = b; i < e; ++i) {
      if (t[i] == cell && used_[i]) return i;
    }
    return kNoSlot;
  }

  std::optional<std::uint32_t> nearest(std::uint64_t cell, std::size_t b, std::size_t e);
  /// The line's node entries, newest first (kNoNode entries skipped), copied into `out` (at most
  /// out.size()); counted like nearest(): a lookup, and a hit when at least one node is returned.
  std::size_t nodes(std::uint64_t cell, std::size_t b, std::size_t e, std::span<std::uint32_t> out);
  CollisionState collision(std::uint64_t cell, std::size_t b, std::size_t e);
  void update(std::uint64_t cell, std::uint32_t node, CollisionState state, std::size_t b, std::size_t e);
  void invalidate(std::uint64_t cell, std::size_t b, std::size_t e);
  /// Back to the just-constructed state: no lines, zero stats, clock and rng reset.
  void clear();
  MemoStats stats() const { return stats_; }

 private:
  static constexpr std::uint64_t kFreeTag = ~std::uint64_t{0};  // tag of a free slot (see used_)

  std::size_t victim(std::size_t b, std::size_t e);

  std::size_t entries_;
  Replacement policy_;
  std::uint64_t seed_;
  std::mt19937_64 rng_;
  std::uint64_t clock_ = 0;             // reference / allocation counter
  std::vector<std::uint64_t> tags_;     // per slot; kFreeTag when free (a cell may equal it: used_ decides)
  std::vector<std::uint8_t> used_;      // per slot
  std::vector<std::uint64_t> ref_;      // per slot: last reference stamp
  std::vector<std::uint64_t> alloc_;    // per slot: allocation stamp
  std::vector<std::uint32_t> count_;    // per slot: entries in use
  std::vector<std::uint32_t> start_;    // per slot: ring index of the oldest entry
  std::vector<std::uint32_t> nodes_;    // slot * entries_ + ring index
  std::vector<CollisionState> states_;  // slot * entries_ + ring index
  MemoStats stats_;
};

}  // namespace mortonplan::detail
