#pragma once
// An obviously-correct reference Morton store for the tests: `sets` independent sets of `ways` slots,
// each a std::optional line with a std::deque of entries; LRU and FIFO orders kept as explicit
// std::lists of cells (front = most recent / oldest); one std::mt19937_64 shared by all sets. The
// placement rules are the ones stated in mortonplan/memo/detail/memo_lines.hpp.

#include <algorithm>
#include <cstdint>
#include <deque>
#include <functional>
#include <list>
#include <optional>
#include <random>
#include <span>
#include <utility>
#include <vector>

#include "mortonplan/memo/memo_store.hpp"

namespace mortonplan::test {

class ReferenceStore {
 public:
  ReferenceStore(std::size_t sets, std::size_t ways, std::size_t entries, Replacement policy, std::uint64_t seed,
                 std::function<std::size_t(std::uint64_t)> set_of)
      : ways_(ways),
        entries_(entries),
        policy_(policy),
        seed_(seed),
        rng_(seed),
        set_of_(std::move(set_of)),
        sets_(sets) {
    for (auto& s : sets_) s.slots.resize(ways);
  }

  std::optional<std::uint32_t> nearest(std::uint64_t cell) {
    ++stats_.nn_lookups;
    Set& s = set(cell);
    Line* line = find(s, cell);
    if (!line) return std::nullopt;
    touch(s, cell);
    for (auto it = line->entries.rbegin(); it != line->entries.rend(); ++it) {
      if (it->first != kNoNode) {
        ++stats_.nn_hits;
        return it->first;
      }
    }
    return std::nullopt;
  }

  std::size_t nodes(std::uint64_t cell, std::span<std::uint32_t> out) {
    ++stats_.nn_lookups;
    Set& s = set(cell);
    Line* line = find(s, cell);
    if (!line) return 0;
    touch(s, cell);
    std::size_t n = 0;
    for (auto it = line->entries.rbegin(); it != line->entries.rend() && n < out.size(); ++it)
      if (it->first != kNoNode) out[n++] = it->first;
    if (n > 0) ++stats_.nn_hits;
    return n;
  }

  CollisionState collision(std::uint64_t cell) {
    ++stats_.col_lookups;
    Set& s = set(cell);
    Line* line = find(s, cell);
    if (!line) return CollisionState::Miss;
    touch(s, cell);
    bool any_collision = false, all_free = true;
    for (const auto& e : line->entries) {
      any_collision = any_collision || e.second == CollisionState::Collision;
      all_free = all_free && e.second == CollisionState::NoCollision;
    }
    const CollisionState r =
        any_collision ? CollisionState::Collision : (all_free ? CollisionState::NoCollision : CollisionState::Miss);
    if (r != CollisionState::Miss) ++stats_.col_hits;
    return r;
  }

  void update(std::uint64_t cell, std::uint32_t node, CollisionState state) {
    ++stats_.updates;
    Set& s = set(cell);
    Line* line = find(s, cell);
    if (!line) {
      std::size_t slot = ways_;
      for (std::size_t i = 0; i < ways_; ++i) {
        if (!s.slots[i]) {
          slot = i;
          break;
        }
      }
      if (slot == ways_) {
        std::uint64_t victim_cell = 0;
        if (policy_ == Replacement::Lru) {
          victim_cell = s.recency.back();
        } else if (policy_ == Replacement::Fifo) {
          victim_cell = s.age.front();
        } else {
          victim_cell = s.slots[rng_() % ways_]->cell;
        }
        slot = drop(s, victim_cell);
        ++stats_.evictions;
      }
      s.slots[slot] = Line{cell, {}};
      s.age.push_back(cell);
      s.recency.push_front(cell);
      line = &*s.slots[slot];
    } else {
      touch(s, cell);
    }
    line->entries.emplace_back(node, state);
    if (line->entries.size() > entries_) line->entries.pop_front();
  }

  void invalidate(std::uint64_t cell) {
    Set& s = set(cell);
    if (!find(s, cell)) return;
    drop(s, cell);
    ++stats_.invalidations;
  }

  void clear() {
    for (auto& s : sets_) s = Set{std::vector<std::optional<Line>>(ways_), {}, {}};
    rng_.seed(seed_);
    stats_ = MemoStats{};
  }

  MemoStats stats() const {
    MemoStats st = stats_;
    st.capacity = sets_.size() * ways_;
    st.occupancy = 0;
    for (const auto& s : sets_)
      st.occupancy +=
          std::size_t(std::count_if(s.slots.begin(), s.slots.end(), [](const auto& l) { return l.has_value(); }));
    return st;
  }

 private:
  struct Line {
    std::uint64_t cell;
    std::deque<std::pair<std::uint32_t, CollisionState>> entries;
  };
  struct Set {
    std::vector<std::optional<Line>> slots;
    std::list<std::uint64_t> recency;  // front: most recently referenced
    std::list<std::uint64_t> age;      // front: oldest allocated
  };

  Set& set(std::uint64_t cell) { return sets_.at(set_of_(cell)); }
  static Line* find(Set& s, std::uint64_t cell) {
    for (auto& l : s.slots) {
      if (l && l->cell == cell) return &*l;
    }
    return nullptr;
  }
  void touch(Set& s, std::uint64_t cell) {
    s.recency.remove(cell);
    s.recency.push_front(cell);
  }
  // Removes the line of `cell`; returns its slot.
  std::size_t drop(Set& s, std::uint64_t cell) {
    s.recency.remove(cell);
    s.age.remove(cell);
    for (std::size_t i = 0; i < ways_; ++i) {
      if (s.slots[i] && s.slots[i]->cell == cell) {
        s.slots[i].reset();
        return i;
      }
    }
    return ways_;
  }

  std::size_t ways_, entries_;
  Replacement policy_;
  std::uint64_t seed_;
  std::mt19937_64 rng_;
  std::function<std::size_t(std::uint64_t)> set_of_;
  std::vector<Set> sets_;
  MemoStats stats_;
};

}  // namespace mortonplan::test
