#include "mortonplan/planner/rrt_morton.hpp"

#include "mortonplan/planner/detail/nn_dispatch.hpp"
#include "mortonplan/planner/detail/rrt_loop.hpp"
#include "mortonplan/planner/memo_policy.hpp"
#include "mortonplan/planner/rrt.hpp"

namespace mortonplan {

std::vector<ParamSpec> rrt_morton_params() {
  std::vector<ParamSpec> s = RrtParams::table().specs();
  for (const ParamSpec& m : MortonParams::table().specs()) s.push_back(m);
  return s;
}

PlanResult RrtMortonPlanner::solve(const PlanRequest& request) {
  const RrtParams rrt = RrtParams::from(request.params);
  const MortonParams mp = MortonParams::from(request.params);
  PlanResult r = detail::with_memo_policy(mp, request.seed, rrt.time_weight, [&](auto make_policy) {
    return detail::with_nn_index(rrt.nn, [&]<class NN>() { return detail::run_rrt<NN>(request, rrt, make_policy); });
  });
  r.stats.memo->mask_bits = mp.mask_bits;
  r.stats.memo->cell_size_xy = mp.resolution * double(1u << (mp.mask_bits / 3));
  return r;
}

}  // namespace mortonplan
