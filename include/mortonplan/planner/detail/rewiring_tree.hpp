#pragma once
// One tree of an RRT*-style search (rrt-star, st-rrt-star): nodes with costs, children lists,
// cheapest-parent insertion and rewiring within a radius, over a range-capable nearest index and a
// memo policy that answers nearest-neighbour queries only. Internal.
//
// Frames as in SearchTree (planner/detail/search_tree.hpp): a backward tree (rooted at goal states)
// works in mirrored time t' = t0 + t_max - t, so "earlier in the frame" serves both directions;
// every node keeps its real state, motions are checked between real states in real-time order, and
// edge costs are measured between real states, so that a returned path's length is the cost the
// tree reports. Cost: length in the (x, y, w*t) metric from the node to its root (a backward tree's
// cost is the cost-to-go to its goal root). Every motion is checked exactly.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include "mortonplan/collision/motion_validator.hpp"
#include "mortonplan/nn/nearest_index.hpp"
#include "mortonplan/planner/planner_stats.hpp"
#include "mortonplan/planner/planning_space.hpp"
#include "mortonplan/planner/steering.hpp"

namespace mortonplan::detail {

/// The rewiring radius's constant (Karaman & Frazzoli's bound in 3 dimensions, as OMPL's RRT* sets
/// it): rewire_factor * (2 (1 + 1/d) V / zeta_d)^(1/d), V the volume of the sampling box x [t0, t_max]
/// in the (x, y, w*t) metric, zeta_3 = 4 pi / 3.
inline double rewire_constant(const PlanningSpace& space, double time_weight, double rewire_factor) {
  constexpr double d = 3.0;
  const Vec2 e = space.sampling_box().size();
  const double volume = e.x * e.y * time_weight * (space.t_max() - space.t0());
  return rewire_factor * std::pow(2.0 * (1.0 + 1.0 / d) * volume / (4.0 * std::numbers::pi / 3.0), 1.0 / d);
}

template <RangeIndex NN, class Memo>
class RewiringTree {
 public:
  /// `memo` (shared by the trees of a search; node ids carry the tree in their top bit) and the
  /// counters must outlive the tree. max_radius: the cap of the rewiring radius (the step).
  RewiringTree(const PlanningSpace& space, double time_weight, bool backward, double rewire_factor, double max_radius,
               Memo& memo, SearchStats& search, AnytimeStats& anytime)
      : space_(space),
        validator_(space.validator()),
        w_(time_weight),
        backward_(backward),
        mirror_(space.t0() + space.t_max()),
        r_constant_(rewire_constant(space, time_weight, rewire_factor)),
        max_radius_(max_radius),
        memo_(memo),
        search_(search),
        anytime_(anytime),
        index_(time_weight, time_scale(space)) {
    watch_deadline(index_, space);
    index_.enable_range_queries();
  }

  bool backward() const { return backward_; }
  std::size_t size() const { return nodes_.size(); }
  StateXYT frame(const StateXYT& real) const { return backward_ ? StateXYT{real.x, real.y, mirror_ - real.t} : real; }
  const StateXYT& state(std::uint32_t i) const { return nodes_[i].state; }
  const StateXYT& real(std::uint32_t i) const { return nodes_[i].real; }
  double cost(std::uint32_t i) const { return nodes_[i].cost; }
  /// Node i's parent (kNoParent for a root); rewiring may change it.
  std::uint32_t parent(std::uint32_t i) const { return nodes_[i].parent; }

  std::uint32_t add_root(const StateXYT& real_state) {
    return push(TreeNode::kNoParent, frame(real_state), real_state, 0.0);
  }

  /// The node nearest to `sample` (frame) that is strictly earlier in the frame: the memo's answer
  /// when it has one, else the index's.
  std::optional<std::uint32_t> nearest(const StateXYT& sample) {
    ++search_.nn_queries;
    auto score = [&](std::uint32_t id) {
      if ((id & kTreeBit) != tree_bit()) return kInf;
      const std::uint32_t n = id & ~kTreeBit;
      return n < nodes_.size() && nodes_[n].state.t < sample.t ? distance2_xyt(nodes_[n].state, sample, w_) : kInf;
    };
    if (const auto hit = memo_.nearest(frame(sample), score)) return *hit & ~kTreeBit;
    ++search_.kd_queries;
    const auto found = index_.nearest_before(sample);
    if (!found) return std::nullopt;
    return found->index;
  }

  /// Checks the motion from node `from` to the real state `to` (later in the frame) exactly; into a
  /// backward root (a goal state), also the arrival the goal asks for (PlanningSpace::arrives).
  bool motion_ok(std::uint32_t from, const StateXYT& to) const {
    if (backward_ && nodes_[from].parent == TreeNode::kNoParent && !space_.goal_ending(to, nodes_[from].real)) {
      ++search_.kinematic_rejects;
      return false;
    }
    return motion_ok(nodes_[from].real, to);
  }

  /// Adds the real state `to`, reached validly from node `from` (checked by the caller), under the
  /// cheapest valid parent among the earlier nodes within the radius, then rewires the later
  /// neighbours it reaches more cheaply. `sample` (frame): what the step was steered toward.
  std::uint32_t insert(std::uint32_t from, const StateXYT& sample, const StateXYT& to) {
    const StateXYT f = frame(to);
    const double n = double(nodes_.size());
    const double radius = std::min(max_radius_, r_constant_ * std::pow(std::log(n) / n, 1.0 / 3.0));
    near_.clear();
    index_.within(f, radius, near_);
    std::uint32_t parent = from;
    double best = nodes_[from].cost + edge(nodes_[from].real, to);
    parents_.clear();
    for (const NearestResult& c : near_)
      if (c.index != from && nodes_[c.index].state.t < f.t)
        parents_.push_back({nodes_[c.index].cost + edge(nodes_[c.index].real, to), c.index});
    std::sort(parents_.begin(), parents_.end(), [](const Candidate& a, const Candidate& b) {
      return a.cost < b.cost || (a.cost == b.cost && a.node < b.node);
    });
    for (const Candidate& c : parents_) {
      if (!(c.cost < best)) break;
      if (motion_ok(c.node, to)) {
        parent = c.node;
        best = c.cost;
        break;
      }
    }
    const std::uint32_t added = push(parent, f, to, best);
    memo_.record_node(frame(sample), to, added | tree_bit());
    for (const NearestResult& c : near_) {
      if (!(nodes_[c.index].state.t > f.t)) continue;
      const double via = best + edge(to, nodes_[c.index].real);
      if (via < nodes_[c.index].cost && motion_ok(to, nodes_[c.index].real)) reparent(c.index, added, via);
    }
    return added;
  }

  /// The real states from node `leaf` to its root in path order (real time increasing).
  void append_branch(std::uint32_t leaf, Path& out) const {
    const std::size_t first = out.size();
    for (std::uint32_t i = leaf; i != TreeNode::kNoParent; i = nodes_[i].parent) out.push_back(nodes_[i].real);
    if (!backward_) std::reverse(out.begin() + std::ptrdiff_t(first), out.end());
  }

  /// One steering step from node `from` toward `sample` (frame), as a real state. In a backward tree
  /// mirroring rounds the time, so a step steered to the speed limit over the frame's time
  /// difference is shortened (direction kept) to the limit over the real one.
  StateXYT steer_to(std::uint32_t from, const StateXYT& sample, const SteerParams& p) const {
    StateXYT r = frame(steer(nodes_[from].state, sample, p, backward_));
    if (backward_ && p.max_speed > 0.0) {
      const StateXYT& later = nodes_[from].real;
      const Vec2 d = r.xy() - later.xy();
      const double limit = p.max_speed * (later.t - r.t), len = norm(d);
      if (len > limit && len > 0.0) {
        const Vec2 e = d * (limit / len);
        r.x = later.x + e.x;
        r.y = later.y + e.y;
      }
    }
    return r;
  }

  /// Edge cost between two real states: their distance in the (x, y, w*t) metric.
  double edge(const StateXYT& a, const StateXYT& b) const { return std::sqrt(distance2_xyt(a, b, w_)); }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  static constexpr std::uint32_t kTreeBit = 0x80000000u;
  struct Node {
    StateXYT state;  ///< in the frame
    StateXYT real;
    std::uint32_t parent;
    double cost;  ///< to the root [map units]
  };
  struct Candidate {
    double cost;
    std::uint32_t node;
  };

  std::uint32_t tree_bit() const { return backward_ ? kTreeBit : 0u; }
  static double time_scale(const PlanningSpace& space) {
    const Vec2 extent = space.sampling_box().size();
    return std::max(extent.x, extent.y) / (space.t_max() - space.t0());
  }
  /// The motion between a node's real state `a` and a real state `b` later in the frame.
  bool motion_ok(const StateXYT& a, const StateXYT& b) const {
    ++search_.motion_checks;
    auto v = backward_ ? validator_.motion_fault(b, a) : validator_.motion_fault(a, b);
    if (v) ++(*v == ViolationKind::Collision ? search_.collision_rejects : search_.kinematic_rejects);
    return !v;
  }
  std::uint32_t push(std::uint32_t parent, const StateXYT& f, const StateXYT& real, double cost) {
    nodes_.push_back({f, real, parent, cost});
    children_.emplace_back();
    const auto id = static_cast<std::uint32_t>(nodes_.size() - 1);
    if (parent != TreeNode::kNoParent) children_[parent].push_back(id);
    index_.add(f);
    return id;
  }
  /// Gives node n the parent p at cost c and passes the saving on to its subtree.
  void reparent(std::uint32_t n, std::uint32_t p, double c) {
    auto& old = children_[nodes_[n].parent];
    old.erase(std::find(old.begin(), old.end(), n));
    children_[p].push_back(n);
    nodes_[n].parent = p;
    const double saving = nodes_[n].cost - c;
    stack_.assign(1, n);
    while (!stack_.empty()) {
      const std::uint32_t i = stack_.back();
      stack_.pop_back();
      nodes_[i].cost -= saving;
      stack_.insert(stack_.end(), children_[i].begin(), children_[i].end());
    }
    ++anytime_.rewires;
  }

  const PlanningSpace& space_;
  const MotionValidator& validator_;
  double w_;
  bool backward_;
  double mirror_;  ///< t0 + t_max [time steps]
  double r_constant_, max_radius_;
  Memo& memo_;
  SearchStats& search_;
  AnytimeStats& anytime_;
  NN index_;
  std::vector<Node> nodes_;
  std::vector<std::vector<std::uint32_t>> children_;
  std::vector<NearestResult> near_;
  std::vector<Candidate> parents_;
  std::vector<std::uint32_t> stack_;
};

}  // namespace mortonplan::detail
