#include "mortonplan/memo/linear_store.hpp"

#include "detail_config.hpp"

namespace mortonplan {

LinearStore::LinearStore(const MemoConfig& config)
    : lines_(detail::checked_lines(config, "linear"), config.entries_per_line, config.replacement, config.seed) {}

std::optional<std::uint32_t> LinearStore::nearest(std::uint64_t cell) {
  return lines_.nearest(cell, 0, lines_.slots());
}

std::size_t LinearStore::nodes(std::uint64_t cell, std::span<std::uint32_t> out) {
  return lines_.nodes(cell, 0, lines_.slots(), out);
}

CollisionState LinearStore::collision(std::uint64_t cell) { return lines_.collision(cell, 0, lines_.slots()); }

void LinearStore::update(std::uint64_t cell, std::uint32_t node, CollisionState state) {
  lines_.update(cell, node, state, 0, lines_.slots());
}

void LinearStore::invalidate(std::uint64_t cell) { lines_.invalidate(cell, 0, lines_.slots()); }

void LinearStore::clear() { lines_.clear(); }

MemoStats LinearStore::stats() const { return lines_.stats(); }

}  // namespace mortonplan
