#pragma once
// The RRT loop of `rrt` (no memo) and of `rrt-morton` (the memo policy MortonParams names) over a
// nearest index NN, one function per planner and index. Each index's instantiations live in one
// translation unit (KdTreeIndex and LinearIndex: rrt.cpp and rrt_morton.cpp; ClassicKdIndex:
// rrt_loops_classic_kd.cpp), declared `extern` here, so that adding an index never changes the code GCC
// generates for another (its inlining decisions depend on everything else a unit instantiates).
// Internal.

#include "mortonplan/nn/classic_kd_index.hpp"
#include "mortonplan/nn/kd_tree_index.hpp"
#include "mortonplan/nn/linear_index.hpp"
#include "mortonplan/planner/detail/rrt_loop.hpp"
#include "mortonplan/planner/memo_policy.hpp"
#include "mortonplan/planner/morton_params.hpp"
#include "mortonplan/planner/rrt.hpp"

namespace mortonplan::detail {

/// The baseline loop (NoMemo).
template <class NN>
PlanResult solve_rrt(const PlanRequest& request, const RrtParams& params) {
  return run_rrt<NN>(request, params, [](const PlanningSpace&) { return NoMemo{}; });
}

/// Algorithm 1's loop over the store, encoder and options of `mp`; fills the memo statistics' cell
/// geometry.
template <class NN>
PlanResult solve_rrt_morton(const PlanRequest& request, const RrtParams& rrt, const MortonParams& mp) {
  PlanResult r = with_memo_policy(mp, request.seed, rrt.time_weight, request.store_trace,
                                  [&](auto make_policy) { return run_rrt<NN>(request, rrt, make_policy); });
  set_memo_geometry(r.stats, mp);
  return r;
}

extern template PlanResult solve_rrt<KdTreeIndex>(const PlanRequest&, const RrtParams&);
extern template PlanResult solve_rrt<LinearIndex>(const PlanRequest&, const RrtParams&);
extern template PlanResult solve_rrt<ClassicKdIndex>(const PlanRequest&, const RrtParams&);
extern template PlanResult solve_rrt_morton<KdTreeIndex>(const PlanRequest&, const RrtParams&, const MortonParams&);
extern template PlanResult solve_rrt_morton<ClassicKdIndex>(const PlanRequest&, const RrtParams&, const MortonParams&);

}  // namespace mortonplan::detail
