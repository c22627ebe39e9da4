#include "mortonplan/memo/cam_store.hpp"

#include <algorithm>
#include <bit>
#include <string>

#include "config_checks.hpp"
#include "mortonplan/core/splitmix64.hpp"
#include "mortonplan/memo/store_trace.hpp"
#include "mortonplan/morton/morton_code.hpp"

namespace mortonplan {

namespace {

// Validates the config; returns its number of lines.
std::size_t checked_lines(const CamConfig& c) {
  constexpr std::string_view kWho = "cam config";
  if (c.memo.entry_bytes != 8) {
    detail::reject(kWho, "entry_bytes",
                   "entry_bytes " + std::to_string(c.memo.entry_bytes) + " is not the 8-byte entry word (expected 8)");
  }
  const std::size_t lines = detail::checked_lines(c.memo, kWho);
  if (lines > (std::size_t{1} << 31)) {
    detail::reject(kWho, "capacity_bytes",
                   "capacity_bytes " + std::to_string(c.memo.capacity_bytes) + " gives " + std::to_string(lines) +
                       " lines (expected at most 2^31)");
  }
  if (c.mask_bits < 0 || c.mask_bits > 63) {
    detail::reject(kWho, "mask_bits", "mask_bits " + std::to_string(c.mask_bits) + " is out of range (expected 0..63)");
  }
  if (c.col_mask_bits < -1 || c.col_mask_bits > 63) {
    detail::reject(kWho, "col_mask_bits",
                   "col_mask_bits " + std::to_string(c.col_mask_bits) +
                       " is out of range (expected -1 for the node cells, or 0..63)");
  }
  return lines;
}

// Smallest power of two >= 2 * lines (load factor <= 1/2), as a shift: size = 2^(64 - shift).
int table_shift(std::size_t lines) {
  const std::uint64_t size = std::bit_ceil(std::uint64_t{2} * lines);
  return 64 - std::countr_zero(size);
}

constexpr std::uint64_t kBit63 = std::uint64_t{1} << 63;

}  // namespace

void CamStore::check(const CamConfig& config) { checked_lines(config); }

CamStore::CamStore(const CamConfig& config)
    : config_(config),
      lines_(checked_lines(config)),
      entries_(config.entries_per_line()),
      rng_(config.memo.seed),
      tags_(lines_, 0),
      count_(lines_, 0),
      start_(lines_, 0),
      words_(lines_ * entries_, kNoAddress),
      prev_(lines_, kNil),
      next_(lines_, kNil),
      free_((lines_ + 63) / 64, 0),
      table_(std::size_t{1} << (64 - table_shift(lines_)), kNil),
      table_shift_(table_shift(lines_)) {
  clear();
}

// ---- operands -> cells ----------------------------------------------------------------------------

inline std::uint64_t CamStore::code_of(std::uint64_t xy, std::uint64_t t) {
  return MortonMagic::encode(std::uint32_t(xy) & kMortonAxisMax, std::uint32_t(xy >> 32) & kMortonAxisMax,
                             std::uint32_t(t & kMortonAxisMax));
}

inline std::uint64_t CamStore::node_cell_of(std::uint64_t code) const { return morton_cell(code, config_.mask_bits); }

inline std::uint64_t CamStore::col_cell_of(std::uint64_t code) const {
  return config_.col_mask_bits < 0 ? morton_cell(code, config_.mask_bits)
                                   : (morton_cell(code, config_.col_mask_bits) | kBit63);
}

std::uint64_t CamStore::node_cell(std::uint64_t xy, std::uint64_t t) const { return node_cell_of(code_of(xy, t)); }

std::uint64_t CamStore::col_cell(std::uint64_t xy, std::uint64_t t) const { return col_cell_of(code_of(xy, t)); }

// ---- hash index ------------------------------------------------------------------------------------

inline std::size_t CamStore::home(std::uint64_t cell) const {
  // Masked cells have many zero low bits, so all bits are mixed; the high bits index.
  return std::size_t(splitmix64(cell) >> table_shift_);
}

inline std::uint32_t CamStore::find(std::uint64_t cell) const {
  const std::size_t mask = table_.size() - 1;
  for (std::size_t i = home(cell);; i = (i + 1) & mask) {
    const std::uint32_t s = table_[i];
    if (s == kNil) return kNil;
    if (tags_[s] == cell) return s;
  }
}

inline void CamStore::index_insert(std::uint64_t cell, std::uint32_t slot) {
  const std::size_t mask = table_.size() - 1;
  std::size_t i = home(cell);
  while (table_[i] != kNil) i = (i + 1) & mask;
  table_[i] = slot;
}

inline void CamStore::index_erase(std::uint64_t cell) {
  // Backward-shift deletion (no tombstones): later entries of the probe run move into the hole
  // unless their home lies cyclically in (hole, position].
  const std::size_t mask = table_.size() - 1;
  std::size_t i = home(cell);
  while (tags_[table_[i]] != cell) i = (i + 1) & mask;  // present: the caller found it
  table_[i] = kNil;
  for (std::size_t j = (i + 1) & mask; table_[j] != kNil; j = (j + 1) & mask) {
    const std::size_t h = home(tags_[table_[j]]);
    const bool stays = i <= j ? (i < h && h <= j) : (i < h || h <= j);
    if (stays) continue;
    table_[i] = table_[j];
    table_[j] = kNil;
    i = j;
  }
}

// ---- replacement -----------------------------------------------------------------------------------

inline void CamStore::list_unlink(std::uint32_t s) {
  if (prev_[s] != kNil) {
    next_[prev_[s]] = next_[s];
  } else {
    head_ = next_[s];
  }
  if (next_[s] != kNil) {
    prev_[next_[s]] = prev_[s];
  } else {
    tail_ = prev_[s];
  }
  prev_[s] = next_[s] = kNil;
}

inline void CamStore::list_push_back(std::uint32_t s) {
  prev_[s] = tail_;
  next_[s] = kNil;
  if (tail_ != kNil) {
    next_[tail_] = s;
  } else {
    head_ = s;
  }
  tail_ = s;
}

inline void CamStore::reference(std::uint32_t s) {
  if (config_.memo.replacement != Replacement::Lru || s == tail_) return;
  list_unlink(s);
  list_push_back(s);
}

inline std::uint32_t CamStore::take_free_slot() {
  if (stats_.occupancy == lines_) return kNil;
  for (std::size_t w = free_hint_; w < free_.size(); ++w) {
    if (free_[w] != 0) {
      const int b = std::countr_zero(free_[w]);
      free_[w] &= free_[w] - 1;
      free_hint_ = w;
      return std::uint32_t(w * 64 + std::size_t(b));
    }
  }
  return kNil;  // unreachable: occupancy < lines_ means a free bit exists
}

inline std::uint32_t CamStore::victim() {
  if (config_.memo.replacement == Replacement::Random) return std::uint32_t(rng_() % std::uint64_t(lines_));
  return head_;  // Lru: least recently referenced; Fifo: oldest allocated
}

// ---- line operations -------------------------------------------------------------------------------

inline std::uint64_t CamStore::do_nearest(std::uint64_t cell) {
  ++stats_.nn_lookups;
  const std::uint32_t s = find(cell);
  if (s == kNil) return kNoAddress;  // a read miss changes nothing
  reference(s);
  const std::uint64_t* w = words_.data() + std::size_t(s) * entries_;
  for (std::size_t k = count_[s]; k > 0; --k) {  // newest to oldest
    std::size_t i = start_[s] + k - 1;
    if (i >= entries_) i -= entries_;
    const std::uint64_t a = w[i] & kNoAddress;
    if (a != kNoAddress) {
      ++stats_.nn_hits;
      return a;
    }
  }
  return kNoAddress;
}

inline std::size_t CamStore::do_nodes(std::uint64_t cell, std::span<std::uint32_t> out) {
  ++stats_.nn_lookups;
  const std::uint32_t s = find(cell);
  if (s == kNil) return 0;
  reference(s);
  const std::uint64_t* w = words_.data() + std::size_t(s) * entries_;
  std::size_t n = 0;
  for (std::size_t k = count_[s]; k > 0 && n < out.size(); --k) {  // newest to oldest
    std::size_t i = start_[s] + k - 1;
    if (i >= entries_) i -= entries_;
    const std::uint64_t a = w[i] & kNoAddress;
    if (a != kNoAddress) out[n++] = std::uint32_t(a);
  }
  if (n > 0) ++stats_.nn_hits;
  return n;
}

inline CollisionState CamStore::do_collision(std::uint64_t cell) {
  ++stats_.col_lookups;
  const std::uint32_t s = find(cell);
  if (s == kNil) return CollisionState::Miss;
  reference(s);
  // The used entries are count_[s] ring positions; their order does not matter for the OR.
  const std::uint64_t* w = words_.data() + std::size_t(s) * entries_;
  const CollisionState r = combine_line_states(count_[s], [&](std::size_t k) {
    std::size_t i = start_[s] + k;
    if (i >= entries_) i -= entries_;
    return entry_state(w[i]);
  });
  if (r != CollisionState::Miss) ++stats_.col_hits;
  return r;
}

inline void CamStore::do_update(std::uint64_t cell, std::uint64_t word) {
  ++stats_.updates;
  std::uint32_t s = find(cell);
  if (s == kNil) {  // write miss: allocate
    s = take_free_slot();
    if (s == kNil) {
      s = victim();
      index_erase(tags_[s]);
      if (config_.memo.replacement != Replacement::Random) list_unlink(s);
      ++stats_.evictions;
    } else {
      ++stats_.occupancy;
    }
    tags_[s] = cell;
    count_[s] = 0;
    start_[s] = 0;
    index_insert(cell, s);
    if (config_.memo.replacement != Replacement::Random) list_push_back(s);  // newest allocation and reference
  } else {
    reference(s);
  }
  std::uint64_t* w = words_.data() + std::size_t(s) * entries_;
  if (count_[s] < entries_) {
    std::size_t i = start_[s] + count_[s];
    if (i >= entries_) i -= entries_;
    w[i] = word;
    ++count_[s];
  } else {  // full line: overwrite the oldest entry
    w[start_[s]] = word;
    start_[s] = std::uint32_t(start_[s] + 1 == entries_ ? 0 : start_[s] + 1);
  }
}

inline void CamStore::do_invalidate(std::uint64_t cell) {
  const std::uint32_t s = find(cell);
  if (s == kNil) return;
  index_erase(cell);
  if (config_.memo.replacement != Replacement::Random) list_unlink(s);
  count_[s] = 0;
  start_[s] = 0;
  free_[s / 64] |= std::uint64_t{1} << (s % 64);
  free_hint_ = std::min<std::size_t>(free_hint_, s / 64);
  ++stats_.invalidations;
  --stats_.occupancy;
}

// ---- instructions ----------------------------------------------------------------------------------
// Each charges one instruction and calls only the private helpers (never another entry point), so a
// profiler that toggles collection on entry to CamStore::morton_* sees no nesting. With a trace set,
// each appends its record (StoreTrace::append_*, not a CamStore entry point).

void CamStore::set_trace(StoreTrace* trace) {
  trace_ = trace;
  if (trace_ != nullptr) trace_->set_config(config_);
}

void CamStore::morton_update(std::uint64_t xy, std::uint64_t t, std::uint64_t word) {
  ++counts_.update;
  if (trace_ != nullptr) [[unlikely]] {
    trace_->append_update(xy, t, word);
  }
  const std::uint64_t w = entry_word(entry_node(word), entry_state(word));
  const std::uint64_t code = code_of(xy, t);
  do_update((w & kNoAddress) == kNoAddress ? col_cell_of(code) : node_cell_of(code), w);
}

std::uint64_t CamStore::morton_col(std::uint64_t xy, std::uint64_t t) {
  ++counts_.col;
  const std::uint64_t r = std::uint64_t(do_collision(col_cell_of(code_of(xy, t))));
  if (trace_ != nullptr) [[unlikely]] {
    trace_->append_col(xy, t, r);
  }
  return r;
}

std::uint64_t CamStore::morton_nn(std::uint64_t xy, std::uint64_t t) {
  ++counts_.nn;
  const std::uint64_t a = do_nearest(node_cell_of(code_of(xy, t)));
  if (trace_ != nullptr) [[unlikely]] {
    trace_->append_nn(xy, t, a);
  }
  return a;
}

std::size_t CamStore::morton_line(std::uint64_t xy, std::uint64_t t, std::span<std::uint32_t> out) {
  ++counts_.line;
  const std::size_t n = do_nodes(node_cell_of(code_of(xy, t)), out);
  if (trace_ != nullptr) [[unlikely]] {
    trace_->append_line(xy, t, out.first(n));
  }
  return n;
}

void CamStore::morton_inval(std::uint64_t xy, std::uint64_t t) {
  ++counts_.inval;
  if (trace_ != nullptr) [[unlikely]] {
    trace_->append_inval(xy, t);
  }
  do_invalidate(col_cell_of(code_of(xy, t)));
}

// ---- cell interface --------------------------------------------------------------------------------

std::optional<std::uint32_t> CamStore::nearest(std::uint64_t cell) {
  ++counts_.nn;
  const std::uint64_t a = do_nearest(cell);
  if (a == kNoAddress) return std::nullopt;
  return std::uint32_t(a);
}

std::size_t CamStore::nodes(std::uint64_t cell, std::span<std::uint32_t> out) {
  ++counts_.line;
  return do_nodes(cell, out);
}

CollisionState CamStore::collision(std::uint64_t cell) {
  ++counts_.col;
  return do_collision(cell);
}

void CamStore::update(std::uint64_t cell, std::uint32_t node, CollisionState state) {
  ++counts_.update;
  do_update(cell, entry_word(node, state));
}

void CamStore::invalidate(std::uint64_t cell) {
  ++counts_.inval;
  do_invalidate(cell);
}

void CamStore::clear() {
  std::fill(tags_.begin(), tags_.end(), 0);
  std::fill(count_.begin(), count_.end(), 0);
  std::fill(start_.begin(), start_.end(), 0);
  std::fill(words_.begin(), words_.end(), kNoAddress);
  std::fill(prev_.begin(), prev_.end(), kNil);
  std::fill(next_.begin(), next_.end(), kNil);
  head_ = tail_ = kNil;
  std::fill(free_.begin(), free_.end(), ~std::uint64_t{0});
  if (lines_ % 64 != 0) free_.back() = (std::uint64_t{1} << (lines_ % 64)) - 1;
  free_hint_ = 0;
  std::fill(table_.begin(), table_.end(), kNil);
  rng_.seed(config_.memo.seed);
  stats_ = MemoStats{};
  stats_.capacity = lines_;
  counts_ = CamCounts{};
}

}  // namespace mortonplan
