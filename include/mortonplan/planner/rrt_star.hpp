#pragma once
// `rrt-star`: space-time RRT* (Karaman & Frazzoli), anytime. Each new node (steered from the nearest
// earlier node, as in rrt) takes the cheapest valid parent among the earlier nodes within the
// rewiring radius, and then becomes the parent of every later node within the radius that it
// reaches more cheaply (rewiring). Cost: path length in the (x, y, w*t) metric. The radius shrinks as
// the tree grows: r = min(step, rewire-factor * (2 (1 + 1/3) V / zeta_3)^(1/3) (log n / n)^(1/3)), V the
// volume of the sampling box x [t0, t_max] in the metric, zeta_3 the unit ball's volume (the bound
// of Karaman & Frazzoli, as OMPL's RRT* sets it).
//
// With anytime = 0 it returns its first solution; with anytime = MS it keeps sampling and rewiring
// until MS milliseconds after the start (or the time or iteration limit) and returns the best
// solution, reporting each improvement in PlanResult::progress. Every motion is checked exactly
// (the store, when given, answers nearest-neighbour queries only: a rewired tree has no subtree
// order in which a deferred check's failure could be repaired). Deterministic for a seed and a
// budget counted in iterations; a wall-clock budget makes the number of improvements depend on the
// machine. The path is re-validated with validate_path.
// Thread safety: one solve() at a time per instance.

#include <vector>

#include "mortonplan/core/params.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/search_params.hpp"

namespace mortonplan {

/// The parameters of the rewiring planners beyond rrt's: the rewiring radius and the anytime budget
/// (search_params.hpp).
struct RrtStarParams : AnytimeParams {
  double rewire_factor = 1.1;  ///< multiplies the rewiring radius bound (OMPL's default 1.1)

  /// rewire-factor, anytime.
  static const ParamTable<RrtStarParams>& table();
  static RrtStarParams from(const ParamSet& params) { return table().read(params); }
};

class RrtStarPlanner final : public Planner {
 public:
  PlanResult solve(const PlanRequest& request) override;
};

/// The parameters of rrt-star: RrtParams', RrtStarParams', MortonParams'.
std::vector<ParamSpec> rrt_star_params();

}  // namespace mortonplan
