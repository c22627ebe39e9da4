#pragma once
// The RRT loop shared by `rrt` and `rrt-morton`, templated on the nearest index and on a memo
// policy (NoMemo for the baseline, MortonMemo for Algorithm 1 of Luo & Suh). Internal.

#include <algorithm>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/memo/memo_store.hpp"
#include "mortonplan/nn/nearest_index.hpp"
#include "mortonplan/planner/detail/solve_setup.hpp"
#include "mortonplan/planner/memo_policy.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/planning_space.hpp"
#include "mortonplan/planner/rrt.hpp"
#include "mortonplan/planner/steering.hpp"

namespace mortonplan::detail {

/// Runs RRT. With a memo policy: a memo nearest-neighbour hit that precedes the sample in time
/// replaces the kd-tree query; a NO_COLLISION cell skips the exact collision check (the static
/// checks still run; the motion is marked unverified); when a goal is reached every unverified
/// motion of the path is checked exactly, and a bad one removes that node's subtree, marks its
/// cell COLLISION and the search goes on (with verify_on_extend, an unverified branch is verified
/// the first time the search extends it). These deferred checks are counted as final_checks.
/// A returned path has always passed validate_path. The limits (time-limit, max-iterations) are the
/// request's common parameters. make_memo(const PlanningSpace&) builds the memo policy once the
/// space is known; the policy adds its own statistics (add_stats).
template <class NN, class MakeMemo>
PlanResult run_rrt(const PlanRequest& request, const RrtParams& params, MakeMemo&& make_memo) {
  const CommonParams limits = CommonParams::from(request.params);
  const SolveClock clock(limits, request.deadline);  // before the space is built: set-up counts toward time_ms
  const PlanningSpace space(request, clock.deadline());
  const MotionValidator& validator = space.validator();
  const PlanningProblem& problem = space.problem();
  const SteerParams steer_params = steer_params_for(space, params.step, params.time_weight);
  auto memo = make_memo(space);
  using Memo = decltype(memo);

  PlanResult result;
  std::size_t nn_queries = 0, memo_nn_hits = 0, motion_checks = 0, skipped_checks = 0, kinematic_rejects = 0,
              collision_rejects = 0, goal_attempts = 0, final_checks = 0, final_failures = 0, removed_nodes = 0;
  auto finish = [&](PlanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.stats.search = SearchStats{nn_queries + memo_nn_hits, nn_queries,        motion_checks,
                                      kinematic_rejects,         collision_rejects, goal_attempts};
    if constexpr (Memo::enabled) {
      MemoSearchStats m;
      m.memo_nn_hits = memo_nn_hits;
      m.collision_memo_hits = skipped_checks;
      m.final_checks = final_checks;
      m.final_check_failures = final_failures;
      m.removed_nodes = removed_nodes;
      result.stats.memo = m;
      memo.add_stats(result.stats);
    }
    result.time_ms = clock.elapsed_ms();
    return result;
  };

  const StateXYT root = problem.initial;
  if (auto v = validator.check_state(root)) return finish(PlanStatus::Failed, "start state invalid: " + v->detail);

  std::vector<TreeNode> nodes;
  // Per node: 1 = motion from the parent checked exactly, 0 = skipped by the collision memo,
  // 2 = removed with its subtree after a failed final check.
  std::vector<unsigned char> verified;
  std::vector<unsigned char> alive;
  // 1 when every motion from the root to the node is known to be checked (a fast stop for
  // verify_branch; a 0 may be stale after a later verification, which only costs a longer walk).
  std::vector<unsigned char> chain_ok;
  std::vector<std::uint32_t> branch;  // scratch for verify_branch
  nodes.push_back({root, TreeNode::kNoParent});
  verified.push_back(1);
  alive.push_back(1);
  chain_ok.push_back(1);
  // Let the kd-tree cut time about as often as space: map [t0, t_max] onto the box's extent.
  const Vec2 extent = space.sampling_box().size();
  NN index(params.time_weight, std::max(extent.x, extent.y) / (space.t_max() - space.t0()));
  watch_deadline(index, space);
  // Room for every node the iteration limit allows (capped): growing these vectors copies them into
  // fresh memory at once, which costs milliseconds of page faults in large trees and would overrun
  // the deadline; reserved pages are faulted in one by one.
  const auto room = static_cast<std::size_t>(std::min<long long>(limits.max_iterations + 2, 1 << 21));
  nodes.reserve(room);
  verified.reserve(room);
  alive.reserve(room);
  chain_ok.reserve(room);
  if constexpr (requires { index.reserve(room); }) index.reserve(room);
  index.add(root);
  // Nodes [0, indexed) are in the kd-tree. With a memo they get there lazily, just before a query
  // needs them: when the memo answers most queries, most insertions are never paid for.
  std::size_t indexed = 1;
  auto flush_index = [&] {
    for (; indexed < nodes.size(); ++indexed) {
      index.add(nodes[indexed].state);
      if (verified[indexed] == 2) index.remove(static_cast<std::uint32_t>(indexed));
    }
  };
  std::mt19937_64 rng(request.seed);

  auto exact = [&](std::uint32_t parent, const StateXYT& to) {
    ++motion_checks;
    auto v = validator.motion_fault(nodes[parent].state, to);
    if (v) ++(*v == ViolationKind::Collision ? collision_rejects : kinematic_rejects);
    return !v;
  };
  auto exact_collision = [&](std::uint32_t parent, const StateXYT& to) {
    ++motion_checks;
    const bool free = validator.collision().motion_free(nodes[parent].state, to);
    if (!free) ++collision_rejects;
    return free;
  };
  auto add_node = [&](std::uint32_t parent, const StateXYT& to, bool checked) {
    nodes.push_back({to, parent});
    verified.push_back(checked ? 1 : 0);
    alive.push_back(1);
    chain_ok.push_back(checked && chain_ok[parent] ? 1 : 0);
    if constexpr (!Memo::enabled) flush_index();  // the baseline indexes every node at once
    return static_cast<std::uint32_t>(nodes.size() - 1);
  };
  // Checks the unverified motions from the root to `leaf`; on a bad one removes its subtree
  // (children have larger indices than parents, so one forward pass finds it).
  auto verify_branch = [&](std::uint32_t leaf) {
    if constexpr (!Memo::enabled) return true;  // every motion was checked when it was added
    branch.clear();
    for (std::uint32_t i = leaf; !chain_ok[i]; i = nodes[i].parent) branch.push_back(i);
    for (auto it = branch.rbegin(); it != branch.rend(); ++it) {
      const std::uint32_t i = *it;
      // An unverified motion already passed the static checks when it was added: only the
      // collision check was deferred.
      const bool ok = verified[i] || (++final_checks, exact_collision(nodes[i].parent, nodes[i].state));
      if (ok) {
        verified[i] = 1;
        chain_ok[i] = chain_ok[nodes[i].parent];
        continue;
      }
      ++final_failures;
      memo.mark_collision(nodes[i].state);
      alive[i] = 0;
      for (std::size_t j = i + 1; j < nodes.size(); ++j)
        if (alive[j] && !alive[nodes[j].parent]) alive[j] = 0;
      for (std::size_t j = i; j < nodes.size(); ++j)
        if (!alive[j] && verified[j] != 2) {
          if (j < indexed) index.remove(static_cast<std::uint32_t>(j));
          verified[j] = 2;
          ++removed_nodes;
        }
      return false;
    }
    return true;
  };

  std::optional<std::uint32_t> goal_leaf;
  if (space.start_arrives()) goal_leaf = 0;
  for (long long it = 0; !goal_leaf && it < limits.max_iterations; ++it) {
    if (clock.poll()) break;
    ++result.iterations;
    const StateXYT sample = unit_uniform(rng) < params.goal_bias ? space.sample_goal(rng) : space.sample_uniform(rng);
    std::uint32_t near;
    // The memo's candidates are scored by distance; dead or not-earlier nodes are unusable.
    auto score = [&](std::uint32_t n) {
      return n < nodes.size() && alive[n] && nodes[n].state.t < sample.t
                 ? distance2_xyt(nodes[n].state, sample, params.time_weight)
                 : std::numeric_limits<double>::infinity();
    };
    const auto hit = memo.nearest(sample, score);
    if (hit) {
      near = *hit;
      ++memo_nn_hits;
    } else {
      ++nn_queries;
      flush_index();  // (a no-op for the baseline)
      const auto found = index.nearest_before(sample);
      if (!found) continue;
      near = found->index;
    }
    // Optionally verify a skipped motion before building on it: a bad one then costs a few nodes,
    // not a whole subtree found bad at the goal.
    if (memo.verify_on_extend() && !verified[near] && !verify_branch(near)) continue;
    const StateXYT target = steer(nodes[near].state, sample, steer_params);
    bool checked = true;
    if (memo.collision(target) == CollisionState::NoCollision) {
      // The memo answers for collisions only: the cheap static constraints (forward time, speed,
      // bounds, road keeping) are still checked, exactly.
      if (validator.kinematic_fault(nodes[near].state, target)) {
        ++kinematic_rejects;
        continue;
      }
      ++skipped_checks;
      checked = false;
    } else if (!exact(near, target)) {
      memo.record_collision(target);
      continue;
    }
    const std::uint32_t added = add_node(near, target, checked);
    memo.record_node(sample, target, added);
    std::optional<std::uint32_t> leaf;
    // The goal leaf after node n (reached from prev): n itself when it arrives as the goal asks, a
    // waiting node added after it where the goal asks for a stop (when that motion is valid), else none.
    auto leaf_after = [&](std::uint32_t n, const StateXYT& prev) -> std::optional<std::uint32_t> {
      const auto e = space.goal_ending(prev, nodes[n].state);
      if (!e) return std::nullopt;
      if (!e->wait) return n;
      if (!exact(n, *e->wait)) return std::nullopt;
      return add_node(n, *e->wait, true);
    };
    if (auto l = leaf_after(added, nodes[near].state)) {
      leaf = l;
    } else if (auto g = goal_connection(space, target, steer_params)) {
      ++goal_attempts;
      if (exact(added, *g)) leaf = leaf_after(add_node(added, *g, true), target);
    }
    if (leaf && verify_branch(*leaf)) goal_leaf = leaf;
  }
  result.tree_nodes = nodes.size() - removed_nodes;
  if (!goal_leaf) {
    return finish(PlanStatus::Failed, clock.failure());
  }
  result.path = extract_path(nodes, *goal_leaf);
  const ValidationReport report = validate_path(validator, problem, result.path);
  if (!report.valid) {
    // Cannot happen unless planner and validator disagree; never return an invalid path.
    result.path.clear();
    return finish(PlanStatus::Failed, "internal error: planned path failed validation: " + report.reason);
  }
  return finish(PlanStatus::Solved, "");
}

}  // namespace mortonplan::detail
