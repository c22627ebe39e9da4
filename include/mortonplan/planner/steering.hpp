#pragma once
// Building blocks shared by the RRT-family planners: steering in the (x, y, w*t) metric with
// forward time and a speed limit, goal connection, and path extraction from a node vector.

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "mortonplan/core/state.hpp"
#include "mortonplan/planner/planning_space.hpp"

namespace mortonplan {

/// A tree node: its state and the index of its parent (kNoParent for the root).
struct TreeNode {
  static constexpr std::uint32_t kNoParent = 0xffffffffu;
  StateXYT state;
  std::uint32_t parent = kNoParent;
};

struct SteerParams {
  double step = 1.0;         ///< maximum motion length in the (x, y, w*t) metric
  double time_weight = 1.0;  ///< w [map units per time step]
  double max_speed = 0.0;    ///< [map units per time step]; 0 = unlimited
};

/// Moves from `from` toward `to` (requires to.t > from.t) by at most `step`; the result has
/// t > from.t. With a speed limit the planar displacement is shortened (direction kept) so that
/// |dxy| <= max_speed * dt.
StateXYT steer(const StateXYT& from, const StateXYT& to, const SteerParams& p);

/// A goal state reachable from `from` in one motion of at most `step`, or nullopt: for each goal
/// alternative, the nearest goal point in the plane and the earliest admissible arrival time
/// (after from.t, inside the goal interval, obeying the speed limit).
std::optional<StateXYT> goal_connection(const PlanningSpace& space, const StateXYT& from, const SteerParams& p);

/// A valid goal state later than the start, to root a backward tree at: up to `attempts` samples of
/// the goal regions and time intervals (PlanningSpace::sample_goal), or nullopt.
std::optional<StateXYT> sample_goal_root(const PlanningSpace& space, std::mt19937_64& rng, int attempts);

/// Root-to-leaf path through parent links.
Path extract_path(std::span<const TreeNode> nodes, std::uint32_t leaf);

/// Uniform double in [0, 1) from the top 53 bits (identical on every platform, unlike
/// std::uniform_real_distribution).
inline double unit_uniform(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

}  // namespace mortonplan
