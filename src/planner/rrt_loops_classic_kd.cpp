// The RRT loops over ClassicKdIndex (nn=classic), in a unit of their own: see
// planner/detail/rrt_solve.hpp.
#include "mortonplan/planner/detail/rrt_solve.hpp"

namespace mortonplan::detail {

template PlanResult solve_rrt<ClassicKdIndex>(const PlanRequest&, const RrtParams&);
template PlanResult solve_rrt_morton<ClassicKdIndex>(const PlanRequest&, const RrtParams&, const MortonParams&);

}  // namespace mortonplan::detail
