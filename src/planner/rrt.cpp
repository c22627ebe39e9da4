#include "mortonplan/planner/rrt.hpp"

#include <string>
#include <type_traits>

#include "mortonplan/core/error.hpp"
#include "mortonplan/planner/detail/nn_dispatch.hpp"
#include "mortonplan/planner/detail/rrt_solve.hpp"

namespace mortonplan {

const ParamTable<RrtParams>& RrtParams::table() {
  static const ParamTable<RrtParams> t =
      with_search_params(ParamTable<RrtParams>())
          .choice("nn", &RrtParams::nn, kNnChoices,
                  "nearest-neighbour index: kd (nanoflann's dynamic kd-tree) or classic (the paper's kind: an "
                  "unbalanced kd-tree in arrival order, libkdtree++); both exact, same paths; rrt-linear: kd only");
  return t;
}

template PlanResult detail::solve_rrt<KdTreeIndex>(const PlanRequest&, const RrtParams&);
template PlanResult detail::solve_rrt<LinearIndex>(const PlanRequest&, const RrtParams&);

template <NearestIndex NN>
PlanResult RrtPlanner<NN>::solve(const PlanRequest& request) {
  const RrtParams params = RrtParams::from(request.params);
  if constexpr (std::is_same_v<NN, KdTreeIndex>) {
    return detail::with_nn_index(params.nn, [&]<class Index>() { return detail::solve_rrt<Index>(request, params); });
  } else {
    if (params.nn != NnKind::Kd)
      throw InputError("--nn: rrt-linear always scans linearly (the oracle); nn=" +
                       std::string(choice_name(kNnChoices, params.nn)) + " is for rrt and rrt-morton");
    return detail::solve_rrt<NN>(request, params);
  }
}

template class RrtPlanner<KdTreeIndex>;
template class RrtPlanner<LinearIndex>;

}  // namespace mortonplan
