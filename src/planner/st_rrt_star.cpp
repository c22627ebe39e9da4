// `st-rrt-star` (include/mortonplan/planner/st_rrt_star.hpp): two RewiringTrees, greedy connection,
// conditional sampling, anytime.
#include "mortonplan/planner/st_rrt_star.hpp"

#include <chrono>
#include <cmath>
#include <random>
#include <string>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/planner/detail/nn_dispatch.hpp"
#include "mortonplan/planner/detail/pm_search.hpp"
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

/// One solve of st-rrt-star: a forward tree from the start and a backward tree from sampled goal
/// states, joined by greedy connection; every join is kept, since rewiring lowers their costs.
template <class NN, class Memo>
class StRrtStarSolve {
 public:
  using Tree = RewiringTree<NN, Memo>;

  StRrtStarSolve(const PlanRequest& request, const RrtParams& params, const RrtStarParams& star,
                 const SolveSetup& setup, Memo& memo)
      : request_(request),
        params_(params),
        star_(star),
        setup_(setup),
        space_(setup.space),
        memo_(memo),
        forward_(space_, params.time_weight, false, star.rewire_factor, params.step, memo, search_, anytime_),
        backward_(space_, params.time_weight, true, star.rewire_factor, params.step, memo, search_, anytime_),
        solutions_(result_, anytime_, setup.clock),
        step2_(params.step * params.step),
        straight_(setup.steer) {
    straight_.follow_lanes = false;  // a connection goes straight at its target
  }

  PlanResult solve() {
    const StateXYT root = setup_.problem.initial;
    if (auto bad = setup_.start_invalid()) return finish(PlanStatus::Failed, *bad);
    forward_.add_root(root);
    if (space_.start_arrives()) {
      joins_.push_back({0, std::nullopt});
      best_ = 0;
      solutions_.offer(0.0, [] { return 0.0; });
      return finish(PlanStatus::Solved, "");
    }
    std::mt19937_64 rng(request_.seed);
    if (auto g = sample_goal_root(space_, rng, 64)) backward_.add_root(*g);

    for (long long it = 0; it < setup_.limits.max_iterations; ++it) {
      // The deadline polled; once solved, the anytime budget read at every iteration.
      if (setup_.clock.stop(best_.has_value(), star_.anytime_ms)) break;
      ++result_.iterations;
      if (backward_.size() == 0 || unit_uniform(rng) < params_.goal_bias)
        if (auto g = sample_goal_root(space_, rng, 1)) backward_.add_root(*g);
      const bool grow_forward = (it & 1) == 0 || backward_.size() == 0;
      Tree& a = grow_forward ? forward_ : backward_;
      Tree& b = grow_forward ? backward_ : forward_;
      const StateXYT sample = a.frame(sample_conditional(space_, rng, setup_.steer.max_speed));
      const auto near = a.nearest(sample);
      if (!near) continue;
      const StateXYT next = a.steer_to(*near, sample, setup_.steer);
      if (!a.motion_ok(*near, next)) continue;
      const std::uint32_t added = a.insert(*near, sample, next);
      if (grow_forward && setup_.problem.goal_reached(next)) {
        joins_.push_back({added, std::nullopt});
      } else if (const auto joined = connect(b, next)) {
        joins_.push_back(grow_forward ? Join{added, *joined} : Join{*joined, added});
      }
      note_best();
      if (best_ && star_.anytime_ms <= 0.0) break;
    }
    if (!best_) return finish(PlanStatus::Failed, setup_.clock.failure());
    return finish(PlanStatus::Solved, "");
  }

 private:
  /// A solution: a forward node and the backward node holding the same state (or none: the forward
  /// node lies in a goal).
  struct Join {
    std::uint32_t f;
    std::optional<std::uint32_t> b;
  };

  double join_cost(const Join& j) const { return forward_.cost(j.f) + (j.b ? backward_.cost(*j.b) : 0.0); }

  /// The last motion of a join's path: into the backward root at the end of j.b's branch (or, without
  /// j.b, into the forward leaf), from the node before it, which rewiring may change.
  std::optional<std::pair<StateXYT, StateXYT>> last_motion(const Join& j) const {
    if (!j.b) {  // the forward root itself when the start already lies in a goal: no motion at all
      if (forward_.parent(j.f) == TreeNode::kNoParent) return std::nullopt;
      return std::pair{forward_.real(forward_.parent(j.f)), forward_.real(j.f)};
    }
    std::uint32_t n = *j.b;
    if (backward_.parent(n) == TreeNode::kNoParent) {  // the joined state is the root itself
      if (forward_.parent(j.f) == TreeNode::kNoParent) return std::nullopt;
      return std::pair{forward_.real(forward_.parent(j.f)), backward_.real(n)};
    }
    while (backward_.parent(backward_.parent(n)) != TreeNode::kNoParent) n = backward_.parent(n);
    return std::pair{backward_.real(n), backward_.real(backward_.parent(n))};
  }

  /// The wait a join's path ends with where its goal asks for a stop and the path does not arrive
  /// otherwise (nullopt: no wait needed, or none possible).
  std::optional<StateXYT> stop_of(const Join& j) const {
    const auto m = last_motion(j);
    const auto e = m ? space_.goal_ending(m->first, m->second) : std::nullopt;
    if (!e || !e->wait || setup_.validator.motion_fault(m->second, *e->wait)) return std::nullopt;
    return e->wait;
  }

  /// Whether a join's path arrives as its goal asks (directly, or by stopping with a valid wait).
  bool arrives(const Join& j) const {
    const auto m = last_motion(j);
    const auto e = m ? space_.goal_ending(m->first, m->second) : std::nullopt;
    return e && (!e->wait || !setup_.validator.motion_fault(m->second, *e->wait));
  }

  Path path_of(const Join& j) const {
    Path p;
    forward_.append_branch(j.f, p);
    if (j.b) {
      Path tail;
      backward_.append_branch(*j.b, tail);
      p.insert(p.end(), tail.begin() + 1, tail.end());  // the joined state once
    }
    if (const auto w = stop_of(j)) p.push_back(*w);
    return p;
  }

  PlanResult finish(PlanStatus status, std::string message) {
    result_.status = status;
    result_.message = std::move(message);
    result_.tree_nodes = forward_.size() + backward_.size();
    result_.stats.search = search_;
    if (!result_.progress.empty()) result_.stats.anytime = anytime_;
    add_nn_memo_stats(result_, search_, memo_);
    if (status == PlanStatus::Solved) result_.path = path_of(joins_[*best_]);
    setup_.conclude(result_);
    return std::move(result_);  // the solve ends here
  }

  /// The best connection by cost (costs fall under rewiring); a better one is an improvement.
  void note_best() {
    std::optional<std::size_t> b;
    for (std::size_t i = 0; i < joins_.size(); ++i)
      if ((!b || join_cost(joins_[i]) < join_cost(joins_[*b])) && arrives(joins_[i])) b = i;
    if (b && solutions_.offer(join_cost(joins_[*b]), [&] { return length_xy(path_of(joins_[*b])); })) best_ = b;
    if (best_ && !arrives(joins_[*best_])) best_ = b;  // rewired away from an arrival the goal accepts
  }

  /// Greedily connects tree b to the real state `target` of the other tree: steps along the straight
  /// segment from b's nearest node, each inserted with rewiring, until target is reached exactly or a
  /// motion is invalid; a target b's nearest node cannot reach at all is given up at once.
  std::optional<std::uint32_t> connect(Tree& b, const StateXYT& target) {
    if (b.size() == 0) return std::nullopt;
    ++search_.goal_attempts;
    const StateXYT goal = b.frame(target);
    auto n = b.nearest(goal);
    while (n) {
      if (setup_.clock.poll()) return std::nullopt;  // a connection can take many motions
      const StateXYT& from = b.state(*n);
      const double dt = goal.t - from.t;
      if (!(dt > 0.0)) return std::nullopt;
      if (!within_speed_limits(setup_.steer, from, goal)) return std::nullopt;
      const bool last = distance2_xyt(from, goal, params_.time_weight) <= step2_;
      const StateXYT next = last ? target : b.steer_to(*n, goal, straight_);
      if (!b.motion_ok(*n, next)) return std::nullopt;
      const std::uint32_t added = b.insert(*n, goal, next);
      if (last) return added;
      n = added;
    }
    return std::nullopt;
  }

  const PlanRequest& request_;
  const RrtParams& params_;
  const RrtStarParams& star_;
  const SolveSetup& setup_;
  const PlanningSpace& space_;
  Memo& memo_;
  PlanResult result_;
  SearchStats search_;
  AnytimeStats anytime_;
  Tree forward_, backward_;
  std::vector<Join> joins_;
  std::optional<std::size_t> best_;  ///< into joins_
  AnytimeBest solutions_;
  const double step2_;
  SteerParams straight_;
};

template <class NN, class MakeMemo>
PlanResult run_st_rrt_star(const PlanRequest& request, const RrtParams& params, const RrtStarParams& star,
                           MakeMemo&& make_memo) {
  const SolveSetup setup(request, params);
  auto memo = make_memo(setup.space);
  if (request.constraints.point_mass)  // planner/detail/pm_search.hpp
    return PmBidirectionalSearch<NN, decltype(memo)>(request, params, setup, memo)
        .solve(star.anytime_ms,
               [&](std::mt19937_64& rng) { return sample_conditional(setup.space, rng, setup.steer.max_speed); });
  return StRrtStarSolve<NN, decltype(memo)>(request, params, star, setup, memo).solve();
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
