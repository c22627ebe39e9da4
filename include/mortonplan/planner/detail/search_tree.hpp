#pragma once
// One tree of a space-time search, over a nearest index NN and a memo policy Memo (NoMemo or a
// Morton store's policy, planner/memo_policy.hpp): the tree `rrt`, `rrt-morton` and `st-connect`
// grow, with Algorithm 1's repair (a motion whose collision check the memo skipped is verified
// before a path uses it; a bad one removes its subtree) written once here. Internal.
//
// A tree grows toward later times in its own frame. A forward tree's frame is real time; a
// backward tree (rooted at goal states, growing toward the start) uses the mirrored frame
// t' = t0 + t_max - t, so that "strictly earlier in the frame" (the index's nearest_before), steering
// and the sampling box are the forward tree's. Motions are always checked in real time (from the
// earlier state to the later one). The memo is keyed by real states, so that one store serves
// both trees of a search: a cell's collision state is a property of the world, and node entries
// carry their tree in the top bit of the node id (a tree scores the other's entries as unusable).

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "mortonplan/collision/motion_validator.hpp"
#include "mortonplan/core/vehicle.hpp"
#include "mortonplan/memo/memo_store.hpp"
#include "mortonplan/nn/nearest_index.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/planning_space.hpp"
#include "mortonplan/planner/pm_steering.hpp"
#include "mortonplan/planner/steering.hpp"

namespace mortonplan::detail {

/// The counters of one search (the trees of a bidirectional search add into the same).
struct SearchCounters {
  std::size_t nn_queries = 0, memo_nn_hits = 0, motion_checks = 0, skipped_checks = 0, kinematic_rejects = 0,
              collision_rejects = 0, connect_attempts = 0, final_checks = 0, final_failures = 0, removed_nodes = 0;
};

/// A search's statistics from its counters (and the memo's own, when there is one).
template <class Memo>
void fill_search_stats(PlanResult& result, const SearchCounters& c, const Memo& memo) {
  result.stats.search = SearchStats{c.nn_queries + c.memo_nn_hits, c.nn_queries,        c.motion_checks,
                                    c.kinematic_rejects,           c.collision_rejects, c.connect_attempts};
  if constexpr (Memo::enabled) {
    MemoSearchStats m;
    m.memo_nn_hits = c.memo_nn_hits;
    m.collision_memo_hits = c.skipped_checks;
    m.final_checks = c.final_checks;
    m.final_check_failures = c.final_failures;
    m.removed_nodes = c.removed_nodes;
    result.stats.memo = m;
    memo.add_stats(result.stats);
  }
}

/// The bit of a memo node id that names the backward tree.
inline constexpr std::uint32_t kBackwardTreeBit = 0x80000000u;

template <class NN, class Memo>
class SearchTree {
 public:
  /// `memo` is shared by both trees of a search and must outlive the tree.
  SearchTree(const PlanningSpace& space, double time_weight, bool backward, Memo& memo, SearchCounters& counters)
      : space_(space),
        validator_(space.validator()),
        time_weight_(time_weight),
        backward_(backward),
        mirror_(space.t0() + space.t_max()),
        memo_(memo),
        c_(counters),
        index_(time_weight, time_scale(space)) {
    watch_deadline(index_, space);
  }

  bool backward() const { return backward_; }
  /// Room for `n` nodes in the node vectors and the index: growing them copies them into fresh
  /// memory at once, which costs milliseconds of page faults in large trees and would overrun the
  /// deadline; reserved pages are faulted in one by one.
  void reserve(std::size_t n) {
    nodes_.reserve(n);
    real_.reserve(n);
    verified_.reserve(n);
    alive_.reserve(n);
    chain_ok_.reserve(n);
    if constexpr (requires { index_.reserve(n); }) index_.reserve(n);
  }
  std::size_t size() const { return nodes_.size(); }
  std::size_t alive_count() const { return nodes_.size() - removed_; }

  /// Frame <-> real time (the same map both ways, up to rounding: each node keeps both states, and
  /// motions are checked between the real ones, which are what a path holds).
  StateXYT frame(const StateXYT& real) const { return backward_ ? StateXYT{real.x, real.y, mirror_ - real.t} : real; }
  /// Node i's state in the tree's frame / in real time.
  const StateXYT& state(std::uint32_t i) const { return nodes_[i].state; }
  const StateXYT& real(std::uint32_t i) const { return real_[i]; }
  std::uint32_t parent(std::uint32_t i) const { return nodes_[i].parent; }
  bool alive(std::uint32_t i) const { return alive_[i] != 0; }

  /// Adds a root (real state, already checked valid). A backward tree may have many (goal states).
  std::uint32_t add_root(const StateXYT& real_state) {
    return push(TreeNode::kNoParent, frame(real_state), real_state, true);
  }

  /// The usable node nearest to `sample` (frame) that is strictly earlier in the frame: the memo's
  /// answer when it has one, else the index's. nullopt when the tree has no such node.
  std::optional<std::uint32_t> nearest(const StateXYT& sample) {
    // The memo scores each entry of a line (the store's share of the work, counted by `profile`):
    // the tree's data is captured by value, and an id of the other tree, whose tree bit differs,
    // becomes an index >= 2^31 beyond any node (id ^ mine), so one comparison rejects it.
    const std::uint32_t mine = backward_ ? kBackwardTreeBit : 0u;
    const std::uint32_t count = static_cast<std::uint32_t>(nodes_.size());
    const TreeNode* nodes = nodes_.data();
    const unsigned char* alive = alive_.data();
    const double w = time_weight_;
    auto score = [mine, count, nodes, alive, w, &sample](std::uint32_t id) {
      const std::uint32_t n = id ^ mine;
      return n < count && alive[n] && nodes[n].state.t < sample.t ? distance2_xyt(nodes[n].state, sample, w) : kInf;
    };
    if (const auto hit = memo_.nearest(frame(sample), score)) {
      ++c_.memo_nn_hits;
      return *hit & ~kBackwardTreeBit;
    }
    ++c_.nn_queries;
    flush_index();
    const auto found = index_.nearest_before(sample);
    if (!found) return std::nullopt;
    return found->index;
  }

  /// Tries the motion from node `from` to `target` (frame; target.t > state(from).t), steered toward
  /// `sample` (frame): the memo may skip its collision check (the static checks always run); else it
  /// is checked exactly. `exact_real`: the new node's real state when the caller has it exactly (a
  /// connection to the other tree's node), else frame(target). Returns the new node, or nullopt when
  /// the motion is invalid.
  std::optional<std::uint32_t> extend(std::uint32_t from, const StateXYT& sample, const StateXYT& target,
                                      const std::optional<StateXYT>& exact_real = std::nullopt) {
    assert(target.t > nodes_[from].state.t);
    StateXYT real_target = exact_real ? *exact_real : frame(target);
    if (backward_ && !exact_real) keep_speed_limit(real_from_(from), real_target);
    const StateXYT& a = backward_ ? real_target : real_[from];  // the motion in real time: a -> b
    const StateXYT& b = backward_ ? real_[from] : real_target;
    // Into a backward root (a goal state): the path's last motion, which the goal may constrain (or
    // the one before a stop there, which a join appends).
    if (backward_ && nodes_[from].parent == TreeNode::kNoParent && !space_.goal_ending(a, b)) {
      ++c_.kinematic_rejects;
      return std::nullopt;
    }
    const std::optional<bool> checked = check_new_motion(
        real_target, true, [&] { return validator_.kinematic_fault(a, b); },
        [&] { return validator_.motion_fault(a, b); });
    if (!checked) return std::nullopt;
    const std::uint32_t added = push(from, target, real_target, *checked);
    memo_.record_node(frame(sample), real_target, memo_id(added));
    return added;
  }

  /// A forward tree's motion from node `from` to the real state `to`, always checked exactly and
  /// left out of the memo (a goal connection, a wait in the goal). Returns the new node, or nullopt
  /// when the motion is invalid.
  std::optional<std::uint32_t> extend_exact(std::uint32_t from, const StateXYT& to) {
    assert(!backward_);
    ++c_.motion_checks;
    if (auto v = validator_.motion_fault(real_[from], to)) {
      ++(*v == ViolationKind::Collision ? c_.collision_rejects : c_.kinematic_rejects);
      return std::nullopt;
    }
    return push(from, to, to, true);
  }

  /// Point mass (Constraints::point_mass): a root with its velocity [map units per step]; nodes added
  /// by extend_pm only, so that node i's velocity, rest heading and cost are velocity(i), heading(i)
  /// and cost(i).
  std::uint32_t add_pm_root(const StateXYT& real_state, Vec2 v, double rest_heading) {
    const std::uint32_t r = add_root(real_state);
    vel_.push_back(v);
    heading_.push_back(pm_heading(v, rest_heading));
    cost_.push_back(0.0);
    return r;
  }
  Vec2 velocity(std::uint32_t i) const { return vel_[i]; }
  /// The rectangle's heading at rest at node i [rad]: the last heading it moved in, along the tree
  /// toward its root. In a backward tree that is a later heading, a guess: a path that joins the tree
  /// at a state at rest re-checks its steps from rest with the heading it really has there.
  double heading(std::uint32_t i) const { return heading_[i]; }
  /// Point mass: the length of node i's branch in the (x, y, w*t) metric, to its root (a backward
  /// tree's: the cost-to-go to its goal root).
  double cost(std::uint32_t i) const { return cost_[i]; }
  /// Point mass: node i's real state with its velocity.
  PmState pm_state(std::uint32_t i) const { return {real_[i], vel_[i]}; }

  /// A point-mass step of one time step of constant acceleration (MotionValidator::pm_step_fault)
  /// between node `from` and the new real state (to, v): in a forward tree `to` is one step later, in
  /// a backward tree one step earlier (the step is checked from it to `from`). As extend(), the memo
  /// keyed by the real `sample` may skip the collision query (the dynamic and static checks always
  /// run); `exact` checks it and leaves it out of the memo (a connection). Returns the new node, or
  /// nullopt when the step is invalid.
  std::optional<std::uint32_t> extend_pm(std::uint32_t from, const StateXYT& sample, const StateXYT& to, Vec2 v,
                                         bool exact) {
    const double rest_new = pm_heading(v, heading_[from]);
    const StateXYT& a = backward_ ? to : real_[from];  // the step in real time: (a, va) -> (b, vb)
    const StateXYT& b = backward_ ? real_[from] : to;
    const Vec2 va = backward_ ? v : vel_[from], vb = backward_ ? vel_[from] : v;
    const double rest = backward_ ? rest_new : heading_[from];
    const std::optional<bool> checked = check_new_motion(
        to, !exact, [&] { return validator_.pm_kinematic_fault(a, va, b, vb, rest); },
        [&] { return validator_.pm_step_fault(a, va, b, vb, rest); });
    if (!checked) return std::nullopt;
    const double cost = cost_[from] + std::sqrt(distance2_xyt(a, b, time_weight_));  // before push moves a, b
    const std::uint32_t added = push(from, frame(to), to, *checked);
    vel_.push_back(v);
    heading_.push_back(rest_new);
    cost_.push_back(cost);
    if (!exact) memo_.record_node(sample, to, memo_id(added));
    return added;
  }
  /// extend_pm(exact) along `steps` (each one time step after the one before it, the first one after
  /// node `from`, in the tree's direction): the last node, or nullopt at the first invalid step (the
  /// nodes before it stay).
  std::optional<std::uint32_t> extend_pm_chain(std::uint32_t from, std::span<const PmState> steps) {
    std::uint32_t at = from;
    for (const PmState& x : steps) {
      const auto added = extend_pm(at, x.s, x.s, x.v, true);
      if (!added) return std::nullopt;
      at = *added;
    }
    return at;
  }
  /// The velocities of append_branch's states, in the same order.
  void append_branch_velocity(std::uint32_t leaf, std::vector<Vec2>& out) const {
    std::vector<Vec2> chain;
    for (std::uint32_t i = leaf; i != TreeNode::kNoParent; i = nodes_[i].parent) chain.push_back(vel_[i]);
    if (!backward_) std::reverse(chain.begin(), chain.end());
    out.insert(out.end(), chain.begin(), chain.end());
  }

  /// With a memo that verifies on extension: verifies node n's branch before the search builds on
  /// it. True when it may be extended.
  bool ready_to_extend(std::uint32_t n) { return !memo_.verify_on_extend() || verified_[n] || verify_branch(n); }

  /// Checks the unverified motions from the root to `leaf` exactly; on a bad one removes that node's
  /// subtree, marks its cell COLLISION and returns false. False too when the branch holds a removed
  /// node (every removed node has an unchecked motion above it, so the walk meets it).
  bool verify_branch(std::uint32_t leaf) {
    if constexpr (!Memo::enabled) return true;  // every motion was checked when it was added
    branch_.clear();
    // A removed node (a bad motion found in its branch) is never verified again: a branch through
    // one, built on before the removal, is refused.
    for (std::uint32_t i = leaf; !chain_ok_[i]; i = nodes_[i].parent) {
      if (!alive_[i]) return false;
      branch_.push_back(i);
    }
    for (auto it = branch_.rbegin(); it != branch_.rend(); ++it) {
      const std::uint32_t i = *it;
      const std::uint32_t p = nodes_[i].parent;
      const StateXYT& a = backward_ ? real_[i] : real_[p];
      const StateXYT& b = backward_ ? real_[p] : real_[i];
      const bool ok = verified_[i] || (++c_.final_checks, ++c_.motion_checks, exactly_free(i, p, a, b));
      if (ok) {
        verified_[i] = 1;
        chain_ok_[i] = chain_ok_[p];
        continue;
      }
      ++c_.collision_rejects;
      ++c_.final_failures;
      memo_.mark_collision(real_[i]);
      remove_subtree(i);
      return false;
    }
    return true;
  }

  /// The real states from node `leaf` to its root, in the order a path takes them: root first for a
  /// forward tree, leaf first for a backward one (real time increasing either way).
  void append_branch(std::uint32_t leaf, Path& out) const {
    std::vector<StateXYT> chain;
    for (std::uint32_t i = leaf; i != TreeNode::kNoParent; i = nodes_[i].parent) chain.push_back(real_[i]);
    if (!backward_) std::reverse(chain.begin(), chain.end());
    out.insert(out.end(), chain.begin(), chain.end());
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  /// The index cuts time about as often as space: [t0, t_max] mapped onto the box's larger extent.
  static double time_scale(const PlanningSpace& space) {
    const Vec2 extent = space.sampling_box().size();
    return std::max(extent.x, extent.y) / (space.t_max() - space.t0());
  }
  const StateXYT& real_from_(std::uint32_t i) const { return real_[i]; }
  /// Node n's id in the memo, which one store shares between the trees: its tree in the top bit.
  std::uint32_t memo_id(std::uint32_t n) const { return n | (backward_ ? kBackwardTreeBit : 0u); }
  /// Mirroring rounds the time: steering kept the speed limit over the frame's time difference, the
  /// validator checks it over the real one. Shortens the planar step (direction kept) where the two
  /// differ, as steer() does for the forward tree.
  void keep_speed_limit(const StateXYT& later_state, StateXYT& earlier_state) const {
    const double vmax = space_.constraints().max_speed;
    if (vmax <= 0.0) return;
    const Vec2 d = earlier_state.xy() - later_state.xy();
    const double limit = vmax * (later_state.t - earlier_state.t), n = norm(d);
    if (n > limit && n > 0.0) {
      const Vec2 e = d * (limit / n);
      earlier_state.x = later_state.x + e.x;
      earlier_state.y = later_state.y + e.y;
    }
  }

  /// Algorithm 1's check of a new motion into the real state `key`: where the memo may skip it and the
  /// cell is NO_COLLISION, the static checks only (`kinematic`), the motion left unverified; else every
  /// check (`full`), and a bad motion marks the cell COLLISION when the memo may. nullopt when the
  /// motion is invalid, else whether it was checked exactly.
  template <class Kinematic, class Full>
  std::optional<bool> check_new_motion(const StateXYT& key, bool memo_may_skip, Kinematic&& kinematic, Full&& full) {
    if (memo_may_skip && memo_.collision(key) == CollisionState::NoCollision) {
      if (kinematic()) {
        ++c_.kinematic_rejects;
        return std::nullopt;
      }
      ++c_.skipped_checks;
      return false;
    }
    ++c_.motion_checks;
    if (auto v = full()) {
      ++(*v == ViolationKind::Collision ? c_.collision_rejects : c_.kinematic_rejects);
      if (memo_may_skip) memo_.record_collision(key);
      return std::nullopt;
    }
    return true;
  }

  /// The collision check a memo skipped on the motion into node i from its parent p (real a -> b):
  /// the body's discs over the point-mass step (vel_ is kept only then), else the disc.
  bool exactly_free(std::uint32_t i, std::uint32_t p, const StateXYT& a, const StateXYT& b) const {
    if (!vel_.empty())
      return backward_ ? !validator_.pm_collision(a, vel_[i], b, vel_[p], heading_[i], false)
                       : !validator_.pm_collision(a, vel_[p], b, vel_[i], heading_[p], false);
    return validator_.collision().motion_free(a, b);
  }

  std::uint32_t push(std::uint32_t parent, const StateXYT& s, const StateXYT& real_state, bool checked) {
    assert(nodes_.size() < kBackwardTreeBit);  // a node index never reaches the memo's tree bit
    nodes_.push_back({s, parent});
    real_.push_back(real_state);
    verified_.push_back(checked ? 1 : 0);
    alive_.push_back(1);
    chain_ok_.push_back(checked && (parent == TreeNode::kNoParent || chain_ok_[parent]) ? 1 : 0);
    if constexpr (!Memo::enabled) flush_index();  // without a memo every node is indexed at once
    return static_cast<std::uint32_t>(nodes_.size() - 1);
  }
  /// Nodes [0, indexed_) are in the index. With a memo they get there lazily, just before a query
  /// needs them: when the memo answers most queries, most insertions are never paid for.
  void flush_index() {
    for (; indexed_ < nodes_.size(); ++indexed_) {
      index_.add(nodes_[indexed_].state);
      if (!alive_[indexed_]) index_.remove(static_cast<std::uint32_t>(indexed_));
    }
  }
  /// Children have larger indices than parents: one forward pass finds the subtree.
  void remove_subtree(std::uint32_t root) {
    alive_[root] = 0;
    for (std::size_t j = root + 1; j < nodes_.size(); ++j)
      if (alive_[j] && nodes_[j].parent != TreeNode::kNoParent && !alive_[nodes_[j].parent]) alive_[j] = 0;
    for (std::size_t j = root; j < nodes_.size(); ++j)
      if (!alive_[j] && !removed_flag_(j)) {
        if (j < indexed_) index_.remove(static_cast<std::uint32_t>(j));
        verified_[j] = 2;
        ++removed_;
        ++c_.removed_nodes;
      }
  }
  bool removed_flag_(std::size_t j) const { return verified_[j] == 2; }

  const PlanningSpace& space_;
  const MotionValidator& validator_;
  double time_weight_;
  bool backward_;
  double mirror_;  ///< t0 + t_max [time steps]
  Memo& memo_;
  SearchCounters& c_;
  NN index_;
  std::vector<TreeNode> nodes_;  ///< states in the tree's frame
  std::vector<StateXYT> real_;   ///< the same in real time
  /// Per node: 1 = motion from the parent checked exactly, 0 = its collision check skipped by the
  /// memo, 2 = removed with its subtree after a failed check.
  std::vector<unsigned char> verified_;
  std::vector<unsigned char> alive_;
  /// 1 when every motion from the root to the node is known to be checked (a fast stop for
  /// verify_branch; a stale 0 only costs a longer walk).
  std::vector<unsigned char> chain_ok_;
  std::vector<std::uint32_t> branch_;  ///< scratch of verify_branch
  std::vector<Vec2> vel_;              ///< point mass: per node, its velocity [map units per step]
  std::vector<double> heading_;        ///< point mass: per node, the rectangle's heading at rest [rad]
  std::vector<double> cost_;           ///< point mass: per node, cost()
  std::size_t indexed_ = 0;
  std::size_t removed_ = 0;
};

}  // namespace mortonplan::detail
