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
#include "mortonplan/planner/memo_policy.hpp"
#include "mortonplan/planner/morton_params.hpp"
#include "mortonplan/planner/rrt.hpp"
#include "mortonplan/planner/steering.hpp"

namespace mortonplan {
namespace detail {
namespace {

/// The rewiring radius's constant (Karaman & Frazzoli's bound in 3 dimensions, as OMPL's RRT* sets
/// it): rewire_factor * (2 (1 + 1/d) V / zeta_d)^(1/d), V the volume of the sampling box x [t0, t_max]
/// in the (x, y, w*t) metric, zeta_3 = 4 pi / 3.
double rewire_constant(const PlanningSpace& space, double time_weight, double rewire_factor) {
  constexpr double d = 3.0;
  const Vec2 e = space.sampling_box().size();
  const double volume = e.x * e.y * time_weight * (space.t_max() - space.t0());
  const double unit_ball = 4.0 * std::numbers::pi / 3.0;
  return rewire_factor * std::pow(2.0 * (1.0 + 1.0 / d) * volume / unit_ball, 1.0 / d);
}

template <class NN, class MakeMemo>
PlanResult run_rrt_star(const PlanRequest& request, const RrtParams& params, const RrtStarParams& star,
                        MakeMemo&& make_memo) {
  using Clock = std::chrono::steady_clock;
  const auto start_time = Clock::now();
  auto elapsed_ms = [&] { return std::chrono::duration<double, std::milli>(Clock::now() - start_time).count(); };
  const CommonParams limits = CommonParams::from(request.params);
  const auto deadline =
      start_time + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(limits.time_limit_s));
  const PlanningSpace space(request);
  const MotionValidator& validator = space.validator();
  const PlanningProblem& problem = space.problem();
  const SteerParams steer_params{params.step, params.time_weight, request.constraints.max_speed};
  const double w = params.time_weight;
  auto memo = make_memo(space);
  using Memo = decltype(memo);

  PlanResult result;
  SearchStats search;
  AnytimeStats anytime;
  struct Node {
    StateXYT state;
    std::uint32_t parent;
    double cost;  ///< from the root, in the (x, y, w*t) metric [map units]
  };
  std::vector<Node> nodes;
  std::vector<std::vector<std::uint32_t>> children;
  std::vector<std::uint32_t> goal_nodes;
  std::optional<std::uint32_t> best;
  auto path_to = [&](std::uint32_t leaf) {
    Path p;
    for (std::uint32_t i = leaf; i != TreeNode::kNoParent; i = nodes[i].parent) p.push_back(nodes[i].state);
    std::reverse(p.begin(), p.end());
    return p;
  };
  auto finish = [&](PlanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.tree_nodes = nodes.size();
    result.stats.search = search;
    if (!result.progress.empty()) result.stats.anytime = anytime;
    if constexpr (Memo::enabled) {
      MemoSearchStats m;
      m.memo_nn_hits = search.nn_queries - search.kd_queries;
      result.stats.memo = m;
      memo.add_stats(result.stats);
    }
    if (status == PlanStatus::Solved) {
      result.path = path_to(*best);
      const ValidationReport report = validate_path(validator, problem, result.path);
      if (!report.valid) {
        result.path.clear();
        result.status = PlanStatus::Failed;
        result.message = "internal error: planned path failed validation: " + report.reason;
      }
    }
    result.time_ms = elapsed_ms();
    return result;
  };

  const StateXYT root = problem.initial;
  if (auto v = validator.check_state(root)) return finish(PlanStatus::Failed, "start state invalid: " + v->detail);
  const Vec2 extent = space.sampling_box().size();
  NN index(w, std::max(extent.x, extent.y) / (space.t_max() - space.t0()));
  index.enable_range_queries();
  auto add = [&](std::uint32_t parent, const StateXYT& s, double cost) {
    nodes.push_back({s, parent, cost});
    children.emplace_back();
    if (parent != TreeNode::kNoParent) children[parent].push_back(std::uint32_t(nodes.size() - 1));
    index.add(s);
    return std::uint32_t(nodes.size() - 1);
  };
  add(TreeNode::kNoParent, root, 0.0);
  auto motion_ok = [&](const StateXYT& a, const StateXYT& b) {
    ++search.motion_checks;
    auto v = validator.check_motion(a, b);
    if (v) ++(v->kind == ViolationKind::Collision ? search.collision_rejects : search.kinematic_rejects);
    return !v;
  };
  auto edge = [&](const StateXYT& a, const StateXYT& b) { return std::sqrt(distance2_xyt(a, b, w)); };
  if (problem.goal_reached(root)) {
    best = 0;
    result.progress.push_back({elapsed_ms(), 0.0, 0.0});
    return finish(PlanStatus::Solved, "");
  }
  // Gives node `n` the parent `p` (cost c) and passes the saving on to its subtree.
  std::vector<std::uint32_t> stack;
  auto reparent = [&](std::uint32_t n, std::uint32_t p, double c) {
    auto& old = children[nodes[n].parent];
    old.erase(std::find(old.begin(), old.end(), n));
    children[p].push_back(n);
    nodes[n].parent = p;
    const double saving = nodes[n].cost - c;
    stack.assign(1, n);
    while (!stack.empty()) {
      const std::uint32_t i = stack.back();
      stack.pop_back();
      nodes[i].cost -= saving;
      stack.insert(stack.end(), children[i].begin(), children[i].end());
    }
    ++anytime.rewires;
  };
  auto note_best = [&] {
    std::optional<std::uint32_t> b = best;
    for (const std::uint32_t g : goal_nodes)
      if (!b || nodes[g].cost < nodes[*b].cost) b = g;
    if (!b) return;
    const bool first = !best;
    if (!first && !(nodes[*b].cost < result.progress.back().cost)) return;
    best = b;
    const double lxy = length_xy(path_to(*b));
    result.progress.push_back({elapsed_ms(), nodes[*b].cost, lxy});
    if (first) {
      anytime.first_solution_ms = result.progress.back().time_ms;
      anytime.first_cost = nodes[*b].cost;
      anytime.first_length_xy = lxy;
    } else {
      ++anytime.improvements;
    }
  };

  const double r_constant = rewire_constant(space, w, star.rewire_factor);
  std::mt19937_64 rng(request.seed);
  std::vector<NearestResult> near_set;
  struct Candidate {
    double cost;
    std::uint32_t node;
  };
  std::vector<Candidate> parents;
  for (long long it = 0; it < limits.max_iterations; ++it) {
    if ((it & 15) == 0) {
      const auto now = Clock::now();
      if (now >= deadline) break;
      if (best && std::chrono::duration<double, std::milli>(now - start_time).count() >= star.anytime_ms) break;
    }
    ++result.iterations;
    const StateXYT sample = unit_uniform(rng) < params.goal_bias ? space.sample_goal(rng) : space.sample_uniform(rng);
    auto score = [&](std::uint32_t n) {
      return n < nodes.size() && nodes[n].state.t < sample.t ? distance2_xyt(nodes[n].state, sample, w)
                                                             : std::numeric_limits<double>::infinity();
    };
    ++search.nn_queries;
    std::uint32_t near;
    if (const auto hit = memo.nearest(sample, score)) {
      near = *hit;
    } else {
      ++search.kd_queries;
      const auto found = index.nearest_before(sample);
      if (!found) continue;
      near = found->index;
    }
    const StateXYT target = steer(nodes[near].state, sample, steer_params);
    if (!motion_ok(nodes[near].state, target)) continue;

    // The cheapest valid parent among the earlier nodes within the radius (the steering origin's
    // motion is known to be valid).
    const double n = double(nodes.size());
    const double radius = std::min(params.step, r_constant * std::pow(std::log(n) / n, 1.0 / 3.0));
    near_set.clear();
    index.within(target, radius, near_set);
    std::uint32_t parent = near;
    double cost = nodes[near].cost + edge(nodes[near].state, target);
    parents.clear();
    for (const NearestResult& c : near_set)
      if (c.index != near && nodes[c.index].state.t < target.t)
        parents.push_back({nodes[c.index].cost + std::sqrt(c.distance2), c.index});
    std::sort(parents.begin(), parents.end(), [](const Candidate& a, const Candidate& b) {
      return a.cost < b.cost || (a.cost == b.cost && a.node < b.node);
    });
    for (const Candidate& c : parents) {
      if (!(c.cost < cost)) break;
      if (motion_ok(nodes[c.node].state, target)) {
        parent = c.node;
        cost = c.cost;
        break;
      }
    }
    const std::uint32_t added = add(parent, target, cost);
    memo.record_node(sample, target, added);

    // Rewiring: the later neighbours that reach more cheaply through the new node.
    for (const NearestResult& c : near_set) {
      if (!(nodes[c.index].state.t > target.t)) continue;
      const double via = cost + std::sqrt(c.distance2);
      if (!(via < nodes[c.index].cost)) continue;
      if (motion_ok(target, nodes[c.index].state)) reparent(c.index, added, via);
    }

    if (problem.goal_reached(target)) {
      goal_nodes.push_back(added);
    } else if (auto g = goal_connection(space, target, steer_params)) {
      ++search.goal_attempts;
      if (motion_ok(target, *g)) goal_nodes.push_back(add(added, *g, cost + edge(target, *g)));
    }
    note_best();
    if (best && star.anytime_ms <= 0.0) break;
  }
  if (!best)
    return finish(PlanStatus::Failed, Clock::now() >= deadline ? "time limit reached" : "iteration limit reached");
  return finish(PlanStatus::Solved, "");
}

}  // namespace
}  // namespace detail

const ParamTable<RrtStarParams>& RrtStarParams::table() {
  static const ParamTable<RrtStarParams> t =
      ParamTable<RrtStarParams>()
          .real("rewire-factor", &RrtStarParams::rewire_factor, 0.01, 100.0,
                "multiplies the rewiring radius bound of Karaman & Frazzoli (docs/planners.md)")
          .real("anytime", &RrtStarParams::anytime_ms, 0.0, 86400000.0,
                "keep improving the path until this long after the start [ms]; 0 = return the first solution");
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
