#pragma once
// The RRT loop shared by `rrt` and `rrt-morton`, templated on the nearest index and on a memo
// policy (NoMemo for the baseline, MortonMemo for Algorithm 1 of Luo & Suh), over the SearchTree
// that st-connect grows too. Internal.

#include <algorithm>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/memo/memo_store.hpp"
#include "mortonplan/nn/nearest_index.hpp"
#include "mortonplan/planner/detail/pm_search.hpp"
#include "mortonplan/planner/detail/search_tree.hpp"
#include "mortonplan/planner/detail/solve_setup.hpp"
#include "mortonplan/planner/memo_policy.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/planning_space.hpp"
#include "mortonplan/planner/pm_steering.hpp"
#include "mortonplan/planner/rrt.hpp"
#include "mortonplan/planner/steering.hpp"

namespace mortonplan::detail {

/// One forward-tree search of `rrt` and `rrt-morton`: its set-up (clock, space, limits), the memo
/// policy make_memo builds once the space is known, the counters, the tree and the result.
template <class NN, class Memo>
struct ForwardSearch {
  template <class MakeMemo>
  ForwardSearch(const PlanRequest& request, const RrtParams& params, MakeMemo& make_memo)
      : setup(request, params), memo(make_memo(setup.space)), tree(setup.space, params.time_weight, false, memo, c) {}
  /// The result with its status, message, tree size and statistics, re-validated (SolveSetup::conclude).
  PlanResult finish(PlanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.tree_nodes = tree.alive_count();
    fill_search_stats(result, c, memo);
    setup.conclude(result);
    return result;
  }
  /// The loop both forward searches run: until a goal leaf or a limit, a sample (draw_sample), the
  /// node to extend toward it (node_to_extend), and `grow(sample, node)`, which extends the tree and
  /// returns a goal leaf or nullopt; a leaf whose branch verifies ends it. `goal_leaf`: the start's
  /// own leaf when it already arrives. Returns the verified goal leaf, or nullopt.
  template <class Grow>
  std::optional<std::uint32_t> search(std::mt19937_64& rng, const RrtParams& params,
                                      std::optional<std::uint32_t> goal_leaf, Grow&& grow);

  const SolveSetup setup;  // first: its clock starts before the space is built, so set-up counts
  Memo memo;
  SearchCounters c;
  SearchTree<NN, Memo> tree;
  PlanResult result;
};

/// A sample of the space: of the goal with probability goal_bias, else uniform.
inline StateXYT draw_sample(const PlanningSpace& space, std::mt19937_64& rng, const RrtParams& params) {
  return unit_uniform(rng) < params.goal_bias ? space.sample_goal(rng) : space.sample_uniform(rng);
}

/// The node to extend toward `sample`: the nearest usable one, when the memo lets the search build
/// on it (a memo that verifies on extension checks a skipped motion first: a bad one then costs a few
/// nodes, not a whole subtree found bad at the goal); nullopt when there is none.
template <class NN, class Memo>
std::optional<std::uint32_t> node_to_extend(SearchTree<NN, Memo>& tree, const StateXYT& sample) {
  const auto near = tree.nearest(sample);
  if (!near || !tree.ready_to_extend(*near)) return std::nullopt;
  return near;
}

template <class NN, class Memo>
template <class Grow>
std::optional<std::uint32_t> ForwardSearch<NN, Memo>::search(std::mt19937_64& rng, const RrtParams& params,
                                                             std::optional<std::uint32_t> goal_leaf, Grow&& grow) {
  for (long long it = 0; !goal_leaf && it < setup.limits.max_iterations; ++it) {
    if (setup.clock.poll()) break;
    ++result.iterations;
    const StateXYT sample = draw_sample(setup.space, rng, params);
    const auto near = node_to_extend(tree, sample);
    if (!near) continue;
    const std::optional<std::uint32_t> leaf = grow(sample, *near);
    if (leaf && tree.verify_branch(*leaf)) goal_leaf = leaf;
  }
  return goal_leaf;
}

template <class MakeMemo>
using MemoOf = std::decay_t<decltype(std::declval<MakeMemo&>()(std::declval<const PlanningSpace&>()))>;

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
template <class NN, class Memo>
PlanResult rrt_loop(ForwardSearch<NN, Memo>& run, const PlanRequest& request, const RrtParams& params) {
  const PlanningSpace& space = run.setup.space;

  if (auto bad = run.setup.start_invalid()) return run.finish(PlanStatus::Failed, *bad);
  // Room for every node the iteration limit allows (capped; search_tree.hpp, reserve).
  run.tree.reserve(static_cast<std::size_t>(std::min<long long>(run.setup.limits.max_iterations + 2, 1 << 21)));
  run.tree.add_root(run.setup.problem.initial);
  std::mt19937_64 rng(request.seed);

  // The goal leaf after node n (reached from prev): n itself when it arrives as the goal asks, a
  // waiting node added after it where the goal asks for a stop (when that motion is valid), else none.
  auto leaf_after = [&](std::uint32_t n, const StateXYT& prev) -> std::optional<std::uint32_t> {
    const auto e = space.goal_ending(prev, run.tree.real(n));
    if (!e) return std::nullopt;
    if (!e->wait) return n;
    return run.tree.extend_exact(n, *e->wait);
  };
  const auto goal_leaf = run.search(rng, params, space.start_arrives() ? std::optional<std::uint32_t>(0) : std::nullopt,
                                    [&](const StateXYT& sample, std::uint32_t near) -> std::optional<std::uint32_t> {
                                      const StateXYT target = steer(run.tree.state(near), sample, run.setup.steer);
                                      const auto added = run.tree.extend(near, sample, target);
                                      if (!added) return std::nullopt;
                                      std::optional<std::uint32_t> leaf = leaf_after(*added, run.tree.real(near));
                                      if (!leaf) {
                                        if (auto g = goal_connection(space, target, run.setup.steer)) {
                                          ++run.c.connect_attempts;
                                          if (const auto n = run.tree.extend_exact(*added, *g))
                                            leaf = leaf_after(*n, target);
                                        }
                                      }
                                      return leaf;
                                    });
  if (!goal_leaf) return run.finish(PlanStatus::Failed, run.setup.clock.failure());
  run.tree.append_branch(*goal_leaf, run.result.path);
  return run.finish(PlanStatus::Solved, "");
}

/// The same loop with the point-mass model (Constraints::point_mass; planner/pm_steering.hpp): each
/// extension from the nearest node aims at the sample with one constant acceleration over the
/// sample's time (pm_aim) and takes up to max_steps steps of it, each a tree node (a node per time
/// step, so that every edge is one step of constant input); after each extension a goal connection
/// (pm_goal_connection) is tried from its last node. The memo works as in run_rrt, per step. A path
/// ends at its first state in a goal (pm_in_goal); result.velocity holds the states' velocities.
template <class NN, class Memo>
PlanResult rrt_pm_loop(ForwardSearch<NN, Memo>& run, const PlanRequest& request, const RrtParams& params) {
  const PlanningSpace& space = run.setup.space;
  const PmSteerParams pm = pm_steer_params_for(space, params.step, params.time_weight);

  if (auto bad = run.setup.start_invalid()) return run.finish(PlanStatus::Failed, *bad);
  run.tree.reserve(
      static_cast<std::size_t>(std::min<long long>(run.setup.limits.max_iterations * pm.max_steps + 2, 1 << 21)));
  const PmState start{run.setup.problem.initial, initial_velocity_vector(run.setup.problem, space.scenario().dt)};
  run.tree.add_pm_root(start.s, start.v, run.setup.problem.initial_orientation.value_or(0.0));
  std::mt19937_64 rng(request.seed);

  const auto goal_leaf =
      run.search(rng, params, pm_in_goal(space, start) ? std::optional<std::uint32_t>(0) : std::nullopt,
                 [&](const StateXYT& sample, std::uint32_t near) -> std::optional<std::uint32_t> {
                   const PmGrowth g = pm_grow(run.tree, near, sample, pm, space);
                   if (g.last == near || g.goal_leaf) return g.goal_leaf;
                   const auto steps = pm_goal_connection(space, run.tree.pm_state(g.last), pm);
                   if (!steps) return std::nullopt;
                   ++run.c.connect_attempts;
                   return run.tree.extend_pm_chain(g.last, *steps);
                 });
  if (!goal_leaf) return run.finish(PlanStatus::Failed, run.setup.clock.failure());
  run.tree.append_branch(*goal_leaf, run.result.path);
  run.tree.append_branch_velocity(*goal_leaf, run.result.velocity);
  return run.finish(PlanStatus::Solved, "");
}

/// The forward search of `rrt` and `rrt-morton`: rrt_pm_loop under Constraints::point_mass, else rrt_loop.
template <class NN, class MakeMemo>
PlanResult run_rrt(const PlanRequest& request, const RrtParams& params, MakeMemo&& make_memo) {
  ForwardSearch<NN, MemoOf<MakeMemo>> run(request, params, make_memo);
  return request.constraints.point_mass ? rrt_pm_loop(run, request, params) : rrt_loop(run, request, params);
}

}  // namespace mortonplan::detail
