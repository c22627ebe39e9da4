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
PlanResult run_rrt(const PlanRequest& request, const RrtParams& params, MakeMemo&& make_memo) {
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

}  // namespace mortonplan::detail
