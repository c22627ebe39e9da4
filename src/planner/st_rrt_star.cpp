// `st-rrt-star` (include/mortonplan/planner/st_rrt_star.hpp): two RewiringTrees, greedy connection,
// conditional sampling, anytime.
#include "mortonplan/planner/st_rrt_star.hpp"

#include <chrono>
#include <cmath>
#include <random>
#include <string>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/planner/detail/nn_dispatch.hpp"
#include "mortonplan/planner/detail/rewiring_tree.hpp"
#include "mortonplan/planner/detail/solve_setup.hpp"
#include "mortonplan/planner/memo_policy.hpp"
#include "mortonplan/planner/morton_params.hpp"
#include "mortonplan/planner/rrt.hpp"
#include "mortonplan/planner/rrt_star.hpp"
#include "mortonplan/planner/steering.hpp"

namespace mortonplan {
namespace detail {
namespace {

/// Conditional sampling: with a speed limit vmax, a uniform state that the start can reach
/// (|xy - start| <= vmax (t - t0)) and that can reach some goal region before its interval ends
/// (|xy - nearest goal point| <= vmax (min(t_hi, t_max) - t)), by rejection (up to 32 tries, then
/// the last uniform sample). Without a speed limit every state qualifies.
StateXYT sample_conditional(const PlanningSpace& space, std::mt19937_64& rng, double vmax) {
  StateXYT s = space.sample_uniform(rng);
  if (vmax <= 0.0) return s;
  const StateXYT& start = space.problem().initial;
  const auto& goals = space.problem().goals;
  for (int attempt = 0; attempt < 32; ++attempt, s = space.sample_uniform(rng)) {
    if (std::hypot(s.x - start.x, s.y - start.y) > vmax * (s.t - start.t)) continue;
    for (std::size_t g = 0; g < goals.size(); ++g) {
      const double t_end = std::min(goals[g].time.hi, space.t_max());
      if (t_end < s.t) continue;
      const Vec2 p = space.goal_target(g, s.xy());
      if (std::hypot(p.x - s.x, p.y - s.y) <= vmax * (t_end - s.t)) return s;
    }
  }
  return s;
}

template <class NN, class MakeMemo>
PlanResult run_st_rrt_star(const PlanRequest& request, const RrtParams& params, const RrtStarParams& star,
                           MakeMemo&& make_memo) {
  const SolveSetup setup(request, params);
  const PlanningSpace& space = setup.space;
  auto memo = make_memo(space);
  using Memo = decltype(memo);
  using Tree = RewiringTree<NN, Memo>;

  PlanResult result;
  SearchStats search;
  AnytimeStats anytime;
  Tree forward(space, params.time_weight, false, star.rewire_factor, params.step, memo, search, anytime);
  Tree backward(space, params.time_weight, true, star.rewire_factor, params.step, memo, search, anytime);
  /// A solution: a forward node and the backward node holding the same state (or none: the forward
  /// node lies in a goal).
  struct Join {
    std::uint32_t f;
    std::optional<std::uint32_t> b;
  };
  std::vector<Join> joins;
  std::optional<std::size_t> best;  // into joins
  auto join_cost = [&](const Join& j) { return forward.cost(j.f) + (j.b ? backward.cost(*j.b) : 0.0); };

  // The last motion of a join's path: into the backward root at the end of j.b's branch (or, without
  // j.b, into the forward leaf), from the node before it, which rewiring may change.
  auto last_motion = [&](const Join& j) -> std::optional<std::pair<StateXYT, StateXYT>> {
    if (!j.b) {  // the forward root itself when the start already lies in a goal: no motion at all
      if (forward.parent(j.f) == TreeNode::kNoParent) return std::nullopt;
      return std::pair{forward.real(forward.parent(j.f)), forward.real(j.f)};
    }
    std::uint32_t n = *j.b;
    if (backward.parent(n) == TreeNode::kNoParent) {  // the joined state is the root itself
      if (forward.parent(j.f) == TreeNode::kNoParent) return std::nullopt;
      return std::pair{forward.real(forward.parent(j.f)), backward.real(n)};
    }
    while (backward.parent(backward.parent(n)) != TreeNode::kNoParent) n = backward.parent(n);
    return std::pair{backward.real(n), backward.real(backward.parent(n))};
  };
  // The wait a join's path ends with where its goal asks for a stop and the path does not arrive
  // otherwise (nullopt: no wait needed, or none possible).
  auto stop_of = [&](const Join& j) -> std::optional<StateXYT> {
    const auto m = last_motion(j);
    const auto e = m ? space.goal_ending(m->first, m->second) : std::nullopt;
    if (!e || !e->wait || setup.validator.motion_fault(m->second, *e->wait)) return std::nullopt;
    return e->wait;
  };
  // Whether a join's path arrives as its goal asks (directly, or by stopping with a valid wait).
  auto arrives = [&](const Join& j) {
    const auto m = last_motion(j);
    const auto e = m ? space.goal_ending(m->first, m->second) : std::nullopt;
    return e && (!e->wait || !setup.validator.motion_fault(m->second, *e->wait));
  };
  auto path_of = [&](const Join& j) {
    Path p;
    forward.append_branch(j.f, p);
    if (j.b) {
      Path tail;
      backward.append_branch(*j.b, tail);
      p.insert(p.end(), tail.begin() + 1, tail.end());  // the joined state once
    }
    if (const auto w = stop_of(j)) p.push_back(*w);
    return p;
  };
  auto finish = [&](PlanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.tree_nodes = forward.size() + backward.size();
    result.stats.search = search;
    if (!result.progress.empty()) result.stats.anytime = anytime;
    add_nn_memo_stats(result, search, memo);
    if (status == PlanStatus::Solved) result.path = path_of(joins[*best]);
    setup.conclude(result);
    return result;
  };

  const StateXYT root = setup.problem.initial;
  if (auto bad = setup.start_invalid()) return finish(PlanStatus::Failed, *bad);
  forward.add_root(root);
  AnytimeBest solutions(result, anytime, setup.clock);
  if (space.start_arrives()) {
    joins.push_back({0, std::nullopt});
    best = 0;
    solutions.offer(0.0, [] { return 0.0; });
    return finish(PlanStatus::Solved, "");
  }
  std::mt19937_64 rng(request.seed);
  if (auto g = sample_goal_root(space, rng, 64)) backward.add_root(*g);

  // The best connection by cost (costs fall under rewiring); a better one is an improvement.
  auto note_best = [&] {
    std::optional<std::size_t> b;
    for (std::size_t i = 0; i < joins.size(); ++i)
      if ((!b || join_cost(joins[i]) < join_cost(joins[*b])) && arrives(joins[i])) b = i;
    if (b && solutions.offer(join_cost(joins[*b]), [&] { return length_xy(path_of(joins[*b])); })) best = b;
    if (best && !arrives(joins[*best])) best = b;  // rewired away from an arrival the goal accepts
  };
  // Greedily connects tree b to the real state `target` of the other tree: steps along the straight
  // segment from b's nearest node, each inserted with rewiring, until target is reached exactly or a
  // motion is invalid; a target b's nearest node cannot reach at all is given up at once.
  const double step2 = params.step * params.step;
  SteerParams straight = setup.steer;  // a connection goes straight at its target
  straight.follow_lanes = false;
  auto connect = [&](Tree& b, const StateXYT& target) -> std::optional<std::uint32_t> {
    if (b.size() == 0) return std::nullopt;
    ++search.goal_attempts;
    const StateXYT goal = b.frame(target);
    auto n = b.nearest(goal);
    while (n) {
      if (setup.clock.poll()) return std::nullopt;  // a connection can take many motions
      const StateXYT& from = b.state(*n);
      const double dt = goal.t - from.t;
      if (!(dt > 0.0)) return std::nullopt;
      if (!within_speed_limits(setup.steer, from, goal)) return std::nullopt;
      const bool last = distance2_xyt(from, goal, params.time_weight) <= step2;
      const StateXYT next = last ? target : b.steer_to(*n, goal, straight);
      if (!b.motion_ok(*n, next)) return std::nullopt;
      const std::uint32_t added = b.insert(*n, goal, next);
      if (last) return added;
      n = added;
    }
    return std::nullopt;
  };

  for (long long it = 0; it < setup.limits.max_iterations; ++it) {
    // The deadline polled; once solved, the anytime budget read at every iteration.
    if (setup.clock.stop(best.has_value(), star.anytime_ms)) break;
    ++result.iterations;
    if (backward.size() == 0 || unit_uniform(rng) < params.goal_bias)
      if (auto g = sample_goal_root(space, rng, 1)) backward.add_root(*g);
    const bool grow_forward = (it & 1) == 0 || backward.size() == 0;
    Tree& a = grow_forward ? forward : backward;
    Tree& b = grow_forward ? backward : forward;
    const StateXYT sample = a.frame(sample_conditional(space, rng, setup.steer.max_speed));
    const auto near = a.nearest(sample);
    if (!near) continue;
    const StateXYT next = a.steer_to(*near, sample, setup.steer);
    if (!a.motion_ok(*near, next)) continue;
    const std::uint32_t added = a.insert(*near, sample, next);
    if (grow_forward && setup.problem.goal_reached(next)) {
      joins.push_back({added, std::nullopt});
    } else if (const auto joined = connect(b, next)) {
      joins.push_back(grow_forward ? Join{added, *joined} : Join{*joined, added});
    }
    note_best();
    if (best && star.anytime_ms <= 0.0) break;
  }
  if (!best) return finish(PlanStatus::Failed, setup.clock.failure());
  return finish(PlanStatus::Solved, "");
}

}  // namespace
}  // namespace detail

PlanResult StRrtStarPlanner::solve(const PlanRequest& request) {
  const RrtParams rrt = RrtParams::from(request.params);
  const RrtStarParams star = RrtStarParams::from(request.params);
  const MortonParams mp = MortonParams::from(request.params);
  return detail::with_nn_index(rrt.nn, [&]<class NN>() {
    PlanResult r = detail::with_memo_policy(mp, request.seed, rrt.time_weight, [&](auto make_policy) {
      return detail::run_st_rrt_star<NN>(request, rrt, star, make_policy);
    });
    detail::set_memo_geometry(r.stats, mp);
    return r;
  });
}

}  // namespace mortonplan
