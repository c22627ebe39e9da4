#pragma once
// `st-rrt-star`: our ST-RRT* (after Grothe et al., "ST-RRT*: Asymptotically-Optimal Bidirectional
// Motion Planning through Space-Time", ICRA 2022): st-connect's two trees (a forward tree from the
// start, a backward tree from sampled goal states, greedy connection) with RRT*'s cheapest-parent
// insertion and rewiring in both (RewiringTree), conditional sampling (with a speed limit, only
// states reachable from the start and able to reach a goal in time), and anytime improvement: every
// connection is a candidate solution of cost forward cost-to-come + backward cost-to-go, and the
// best one is returned. Cost: length in the (x, y, w*t) metric. The time horizon is the goals'
// (CommonRoad goal intervals are finite): [t0, latest goal time] from the start.
//
// Parameters: rrt-star's (step, goal-bias: the probability of a new goal root, time-weight, nn,
// rewire-factor, anytime; the store answering nearest-neighbour queries only, default none).
// Every motion is checked exactly; the path is re-validated with validate_path. Deterministic for
// a seed and an iteration budget. Thread safety: one solve() at a time per instance.

#include <vector>

#include "mortonplan/core/params.hpp"
#include "mortonplan/planner/planner.hpp"

namespace mortonplan {

class StRrtStarPlanner final : public Planner {
 public:
  PlanResult solve(const PlanRequest& request) override;
};

}  // namespace mortonplan
