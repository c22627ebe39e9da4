#pragma once
// Config checks shared by the software stores (private to src/memo).

#include <string>

#include "mortonplan/core/error.hpp"
#include "mortonplan/memo/memo_store.hpp"

namespace mortonplan::detail {

/// Throws InputError unless the config gives >= 1 line of >= 1 entry; returns config.lines().
inline std::size_t checked_lines(const MemoConfig& c, const char* store) {
  const std::string who = std::string("memo config (") + store + "): ";
  if (c.entries_per_line == 0) throw InputError(who + "entries_per_line is 0 (expected >= 1)");
  if (c.entry_bytes == 0) throw InputError(who + "entry_bytes is 0 (expected >= 1)");
  const std::size_t lines = c.lines();
  if (lines == 0) {
    throw InputError(who + "capacity_bytes " + std::to_string(c.capacity_bytes) +
                     " gives 0 lines (expected >= entries_per_line * entry_bytes = " +
                     std::to_string(c.entries_per_line * c.entry_bytes) + ")");
  }
  if (c.entries_per_line > 0xffffffffu) throw InputError(who + "entries_per_line exceeds 2^32 - 1");
  return lines;
}

}  // namespace mortonplan::detail
