#include "mortonplan/planner/rrt_morton.hpp"

#include "mortonplan/planner/detail/nn_dispatch.hpp"
#include "mortonplan/planner/detail/rrt_solve.hpp"
#include "mortonplan/planner/rrt.hpp"

namespace mortonplan {

template PlanResult detail::solve_rrt_morton<KdTreeIndex>(const PlanRequest&, const RrtParams&, const MortonParams&);

std::vector<ParamSpec> rrt_morton_params() {
  std::vector<ParamSpec> s = RrtParams::table().specs();
  for (const ParamSpec& m : MortonParams::table().specs()) s.push_back(m);
  return s;
}

PlanResult RrtMortonPlanner::solve(const PlanRequest& request) {
  const RrtParams rrt = RrtParams::from(request.params);
  const MortonParams mp = MortonParams::from(request.params);
  return detail::with_nn_index(rrt.nn, [&]<class NN>() { return detail::solve_rrt_morton<NN>(request, rrt, mp); });
}

}  // namespace mortonplan
