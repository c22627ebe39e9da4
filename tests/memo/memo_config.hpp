#pragma once
// Test helper: a MemoConfig of `lines` lines of `entries` 8-byte entries.

#include <cstddef>
#include <cstdint>

#include "mortonplan/memo/memo_store.hpp"

namespace mortonplan::test {

inline MemoConfig memo_config(std::size_t lines, std::size_t entries, Replacement r, std::size_t ways = 1,
                              std::uint64_t seed = 1) {
  MemoConfig c;
  c.entries_per_line = entries;
  c.entry_bytes = 8;
  c.capacity_bytes = lines * entries * 8;
  c.ways = ways;
  c.replacement = r;
  c.seed = seed;
  return c;
}

}  // namespace mortonplan::test
