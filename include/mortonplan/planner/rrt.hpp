#pragma once
// Baseline RRT in space-time (x, y, t), the reference planner of Luo & Suh, "Accelerating Path
// Planning for Autonomous Driving with Hardware-Assisted Memoization": uniform samples in the
// sampling box x [t0, t_max], goal bias, nearest tree node strictly earlier in time (exact
// kd-tree), steering by a fixed step in the (x, y, w*t) metric with an optional speed limit,
// exact continuous-time motion checks, connection to the goal when in reach. Stops on success,
// the iteration limit or the deadline. Deterministic for a seed (the deadline aside). The path is
// re-validated with validate_path before it is returned.
//
// The nearest-neighbour index is a compile-time type of the loop (NearestIndex concept).
// Thread safety: one solve() at a time per instance; separate instances are independent.

#include <vector>

#include "mortonplan/core/params.hpp"
#include "mortonplan/nn/nearest_index.hpp"
#include "mortonplan/nn/nn_kind.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/search_params.hpp"
#include "mortonplan/planner/steering.hpp"

namespace mortonplan {

/// The RRT loop's own parameters (the limits are the common ones, CommonParams): the search's
/// (search_params.hpp) and the index.
struct RrtParams : SearchParams {
  NnKind nn = NnKind::Kd;  ///< the nearest-neighbour index (nn/nn_kind.hpp)

  /// step, goal-bias, time-weight, nn.
  static const ParamTable<RrtParams>& table();
  static RrtParams from(const ParamSet& params) { return table().read(params); }
};

/// The RRT over the index NN. RrtPlanner<KdTreeIndex> (`rrt`) takes the index from the parameter
/// nn at each solve (kd: KdTreeIndex, classic: ClassicKdIndex; detail::with_nn_index). Any other NN
/// is fixed (RrtPlanner<LinearIndex>, `rrt-linear`, the oracle): nn must be kd (the default), and
/// solve() throws InputError "--nn: ..." otherwise, so that a run never records an index it did
/// not use.
template <NearestIndex NN>
class RrtPlanner final : public Planner {
 public:
  PlanResult solve(const PlanRequest& request) override;
};

}  // namespace mortonplan
