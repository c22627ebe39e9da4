// `st-connect` (include/mortonplan/planner/st_connect.hpp): bidirectional space-time RRT-Connect over
// two SearchTrees, any nearest index and any Morton store.
#include "mortonplan/planner/st_connect.hpp"

#include <chrono>
#include <cmath>
#include <random>
#include <string>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/planner/detail/nn_dispatch.hpp"
#include "mortonplan/planner/detail/pm_search.hpp"
#include "mortonplan/planner/detail/search_tree.hpp"
#include "mortonplan/planner/detail/solve_setup.hpp"
#include "mortonplan/planner/memo_policy.hpp"
#include "mortonplan/planner/morton_params.hpp"
#include "mortonplan/planner/rrt.hpp"

namespace mortonplan {
namespace detail {
namespace {

template <class NN, class MakeMemo>
PlanResult run_st_connect(const PlanRequest& request, const RrtParams& params, MakeMemo&& make_memo) {
  const SolveSetup setup(request, params);
  const PlanningSpace& space = setup.space;
  auto memo = make_memo(space);
  using Memo = decltype(memo);
  if (request.constraints.point_mass)  // planner/detail/pm_search.hpp
    return PmBidirectionalSearch<NN, Memo>(request, params, setup, memo).solve(std::nullopt, [&](std::mt19937_64& rng) {
      return space.sample_uniform(rng);
    });
  SearchCounters c;
  SearchTree<NN, Memo> forward(space, params.time_weight, false, memo, c);
  SearchTree<NN, Memo> backward(space, params.time_weight, true, memo, c);

  PlanResult result;
  auto finish = [&](PlanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.tree_nodes = forward.alive_count() + backward.alive_count();
    fill_search_stats(result, c, memo);
    setup.conclude(result);
    return result;
  };

  const StateXYT root = setup.problem.initial;
  if (auto bad = setup.start_invalid()) return finish(PlanStatus::Failed, *bad);
  if (space.start_arrives()) {
    result.path = {root};
    return finish(PlanStatus::Solved, "");
  }
  forward.add_root(root);
  std::mt19937_64 rng(request.seed);
  if (auto g = sample_goal_root(space, rng, 64)) backward.add_root(*g);

  // Greedily connects tree `b` to the real state `target` (a node of the other tree): straight
  // steps from b's nearest node until it is reached (the last node then holds target exactly) or a
  // motion is invalid. A target that b's nearest node cannot reach in time or within the speed
  // limit is given up at once.
  const double step2 = params.step * params.step;
  SteerParams straight = setup.steer;  // a connection goes straight at its target
  straight.follow_lanes = false;
  auto connect = [&](SearchTree<NN, Memo>& b, const StateXYT& target) -> std::optional<std::uint32_t> {
    if (b.size() == 0) return std::nullopt;
    ++c.connect_attempts;
    const StateXYT goal = b.frame(target);
    auto n = b.nearest(goal);
    while (n) {
      // A connection can take many motions: the deadline is asked at each.
      if (setup.clock.poll() || !b.ready_to_extend(*n)) return std::nullopt;
      const StateXYT& from = b.state(*n);
      const double dt = goal.t - from.t;
      if (!(dt > 0.0)) return std::nullopt;
      if (!within_speed_limits(setup.steer, from, goal)) return std::nullopt;
      if (distance2_xyt(from, goal, params.time_weight) <= step2) return b.extend(*n, goal, goal, target);
      n = b.extend(*n, goal, steer(from, goal, straight));
    }
    return std::nullopt;
  };
  // Ends a path in its goal: as it is when it arrives as the goal asks, else with the wait where
  // the goal asks for a stop (when that motion is valid); false when neither works.
  auto end_in_goal = [&](Path& path) {
    if (path.size() < 2) return false;
    const auto e = space.goal_ending(path[path.size() - 2], path.back());
    if (!e) return false;
    if (e->wait) {
      if (setup.validator.motion_fault(path.back(), *e->wait)) return false;
      path.push_back(*e->wait);
    }
    return true;
  };
  auto join = [&](std::uint32_t forward_leaf, std::uint32_t backward_leaf) {
    Path path;
    forward.append_branch(forward_leaf, path);
    Path tail;
    backward.append_branch(backward_leaf, tail);
    // The two leaves hold the same state: the joined one keeps the exact copy of the other.
    path.insert(path.end(), tail.begin() + 1, tail.end());
    // The backward tree's roots are goal states; the goal may also ask how the path arrives there,
    // or to stop there: then a wait is appended (when valid).
    if (!end_in_goal(path)) return false;
    if (!forward.verify_branch(forward_leaf) || !backward.verify_branch(backward_leaf)) return false;
    result.path = std::move(path);
    return true;
  };

  for (long long it = 0; it < setup.limits.max_iterations; ++it) {
    if (setup.clock.poll()) break;
    ++result.iterations;
    if (backward.size() == 0 || unit_uniform(rng) < params.goal_bias)
      if (auto g = sample_goal_root(space, rng, 1)) backward.add_root(*g);
    const bool grow_forward = (it & 1) == 0 || backward.size() == 0;
    SearchTree<NN, Memo>& a = grow_forward ? forward : backward;
    SearchTree<NN, Memo>& b = grow_forward ? backward : forward;
    const StateXYT sample = a.frame(space.sample_uniform(rng));
    const auto near = a.nearest(sample);
    if (!near || !a.ready_to_extend(*near)) continue;
    const auto added = a.extend(*near, sample, steer(a.state(*near), sample, setup.steer, a.backward()));
    if (!added) continue;
    if (grow_forward && space.goal_ending(a.real(*near), a.real(*added))) {
      if (forward.verify_branch(*added)) {
        Path path;
        forward.append_branch(*added, path);
        if (!end_in_goal(path)) continue;
        result.path = std::move(path);
        return finish(PlanStatus::Solved, "");
      }
      continue;
    }
    const auto joined = connect(b, a.real(*added));
    if (!joined) continue;
    if (grow_forward ? join(*added, *joined) : join(*joined, *added)) return finish(PlanStatus::Solved, "");
  }
  return finish(PlanStatus::Failed, setup.clock.failure());
}

}  // namespace
}  // namespace detail

std::vector<ParamSpec> st_connect_params() {
  std::vector<ParamSpec> s = RrtParams::table().specs();
  for (const ParamSpec& m : MortonParams::table().specs()) s.push_back(m);
  return s;
}

PlanResult StConnectPlanner::solve(const PlanRequest& request) {
  const RrtParams rrt = RrtParams::from(request.params);
  const MortonParams mp = MortonParams::from(request.params);
  return detail::with_nn_index(rrt.nn, [&]<class NN>() {
    PlanResult r = detail::with_memo_policy(mp, request.seed, rrt.time_weight, [&](auto make_policy) {
      return detail::run_st_connect<NN>(request, rrt, make_policy);
    });
    detail::set_memo_geometry(r.stats, mp);
    return r;
  });
}

}  // namespace mortonplan
