#pragma once
// `rrt-morton`: the baseline RRT with the Morton store of Luo & Suh, "Accelerating Path Planning
// for Autonomous Driving with Hardware-Assisted Memoization", Algorithm 1. Each sample's Morton
// cell (quantized (x, y, t), bit-interleaved, k low bits masked) is looked up in a small store of
// recent tree nodes and collision states: a stored node that precedes the sample in time replaces
// the exact kd-tree search; a NO_COLLISION state for the new node's cell skips the exact motion
// check. Safety: before a path is returned every skipped motion on it is checked exactly; a bad one
// removes that node's subtree, marks the cell COLLISION, and the search goes on. Returned paths
// are therefore always exactly valid (and re-validated with validate_path).
//
// The store (linear | hashed | cam, the modelled hardware store of docs/hardware.md) and the Morton
// encoder (BMI2 | portable) are template parameters, picked at run time from the parameters `store`
// and `morton`.
// Thread safety: one solve() at a time per instance.

#include <string_view>
#include <vector>

#include "mortonplan/memo/cam_store.hpp"
#include "mortonplan/memo/memo_store.hpp"
#include "mortonplan/morton/quantizer.hpp"
#include "mortonplan/planner/planner.hpp"

namespace mortonplan {

struct MortonParams {
  std::string store = "hashed";    ///< linear | hashed | cam
  int mask_bits = 18;              ///< k: low Morton bits masked to form a cell (paper: 18)
  int col_mask_bits = 6;           ///< cells of the collision states; -1 = the node cells (paper)
  std::size_t capacity = 32768;    ///< store capacity [bytes] (paper: 32 KB)
  std::size_t entries = 8;         ///< node entries per line (paper: 8)
  std::size_t ways = 8;            ///< hashed store associativity
  Replacement replacement = Replacement::Lru;
  double resolution = 0.5;         ///< quantum [map units]; the time quantum is resolution / time-weight
  std::string morton = "auto";     ///< auto | bmi2 | portable
  std::string memo_nn = "best";    ///< newest (paper) | best (nearest earlier entry of the line)
  std::string memo_key = "node";   ///< node (paper: the new node's cell) | sample (the sample's cell)
  std::uint32_t cam_latency = 2;   ///< cam store: cycles per Morton instruction (paper: 2)
  std::string verify = "extend";   ///< goal (paper: final check only) | extend (also before extending a node)

  static std::vector<ParamSpec> specs();
  static MortonParams from(const ParamSet& params);
  MemoConfig memo_config(std::uint64_t seed) const;
  /// The CAM of the hardware store: line size = 8 bytes x entries.
  CamConfig cam_config(std::uint64_t seed) const;
};

/// The memo policies (the store, the Morton encoding and the scoring of a line's candidates) live in
/// the namespace mortonplan::memo_policy, their operations never inlined: `mortonplan profile`
/// reports the instructions of functions whose demangled names start with this as the store's share.
inline constexpr std::string_view kMemoPolicyScope = "mortonplan::memo_policy::";

class RrtMortonPlanner final : public Planner {
 public:
  PlanResult solve(const PlanRequest& request) override;
};

/// "bmi2" or "portable": what `morton=auto` picks on this CPU (BMI2 when the CPU has it, unless the
/// build set MORTONPLAN_MORTON_IMPL=portable).
std::string_view resolve_morton_impl(std::string_view requested);

}  // namespace mortonplan
