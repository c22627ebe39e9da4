#pragma once
// Config checks shared by the stores (private to src/memo). Each throws a ConfigError naming the
// field, its message prefixed by `who` (e.g. "memo config (linear)", "cam config").

#include <string>
#include <string_view>

#include "mortonplan/memo/config_error.hpp"
#include "mortonplan/memo/memo_store.hpp"

namespace mortonplan::detail {

/// Throws ConfigError(field, "<who>: <what>").
[[noreturn]] inline void reject(std::string_view who, const char* field, const std::string& what) {
  throw ConfigError(field, std::string(who) + ": " + what);
}

/// Checks the fields every store uses: >= 1 entry of >= 1 byte per line, at most 2^32 - 1 entries,
/// >= 1 line, a known replacement policy. Returns c.lines().
inline std::size_t checked_lines(const MemoConfig& c, std::string_view who) {
  if (c.entries_per_line == 0) reject(who, "entries_per_line", "entries_per_line is 0 (expected >= 1)");
  if (c.entry_bytes == 0) reject(who, "entry_bytes", "entry_bytes is 0 (expected >= 1)");
  const std::size_t lines = c.lines();
  if (lines == 0) {
    reject(who, "capacity_bytes",
           "capacity_bytes " + std::to_string(c.capacity_bytes) +
               " gives 0 lines (expected >= entries_per_line * entry_bytes = " +
               std::to_string(c.entries_per_line * c.entry_bytes) + ")");
  }
  if (c.entries_per_line > 0xffffffffu) reject(who, "entries_per_line", "entries_per_line exceeds 2^32 - 1");
  if (c.replacement != Replacement::Lru && c.replacement != Replacement::Fifo && c.replacement != Replacement::Random) {
    reject(who, "replacement",
           "replacement " + std::to_string(int(c.replacement)) + " is not a policy (expected lru, fifo or random)");
  }
  return lines;
}

}  // namespace mortonplan::detail
