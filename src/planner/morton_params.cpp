#include "mortonplan/planner/morton_params.hpp"

#include <string>
#include <string_view>
#include <utility>

#include "mortonplan/core/error.hpp"
#include "mortonplan/memo/config_error.hpp"
#include "mortonplan/memo/set_associative_store.hpp"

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

/// The parameter that sets a store config field (ConfigError::field()), or "" for none.
std::string_view param_of_field(std::string_view field) {
  static constexpr std::pair<std::string_view, std::string_view> kFields[] = {
      {"capacity_bytes", "store-capacity"}, {"entries_per_line", "store-entries"},
      {"entry_bytes", "store-entries"},     {"ways", "store-ways"},
      {"replacement", "replacement"},       {"mask_bits", "mask-bits"},
      {"col_mask_bits", "col-mask-bits"},   {"latency_cycles", "cam-latency"}};
  for (const auto& [f, p] : kFields)
    if (f == field) return p;
  return {};
}

}  // namespace

const ParamTable<MortonParams>& MortonParams::table() {
  using P = MortonParams;
  static const ParamTable<P> t =
      ParamTable<P>()
          .choice("store", &P::store, kStoreChoices,
                  "Morton store: linear (the paper's software store, a sequential scan), hashed "
                  "(set-associative), cam (the paper's hardware store, a modelled content-addressable memory) or "
                  "none (the same planner without a memo)")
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
          .real("nn-guard", &P::nn_guard, 0.0, 1e9,
                "take the memo's node only when it is nearer to the sample than this many times the distance to "
                "the nearest face of the sample's node cell, else query the index; 1 = no node outside the cell is "
                "nearer, 0 = no guard (the paper)")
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
  // The store's own checks (without building it), its ConfigError named by our parameter.
  try {
    if (m.store == StoreKind::Cam) {
      CamStore::check(m.cam_config(1));
    } else if (m.store != StoreKind::None) {
      SetAssociativeStore::check(m.memo_config(1),
                                 m.store == StoreKind::Linear ? SetLayout::Linear : SetLayout::Hashed);
    }
  } catch (const ConfigError& e) {
    const std::string_view param = param_of_field(e.field());
    if (param.empty()) throw;
    throw InputError("--" + std::string(param) + ": " + e.what());
  }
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
  c.memo = memo_config(seed);
  c.latency_cycles = cam_latency;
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
