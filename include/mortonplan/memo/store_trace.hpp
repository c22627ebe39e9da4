#pragma once
// StoreTrace: a record of the Morton instructions a CamStore executed, each with the answer it gave,
// and the text file a hardware testbench replays (docs/hardware.md, "Store traces").
//
// Recording: CamStore::set_trace(&trace) (the store appends one record per morton_* instruction;
// the cell interface is not recorded). Replaying: replay(trace, cam) drives a store with the
// recorded instructions and compares every answer.
//
// File format (v1, text, one instruction per line, "\n" line ends):
//   # mortonplan store trace v1 lines=L entries=E mask_bits=K col_mask_bits=C latency=D replacement=R
//   # seed=S                       (optional, line 2 only: memo.seed, the rng of replacement=random)
//   U <xy> <t> <word>              morton_update
//   C <xy> <t> <r>                 morton_col, r = 0 NoCollision, 1 Collision, 2 Miss
//   N <xy> <t> <addr>              morton_nn, addr = the 56-bit address (ffffffffffffff on a miss)
//   L <xy> <t> <n> <a0> ... <an-1> morton_line, the n node addresses newest first (n <= E)
//   I <xy> <t>                     morton_inval
// Header values (and the seed) are decimal; record fields are lower-case hex without 0x, 1 to 16
// digits, separated by single spaces. Any other line starting with '#' is a comment.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mortonplan/memo/cam_store.hpp"

namespace mortonplan {

/// The Morton instructions, in the order of the paper's table and this project's additions.
enum class TraceOp : std::uint8_t { Update, Col, Nn, Line, Inval };

/// One executed instruction: its operands exactly as given and its answer (32 bytes).
struct TraceRecord {
  std::uint64_t xy = 0;  ///< the <x|y> operand as given (CamStore::pack_xy)
  std::uint64_t t = 0;   ///< the <t> operand as given
  /// Update: the operand word as given (not canonicalized); Col: uint64(CollisionState) 0/1/2;
  /// Nn: the address returned (CamStore::kNoAddress on a miss); Line: the index of its first address
  /// in StoreTrace::addresses(); Inval: 0.
  std::uint64_t value = 0;
  std::uint32_t count = 0;  ///< Line: the number of addresses returned; 0 for the other ops
  TraceOp op = TraceOp::Update;
  bool operator==(const TraceRecord&) const = default;
};

class StoreTrace {
 public:
  /// An empty trace under the default CamConfig (set_config or CamStore::set_trace sets it).
  StoreTrace() = default;
  explicit StoreTrace(const CamConfig& config) : config_(config) {}

  /// The configuration of the store the records were executed on. The file keeps lines(),
  /// entries_per_line(), mask_bits, col_mask_bits, latency_cycles, memo.replacement and memo.seed; a
  /// trace read from a file has memo.capacity_bytes = lines * entries * 8, memo.entry_bytes = 8 and
  /// the other MemoConfig fields at their defaults.
  const CamConfig& config() const { return config_; }
  void set_config(const CamConfig& config) { config_ = config; }

  // ---- recording (CamStore calls these; amortized O(1), no allocation but vector growth) ----------
  void append_update(std::uint64_t xy, std::uint64_t t, std::uint64_t word);
  void append_col(std::uint64_t xy, std::uint64_t t, std::uint64_t result);
  void append_nn(std::uint64_t xy, std::uint64_t t, std::uint64_t address);
  /// `nodes`: the addresses morton_line returned, newest first.
  void append_line(std::uint64_t xy, std::uint64_t t, std::span<const std::uint32_t> nodes);
  void append_inval(std::uint64_t xy, std::uint64_t t);

  // ---- reading -----------------------------------------------------------------------------------
  const std::vector<TraceRecord>& records() const { return records_; }
  std::size_t size() const { return records_.size(); }
  bool empty() const { return records_.empty(); }
  /// The addresses of every Line record, concatenated in record order.
  const std::vector<std::uint32_t>& addresses() const { return addresses_; }
  /// The addresses of Line record r (newest first); empty for the other ops.
  std::span<const std::uint32_t> line_nodes(const TraceRecord& r) const {
    if (r.op != TraceOp::Line) return {};
    return std::span<const std::uint32_t>(addresses_).subspan(std::size_t(r.value), r.count);
  }
  /// Records per op, as the CAM counts instructions.
  CamCounts counts() const;
  /// Drops the records (keeps the config).
  void clear();
  /// Reserves room for `records` records (and as many Line addresses as entries_per_line allows for
  /// none of them; grow as needed).
  void reserve(std::size_t records) { records_.reserve(records); }

  /// Same config fields (those the file keeps), same records and addresses.
  bool operator==(const StoreTrace& other) const;

  // ---- the file ----------------------------------------------------------------------------------
  /// The file's text: the header, "# seed=S", then one line per record.
  std::string to_text() const;
  /// Writes to_text() to `file`, whole or not at all (OutputFile, core/files.hpp). Throws InputError
  /// "cannot write FILE (...)".
  void write(const std::filesystem::path& file) const;
  /// Parses a trace's text; `name` names it in errors. Throws InputError "NAME:LINE: what" (one line)
  /// on any departure from the format: a bad header, an unknown op, a bad or out-of-range number, a
  /// missing or extra field, L with n > entries, an empty line.
  static StoreTrace parse(std::string_view text, std::string_view name);
  /// parse() of the file's contents. Throws InputError "FILE: cannot read (...)" when it cannot be read.
  static StoreTrace read(const std::filesystem::path& file);

 private:
  CamConfig config_;
  std::vector<TraceRecord> records_;
  std::vector<std::uint32_t> addresses_;
};

/// Drives `cam` (a store in the state the trace started from: a fresh one with trace.config()) with
/// every record's instruction and compares its answer with the recorded one; Line instructions get an
/// output buffer of entries_per_line addresses. Returns the index of the first record whose answer
/// differs, or nullopt when all match. `cam` keeps the state the instructions left.
std::optional<std::size_t> replay(const StoreTrace& trace, CamStore& cam);

}  // namespace mortonplan
