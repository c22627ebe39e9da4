#pragma once
// Building blocks shared by the RRT-family planners: steering in the (x, y, w*t) metric with
// forward time and a speed limit, goal connection and goal roots (tree nodes: tree_node.hpp).

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "mortonplan/core/state.hpp"
#include "mortonplan/planner/planning_space.hpp"
#include "mortonplan/planner/tree_node.hpp"

namespace mortonplan {

struct SteerParams {
  double step = 1.0;         ///< maximum motion length in the (x, y, w*t) metric
  double time_weight = 1.0;  ///< w [map units per time step]
  double max_speed = 0.0;    ///< [map units per time step]; 0 = unlimited
  /// The lanes' rules (directions, speed limits) when some bind, else null: steering then keeps
  /// the speed limits of the lanes the step touches and turns a step that starts against its lane.
  const LaneRules* lanes = nullptr;
  /// Turn steps into the lane's direction (off for greedy connections, which must go straight).
  bool follow_lanes = true;
};

/// The steering parameters of a search in `space`: its max_speed and lane rules.
SteerParams steer_params_for(const PlanningSpace& space, double step, double time_weight);

/// Moves from `from` toward `to` (requires to.t > from.t) by at most `step`; the result has
/// t > from.t. With lane rules and follow_lanes, a planar step that no lane at `from` allows in its
/// direction is turned into the nearest lane's (LaneRules::steer_direction; `reverse`: the step is a
/// backward tree's, whose motion runs the other way in real time). With a speed limit (max_speed,
/// and the lowest limit of the lanes the step touches) the planar displacement is shortened
/// (direction kept) so that |dxy| <= limit * dt.
StateXYT steer(const StateXYT& from, const StateXYT& to, const SteerParams& p, bool reverse = false);

/// Whether the straight motion from -> to (to.t > from.t) is within the speed limits steering keeps:
/// max_speed and the lowest limit of the lanes the segment touches (LaneRules::speed_bound; a
/// conservative test where the segment touches lanes of different limits). Greedy connections give
/// up at once on a target that fails it rather than step toward it until time runs out.
bool within_speed_limits(const SteerParams& p, const StateXYT& from, const StateXYT& to);

/// (Goal rules: the motion arrives as the goal asks, or, for a goal that accepts a stop, ends in its
/// region where PlanningSpace::stop_in_goal then waits: callers add that wait.)
/// A goal state reachable from `from` in one motion of at most `step`, or nullopt: for each goal
/// alternative, the nearest goal point in the plane and the earliest admissible arrival time
/// (after from.t, inside the goal interval, obeying the speed limit).
std::optional<StateXYT> goal_connection(const PlanningSpace& space, const StateXYT& from, const SteerParams& p);

/// A valid goal state later than the start, to root a backward tree at: up to `attempts` samples of
/// the goal regions and time intervals (PlanningSpace::sample_goal), or nullopt.
std::optional<StateXYT> sample_goal_root(const PlanningSpace& space, std::mt19937_64& rng, int attempts);

/// Uniform double in [0, 1) from the top 53 bits (identical on every platform, unlike
/// std::uniform_real_distribution).
inline double unit_uniform(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

}  // namespace mortonplan
