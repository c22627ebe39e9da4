#include "mortonplan/memo/hashed_store.hpp"

#include <string>

#include "detail_config.hpp"

namespace mortonplan {

namespace {

std::size_t checked_sets(const MemoConfig& c) {
  const std::size_t lines = detail::checked_lines(c, "hashed");
  if (c.ways == 0) throw InputError("memo config (hashed): ways is 0 (expected 1..lines)");
  if (c.ways > lines) {
    throw InputError("memo config (hashed): ways " + std::to_string(c.ways) + " exceeds the " + std::to_string(lines) +
                     " lines (expected 1..lines)");
  }
  const std::size_t sets = lines / c.ways;
  if (sets > (std::size_t{1} << 32)) throw InputError("memo config (hashed): more than 2^32 sets");
  return sets;
}

}  // namespace

HashedStore::HashedStore(const MemoConfig& config)
    : sets_(checked_sets(config)),
      ways_(config.ways),
      lines_(sets_ * ways_, config.entries_per_line, config.replacement, config.seed) {}

std::optional<std::uint32_t> HashedStore::nearest(std::uint64_t cell) {
  const std::size_t b = detail::memo_set_index(cell, sets_) * ways_;
  return lines_.nearest(cell, b, b + ways_);
}

std::size_t HashedStore::nodes(std::uint64_t cell, std::span<std::uint32_t> out) {
  const std::size_t b = detail::memo_set_index(cell, sets_) * ways_;
  return lines_.nodes(cell, b, b + ways_, out);
}

CollisionState HashedStore::collision(std::uint64_t cell) {
  const std::size_t b = detail::memo_set_index(cell, sets_) * ways_;
  return lines_.collision(cell, b, b + ways_);
}

void HashedStore::update(std::uint64_t cell, std::uint32_t node, CollisionState state) {
  const std::size_t b = detail::memo_set_index(cell, sets_) * ways_;
  lines_.update(cell, node, state, b, b + ways_);
}

void HashedStore::invalidate(std::uint64_t cell) {
  const std::size_t b = detail::memo_set_index(cell, sets_) * ways_;
  lines_.invalidate(cell, b, b + ways_);
}

void HashedStore::clear() { lines_.clear(); }

MemoStats HashedStore::stats() const { return lines_.stats(); }

}  // namespace mortonplan
