#include "mortonplan/memo/detail/memo_lines.hpp"

#include <algorithm>

namespace mortonplan::detail {

MemoLines::MemoLines(std::size_t slots, std::size_t entries, Replacement policy, std::uint64_t seed)
    : entries_(entries),
      policy_(policy),
      seed_(seed),
      rng_(seed),
      tags_(slots, kFreeTag),
      used_(slots, 0),
      ref_(slots, 0),
      alloc_(slots, 0),
      count_(slots, 0),
      start_(slots, 0),
      nodes_(slots * entries, kNoNode),
      states_(slots * entries, CollisionState::Miss) {
  assert(slots >= 1 && entries >= 1);
  stats_.capacity = slots;
}

std::optional<std::uint32_t> MemoLines::nearest(std::uint64_t cell, std::size_t b, std::size_t e) {
  ++stats_.nn_lookups;
  const std::size_t s = find(cell, b, e);
  if (s == kNoSlot) return std::nullopt;
  ref_[s] = ++clock_;
  const std::uint32_t* nodes = nodes_.data() + s * entries_;
  // Newest to oldest.
  for (std::uint32_t k = count_[s]; k > 0; --k) {
    const std::uint32_t n = nodes[(start_[s] + k - 1) % entries_];
    if (n != kNoNode) {
      ++stats_.nn_hits;
      return n;
    }
  }
  return std::nullopt;
}

std::size_t MemoLines::nodes(std::uint64_t cell, std::size_t b, std::size_t e, std::span<std::uint32_t> out) {
  ++stats_.nn_lookups;
  const std::size_t s = find(cell, b, e);
  if (s == kNoSlot) return 0;
  ref_[s] = ++clock_;
  const std::uint32_t* nodes = nodes_.data() + s * entries_;
  std::size_t n = 0;
  for (std::uint32_t k = count_[s]; k > 0 && n < out.size(); --k) {
    const std::uint32_t node = nodes[(start_[s] + k - 1) % entries_];
    if (node != kNoNode) out[n++] = node;
  }
  if (n > 0) ++stats_.nn_hits;
  return n;
}

CollisionState MemoLines::collision(std::uint64_t cell, std::size_t b, std::size_t e) {
  ++stats_.col_lookups;
  const std::size_t s = find(cell, b, e);
  if (s == kNoSlot) return CollisionState::Miss;
  ref_[s] = ++clock_;
  // The ring's used entries are exactly count_[s] of the line's `entries_` positions.
  const CollisionState* states = states_.data() + s * entries_;
  const CollisionState r =
      combine_line_states(count_[s], [&](std::size_t k) { return states[(start_[s] + k) % entries_]; });
  if (r != CollisionState::Miss) ++stats_.col_hits;
  return r;
}

std::size_t MemoLines::victim(std::size_t b, std::size_t e) {
  switch (policy_) {
    case Replacement::Lru:
      return std::size_t(std::min_element(ref_.begin() + std::ptrdiff_t(b), ref_.begin() + std::ptrdiff_t(e)) -
                         ref_.begin());
    case Replacement::Fifo:
      return std::size_t(std::min_element(alloc_.begin() + std::ptrdiff_t(b), alloc_.begin() + std::ptrdiff_t(e)) -
                         alloc_.begin());
    case Replacement::Random:
      break;
  }
  return b + std::size_t(rng_() % std::uint64_t(e - b));
}

void MemoLines::update(std::uint64_t cell, std::uint32_t node, CollisionState state, std::size_t b, std::size_t e) {
  ++stats_.updates;
  std::size_t s = find(cell, b, e);
  if (s == kNoSlot) {
    s = std::size_t(std::find(used_.begin() + std::ptrdiff_t(b), used_.begin() + std::ptrdiff_t(e), 0) - used_.begin());
    if (s == e) {
      s = victim(b, e);
      ++stats_.evictions;
    } else {
      used_[s] = 1;
      ++stats_.occupancy;
    }
    tags_[s] = cell;
    count_[s] = 0;
    start_[s] = 0;
    alloc_[s] = clock_ + 1;
  }
  ref_[s] = ++clock_;
  const std::size_t base = s * entries_;
  std::size_t pos;
  if (count_[s] < entries_) {
    pos = (start_[s] + count_[s]) % entries_;
    ++count_[s];
  } else {  // full line: overwrite the oldest entry
    pos = start_[s];
    start_[s] = std::uint32_t((start_[s] + 1) % entries_);
  }
  nodes_[base + pos] = node;
  states_[base + pos] = state;
}

void MemoLines::invalidate(std::uint64_t cell, std::size_t b, std::size_t e) {
  const std::size_t s = find(cell, b, e);
  if (s == kNoSlot) return;
  tags_[s] = kFreeTag;
  used_[s] = 0;
  count_[s] = 0;
  start_[s] = 0;
  ++stats_.invalidations;
  --stats_.occupancy;
}

void MemoLines::clear() {
  std::fill(tags_.begin(), tags_.end(), kFreeTag);
  std::fill(used_.begin(), used_.end(), 0);
  std::fill(ref_.begin(), ref_.end(), 0);
  std::fill(alloc_.begin(), alloc_.end(), 0);
  std::fill(count_.begin(), count_.end(), 0);
  std::fill(start_.begin(), start_.end(), 0);
  std::fill(nodes_.begin(), nodes_.end(), kNoNode);
  std::fill(states_.begin(), states_.end(), CollisionState::Miss);
  rng_.seed(seed_);
  clock_ = 0;
  const std::size_t cap = stats_.capacity;
  stats_ = MemoStats{};
  stats_.capacity = cap;
}

}  // namespace mortonplan::detail
