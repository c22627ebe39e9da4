#include "mortonplan/planner/rrt_morton.hpp"

#include <limits>
#include <span>

#include "mortonplan/core/error.hpp"
#include "mortonplan/memo/cam_store.hpp"
#include "mortonplan/memo/hashed_store.hpp"
#include "mortonplan/memo/linear_store.hpp"
#include "mortonplan/nn/kd_tree_index.hpp"
#include "mortonplan/planner/detail/rrt_loop.hpp"

#ifndef MORTONPLAN_MORTON_DEFAULT
#define MORTONPLAN_MORTON_DEFAULT "auto"
#endif

namespace mortonplan {
// The memo policies live in a named namespace of their own and their operations are never inlined,
// so that `mortonplan profile` can attribute instructions to them (callgrind, functions whose names
// start with "mortonplan::memo_policy::"; docs/hardware.md).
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

inline void add_store_stats(const MemoStats& m, std::map<std::string, double>& st) {
  st["memo_nn_lookups"] = double(m.nn_lookups);
  st["memo_col_lookups"] = double(m.col_lookups);
  st["memo_col_hits"] = double(m.col_hits);
  st["store_updates"] = double(m.updates);
  st["store_evictions"] = double(m.evictions);
  st["store_invalidations"] = double(m.invalidations);
  st["store_occupancy"] = double(m.occupancy);
  st["store_capacity"] = double(m.capacity);
}

/// Algorithm 1's memo policy over a software store S and an encoder E.
template <MemoStore S, class E>
class MortonMemo {
 public:
  static constexpr bool enabled = true;

  /// col_mask_bits < 0: collision states use the same cells as nodes (the paper). Otherwise they
  /// are kept in cells of their own (bit 63, never set in a Morton code, tells them apart).
  MortonMemo(const MemoConfig& config, const Quantizer& q, int mask_bits, int col_mask_bits, bool best_of_line,
             bool key_sample, bool verify_on_extend)
      : verify_on_extend_(verify_on_extend),
        store_(config),
        q_(q),
        k_(mask_bits),
        kc_(col_mask_bits),
        best_(best_of_line),
        key_sample_(key_sample),
        buf_(config.entries_per_line) {}

  /// The paper's morton_nn (the line's newest node) or, with best_of_line, the line's node of
  /// lowest finite score; nullopt when the candidate(s) score infinity (unusable).
  template <class Score>
  [[gnu::noinline]] std::optional<std::uint32_t> nearest(const StateXYT& s, Score&& score) {
    if (!best_) {
      const auto n = store_.nearest(cell(s));
      if (n && score(*n) < std::numeric_limits<double>::infinity()) return n;
      return std::nullopt;
    }
    return best_scored(std::span(buf_).first(store_.nodes(cell(s), buf_)), score);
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
    if (kc_ < 0 && !key_sample_) {
      store_.update(cell(target), node, CollisionState::NoCollision);
      return;
    }
    store_.update(cell(key_sample_ ? sample : target), node, CollisionState::Miss);
    store_.update(col_cell(target), kNoNode, CollisionState::NoCollision);
  }
  [[gnu::noinline]] void mark_collision(const StateXYT& s) {
    const std::uint64_t c = col_cell(s);
    store_.invalidate(c);
    store_.update(c, kNoNode, CollisionState::Collision);
  }
  bool verify_on_extend() const { return verify_on_extend_; }
  void add_stats(std::map<std::string, double>& st) const { add_store_stats(store_.stats(), st); }

 private:
  std::uint64_t cell(const StateXYT& s) const { return morton_cell(q_.encode<E>(s.x, s.y, s.t), k_); }
  std::uint64_t col_cell(const StateXYT& s) const {
    return kc_ < 0 ? cell(s) : (morton_cell(q_.encode<E>(s.x, s.y, s.t), kc_) | (std::uint64_t{1} << 63));
  }
  bool verify_on_extend_;
  S store_;
  Quantizer q_;
  int k_;
  int kc_;
  bool best_;
  bool key_sample_;
  std::vector<std::uint32_t> buf_;
};

/// The same policy over the hardware store (issue 4): every store operation is one of the CAM's
/// instructions on quantized operands (x|y packed, t); the CAM encodes and masks in hardware, so
/// only the quantization runs in software. Writes, reads and cells are exactly MortonMemo's, so
/// `--store cam` and `--store linear` (both fully associative) build identical trees.
/// memo-nn newest uses the paper's morton_nn; best uses morton_line (the line's eight addresses).
class CamMemo {
 public:
  static constexpr bool enabled = true;

  CamMemo(const CamConfig& config, const Quantizer& q, bool best_of_line, bool key_sample, bool verify_on_extend)
      : verify_on_extend_(verify_on_extend),
        cam_(config),
        q_(q),
        separate_col_(config.col_mask_bits >= 0),
        best_(best_of_line),
        key_sample_(key_sample),
        buf_(config.entries_per_line()) {}

  template <class Score>
  [[gnu::noinline]] std::optional<std::uint32_t> nearest(const StateXYT& s, Score&& score) {
    const auto [xy, t] = operands(s);
    if (!best_) {
      const std::uint64_t a = cam_.morton_nn(xy, t);
      if (a == CamStore::kNoAddress) return std::nullopt;
      const std::uint32_t n = CamStore::entry_node(a);
      if (score(n) < std::numeric_limits<double>::infinity()) return n;
      return std::nullopt;
    }
    return best_scored(std::span(buf_).first(cam_.morton_line(xy, t, buf_)), score);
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
    if (!separate_col_ && !key_sample_) {
      cam_.morton_update(at.xy, at.t, CamStore::entry_word(node, CollisionState::NoCollision));
      return;
    }
    const Operands key = key_sample_ ? operands(sample) : at;
    cam_.morton_update(key.xy, key.t, CamStore::entry_word(node, CollisionState::Miss));
    cam_.morton_update(at.xy, at.t, CamStore::entry_word(kNoNode, CollisionState::NoCollision));
  }
  [[gnu::noinline]] void mark_collision(const StateXYT& s) {
    const auto [xy, t] = operands(s);
    cam_.morton_inval(xy, t);
    cam_.morton_update(xy, t, CamStore::entry_word(kNoNode, CollisionState::Collision));
  }
  bool verify_on_extend() const { return verify_on_extend_; }
  void add_stats(std::map<std::string, double>& st) const {
    add_store_stats(cam_.stats(), st);
    const CamCounts c = cam_.counts();
    st["cam_cycles"] = double(cam_.cycles());
    st["cam_latency"] = double(cam_.config().latency_cycles);
    st["cam_instructions"] = double(c.total());
    st["cam_update"] = double(c.update);
    st["cam_col"] = double(c.col);
    st["cam_nn"] = double(c.nn);
    st["cam_line"] = double(c.line);
    st["cam_inval"] = double(c.inval);
  }

 private:
  struct Operands {
    std::uint64_t xy, t;
  };
  Operands operands(const StateXYT& s) const {
    const MortonCoords c = q_.quantize(s.x, s.y, s.t);
    return {CamStore::pack_xy(c.x, c.y), c.t};
  }
  bool verify_on_extend_;
  CamStore cam_;
  Quantizer q_;
  bool separate_col_;
  bool best_;
  bool key_sample_;
  std::vector<std::uint32_t> buf_;
};

}  // namespace memo_policy
namespace {

using memo_policy::CamMemo;
using memo_policy::MortonMemo;

/// Runs the RRT loop with the memo policy make(quantizer).
template <class MakePolicy>
PlanResult solve_with(const PlanRequest& request, const RrtParams& rrt, const MortonParams& mp, MakePolicy&& make) {
  PlanResult r = detail::run_rrt<KdTreeIndex>(request, rrt, [&](const PlanningSpace& space) {
    // Origin at the sampling box's corner and the initial time: every sample maps into range.
    const Quantizer q{
        space.sampling_box().lo.x,      space.sampling_box().lo.y, space.t0(), mp.resolution, mp.resolution,
        mp.resolution / rrt.time_weight};
    return make(q);
  });
  r.stats["mask_bits"] = mp.mask_bits;
  r.stats["cell_size_xy"] = mp.resolution * double(1u << (mp.mask_bits / 3));
  return r;
}

template <MemoStore S, class E>
PlanResult solve_software(const PlanRequest& request, const RrtParams& rrt, const MortonParams& mp) {
  return solve_with(request, rrt, mp, [&](const Quantizer& q) {
    return MortonMemo<S, E>(mp.memo_config(request.seed), q, mp.mask_bits, mp.col_mask_bits, mp.memo_nn == "best",
                            mp.memo_key == "sample", mp.verify == "extend");
  });
}

PlanResult solve_cam(const PlanRequest& request, const RrtParams& rrt, const MortonParams& mp) {
  return solve_with(request, rrt, mp, [&](const Quantizer& q) {
    return CamMemo(mp.cam_config(request.seed), q, mp.memo_nn == "best", mp.memo_key == "sample",
                   mp.verify == "extend");
  });
}

template <MemoStore S>
PlanResult solve_store(const PlanRequest& request, const RrtParams& rrt, const MortonParams& mp) {
  if (resolve_morton_impl(mp.morton) == "bmi2") return solve_software<S, MortonBmi2>(request, rrt, mp);
  return solve_software<S, MortonMagic>(request, rrt, mp);
}

}  // namespace

std::string_view resolve_morton_impl(std::string_view requested) {
  if (requested == "auto") requested = MORTONPLAN_MORTON_DEFAULT;
  if (requested == "auto") return cpu_has_bmi2() ? "bmi2" : "portable";
  if (requested == "bmi2" && !cpu_has_bmi2()) throw InputError("--morton: bmi2 requested but this CPU has no BMI2");
  return requested == "bmi2" ? "bmi2" : "portable";
}

std::vector<ParamSpec> MortonParams::specs() {
  std::vector<ParamSpec> s = RrtParams::specs();
  s.push_back({"store",
               "Morton store: linear (the paper's software store, a sequential scan), hashed "
               "(set-associative) or cam (the paper's hardware store, a modelled content-addressable memory)",
               ParamKind::Choice,
               "hashed",
               0,
               0,
               {"linear", "hashed", "cam"}});
  s.push_back({"mask-bits",
               "k: low Morton-code bits masked to form a cell (3 per axis = a factor 2 per axis)",
               ParamKind::Integer,
               "18",
               0,
               63,
               {}});
  s.push_back({"col-mask-bits",
               "mask bits of the cells that hold collision states; -1 = the same cells as nodes "
               "(the paper)",
               ParamKind::Integer,
               "6",
               -1,
               63,
               {}});
  s.push_back({"store-capacity", "store capacity [bytes]", ParamKind::Integer, "32768", 64, 1 << 30, {}});
  s.push_back({"store-entries", "node entries per store line", ParamKind::Integer, "8", 1, 64, {}});
  s.push_back({"store-ways", "hashed store associativity [lines per set]", ParamKind::Integer, "8", 1, 4096, {}});
  s.push_back({"cam-latency",
               "cam store: cycles charged per Morton instruction (paper: 2)",
               ParamKind::Integer,
               "2",
               0,
               1000000,
               {}});
  s.push_back({"replacement", "store replacement policy", ParamKind::Choice, "lru", 0, 0, {"lru", "fifo", "random"}});
  s.push_back({"resolution",
               "Morton quantum [map units]; the time quantum is resolution / time-weight [steps]",
               ParamKind::Real,
               "0.5",
               1e-9,
               1e9,
               {}});
  s.push_back({"memo-nn",
               "which node of the sample's store line serves as nearest: newest (the paper's morton_nn) or "
               "best (the nearest earlier one among the line's entries)",
               ParamKind::Choice,
               "best",
               0,
               0,
               {"newest", "best"}});
  s.push_back({"memo-key",
               "the cell a new node is stored under: node (its own cell, the paper) or sample (the cell of "
               "the sample it was steered toward)",
               ParamKind::Choice,
               "node",
               0,
               0,
               {"node", "sample"}});
  s.push_back({"verify",
               "when a motion whose collision check the memo skipped is checked exactly: goal (only on "
               "a path to the goal, the paper) or extend (also the first time the search extends its node)",
               ParamKind::Choice,
               "extend",
               0,
               0,
               {"goal", "extend"}});
  s.push_back({"morton",
               "Morton encoder: auto (BMI2 when the CPU has it), bmi2 or portable",
               ParamKind::Choice,
               "auto",
               0,
               0,
               {"auto", "bmi2", "portable"}});
  return s;
}

MortonParams MortonParams::from(const ParamSet& p) {
  MortonParams m;
  m.store = p.text("store");
  m.mask_bits = int(p.integer("mask-bits"));
  m.col_mask_bits = int(p.integer("col-mask-bits"));
  m.capacity = std::size_t(p.integer("store-capacity"));
  m.entries = std::size_t(p.integer("store-entries"));
  m.ways = std::size_t(p.integer("store-ways"));
  m.replacement = parse_replacement(p.text("replacement"), "--replacement");
  m.resolution = p.real("resolution");
  m.morton = p.text("morton");
  m.cam_latency = static_cast<std::uint32_t>(p.integer("cam-latency"));
  m.memo_nn = p.text("memo-nn");
  const std::size_t lines = m.memo_config(1).lines();
  if (lines == 0)
    throw InputError("--store-capacity: " + std::to_string(m.capacity) + " bytes hold no line of --store-entries " +
                     std::to_string(m.entries) + " (expected >= " + std::to_string(m.entries * 8) + ")");
  if (m.store == "hashed" && m.ways > lines)
    throw InputError("--store-ways: " + std::to_string(m.ways) + " exceeds the " + std::to_string(lines) +
                     " lines of --store-capacity " + std::to_string(m.capacity));
  m.memo_key = p.text("memo-key");
  m.verify = p.text("verify");
  return m;
}

MemoConfig MortonParams::memo_config(std::uint64_t seed) const {
  MemoConfig c;
  c.capacity_bytes = capacity;
  c.entries_per_line = entries;
  c.ways = ways;
  c.replacement = replacement;
  c.seed = seed;
  return c;
}

CamConfig MortonParams::cam_config(std::uint64_t seed) const {
  CamConfig c;
  c.capacity_bytes = capacity;
  c.line_bytes = entries * 8;
  c.latency_cycles = cam_latency;
  c.replacement = replacement;
  c.seed = seed;
  c.mask_bits = mask_bits;
  c.col_mask_bits = col_mask_bits;
  return c;
}

PlanResult RrtMortonPlanner::solve(const PlanRequest& request) {
  const RrtParams rrt = RrtParams::from(request.params);
  const MortonParams mp = MortonParams::from(request.params);
  if (mp.store == "linear") return solve_store<LinearStore>(request, rrt, mp);
  if (mp.store == "cam") return solve_cam(request, rrt, mp);
  return solve_store<HashedStore>(request, rrt, mp);
}

}  // namespace mortonplan
