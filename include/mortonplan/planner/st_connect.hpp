#pragma once
// `st-connect`: bidirectional space-time RRT-Connect. A forward tree grows from the start toward
// later times; a backward tree grows from goal states (sampled inside the goal regions and their
// time intervals, exact-time goals included) toward earlier times. Each iteration extends one tree
// by one step toward a uniform sample and then greedily connects the other tree to the new node
// (steps along the straight segment until it is reached or a motion is invalid), alternating the
// trees. Time strictly increases along every motion of a path; every motion is checked exactly in
// real time (the memo may defer a collision check, as in rrt-morton, and every deferred check on a
// path is made before it is returned). Deterministic for a seed (the deadline aside); the path is
// re-validated with validate_path.
//
// Parameters: rrt's (step, goal-bias: here the probability per iteration of adding a goal state as
// a new root of the backward tree, time-weight, nn) and the Morton store's (store=none runs without
// a memo; one store serves both trees, docs/planners.md).
// Thread safety: one solve() at a time per instance.

#include <vector>

#include "mortonplan/core/params.hpp"
#include "mortonplan/planner/planner.hpp"

namespace mortonplan {

class StConnectPlanner final : public Planner {
 public:
  PlanResult solve(const PlanRequest& request) override;
};

/// The parameters of st-connect: RrtParams' followed by MortonParams'.
std::vector<ParamSpec> st_connect_params();

}  // namespace mortonplan
