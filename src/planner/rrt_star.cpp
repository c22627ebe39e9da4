// `rrt-star` (include/mortonplan/planner/rrt_star.hpp): space-time RRT* over any range-capable
// nearest index and any Morton store (for nearest-neighbour answers).
#include "mortonplan/planner/rrt_star.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/planner/detail/nn_dispatch.hpp"
#include "mortonplan/planner/detail/rewiring_tree.hpp"
#include "mortonplan/planner/detail/solve_setup.hpp"
#include "mortonplan/planner/memo_policy.hpp"
#include "mortonplan/planner/morton_params.hpp"
#include "mortonplan/planner/rrt.hpp"
#include "mortonplan/planner/steering.hpp"

namespace mortonplan {
namespace detail {
namespace {

template <class NN, class MakeMemo>
PlanResult run_rrt_star(const PlanRequest& request, const RrtParams& params, const RrtStarParams& star,
                        MakeMemo&& make_memo) {
  const SolveSetup setup(request, params);
  const PlanningSpace& space = setup.space;
  auto memo = make_memo(space);
  using Memo = decltype(memo);

  PlanResult result;
  SearchStats search;
  AnytimeStats anytime;
  RewiringTree<NN, Memo> tree(space, params.time_weight, false, star.rewire_factor, params.step, memo, search, anytime);
  std::vector<std::uint32_t> goal_nodes;
  std::optional<std::uint32_t> best;
  auto path_to = [&](std::uint32_t leaf) {
    Path p;
    tree.append_branch(leaf, p);
    return p;
  };
  auto finish = [&](PlanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.tree_nodes = tree.size();
    result.stats.search = search;
    if (!result.progress.empty()) result.stats.anytime = anytime;
    add_nn_memo_stats(result, search, memo);
    if (status == PlanStatus::Solved) result.path = path_to(*best);
    setup.conclude(result);
    return result;
  };

  const StateXYT root = setup.problem.initial;
  if (auto bad = setup.start_invalid()) return finish(PlanStatus::Failed, *bad);
  tree.add_root(root);
  AnytimeBest solutions(result, anytime, setup.clock);
  if (space.start_arrives()) {
    best = 0;
    solutions.offer(0.0, [] { return 0.0; });
    return finish(PlanStatus::Solved, "");
  }
  // Whether goal node g's path arrives as the goal asks: its last motion is the edge from its
  // current parent, which insertion chose and rewiring may change.
  auto arrives = [&](std::uint32_t g) {
    const std::uint32_t p = tree.parent(g);
    if (tree.parent(p) == TreeNode::kNoParent) return space.arrives(tree.real(p), tree.real(g));
    const StateXYT tail[3] = {tree.real(tree.parent(p)), tree.real(p), tree.real(g)};  // a wait needs the motion before
    return space.arrives(tail);
  };
  // The best goal node by cost (costs fall under rewiring) that arrives; a better one is an improvement.
  auto note_best = [&] {
    std::optional<std::uint32_t> b;
    for (const std::uint32_t g : goal_nodes)
      if ((!b || tree.cost(g) < tree.cost(*b)) && arrives(g)) b = g;
    if (b && solutions.offer(tree.cost(*b), [&] { return length_xy(path_to(*b)); })) best = b;
    if (best && !arrives(*best)) best = b;  // rewired away from an arrival the goal accepts
  };

  std::mt19937_64 rng(request.seed);
  for (long long it = 0; it < setup.limits.max_iterations; ++it) {
    // The deadline polled; once solved, the anytime budget read at every iteration.
    if (setup.clock.stop(best.has_value(), star.anytime_ms)) break;
    ++result.iterations;
    const StateXYT sample = unit_uniform(rng) < params.goal_bias ? space.sample_goal(rng) : space.sample_uniform(rng);
    const auto near = tree.nearest(sample);
    if (!near) continue;
    const StateXYT target = steer(tree.state(*near), sample, setup.steer);
    if (!tree.motion_ok(*near, target)) continue;
    const std::uint32_t added = tree.insert(*near, sample, target);
    if (setup.problem.goal_reached(target)) {  // note_best checks how it arrives
      goal_nodes.push_back(added);
    } else if (auto g = goal_connection(space, target, setup.steer)) {
      ++search.goal_attempts;
      if (tree.motion_ok(added, *g)) {
        const std::uint32_t reached = tree.insert(added, *g, *g);
        goal_nodes.push_back(reached);
        // Where the goal asks for a stop: the wait after it (note_best judges how each arrives).
        if (const auto w = space.stop_in_goal(tree.real(tree.parent(reached)), *g); w && tree.motion_ok(reached, *w))
          goal_nodes.push_back(tree.insert(reached, *w, *w));
      }
    }
    note_best();
    if (best && star.anytime_ms <= 0.0) break;
  }
  if (!best) return finish(PlanStatus::Failed, setup.clock.failure());
  return finish(PlanStatus::Solved, "");
}

}  // namespace
}  // namespace detail

const ParamTable<RrtStarParams>& RrtStarParams::table() {
  static const ParamTable<RrtStarParams> t = with_anytime_param(ParamTable<RrtStarParams>().real(
      "rewire-factor", &RrtStarParams::rewire_factor, 0.01, 100.0,
      "multiplies the rewiring radius bound of Karaman & Frazzoli (docs/planners.md)"));
  return t;
}

std::vector<ParamSpec> rrt_star_params() {
  std::vector<ParamSpec> s = RrtParams::table().specs();
  for (const ParamSpec& p : RrtStarParams::table().specs()) s.push_back(p);
  // Without a store by default: the store only answers nearest-neighbour queries here, which would
  // change RRT*'s tree (an answer may be a farther node) for little gain on small trees.
  for (ParamSpec m : MortonParams::table().specs()) {
    if (m.name == "store") m.default_value = "none";
    s.push_back(m);
  }
  return s;
}

PlanResult RrtStarPlanner::solve(const PlanRequest& request) {
  const RrtParams rrt = RrtParams::from(request.params);
  const RrtStarParams star = RrtStarParams::from(request.params);
  MortonParams mp = MortonParams::from(request.params);
  return detail::with_nn_index(rrt.nn, [&]<class NN>() {
    PlanResult r = detail::with_memo_policy(mp, request.seed, rrt.time_weight, [&](auto make_policy) {
      return detail::run_rrt_star<NN>(request, rrt, star, make_policy);
    });
    detail::set_memo_geometry(r.stats, mp);
    return r;
  });
}

}  // namespace mortonplan
