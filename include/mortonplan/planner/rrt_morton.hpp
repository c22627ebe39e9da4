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
// encoder (BMI2 | portable) are template parameters of the memo policy (planner/memo_policy.hpp),
// picked at run time from the parameters `store` and `morton` (planner/morton_params.hpp).
// Thread safety: one solve() at a time per instance.

#include <vector>

#include "mortonplan/core/params.hpp"
#include "mortonplan/planner/memo_policy.hpp"
#include "mortonplan/planner/morton_params.hpp"
#include "mortonplan/planner/planner.hpp"

namespace mortonplan {

class RrtMortonPlanner final : public Planner {
 public:
  PlanResult solve(const PlanRequest& request) override;
};

/// The parameters of rrt-morton: RrtParams' followed by MortonParams'.
std::vector<ParamSpec> rrt_morton_params();

}  // namespace mortonplan
