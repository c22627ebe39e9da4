#include "mortonplan/planner/morton_params.hpp"

#include <string>

#include "mortonplan/core/error.hpp"

#ifndef MORTONPLAN_MORTON_DEFAULT
#define MORTONPLAN_MORTON_DEFAULT "auto"
#endif

namespace mortonplan {
namespace {

/// CMake's MORTONPLAN_MORTON_IMPL as the enum.
constexpr MortonImpl build_default_impl() {
  constexpr std::string_view d = MORTONPLAN_MORTON_DEFAULT;
  static_assert(d == "auto" || d == "bmi2" || d == "portable", "MORTONPLAN_MORTON_IMPL must be auto, bmi2 or portable");
  return d == "bmi2" ? MortonImpl::Bmi2 : (d == "portable" ? MortonImpl::Portable : MortonImpl::Auto);
}

}  // namespace

const ParamTable<MortonParams>& MortonParams::table() {
  using P = MortonParams;
  static const ParamTable<P> t =
      ParamTable<P>()
          .choice("store", &P::store, kStoreChoices,
                  "Morton store: linear (the paper's software store, a sequential scan), hashed "
                  "(set-associative) or cam (the paper's hardware store, a modelled content-addressable memory)")
          .integer("mask-bits", &P::mask_bits, 0, 63,
                   "k: low Morton-code bits masked to form a cell (3 per axis = a factor 2 per axis)")
          .integer("col-mask-bits", &P::col_mask_bits, -1, 63,
                   "mask bits of the cells that hold collision states; -1 = the same cells as nodes (the paper)")
          .integer("store-capacity", &P::capacity, 64, 1 << 30, "store capacity [bytes]")
          .integer("store-entries", &P::entries, 1, 64, "node entries per store line")
          .integer("store-ways", &P::ways, 1, 4096, "hashed store associativity [lines per set]")
          .integer("cam-latency", &P::cam_latency, 0, 1000000,
                   "cam store: cycles charged per Morton instruction (paper: 2)")
          .choice("replacement", &P::replacement, kReplacementChoices, "store replacement policy")
          .real("resolution", &P::resolution, 1e-9, 1e9,
                "Morton quantum [map units]; the time quantum is resolution / time-weight [steps]")
          .choice("memo-nn", &P::memo_nn, kMemoNnChoices,
                  "which node of the sample's store line serves as nearest: newest (the paper's morton_nn) or "
                  "best (the nearest earlier one among the line's entries)")
          .choice("memo-key", &P::memo_key, kMemoKeyChoices,
                  "the cell a new node is stored under: node (its own cell, the paper) or sample (the cell of "
                  "the sample it was steered toward)")
          .choice("verify", &P::verify, kVerifyChoices,
                  "when a motion whose collision check the memo skipped is checked exactly: goal (only on "
                  "a path to the goal, the paper) or extend (also the first time the search extends its node)")
          .choice("morton", &P::morton, kMortonImplChoices,
                  "Morton encoder: auto (BMI2 when the CPU has it), bmi2 or portable");
  return t;
}

MortonParams MortonParams::from(const ParamSet& params) {
  const MortonParams m = table().read(params);
  const std::size_t lines = m.memo_config(1).lines();
  if (lines == 0)
    throw InputError("--store-capacity: " + std::to_string(m.capacity) + " bytes hold no line of --store-entries " +
                     std::to_string(m.entries) + " (expected >= " + std::to_string(m.entries * 8) + ")");
  if (m.store == StoreKind::Hashed && m.ways > lines)
    throw InputError("--store-ways: " + std::to_string(m.ways) + " exceeds the " + std::to_string(lines) +
                     " lines of --store-capacity " + std::to_string(m.capacity));
  return m;
}

MemoConfig MortonParams::memo_config(std::uint64_t seed) const {
  MemoConfig c;
  c.capacity_bytes = capacity;
  c.entries_per_line = entries;
  c.ways = ways;
  c.replacement = replacement;
  c.seed = seed;
  return c;
}

CamConfig MortonParams::cam_config(std::uint64_t seed) const {
  CamConfig c;
  c.capacity_bytes = capacity;
  c.line_bytes = entries * 8;
  c.latency_cycles = cam_latency;
  c.replacement = replacement;
  c.seed = seed;
  c.mask_bits = mask_bits;
  c.col_mask_bits = col_mask_bits;
  return c;
}

MortonImpl resolve_morton_impl(MortonImpl requested, MortonImpl build_default, bool cpu_bmi2) {
  switch (requested) {
    case MortonImpl::Bmi2:
      if (!cpu_bmi2) throw InputError("--morton: bmi2 requested but this CPU has no BMI2");
      return MortonImpl::Bmi2;
    case MortonImpl::Portable:
      return MortonImpl::Portable;
    case MortonImpl::Auto:
      break;
  }
  if (build_default == MortonImpl::Portable) return MortonImpl::Portable;
  return cpu_bmi2 ? MortonImpl::Bmi2 : MortonImpl::Portable;  // the build's bmi2 needs the CPU too
}

MortonImpl resolve_morton_impl(MortonImpl requested) {
  static const bool bmi2 = cpu_has_bmi2();
  return resolve_morton_impl(requested, build_default_impl(), bmi2);
}

}  // namespace mortonplan
