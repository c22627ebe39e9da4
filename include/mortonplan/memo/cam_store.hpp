#pragma once
// CamStore: a model of the paper's hardware Morton store (Luo & Suh), a fully associative
// content-addressable memory (CAM) next to the CPU, driven by Morton instructions.
//
// Organisation (config.memo, paper defaults): capacity_bytes / (entries_per_line * 8) lines (32 KB / 64 B =
// 512 lines), any line may hold any tag (fully associative; memo.ways is unused). A line's tag is a cell (a
// Morton code with its low mask bits cleared); its data is entries_per_line entries of 8 bytes (paper:
// eight; memo.entry_bytes must be 8). An entry word is
//     bits 56..63: the collision state (CollisionState: 0 NoCollision, 1 Collision, 2 Miss = unknown),
//     bits  0..55: the address, a tree node index, or kNoAddress for an entry that records only a state.
//
// Line semantics: exactly those of memo_store.hpp with the placement rules of detail/memo_lines.hpp,
// over the whole store (one set), so that CamStore behaves EXACTLY like the linear configuration of
// SetAssociativeStore (set_associative_store.hpp) with the same MemoConfig (lines, entries per line,
// replacement policy and seed): same answers, same victims, same MemoStats.
//  - a read miss changes nothing (no allocation, no reference);
//  - a write miss allocates a line: the lowest free slot, else a victim: Lru (default) the least
//    recently referenced line, Fifo the oldest allocated line, Random slot rng() % lines with
//    rng = std::mt19937_64(seed), one draw per eviction;
//  - reads that find the line and all writes are references (LRU);
//  - a line full of entries overwrites its oldest entry;
//  - collision lookup: COLLISION if any entry says Collision, NO_COLLISION if all entries say
//    NoCollision, MISS on a miss or when an entry is unknown (Miss) and none says Collision;
//  - morton_nn returns the NEWEST node entry of the line (state-only entries skipped).
// Only the implementation differs from the linear store: a hash index from tag to slot (open addressing,
// linear probing, sized at construction) replaces the sequential tag scan, and the LRU / FIFO orders
// are intrusive lists, so every operation is O(1) expected in native runs (a write miss with free
// slots left scans a free-slot bitmap). Allocation-free after construction.
//
// Instructions (the paper's table, one 64-bit operand each for x|y, t and the address/state):
//   morton_update <x|y>, <t>, <word>  write an entry word;
//   morton_col    <x|y>, <t>          -> the line's collision state (uint64(CollisionState));
//   morton_nn     <x|y>, <t>          -> the newest node address of the line, or kNoAddress.
// Beyond the paper's table (this project's additions):
//   morton_line   <x|y>, <t>, <buf>   -> every node entry of the line, newest first (one 64-byte line read);
//   morton_inval  <x|y>, <t>          drops the collision-cell line (a repair that marks a cell).
// Operands: x|y = pack_xy(qx, qy) (x in bits 0..31, y in bits 32..63); qx, qy and t are quantized
// coordinates of kMortonBitsPerAxis = 21 bits; higher bits are ignored (each axis is masked to 21 bits).
// The CAM interleaves them itself (x bit 0, y bit 1, t bit 2, the MortonMagic/MortonReference order) and
// masks the low bits: node entries live in node cells morton_cell(code, mask_bits); state-only entries
// (address kNoAddress) and morton_col / morton_inval use the collision cells (col_cell()).
//
// The cell interface (nearest / nodes / collision / update / invalidate on precomputed cells) is the
// MemoStore concept with the linear store's semantics; it shares the lines, stats and counts with the
// instructions, each call counting as its instruction.
//
// Latency model: every operation, through either interface, costs exactly latency_cycles (paper: 2
// cycles per instruction), hit or miss, read or write; cycles() == counts().total() * latency_cycles.
// clear(), stats(), counts(), cycles(), config(), node_cell() and col_cell() are free.
//
// Store traces (store_trace.hpp): with set_trace(&trace), each morton_* instruction appends its record
// (operands as given and the answer it returns) to the trace; the cell-interface calls take no x|y, t
// operands and are not recorded. Off (nullptr) by default: then each instruction costs one
// predictable branch more.
// Thread safety: none; one store per planning run.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <string_view>
#include <vector>

#include "mortonplan/memo/memo_store.hpp"

namespace mortonplan {

class StoreTrace;

struct CamConfig {
  /// The store's organisation, shared with the software store: capacity_bytes (paper: 32 KB; at least
  /// one line, at most 2^31 lines), entries_per_line (paper: 8, so 64-byte lines), entry_bytes (must be
  /// 8: the entry word), replacement and seed. memo.ways is unused (the CAM is fully associative).
  MemoConfig memo;
  std::uint32_t latency_cycles = 2;  ///< cycles per instruction (paper: 2); any value, 0 included
  int mask_bits = 18;                ///< k: low Morton bits masked to form a node cell (paper: 18), 0..63
  int col_mask_bits = -1;            ///< cells of state-only entries: -1 = the node cells (paper), else 0..63

  /// memo.lines() (paper: 512); 0 when a line has 0 bytes.
  std::size_t lines() const { return memo.lines(); }
  /// memo.entries_per_line (paper: 8).
  std::size_t entries_per_line() const { return memo.entries_per_line; }
  /// Bytes per line, entries_per_line * entry_bytes (paper: 64).
  std::size_t line_bytes() const { return memo.entries_per_line * memo.entry_bytes; }
};

/// Operations executed, per instruction kind (cell-interface calls count as their instruction).
struct CamCounts {
  std::uint64_t update = 0;  ///< morton_update, update()
  std::uint64_t col = 0;     ///< morton_col, collision()
  std::uint64_t nn = 0;      ///< morton_nn, nearest()
  std::uint64_t line = 0;    ///< morton_line, nodes()
  std::uint64_t inval = 0;   ///< morton_inval, invalidate()
  std::uint64_t total() const { return update + col + nn + line + inval; }
};

class CamStore {
 public:
  /// Address of a state-only entry (56 bits all ones).
  static constexpr std::uint64_t kNoAddress = 0x00ff'ffff'ffff'ffffULL;

  /// Throws ConfigError naming the field when memo.entry_bytes != 8, memo.entries_per_line is 0 or
  /// > 2^32 - 1, lines() == 0 (capacity smaller than a line), lines() > 2^31, memo.replacement is not
  /// a policy, mask_bits is outside 0..63 or col_mask_bits outside -1..63.
  explicit CamStore(const CamConfig& config);
  /// The constructor's checks alone (allocates nothing): throws the ConfigError it would throw.
  static void check(const CamConfig& config);

  // ---- entry words ---------------------------------------------------------------------------
  /// (uint64(state) << 56) | address, address = node, or kNoAddress when node == kNoNode.
  static constexpr std::uint64_t entry_word(std::uint32_t node, CollisionState st) {
    return (std::uint64_t(st) << 56) | (node == kNoNode ? kNoAddress : std::uint64_t{node});
  }
  /// The node index of a word: its address, or kNoNode when the address is not a node index
  /// (kNoAddress, or any address >= 2^32 - 1).
  static constexpr std::uint32_t entry_node(std::uint64_t word) {
    const std::uint64_t a = word & kNoAddress;
    return a >= kNoNode ? kNoNode : std::uint32_t(a);
  }
  /// The state byte of a word; a byte other than 0 (NoCollision) or 1 (Collision) reads as Miss (unknown).
  static constexpr CollisionState entry_state(std::uint64_t word) {
    const std::uint64_t s = word >> 56;
    return s == 0 ? CollisionState::NoCollision : (s == 1 ? CollisionState::Collision : CollisionState::Miss);
  }
  /// The <x|y> operand: x in bits 0..31, y in bits 32..63 (the CAM uses the low 21 bits of each).
  static constexpr std::uint64_t pack_xy(std::uint32_t qx, std::uint32_t qy) {
    return std::uint64_t{qx} | (std::uint64_t{qy} << 32);
  }

  // ---- instructions (defined out of line; none calls another entry point) -------------------------
  // `mortonplan profile` leaves these functions' instructions uncounted and charges the latency
  // instead (eval/profile.hpp, kCamInstructionSymbols, names them).
  /// morton_update <x|y>, <t>, <word>: writes the entry into the node cell of (x, y, t), or into its
  /// collision cell when the word's address is not a node index. The word is stored canonically as
  /// entry_word(entry_node(word), entry_state(word)).
  void morton_update(std::uint64_t xy, std::uint64_t t, std::uint64_t word);
  /// morton_col <x|y>, <t>: the collision state of the collision cell, as uint64(CollisionState).
  std::uint64_t morton_col(std::uint64_t xy, std::uint64_t t);
  /// morton_nn <x|y>, <t>: the newest node address of the node cell's line, or kNoAddress (a miss,
  /// or a line without node entries).
  std::uint64_t morton_nn(std::uint64_t xy, std::uint64_t t);
  /// Beyond the paper: all node entries of the node cell's line, newest first, into out (at most
  /// out.size()); returns how many. Counted like nodes() (an NN lookup; a hit when one is returned).
  std::size_t morton_line(std::uint64_t xy, std::uint64_t t, std::span<std::uint32_t> out);
  /// Beyond the paper: drops the collision cell's line, if present.
  void morton_inval(std::uint64_t xy, std::uint64_t t);

  // ---- MemoStore on precomputed cells (the linear store's semantics) -------------------------------
  std::optional<std::uint32_t> nearest(std::uint64_t cell);
  std::size_t nodes(std::uint64_t cell, std::span<std::uint32_t> out);
  CollisionState collision(std::uint64_t cell);
  void update(std::uint64_t cell, std::uint32_t node, CollisionState state);
  void invalidate(std::uint64_t cell);
  /// Back to the just-constructed state: no lines, zero stats and counts (so zero cycles), LRU/FIFO
  /// clock and rng reset.
  void clear();
  MemoStats stats() const { return stats_; }

  // ---- store traces ------------------------------------------------------------------------------
  /// From now on every morton_* instruction appends its record to `trace` (nullptr: recording off, the
  /// default); copies of the store record into the same trace. Also sets trace->config() to config().
  /// The store does not own the trace, which must outlive the recording. A trace replays from a fresh
  /// store only when recording started on a fresh (or just cleared) one and clear() was not called
  /// during it (clear() is not recorded).
  void set_trace(StoreTrace* trace);
  StoreTrace* trace() const { return trace_; }

  // ---- timing ------------------------------------------------------------------------------------
  /// Cycles spent so far: counts().total() * latency_cycles.
  std::uint64_t cycles() const { return counts_.total() * config_.latency_cycles; }
  CamCounts counts() const { return counts_; }
  const CamConfig& config() const { return config_; }

  /// The cell a node instruction addresses: morton_cell(code, mask_bits), code = the 21-bit-per-axis
  /// Morton code of (x, y, t).
  std::uint64_t node_cell(std::uint64_t xy, std::uint64_t t) const;
  /// The cell of state-only entries, morton_col and morton_inval: node_cell() when col_mask_bits < 0,
  /// else morton_cell(code, col_mask_bits) | (1 << 63) (bit 63 is never set in a Morton code).
  std::uint64_t col_cell(std::uint64_t xy, std::uint64_t t) const;

 private:
  static constexpr std::uint32_t kNil = 0xffffffffu;  // no slot (hash table, lists)

  // Private helpers, defined (inline, so that they inline into the entry points despite -fPIC) and
  // used only in cam_store.cpp. None is an entry point; none is named morton_*.
  static inline std::uint64_t code_of(std::uint64_t xy, std::uint64_t t);
  inline std::uint64_t node_cell_of(std::uint64_t code) const;
  inline std::uint64_t col_cell_of(std::uint64_t code) const;

  // The line operations shared by both interfaces (no counting of instructions here).
  inline std::uint64_t do_nearest(std::uint64_t cell);  // newest node address, or kNoAddress
  inline std::size_t do_nodes(std::uint64_t cell, std::span<std::uint32_t> out);
  inline CollisionState do_collision(std::uint64_t cell);
  inline void do_update(std::uint64_t cell, std::uint64_t word);  // word canonical
  inline void do_invalidate(std::uint64_t cell);

  // Hash index: tag -> slot.
  inline std::size_t home(std::uint64_t cell) const;
  inline std::uint32_t find(std::uint64_t cell) const;  // slot, or kNil
  inline void index_insert(std::uint64_t cell, std::uint32_t slot);
  inline void index_erase(std::uint64_t cell);
  // Replacement order: a list from the next victim (head) to the newest (tail); Lru / Fifo only.
  inline void list_unlink(std::uint32_t s);
  inline void list_push_back(std::uint32_t s);
  inline void reference(std::uint32_t s);  // a reference to a present line (Lru: move to the tail)
  inline std::uint32_t take_free_slot();   // lowest free slot, or kNil
  inline std::uint32_t victim();

  CamConfig config_;
  std::size_t lines_;
  std::size_t entries_;
  std::mt19937_64 rng_;
  std::vector<std::uint64_t> tags_;   // per slot; meaningful when the slot is in use
  std::vector<std::uint32_t> count_;  // per slot: entries in use
  std::vector<std::uint32_t> start_;  // per slot: ring index of the oldest entry
  std::vector<std::uint64_t> words_;  // slot * entries_ + ring index: entry words
  std::vector<std::uint32_t> prev_;   // per slot: replacement list links (kNil at the ends)
  std::vector<std::uint32_t> next_;
  std::uint32_t head_ = kNil, tail_ = kNil;
  std::vector<std::uint64_t> free_;   // bitmap, bit set = slot free
  std::size_t free_hint_ = 0;         // no free bit below word free_hint_
  std::vector<std::uint32_t> table_;  // open addressing, linear probing: slots, kNil = empty
  int table_shift_ = 63;              // home = hash >> table_shift_ (table size = 2^(64 - shift))
  MemoStats stats_;
  CamCounts counts_;
  StoreTrace* trace_ = nullptr;  // not owned; nullptr = not recording
};

static_assert(MemoStore<CamStore>);

}  // namespace mortonplan
