#include "mortonplan/memo/set_associative_store.hpp"

#include <string>

#include "config_checks.hpp"

namespace mortonplan {

namespace {

// Validates the config; returns the number of sets (1 for Linear).
std::size_t checked_sets(const MemoConfig& c, SetLayout layout) {
  const std::string who = "memo config (" + std::string(to_string(layout)) + ")";
  const std::size_t lines = detail::checked_lines(c, who);
  if (layout == SetLayout::Linear) return 1;
  if (c.ways == 0) detail::reject(who, "ways", "ways is 0 (expected 1..lines)");
  if (c.ways > lines) {
    detail::reject(
        who, "ways",
        "ways " + std::to_string(c.ways) + " exceeds the " + std::to_string(lines) + " lines (expected 1..lines)");
  }
  const std::size_t sets = lines / c.ways;
  if (sets > (std::size_t{1} << 32)) detail::reject(who, "ways", "more than 2^32 sets");
  return sets;
}

}  // namespace

std::string_view to_string(SetLayout layout) {
  switch (layout) {
    case SetLayout::Linear:
      return "linear";
    case SetLayout::Hashed:
      return "hashed";
  }
  return "unknown";
}

void SetAssociativeStore::check(const MemoConfig& config, SetLayout layout) { checked_sets(config, layout); }

SetAssociativeStore::SetAssociativeStore(const MemoConfig& config, SetLayout layout)
    : layout_(layout),
      sets_(checked_sets(config, layout)),
      ways_(layout == SetLayout::Linear ? config.lines() : config.ways),
      lines_(sets_ * ways_, config.entries_per_line, config.replacement, config.seed) {}

// One set (linear, or hashed with ways == lines): no set index to compute. The branch is marked
// unlikely only to keep the hashed path straight; the linear path's cost is its scan of all tags.
inline std::size_t SetAssociativeStore::set_begin(std::uint64_t cell) const {
  if (sets_ == 1) [[unlikely]] {
    return 0;
  }
  return detail::memo_set_index(cell, sets_) * ways_;
}

std::optional<std::uint32_t> SetAssociativeStore::nearest(std::uint64_t cell) {
  const std::size_t b = set_begin(cell);
  return lines_.nearest(cell, b, b + ways_);
}

std::size_t SetAssociativeStore::nodes(std::uint64_t cell, std::span<std::uint32_t> out) {
  const std::size_t b = set_begin(cell);
  return lines_.nodes(cell, b, b + ways_, out);
}

CollisionState SetAssociativeStore::collision(std::uint64_t cell) {
  const std::size_t b = set_begin(cell);
  return lines_.collision(cell, b, b + ways_);
}

void SetAssociativeStore::update(std::uint64_t cell, std::uint32_t node, CollisionState state) {
  const std::size_t b = set_begin(cell);
  lines_.update(cell, node, state, b, b + ways_);
}

void SetAssociativeStore::invalidate(std::uint64_t cell) {
  const std::size_t b = set_begin(cell);
  lines_.invalidate(cell, b, b + ways_);
}

void SetAssociativeStore::clear() { lines_.clear(); }

MemoStats SetAssociativeStore::stats() const { return lines_.stats(); }

}  // namespace mortonplan
