#include "mortonplan/planner/rrt.hpp"

#include "mortonplan/nn/kd_tree_index.hpp"
#include "mortonplan/nn/linear_index.hpp"
#include "mortonplan/planner/detail/rrt_loop.hpp"

namespace mortonplan {

const ParamTable<RrtParams>& RrtParams::table() {
  static const ParamTable<RrtParams> t =
      ParamTable<RrtParams>()
          .real("step", &RrtParams::step, 1e-6, 1e9, "steering step in the (x, y, w*t) metric [map units]")
          .real("goal-bias", &RrtParams::goal_bias, 0.0, 1.0, "probability of sampling the goal region")
          .real("time-weight", &RrtParams::time_weight, 1e-6, 1e6,
                "w: weight of time in the metric [map units per time step]");
  return t;
}

template <NearestIndex NN>
PlanResult RrtPlanner<NN>::solve(const PlanRequest& request) {
  return detail::run_rrt<NN>(request, RrtParams::from(request.params),
                             [](const PlanningSpace&) { return detail::NoMemo{}; });
}

template class RrtPlanner<KdTreeIndex>;
template class RrtPlanner<LinearIndex>;

}  // namespace mortonplan
