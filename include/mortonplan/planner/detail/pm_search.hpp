#pragma once
// The searches with the point-mass vehicle model (Constraints::point_mass; planner/pm_steering.hpp)
// over SearchTrees: a tree's growth toward a sample in either time direction (rrt, rrt-morton and
// the bidirectional search), and the bidirectional search itself, which `st-connect` runs to its
// first solution and `st-rrt-star` runs as an anytime search. Internal.
//
// The bidirectional search: a forward tree from the start state with its velocity, a backward tree
// from goal states with sampled accepted velocities (pm_sample_goal_state), each node one time step of
// constant acceleration from its parent. Both trees grow toward uniform samples (the backward one in
// reversed time, pm_step_back); after each growth the new node is joined to the other tree by the
// exact two-piece connection (pm_bridge) to one node there: the first of the nearest and its
// parents whose connection keeps the dynamics, its steps checked exactly and added to the forward tree. The forward
// tree also tries a direct goal connection (pm_goal_connection) as rrt does. A joined path holds every step once; its
// steps that leave rest in the backward part are re-checked with the heading the path really has at
// rest there (a backward tree can only guess it). Anytime: each solution cheaper (length in the
// (x, y, w*t) metric) than the best so far is reported; after the first, samples, extensions,
// connections and goal roots that cannot lead to a cheaper one by an admissible bound (straight
// distances) are skipped. No rewiring: a point-mass node is a state with its velocity, which a new
// parent reaches only by a connection of two or more steps, not by one edge.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "mortonplan/core/vehicle.hpp"
#include "mortonplan/planner/detail/search_tree.hpp"
#include "mortonplan/planner/detail/solve_setup.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/planning_space.hpp"
#include "mortonplan/planner/pm_steering.hpp"
#include "mortonplan/planner/rrt.hpp"

namespace mortonplan::detail {

/// What pm_grow added: the last node (the node grown from when none), and the first node in a goal.
struct PmGrowth {
  std::uint32_t last;
  std::optional<std::uint32_t> goal_leaf;
};

/// Grows `tree` from node `near` toward the real state `sample`: one constant acceleration aimed at
/// the sample over the time between them (pm_aim; in a backward tree from the node's reversed
/// velocity, stepped back with pm_step_back), up to max_steps steps of it, each a node through
/// extend_pm (the memo may skip its collision query). Stops at an invalid step, at the ends of the
/// planning horizon (a backward node stays at least one step after the start), or in a forward tree
/// at its first state in a goal (pm_in_goal).
template <class NN, class Memo>
PmGrowth pm_grow(SearchTree<NN, Memo>& tree, std::uint32_t near, const StateXYT& sample, const PmSteerParams& pm,
                 const PlanningSpace& space) {
  const bool back = tree.backward();
  const PmState from = tree.pm_state(near);
  const double span = back ? from.s.t - sample.t : sample.t - from.s.t;
  const int horizon = std::max(1, static_cast<int>(std::round(span)));
  const Vec2 a = pm_aim(from.s.xy(), back ? -from.v : from.v, sample.xy(), horizon, pm.max_accel);
  PmGrowth g{near, std::nullopt};
  for (int k = 0; k < std::min(horizon, pm.max_steps) && !g.goal_leaf; ++k) {
    const PmState at = tree.pm_state(g.last);
    const PmState x = back ? pm_step_back(at, a, pm) : pm_step(at, a, pm);
    if (back ? x.s.t < space.t0() + 1.0 : x.s.t > space.t_max()) break;
    const auto added = tree.extend_pm(g.last, sample, x.s, x.v, false);
    if (!added) break;
    g.last = *added;
    if (!back && pm_in_goal(space, x)) g.goal_leaf = g.last;
  }
  return g;
}

/// The bidirectional point-mass search (the header's comment) of one solve.
template <class NN, class Memo>
class PmBidirectionalSearch {
 public:
  using Tree = SearchTree<NN, Memo>;
  /// How many nodes of the other tree a new node may try to join: the nearest, then its parents, until
  /// one's connection keeps the dynamics (only that one is checked step by step).
  static constexpr int kJoinTries = 4;

  /// `setup` and `memo` must outlive the search.
  PmBidirectionalSearch(const PlanRequest& request, const RrtParams& params, const SolveSetup& setup, Memo& memo)
      : request_(request),
        params_(params),
        setup_(setup),
        space_(setup.space),
        memo_(memo),
        pm_(pm_steer_params_for(space_, params.step, params.time_weight)),
        forward_(space_, params.time_weight, false, memo, c_),
        backward_(space_, params.time_weight, true, memo, c_),
        solutions_(result_, anytime_, setup.clock) {}

  /// Runs to the first solution (anytime_ms nullopt), or as an anytime search until the deadline or,
  /// once solved, anytime_ms [ms] since the start (<= 0: the first solution). `sample(rng)` draws the
  /// real states the trees grow toward.
  template <class Sampler>
  PlanResult solve(std::optional<double> anytime_ms, Sampler&& sample) {
    anytime_on_ = anytime_ms.has_value();
    if (auto bad = setup_.start_invalid()) return finish(PlanStatus::Failed, *bad);
    const auto room =
        static_cast<std::size_t>(std::min<long long>(setup_.limits.max_iterations * (pm_.max_steps + 1) + 2, 1 << 20));
    forward_.reserve(room);
    backward_.reserve(room);
    const PlanningProblem& problem = setup_.problem;
    const PmState start{problem.initial, initial_velocity_vector(problem, space_.scenario().dt)};
    forward_.add_pm_root(start.s, start.v, problem.initial_orientation.value_or(0.0));
    if (pm_in_goal(space_, start)) {
      offer(0, std::nullopt);
      return finish(PlanStatus::Solved, "");
    }
    std::mt19937_64 rng(request_.seed);
    add_goal_root(rng, 64);
    const double budget = anytime_ms.value_or(0.0);
    for (long long it = 0; it < setup_.limits.max_iterations; ++it) {
      if (anytime_on_ ? setup_.clock.stop(best_.has_value(), budget) : setup_.clock.poll()) break;
      ++result_.iterations;
      if (backward_.size() == 0 || unit_uniform(rng) < params_.goal_bias) add_goal_root(rng, 1);
      const bool grow_forward = (it & 1) == 0 || backward_.size() == 0;
      Tree& a = grow_forward ? forward_ : backward_;
      const StateXYT s = draw(rng, sample);
      const auto near = a.nearest(a.frame(s));
      if (!near || !a.ready_to_extend(*near) || pruned(a, *near)) continue;
      const PmGrowth g = pm_grow(a, *near, s, pm_, space_);
      if (g.last == *near) continue;
      if (g.goal_leaf) {
        offer(*g.goal_leaf, std::nullopt);
      } else if (grow_forward) {
        if (auto steps = pm_goal_connection(space_, forward_.pm_state(g.last), pm_)) {
          ++c_.connect_attempts;
          if (const auto leaf = forward_.extend_pm_chain(g.last, *steps)) offer(*leaf, std::nullopt);
        }
      }
      if (!done(budget) && a.alive(g.last)) join(grow_forward, g.last);  // an offer's repair may remove it
      if (done(budget)) break;
    }
    if (!best_) return finish(PlanStatus::Failed, setup_.clock.failure());
    return finish(PlanStatus::Solved, "");
  }

 private:
  struct Best {
    Path path;
    std::vector<Vec2> velocity;
    double cost = 0.0;
  };

  bool done(double budget) const { return best_ && (!anytime_on_ || budget <= 0.0); }

  /// An admissible bound of the cost from real state s to a goal: the straight (x, y, w*t) distance
  /// to the nearest goal point at the goal's earliest time after s.
  double to_goal_bound(const StateXYT& s) const {
    double best = std::numeric_limits<double>::infinity();
    const auto& goals = setup_.problem.goals;
    for (std::size_t g = 0; g < goals.size(); ++g) {
      const Vec2 d = space_.goal_target(g, s.xy()) - s.xy();
      const double dt = std::max(0.0, goals[g].time.lo - s.t);
      best = std::min(best, std::hypot(d.x, d.y, params_.time_weight * dt));
    }
    return best;
  }
  double from_start_bound(const StateXYT& s) const {
    return std::sqrt(distance2_xyt(setup_.problem.initial, s, params_.time_weight));
  }
  /// Whether no path through node n of tree t can be cheaper than the best so far.
  bool pruned(const Tree& t, std::uint32_t n) const {
    if (!best_) return false;
    const double bound = t.backward() ? from_start_bound(t.real(n)) : to_goal_bound(t.real(n));
    return t.cost(n) + bound >= best_->cost;
  }
  /// A sample from `sample`; once solved (anytime), one that could lie on a cheaper path, by
  /// rejection (up to 32 tries, then the last).
  template <class Sampler>
  StateXYT draw(std::mt19937_64& rng, Sampler& sample) const {
    StateXYT s = sample(rng);
    for (int i = 0; best_ && i < 32; ++i, s = sample(rng))
      if (from_start_bound(s) + to_goal_bound(s) < best_->cost) break;
    return s;
  }

  void add_goal_root(std::mt19937_64& rng, int attempts) {
    const auto g = pm_sample_goal_state(space_, rng, pm_, attempts);
    if (!g || (best_ && from_start_bound(g->s) >= best_->cost)) return;
    backward_.add_pm_root(g->s, g->v, pm_orientation(g->v));
  }

  /// Joins node n of the grown tree to the other tree (pm_bridge from the forward node to the
  /// backward one, its steps added to the forward tree): the first of the other tree's nearest node
  /// and its parents whose connection keeps the dynamics is tried, and only that one.
  void join(bool grown_forward, std::uint32_t n) {
    Tree& other = grown_forward ? backward_ : forward_;
    if (other.size() == 0) return;
    ++c_.connect_attempts;
    const StateXYT& at = (grown_forward ? forward_ : backward_).real(n);
    auto m = other.nearest(other.frame(at));
    for (int k = 0; m && k < kJoinTries; ++k) {
      if (setup_.clock.poll()) return;  // a connection takes many steps: the deadline is asked at each try
      const std::uint32_t f = grown_forward ? n : *m, b = grown_forward ? *m : n;
      const bool hopeless =
          best_ && forward_.cost(f) + backward_.cost(b) +
                           std::sqrt(distance2_xyt(forward_.real(f), backward_.real(b), params_.time_weight)) >=
                       best_->cost;
      if (other.ready_to_extend(*m) && !hopeless) {
        if (const auto steps = pm_bridge(forward_.pm_state(f), backward_.pm_state(b), pm_)) {
          // One connection per join, valid or not: each costs its steps' exact checks, and a failed
          // one's valid steps stay in the forward tree.
          if (const auto leaf = forward_.extend_pm_chain(f, *steps)) offer(*leaf, b);
          return;
        }
      }
      const std::uint32_t p = other.parent(*m);
      if (p == TreeNode::kNoParent) return;
      m = p;
    }
  }

  /// Offers the path through forward node f and, when given, backward node b holding the same state:
  /// its unverified steps are verified (the memo), steps from rest in the backward part re-checked
  /// with the path's own rest heading; kept when it is the first or cheaper than the best.
  void offer(std::uint32_t f, std::optional<std::uint32_t> b) {
    const double cost = forward_.cost(f) + (b ? backward_.cost(*b) : 0.0);
    if (best_ && !(cost < best_->cost)) return;
    if (!forward_.verify_branch(f) || (b && !backward_.verify_branch(*b))) return;
    Best next;
    forward_.append_branch(f, next.path);
    forward_.append_branch_velocity(f, next.velocity);
    const std::size_t joined = next.path.size() - 1;
    if (b) {
      Path tail;
      std::vector<Vec2> tail_v;
      backward_.append_branch(*b, tail);
      backward_.append_branch_velocity(*b, tail_v);
      next.path.insert(next.path.end(), tail.begin() + 1, tail.end());  // the joined state once
      next.velocity.insert(next.velocity.end(), tail_v.begin() + 1, tail_v.end());
      if (!rest_steps_ok(next, joined)) return;
    }
    next.cost = cost;
    if (anytime_on_ && !solutions_.offer(cost, [&] { return length_xy(next.path); })) return;
    best_ = std::move(next);
  }

  /// The steps of `p` from index `from` on that leave rest, checked with the heading the path has at
  /// rest there (the last one it moved in before, else the initial orientation).
  bool rest_steps_ok(const Best& p, std::size_t from) {
    double heading = setup_.problem.initial_orientation.value_or(0.0);
    for (std::size_t i = 0; i + 1 < p.path.size(); ++i) {
      heading = pm_heading(p.velocity[i], heading);
      if (i < from || norm(p.velocity[i]) > 0.0) continue;
      ++c_.motion_checks;
      if (setup_.validator.pm_step_fault(p.path[i], p.velocity[i], p.path[i + 1], p.velocity[i + 1], heading))
        return false;
    }
    return true;
  }

  PlanResult finish(PlanStatus status, std::string message) {
    result_.status = status;
    result_.message = std::move(message);
    result_.tree_nodes = forward_.alive_count() + backward_.alive_count();
    fill_search_stats(result_, c_, memo_);
    if (anytime_on_ && !result_.progress.empty()) result_.stats.anytime = anytime_;
    if (status == PlanStatus::Solved) {
      result_.path = std::move(best_->path);
      result_.velocity = std::move(best_->velocity);
    }
    setup_.conclude(result_);
    return std::move(result_);  // the solve ends here
  }

  const PlanRequest& request_;
  const RrtParams& params_;
  const SolveSetup& setup_;
  const PlanningSpace& space_;
  Memo& memo_;
  const PmSteerParams pm_;
  SearchCounters c_;
  PlanResult result_;
  AnytimeStats anytime_;
  bool anytime_on_ = false;
  Tree forward_, backward_;
  AnytimeBest solutions_;
  std::optional<Best> best_;
};

}  // namespace mortonplan::detail
