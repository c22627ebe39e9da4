#pragma once
// The memo policies of Algorithm 1 (Luo & Suh), the part of a planner that talks to a Morton store:
// MortonMemo over a software store and an encoder, CamMemo over the modelled hardware store, and
// detail::with_memo_policy, which picks the policy a MortonParams names. The RRT loop
// (detail/rrt_loop.hpp) takes them as a template parameter; any planner over a store can.
// A policy's interface: nearest(sample, score), collision(state), record_collision(target),
// record_node(sample, target, node), mark_collision(state), verify_on_extend(), add_stats(stats).
//
// The policies live in the namespace mortonplan::memo_policy and their operations are never inlined,
// so that `mortonplan profile` can attribute instructions to them (callgrind, functions whose names
// start with the profiler's kMemoPolicyScope, eval/profile.hpp; docs/hardware.md).

#include <algorithm>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "mortonplan/memo/cam_store.hpp"
#include "mortonplan/memo/memo_store.hpp"
#include "mortonplan/memo/set_associative_store.hpp"
#include "mortonplan/morton/morton_code.hpp"
#include "mortonplan/morton/quantizer.hpp"
#include "mortonplan/planner/morton_params.hpp"
#include "mortonplan/planner/planner_stats.hpp"
#include "mortonplan/planner/planning_space.hpp"

namespace mortonplan {

namespace detail {

/// The baseline's memo policy: never hits, records nothing. Compiles away.
struct NoMemo {
  static constexpr bool enabled = false;
  template <class Score>
  std::optional<std::uint32_t> nearest(const StateXYT&, Score&&) {
    return std::nullopt;
  }
  CollisionState collision(const StateXYT&) { return CollisionState::Miss; }
  void record_collision(const StateXYT&) {}
  void record_node(const StateXYT&, const StateXYT&, std::uint32_t) {}
  void mark_collision(const StateXYT&) {}
  void add_stats(PlannerStats&) const {}
  bool verify_on_extend() const { return false; }
};

}  // namespace detail

namespace memo_policy {

/// The candidate of lowest finite score, or nullopt (none, or all unusable: score infinity).
template <class Score>
std::optional<std::uint32_t> best_scored(std::span<const std::uint32_t> candidates, Score&& score) {
  std::optional<std::uint32_t> best;
  double best_score = std::numeric_limits<double>::infinity();
  for (const std::uint32_t n : candidates) {
    const double d = score(n);
    if (d < best_score) {
      best_score = d;
      best = n;
    }
  }
  return best;
}

/// The options of MortonParams a policy reads on its hot path, as plain flags.
struct PolicyOptions {
  bool best_of_line;      ///< memo-nn best
  bool key_sample;        ///< memo-key sample
  bool verify_on_extend;  ///< verify extend
  double nn_guard2;       ///< nn-guard squared (0: off)
  explicit PolicyOptions(const MortonParams& mp)
      : best_of_line(mp.memo_nn == MemoNn::Best),
        key_sample(mp.memo_key == MemoKey::Sample),
        verify_on_extend(mp.verify == Verify::Extend),
        nn_guard2(mp.nn_guard * mp.nn_guard) {}
};

/// The node cells' geometry in the planner's (x, y, w·t) metric, for the nearest-neighbour guard.
/// A cell of k masked bits spans 2^bx quanta in x, 2^by in y and 2^bt in t (x is bit 0 of the code:
/// bx = ceil(k/3), by = ceil((k-1)/3), bt = ceil((k-2)/3)).
class CellFaces {
 public:
  CellFaces(const Quantizer& q, int k, double time_weight)
      : q_(q), w_(time_weight), bx_(bits(k)), by_(bits(k - 1)), bt_(bits(k - 2)) {}
  /// The squared distance from s to the nearest face of its cell [map units^2]: every state outside
  /// the cell is at least this far from s. Both time faces count (a backward tree's usable nodes
  /// are later in real time). 0 for a state outside the quantizer's range (clamped).
  double inner_radius2(const StateXYT& s) const {
    const double d = std::min({face(s.x, q_.origin_x, q_.res_x, bx_), face(s.y, q_.origin_y, q_.res_y, by_),
                               w_ * face(s.t, q_.origin_t, q_.res_t, bt_)});
    return d > 0.0 ? d * d : 0.0;
  }

 private:
  static int bits(int k) { return k <= 0 ? 0 : (k + 2) / 3; }
  /// The distance [axis units] from v to the nearer end of its cell's interval on one axis.
  static double face(double v, double origin, double res, int b) {
    const std::uint32_t q = Quantizer::quantize_axis(v, origin, res);
    if (b >= 32) return std::numeric_limits<double>::infinity();  // one cell spans the whole axis
    const std::uint64_t lo = (std::uint64_t{q} >> b) << b;
    const double wlo = origin + double(lo) * res, whi = origin + double(lo + (std::uint64_t{1} << b)) * res;
    return std::min(v - wlo, whi - v);
  }
  Quantizer q_;
  double w_;
  int bx_, by_, bt_;
};

/// The line's answer `n` (score d2) under the guard: kept when d2 < factor2 x radius2, else nullopt.
inline std::optional<std::uint32_t> guarded(std::optional<std::uint32_t> n, double d2, double factor2, double radius2) {
  return n && d2 < factor2 * radius2 ? n : std::nullopt;
}

/// Algorithm 1's memo policy over a software store S and an encoder E.
template <MemoStore S, class E>
class MortonMemo {
 public:
  static constexpr bool enabled = true;

  /// mp.col_mask_bits < 0: collision states use the same cells as nodes (the paper). Otherwise they
  /// are kept in cells of their own (bit 63, never set in a Morton code, tells them apart).
  /// `entries_per_line`: the store's line size (the most nodes one lookup returns).
  /// `time_weight`: the planner's metric's w [map units per time step] (for the guard).
  MortonMemo(S store, std::size_t entries_per_line, const Quantizer& q, const MortonParams& mp, double time_weight)
      : opt_(mp),
        store_(std::move(store)),
        q_(q),
        faces_(q, mp.mask_bits, time_weight),
        k_(mp.mask_bits),
        kc_(mp.col_mask_bits),
        buf_(entries_per_line) {}

  /// The paper's morton_nn (the line's newest node) or, with best_of_line, the line's node of
  /// lowest finite score; nullopt when the candidate(s) score infinity (unusable), and with the
  /// guard when the candidate is not nearer than the cell's faces (score is the squared distance).
  template <class Score>
  [[gnu::noinline]] std::optional<std::uint32_t> nearest(const StateXYT& s, Score&& score) {
    std::optional<std::uint32_t> n;
    if (!opt_.best_of_line) {
      n = store_.nearest(cell(s));
      if (n && !(score(*n) < std::numeric_limits<double>::infinity())) n.reset();
    } else {
      n = best_scored(std::span(buf_).first(store_.nodes(cell(s), buf_)), score);
    }
    if (opt_.nn_guard2 <= 0.0 || !n) return n;
    return guarded(n, score(*n), opt_.nn_guard2, faces_.inner_radius2(s));
  }
  [[gnu::noinline]] CollisionState collision(const StateXYT& s) { return store_.collision(col_cell(s)); }
  /// A motion to `target` failed its exact check.
  [[gnu::noinline]] void record_collision(const StateXYT& target) {
    store_.update(col_cell(target), kNoNode, CollisionState::Collision);
  }
  /// Node `node` at `target` was added, steered toward `sample`. The paper writes the node and
  /// NO_COLLISION into the node's cell; with key_sample the node goes to the sample's cell instead
  /// (it is the tree's latest answer to samples there), and with separate collision cells the state
  /// goes to the target's collision cell. Node entries written apart from their state say Miss.
  [[gnu::noinline]] void record_node(const StateXYT& sample, const StateXYT& target, std::uint32_t node) {
    if (kc_ < 0 && !opt_.key_sample) {
      store_.update(cell(target), node, CollisionState::NoCollision);
      return;
    }
    store_.update(cell(opt_.key_sample ? sample : target), node, CollisionState::Miss);
    store_.update(col_cell(target), kNoNode, CollisionState::NoCollision);
  }
  [[gnu::noinline]] void mark_collision(const StateXYT& s) {
    const std::uint64_t c = col_cell(s);
    store_.invalidate(c);
    store_.update(c, kNoNode, CollisionState::Collision);
  }
  bool verify_on_extend() const { return opt_.verify_on_extend; }
  /// The store's counters into st.memo (which the loop has set).
  void add_stats(PlannerStats& st) const { st.memo->store = store_.stats(); }

 private:
  std::uint64_t cell(const StateXYT& s) const { return morton_cell(q_.encode<E>(s.x, s.y, s.t), k_); }
  std::uint64_t col_cell(const StateXYT& s) const {
    return kc_ < 0 ? cell(s) : (morton_cell(q_.encode<E>(s.x, s.y, s.t), kc_) | (std::uint64_t{1} << 63));
  }
  PolicyOptions opt_;
  S store_;
  Quantizer q_;
  CellFaces faces_;
  int k_;
  int kc_;
  std::vector<std::uint32_t> buf_;
};

/// The same policy over the hardware store: every store operation is one of the CAM's instructions
/// on quantized operands (x|y packed, t); the CAM encodes and masks in hardware, so only the
/// quantization runs in software. Writes, reads and cells are exactly MortonMemo's, so `--store cam`
/// and `--store linear` (both fully associative) build identical trees. memo-nn newest uses the
/// paper's morton_nn; best uses morton_line (the line's eight addresses).
class CamMemo {
 public:
  static constexpr bool enabled = true;

  /// `trace`: when not nullptr, the CAM records every instruction into it (CamStore::set_trace).
  CamMemo(const CamConfig& config, const Quantizer& q, const MortonParams& mp, double time_weight,
          StoreTrace* trace = nullptr)
      : opt_(mp),
        cam_(config),
        q_(q),
        faces_(q, mp.mask_bits, time_weight),
        separate_col_(config.col_mask_bits >= 0),
        buf_(config.entries_per_line()) {
    cam_.set_trace(trace);
  }

  /// As MortonMemo::nearest (the guard included: the comparison runs in software after the CAM's
  /// read, so it is charged no instruction).
  template <class Score>
  [[gnu::noinline]] std::optional<std::uint32_t> nearest(const StateXYT& s, Score&& score) {
    const auto [xy, t] = operands(s);
    std::optional<std::uint32_t> n;
    if (!opt_.best_of_line) {
      const std::uint64_t a = cam_.morton_nn(xy, t);
      if (a == CamStore::kNoAddress) return std::nullopt;
      n = CamStore::entry_node(a);
      if (!(score(*n) < std::numeric_limits<double>::infinity())) return std::nullopt;
    } else {
      n = best_scored(std::span(buf_).first(cam_.morton_line(xy, t, buf_)), score);
    }
    if (opt_.nn_guard2 <= 0.0 || !n) return n;
    return guarded(n, score(*n), opt_.nn_guard2, faces_.inner_radius2(s));
  }
  [[gnu::noinline]] CollisionState collision(const StateXYT& s) {
    const auto [xy, t] = operands(s);
    return static_cast<CollisionState>(cam_.morton_col(xy, t));
  }
  [[gnu::noinline]] void record_collision(const StateXYT& target) {
    const auto [xy, t] = operands(target);
    cam_.morton_update(xy, t, CamStore::entry_word(kNoNode, CollisionState::Collision));
  }
  [[gnu::noinline]] void record_node(const StateXYT& sample, const StateXYT& target, std::uint32_t node) {
    const Operands at = operands(target);
    if (!separate_col_ && !opt_.key_sample) {
      cam_.morton_update(at.xy, at.t, CamStore::entry_word(node, CollisionState::NoCollision));
      return;
    }
    const Operands key = opt_.key_sample ? operands(sample) : at;
    cam_.morton_update(key.xy, key.t, CamStore::entry_word(node, CollisionState::Miss));
    cam_.morton_update(at.xy, at.t, CamStore::entry_word(kNoNode, CollisionState::NoCollision));
  }
  [[gnu::noinline]] void mark_collision(const StateXYT& s) {
    const auto [xy, t] = operands(s);
    cam_.morton_inval(xy, t);
    cam_.morton_update(xy, t, CamStore::entry_word(kNoNode, CollisionState::Collision));
  }
  bool verify_on_extend() const { return opt_.verify_on_extend; }
  /// The store's counters into st.memo (which the loop has set) and the CAM's into st.cam.
  void add_stats(PlannerStats& st) const {
    st.memo->store = cam_.stats();
    st.cam = CamStats{cam_.counts(), cam_.config().latency_cycles, cam_.cycles()};
  }

 private:
  struct Operands {
    std::uint64_t xy, t;
  };
  Operands operands(const StateXYT& s) const {
    const MortonCoords c = q_.quantize(s.x, s.y, s.t);
    return {CamStore::pack_xy(c.x, c.y), c.t};
  }
  PolicyOptions opt_;
  CamStore cam_;
  Quantizer q_;
  CellFaces faces_;
  bool separate_col_;
  std::vector<std::uint32_t> buf_;
};

}  // namespace memo_policy

namespace detail {

/// The Morton quantizer of a planning space: origin at the sampling box's corner and the initial
/// time (so every sample maps into range), quantum mp.resolution in x and y and
/// mp.resolution / time_weight in t.
inline Quantizer morton_quantizer(const PlanningSpace& space, const MortonParams& mp, double time_weight) {
  return {space.sampling_box().lo.x,  space.sampling_box().lo.y, space.t0(), mp.resolution, mp.resolution,
          mp.resolution / time_weight};
}

/// The memo statistics' cell geometry (k and the node cell's edge) of a run with `mp`; nothing
/// without a memo (store=none).
inline void set_memo_geometry(PlannerStats& st, const MortonParams& mp) {
  if (!st.memo) return;
  st.memo->mask_bits = mp.mask_bits;
  st.memo->cell_size_xy = mp.resolution * double(1u << (mp.mask_bits / 3));
}

/// Calls run(make) with make(const PlanningSpace&) building the memo policy that mp names (its store
/// and encoder) for a run with `seed` and `time_weight`, and returns run's result. run is
/// instantiated once per store configuration and encoder, so the planner's loop is compiled for each
/// (the store's layout a compile-time constant of each copy: passing it at run time through one
/// copy changed GCC's inlining of the loop and cost about 0.3 % of the instructions on every store).
/// `trace`: the store trace the CAM records into (store=cam only; ignored by the other stores).
template <class Run>
auto with_memo_policy(const MortonParams& mp, std::uint64_t seed, double time_weight, StoreTrace* trace, Run&& run) {
  auto software = [&]<SetLayout L>() {
    auto make = [&]<class E>() {
      return [&, seed, time_weight](const PlanningSpace& space) {
        const MemoConfig config = mp.memo_config(seed);
        return memo_policy::MortonMemo<SetAssociativeStore, E>(SetAssociativeStore(config, L), config.entries_per_line,
                                                               morton_quantizer(space, mp, time_weight), mp,
                                                               time_weight);
      };
    };
    if (resolve_morton_impl(mp.morton) == MortonImpl::Bmi2) return run(make.template operator()<MortonBmi2>());
    return run(make.template operator()<MortonMagic>());
  };
  switch (mp.store) {
    case StoreKind::None:
      return run([](const PlanningSpace&) { return NoMemo{}; });
    case StoreKind::Linear:
      return software.template operator()<SetLayout::Linear>();
    case StoreKind::Hashed:
      return software.template operator()<SetLayout::Hashed>();
    case StoreKind::Cam:
      break;
  }
  return run([&, seed, time_weight, trace](const PlanningSpace& space) {
    return memo_policy::CamMemo(mp.cam_config(seed), morton_quantizer(space, mp, time_weight), mp, time_weight, trace);
  });
}

/// with_memo_policy without a store trace.
template <class Run>
auto with_memo_policy(const MortonParams& mp, std::uint64_t seed, double time_weight, Run&& run) {
  return with_memo_policy(mp, seed, time_weight, nullptr, std::forward<Run>(run));
}

}  // namespace detail
}  // namespace mortonplan
