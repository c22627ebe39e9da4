#include "mortonplan/planner/rrt.hpp"

#include "mortonplan/nn/kd_tree_index.hpp"
#include "mortonplan/nn/linear_index.hpp"
#include "mortonplan/planner/detail/rrt_loop.hpp"

namespace mortonplan {

std::vector<ParamSpec> RrtParams::specs() {
  return {
      {"step", "steering step in the (x, y, w*t) metric [map units]", ParamKind::Real, "1", 1e-6, 1e9, {}},
      {"goal-bias", "probability of sampling the goal region", ParamKind::Real, "0.05", 0.0, 1.0, {}},
      {"time-weight", "w: weight of time in the metric [map units per time step]", ParamKind::Real, "1", 1e-6, 1e6, {}},
  };
}

RrtParams RrtParams::from(const ParamSet& params) {
  RrtParams p;
  p.step = params.real("step");
  p.goal_bias = params.real("goal-bias");
  p.time_weight = params.real("time-weight");
  p.max_iterations = params.integer("max-iterations");
  p.time_limit_s = params.real("time-limit");
  return p;
}

template <NearestIndex NN>
PlanResult RrtPlanner<NN>::solve(const PlanRequest& request) {
  return detail::run_rrt<NN>(request, RrtParams::from(request.params),
                             [](const PlanningSpace&) { return detail::NoMemo{}; });
}

template class RrtPlanner<KdTreeIndex>;
template class RrtPlanner<LinearIndex>;

}  // namespace mortonplan
