#include "mortonplan/planner/rrt.hpp"

#include <algorithm>
#include <chrono>
#include <random>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/nn/kd_tree_index.hpp"
#include "mortonplan/nn/linear_index.hpp"
#include "mortonplan/planner/planning_space.hpp"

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
  using Clock = std::chrono::steady_clock;
  const auto start_time = Clock::now();
  const RrtParams params = RrtParams::from(request.params);
  const auto deadline = start_time + std::chrono::duration_cast<Clock::duration>(
                                         std::chrono::duration<double>(params.time_limit_s));
  const PlanningSpace space(request);
  const MotionValidator& validator = space.validator();
  const SteerParams steer_params{params.step, params.time_weight, request.constraints.max_speed};

  PlanResult result;
  std::size_t nn_queries = 0, motion_checks = 0, kinematic_rejects = 0, collision_rejects = 0, goal_attempts = 0;
  auto finish = [&](PlanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.stats["nn_queries"] = double(nn_queries);
    result.stats["motion_checks"] = double(motion_checks);
    result.stats["exact_checks"] = double(motion_checks);
    result.stats["kinematic_rejects"] = double(kinematic_rejects);
    result.stats["collision_rejects"] = double(collision_rejects);
    result.stats["goal_attempts"] = double(goal_attempts);
    result.time_ms = std::chrono::duration<double, std::milli>(Clock::now() - start_time).count();
    return result;
  };

  const StateXYT root = space.problem().initial;
  if (auto v = validator.check_state(root)) return finish(PlanStatus::Failed, "start state invalid: " + v->detail);

  std::vector<TreeNode> nodes;
  nodes.push_back({root, TreeNode::kNoParent});
  // Let the kd-tree cut time about as often as space: map [t0, t_max] onto the box's extent.
  const Vec2 extent = space.sampling_box().size();
  NN index(params.time_weight, std::max(extent.x, extent.y) / (space.t_max() - space.t0()));
  index.add(root);
  std::mt19937_64 rng(request.seed);

  // Adds `to` as a child of `parent` when the motion is valid; returns the new node's index.
  auto extend = [&](std::uint32_t parent, const StateXYT& to) -> std::optional<std::uint32_t> {
    ++motion_checks;
    if (auto v = validator.check_motion(nodes[parent].state, to)) {
      ++(v->kind == ViolationKind::Collision ? collision_rejects : kinematic_rejects);
      return std::nullopt;
    }
    nodes.push_back({to, parent});
    index.add(to);
    return static_cast<std::uint32_t>(nodes.size() - 1);
  };

  std::optional<std::uint32_t> goal_leaf;
  if (space.problem().goal_reached(root)) goal_leaf = 0;
  for (long long it = 0; !goal_leaf && it < params.max_iterations; ++it) {
    if ((it & 63) == 0 && Clock::now() >= deadline) break;
    ++result.iterations;
    const StateXYT sample =
        unit_uniform(rng) < params.goal_bias ? space.sample_goal(rng) : space.sample_uniform(rng);
    ++nn_queries;
    const auto near = index.nearest_before(sample);
    if (!near) continue;
    const StateXYT target = steer(nodes[near->index].state, sample, steer_params);
    const auto added = extend(near->index, target);
    if (!added) continue;
    if (space.problem().goal_reached(target)) {
      goal_leaf = *added;
      break;
    }
    if (auto g = goal_connection(space, target, steer_params)) {
      ++goal_attempts;
      if (auto leaf = extend(*added, *g)) goal_leaf = *leaf;
    }
  }
  result.tree_nodes = nodes.size();
  if (!goal_leaf) {
    const bool timed_out = Clock::now() >= deadline;
    return finish(PlanStatus::Failed, timed_out ? "time limit reached" : "iteration limit reached");
  }
  result.path = extract_path(nodes, *goal_leaf);
  const ValidationReport report = validate_path(validator, space.problem(), result.path);
  if (!report.valid) {
    // Cannot happen unless planner and validator disagree; never return an invalid path.
    result.path.clear();
    return finish(PlanStatus::Failed, "internal error: planned path failed validation: " + report.reason);
  }
  return finish(PlanStatus::Solved, "");
}

template class RrtPlanner<KdTreeIndex>;
template class RrtPlanner<LinearIndex>;

}  // namespace mortonplan
