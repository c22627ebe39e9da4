#pragma once
// The RRT loop shared by `rrt` and `rrt-morton`, templated on the nearest index and on a memo
// policy (NoMemo for the baseline, MortonMemo for Algorithm 1 of Luo & Suh), over the SearchTree
// that st-connect grows too. Internal.

#include <algorithm>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/memo/memo_store.hpp"
#include "mortonplan/nn/nearest_index.hpp"
#include "mortonplan/planner/detail/search_tree.hpp"
#include "mortonplan/planner/detail/solve_setup.hpp"
#include "mortonplan/planner/memo_policy.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/planning_space.hpp"
#include "mortonplan/planner/pm_steering.hpp"
#include "mortonplan/planner/rrt.hpp"
#include "mortonplan/planner/steering.hpp"

namespace mortonplan::detail {

/// Runs RRT on one SearchTree (search_tree.hpp, which holds Algorithm 1's repair). With a memo
/// policy: a memo nearest-neighbour hit that precedes the sample in time replaces the kd-tree
/// query; a NO_COLLISION cell skips the exact collision check (the static checks still run; the
/// motion is marked unverified); when a goal is reached every unverified motion of the path is
/// checked exactly, and a bad one removes that node's subtree, marks its cell COLLISION and the
/// search goes on (with verify_on_extend, an unverified branch is verified the first time the
/// search extends it). These deferred checks are counted as final_checks. A returned path has
/// always passed validate_path. The limits (time-limit, max-iterations) are the request's common
/// parameters. make_memo(const PlanningSpace&) builds the memo policy once the space is known; the
/// policy adds its own statistics (add_stats).
template <class NN, class MakeMemo>
PlanResult run_rrt_pm(const PlanRequest& request, const RrtParams& params, MakeMemo&& make_memo);

template <class NN, class MakeMemo>
PlanResult run_rrt(const PlanRequest& request, const RrtParams& params, MakeMemo&& make_memo) {
  if (request.constraints.point_mass) return run_rrt_pm<NN>(request, params, make_memo);
  const SolveSetup setup(request, params);  // its clock starts before the space is built: set-up counts
  const PlanningSpace& space = setup.space;
  auto memo = make_memo(space);
  using Memo = decltype(memo);
  SearchCounters c;
  SearchTree<NN, Memo> tree(space, params.time_weight, false, memo, c);

  PlanResult result;
  auto finish = [&](PlanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.tree_nodes = tree.alive_count();
    fill_search_stats(result, c, memo);
    setup.conclude(result);
    return result;
  };

  if (auto bad = setup.start_invalid()) return finish(PlanStatus::Failed, *bad);
  // Room for every node the iteration limit allows (capped; search_tree.hpp, reserve).
  tree.reserve(static_cast<std::size_t>(std::min<long long>(setup.limits.max_iterations + 2, 1 << 21)));
  tree.add_root(setup.problem.initial);
  std::mt19937_64 rng(request.seed);

  // The goal leaf after node n (reached from prev): n itself when it arrives as the goal asks, a
  // waiting node added after it where the goal asks for a stop (when that motion is valid), else none.
  auto leaf_after = [&](std::uint32_t n, const StateXYT& prev) -> std::optional<std::uint32_t> {
    const auto e = space.goal_ending(prev, tree.real(n));
    if (!e) return std::nullopt;
    if (!e->wait) return n;
    return tree.extend_exact(n, *e->wait);
  };
  std::optional<std::uint32_t> goal_leaf;
  if (space.start_arrives()) goal_leaf = 0;
  for (long long it = 0; !goal_leaf && it < setup.limits.max_iterations; ++it) {
    if (setup.clock.poll()) break;
    ++result.iterations;
    const StateXYT sample = unit_uniform(rng) < params.goal_bias ? space.sample_goal(rng) : space.sample_uniform(rng);
    const auto near = tree.nearest(sample);
    // Optionally verify a skipped motion before building on it: a bad one then costs a few nodes,
    // not a whole subtree found bad at the goal.
    if (!near || !tree.ready_to_extend(*near)) continue;
    const StateXYT target = steer(tree.state(*near), sample, setup.steer);
    const auto added = tree.extend(*near, sample, target);
    if (!added) continue;
    std::optional<std::uint32_t> leaf = leaf_after(*added, tree.real(*near));
    if (!leaf) {
      if (auto g = goal_connection(space, target, setup.steer)) {
        ++c.connect_attempts;
        if (const auto n = tree.extend_exact(*added, *g)) leaf = leaf_after(*n, target);
      }
    }
    if (leaf && tree.verify_branch(*leaf)) goal_leaf = leaf;
  }
  if (!goal_leaf) return finish(PlanStatus::Failed, setup.clock.failure());
  tree.append_branch(*goal_leaf, result.path);
  return finish(PlanStatus::Solved, "");
}

/// The same loop with the point-mass model (Constraints::point_mass; planner/pm_steering.hpp): each
/// extension from the nearest node aims at the sample with one constant acceleration over the
/// sample's time (pm_aim) and takes up to max_steps steps of it, each a tree node (a node per time
/// step, so that every edge is one step of constant input); after each extension a goal connection
/// (pm_goal_connection) is tried from its last node. The memo works as in run_rrt, per step. A path
/// ends at its first state in a goal (pm_in_goal); result.velocity holds the states' velocities.
template <class NN, class MakeMemo>
PlanResult run_rrt_pm(const PlanRequest& request, const RrtParams& params, MakeMemo&& make_memo) {
  const SolveSetup setup(request, params);
  const PlanningSpace& space = setup.space;
  auto memo = make_memo(space);
  using Memo = decltype(memo);
  SearchCounters c;
  SearchTree<NN, Memo> tree(space, params.time_weight, false, memo, c);
  const PmSteerParams pm = pm_steer_params_for(space, params.step, params.time_weight);

  PlanResult result;
  auto finish = [&](PlanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.tree_nodes = tree.alive_count();
    fill_search_stats(result, c, memo);
    setup.conclude(result);
    return result;
  };

  if (auto bad = setup.start_invalid()) return finish(PlanStatus::Failed, *bad);
  tree.reserve(static_cast<std::size_t>(std::min<long long>(setup.limits.max_iterations * pm.max_steps + 2, 1 << 21)));
  const PmState start{setup.problem.initial, initial_velocity_vector(setup.problem, space.scenario().dt)};
  tree.add_pm_root(start.s, start.v, setup.problem.initial_orientation.value_or(0.0));
  std::mt19937_64 rng(request.seed);
  const auto state_of = [&](std::uint32_t n) { return PmState{tree.real(n), tree.velocity(n)}; };

  std::optional<std::uint32_t> goal_leaf;
  if (pm_in_goal(space, start)) goal_leaf = 0;
  for (long long it = 0; !goal_leaf && it < setup.limits.max_iterations; ++it) {
    if (setup.clock.poll()) break;
    ++result.iterations;
    const StateXYT sample = unit_uniform(rng) < params.goal_bias ? space.sample_goal(rng) : space.sample_uniform(rng);
    const auto near = tree.nearest(sample);
    if (!near || !tree.ready_to_extend(*near)) continue;
    const PmState from = state_of(*near);
    const int horizon = std::max(1, static_cast<int>(std::round(sample.t - from.s.t)));
    const Vec2 a = pm_aim(from.s.xy(), from.v, sample.xy(), horizon, pm.max_accel);
    std::uint32_t last = *near;
    std::optional<std::uint32_t> leaf;
    for (int k = 0; k < std::min(horizon, pm.max_steps) && !leaf; ++k) {
      const PmState x = pm_step(state_of(last), a, pm);
      if (x.s.t > space.t_max()) break;
      const auto added = tree.extend_pm(last, sample, x.s, x.v, false);
      if (!added) break;
      last = *added;
      if (pm_in_goal(space, x)) leaf = last;
    }
    if (last == *near) continue;
    if (!leaf) {
      if (auto steps = pm_goal_connection(space, state_of(last), pm)) {
        ++c.connect_attempts;
        std::uint32_t at = last;
        bool ok = true;
        for (const PmState& x : *steps) {
          const auto added = tree.extend_pm(at, x.s, x.s, x.v, true);
          if (!added) {
            ok = false;
            break;
          }
          at = *added;
        }
        if (ok) leaf = at;
      }
    }
    if (leaf && tree.verify_branch(*leaf)) goal_leaf = leaf;
  }
  if (!goal_leaf) return finish(PlanStatus::Failed, setup.clock.failure());
  tree.append_branch(*goal_leaf, result.path);
  tree.append_branch_velocity(*goal_leaf, result.velocity);
  return finish(PlanStatus::Solved, "");
}

}  // namespace mortonplan::detail
