#pragma once
// The parameters of a planner over a Morton store (rrt-morton; the same table serves every planner
// that takes a store): which store, its geometry and replacement, the Morton cells, the memo
// policy's choices and the encoder. Each is declared once in MortonParams::table(), bound to its
// member, its default the member's initialiser below; choices are enums, parsed once when read.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "mortonplan/core/choice.hpp"
#include "mortonplan/core/params.hpp"
#include "mortonplan/memo/cam_store.hpp"
#include "mortonplan/memo/memo_store.hpp"
#include "mortonplan/memo/store_kind.hpp"
#include "mortonplan/morton/morton_code.hpp"

namespace mortonplan {

/// Which node of the sample's store line answers a nearest-neighbour query.
enum class MemoNn : std::uint8_t {
  Newest,  ///< the line's newest node (the paper's morton_nn)
  Best,    ///< the nearest earlier node among the line's entries
};
inline constexpr std::array<Choice<MemoNn>, 2> kMemoNnChoices{{{"newest", MemoNn::Newest}, {"best", MemoNn::Best}}};

/// The cell a new node is stored under.
enum class MemoKey : std::uint8_t {
  Node,    ///< the node's own cell (the paper)
  Sample,  ///< the cell of the sample it was steered toward
};
inline constexpr std::array<Choice<MemoKey>, 2> kMemoKeyChoices{{{"node", MemoKey::Node}, {"sample", MemoKey::Sample}}};

/// When a motion whose collision check the memo skipped is checked exactly.
enum class Verify : std::uint8_t {
  Goal,    ///< only on a path to the goal (the paper)
  Extend,  ///< also the first time the search extends its node
};
inline constexpr std::array<Choice<Verify>, 2> kVerifyChoices{{{"goal", Verify::Goal}, {"extend", Verify::Extend}}};

inline constexpr std::array<Choice<MortonImpl>, 3> kMortonImplChoices{
    {{"auto", MortonImpl::Auto}, {"bmi2", MortonImpl::Bmi2}, {"portable", MortonImpl::Portable}}};

struct MortonParams {
  StoreKind store = StoreKind::Hashed;
  int mask_bits = 18;             ///< k: low Morton bits masked to form a cell (paper: 18)
  int col_mask_bits = 6;          ///< cells of the collision states; -1 = the node cells (paper)
  std::size_t capacity = 32768;   ///< store capacity [bytes] (paper: 32 KB)
  std::size_t entries = 8;        ///< node entries per line (paper: 8)
  std::size_t ways = 8;           ///< hashed store associativity [lines per set]
  std::uint32_t cam_latency = 2;  ///< cam store: cycles per Morton instruction (paper: 2)
  Replacement replacement = Replacement::Lru;
  double resolution = 0.5;  ///< quantum [map units]; the time quantum is resolution / time-weight
  MemoNn memo_nn = MemoNn::Best;
  /// The memo's node answers a nearest-neighbour query only when its distance to the sample is
  /// below nn_guard x the distance from the sample to the nearest face of its node cell (so no node
  /// outside the cell is more than nn_guard times nearer); else the index is queried. 0 = no guard:
  /// the memo's node is taken however far it is (the paper, the default). docs/memo.md, "Robustness".
  double nn_guard = 0.0;
  MemoKey memo_key = MemoKey::Node;
  Verify verify = Verify::Extend;
  MortonImpl morton = MortonImpl::Auto;

  static const ParamTable<MortonParams>& table();
  /// table().read(params), then the store's own checks across fields (SetAssociativeStore::check,
  /// CamStore::check: the capacity holds at least one line, the hashed store's ways fit its lines,
  /// ...), whose ConfigError is rethrown as an InputError naming the parameter that sets the field:
  /// "--store-ways: memo config (hashed): ways 64 exceeds the 2 lines (expected 1..lines)".
  static MortonParams from(const ParamSet& params);
  /// The software store's configuration (ways = all lines for the linear store).
  MemoConfig memo_config(std::uint64_t seed) const;
  /// The CAM of the hardware store: line size = 8 bytes x entries.
  CamConfig cam_config(std::uint64_t seed) const;
};

/// The encoder a run uses: `requested` unless it is Auto; Auto means the build's default
/// (`build_default`, CMake's MORTONPLAN_MORTON_IMPL) when it is usable here, else BMI2 when the CPU
/// has it, else portable. A build default of bmi2 on a CPU without BMI2 falls back to portable.
/// Throws InputError "--morton: bmi2 requested but this CPU has no BMI2" only for an explicit Bmi2.
/// Never returns Auto.
MortonImpl resolve_morton_impl(MortonImpl requested, MortonImpl build_default, bool cpu_bmi2);
/// The same with this build's default and this CPU.
MortonImpl resolve_morton_impl(MortonImpl requested);

}  // namespace mortonplan
