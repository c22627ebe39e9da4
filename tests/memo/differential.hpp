#pragma once
// The one random differential driver of the store tests. It generates a random operation sequence
// (update / nearest / nodes / collision / invalidate / clear) and applies every operation to two
// MemoStores, typically the reference model (reference_store.hpp) and a store under test, comparing
// every answer and the full MemoStats after every step. A mismatch fails the run with its name, seed
// and step, the operation and both answers.
//
// The sequence, a function of DifferentialRun only:
//  - operations: 40% update, 15% nearest, 10% nodes, 25% collision, 9.98% invalidate, 0.02% clear;
//  - nodes() fills `entries` slots (a whole line, as the planner asks) half the time, else 1 .. entries + 1;
//  - updates write kNoNode one time in six, and the states NoCollision 60%, Collision 30%, Miss 10%;
//  - cells: 80% from a hot pool of lines / 2 + 1 cells (they stay resident, so lines fill up and
//    overflow), 30% from the whole pool: the hot cells, further cells up to 3 * lines + 2 masked-looking
//    cells (i << 18), and 0 and the all-ones cell (misses and evictions).

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "mortonplan/memo/memo_store.hpp"

namespace mortonplan::test {

inline bool stats_eq(const MemoStats& a, const MemoStats& b) {
  return a.nn_lookups == b.nn_lookups && a.nn_hits == b.nn_hits && a.col_lookups == b.col_lookups &&
         a.col_hits == b.col_hits && a.updates == b.updates && a.evictions == b.evictions &&
         a.invalidations == b.invalidations && a.occupancy == b.occupancy && a.capacity == b.capacity;
}

inline std::string stats_str(const MemoStats& s) {
  return "{nn " + std::to_string(s.nn_lookups) + "/" + std::to_string(s.nn_hits) + ", col " +
         std::to_string(s.col_lookups) + "/" + std::to_string(s.col_hits) + ", upd " + std::to_string(s.updates) +
         ", evict " + std::to_string(s.evictions) + ", inval " + std::to_string(s.invalidations) + ", occ " +
         std::to_string(s.occupancy) + "/" + std::to_string(s.capacity) + "}";
}

/// One random run: its sequence is a function of these fields alone.
struct DifferentialRun {
  std::string name;         ///< reported on a mismatch
  std::size_t lines = 1;    ///< the stores' capacity in lines: sizes the cell pools
  std::size_t entries = 1;  ///< entries per line: sizes the nodes() outputs
  std::uint64_t seed = 1;
  std::size_t steps = 0;
  /// The pool holds the all-ones cell. Off for stores driven through Morton operands, whose cells
  /// never have bit 63 set; then the pool's last cell is the largest 18-bit-masked 63-bit code.
  bool all_ones_cell = true;
};

/// What a run exercised.
struct DifferentialTally {
  // Operations issued since the last clear() (which resets a CAM's instruction counts too).
  std::uint64_t updates = 0, nearest = 0, nodes = 0, collision = 0, invalidate = 0;
  std::uint64_t clears = 0;
  std::size_t full_lines = 0;  ///< nodes() answers that returned a whole line of node entries
  MemoStats total;             ///< the stats summed over the run (clear() resets a store's own)
};

enum class OpKind { Update, Nearest, Nodes, Collision, Invalidate, Clear };

struct Op {
  OpKind kind = OpKind::Clear;
  std::uint64_t cell = 0;
  std::uint32_t node = kNoNode;                 ///< Update
  CollisionState state = CollisionState::Miss;  ///< Update
  std::size_t out_size = 0;                     ///< Nodes
};

inline std::string op_str(const Op& op) {
  std::ostringstream os;
  os << std::hex << "0x" << op.cell << std::dec;
  const std::string cell = os.str();
  switch (op.kind) {
    case OpKind::Update:
      return "update(" + cell + ", " + (op.node == kNoNode ? std::string("kNoNode") : std::to_string(op.node)) +
             ", state " + std::to_string(int(op.state)) + ")";
    case OpKind::Nearest:
      return "nearest(" + cell + ")";
    case OpKind::Nodes:
      return "nodes(" + cell + ", " + std::to_string(op.out_size) + " slots)";
    case OpKind::Collision:
      return "collision(" + cell + ")";
    case OpKind::Invalidate:
      return "invalidate(" + cell + ")";
    case OpKind::Clear:
      return "clear()";
  }
  return "?";
}

/// The random operation sequence of a run (see the file comment).
class OpGenerator {
 public:
  explicit OpGenerator(const DifferentialRun& run) : rng_(run.seed * 104729 + 7), entries_(run.entries) {
    const std::size_t n = 3 * run.lines + 2;
    for (std::size_t i = 0; i < n; ++i) pool_.push_back(std::uint64_t(i + 1) << 18);
    pool_.push_back(0);
    pool_.push_back(run.all_ones_cell ? ~std::uint64_t{0} : (~std::uint64_t{0} >> 1) & ~std::uint64_t{0x3ffff});
    hot_ = run.lines / 2 + 1;
  }

  /// Every cell the sequence may use.
  const std::vector<std::uint64_t>& pool() const { return pool_; }

  Op next() {
    Op op;
    op.cell = pick(10) < 8 ? pool_[pick(hot_)] : pool_[pick(pool_.size())];
    const std::size_t r = pick(10000);
    if (r < 4000) {
      op.kind = OpKind::Update;
      op.node = pick(6) == 0 ? kNoNode : std::uint32_t(pick(1000));
      const std::size_t s = pick(10);
      op.state = s < 6 ? CollisionState::NoCollision : (s < 9 ? CollisionState::Collision : CollisionState::Miss);
    } else if (r < 5500) {
      op.kind = OpKind::Nearest;
    } else if (r < 6500) {
      op.kind = OpKind::Nodes;
      op.out_size = pick(2) == 0 ? entries_ : 1 + pick(entries_ + 1);
    } else if (r < 9000) {
      op.kind = OpKind::Collision;
    } else if (r < 9998) {
      op.kind = OpKind::Invalidate;
    } else {
      op.kind = OpKind::Clear;
    }
    return op;
  }

 private:
  std::size_t pick(std::size_t m) { return std::size_t(rng_() % m); }

  std::mt19937_64 rng_;
  std::size_t entries_;
  std::vector<std::uint64_t> pool_;
  std::size_t hot_ = 1;
};

/// What one store answered to an operation (writes answer nothing).
struct Answer {
  std::optional<std::uint32_t> nearest;
  std::vector<std::uint32_t> nodes;
  CollisionState state = CollisionState::Miss;
  bool operator==(const Answer&) const = default;
};

inline std::string answer_str(const Op& op, const Answer& a) {
  switch (op.kind) {
    case OpKind::Nearest:
      return a.nearest ? std::to_string(*a.nearest) : "nullopt";
    case OpKind::Nodes: {
      std::string s = "[";
      for (std::size_t k = 0; k < a.nodes.size(); ++k) s += (k ? ", " : "") + std::to_string(a.nodes[k]);
      return s + "]";
    }
    case OpKind::Collision:
      return "state " + std::to_string(int(a.state));
    default:
      return "-";
  }
}

template <MemoStore S>
Answer apply(S& s, const Op& op) {
  Answer a;
  switch (op.kind) {
    case OpKind::Update:
      s.update(op.cell, op.node, op.state);
      break;
    case OpKind::Nearest:
      a.nearest = s.nearest(op.cell);
      break;
    case OpKind::Nodes:
      a.nodes.assign(op.out_size, 0);
      a.nodes.resize(s.nodes(op.cell, a.nodes));
      break;
    case OpKind::Collision:
      a.state = s.collision(op.cell);
      break;
    case OpKind::Invalidate:
      s.invalidate(op.cell);
      break;
    case OpKind::Clear:
      s.clear();
      break;
  }
  return a;
}

inline void add_stats(MemoStats& sum, const MemoStats& s) {
  sum.nn_lookups += s.nn_lookups;
  sum.nn_hits += s.nn_hits;
  sum.col_lookups += s.col_lookups;
  sum.col_hits += s.col_hits;
  sum.updates += s.updates;
  sum.evictions += s.evictions;
  sum.invalidations += s.invalidations;
}

/// Runs `run` on `a` and `b` (both freshly constructed or cleared, with the same capacity), comparing
/// every answer and the stats after every step; stops at the first mismatch. Fills `tally` on success.
template <MemoStore A, MemoStore B>
::testing::AssertionResult run_differential(A& a, B& b, const DifferentialRun& run,
                                            DifferentialTally* tally = nullptr) {
  OpGenerator gen(run);
  DifferentialTally t;
  for (std::size_t step = 0; step < run.steps; ++step) {
    const Op op = gen.next();
    if (op.kind == OpKind::Clear) add_stats(t.total, a.stats());
    const Answer ra = apply(a, op);
    const Answer rb = apply(b, op);
    const auto where = [&] { return run.name + " seed " + std::to_string(run.seed) + " step " + std::to_string(step); };
    if (!(ra == rb)) {
      return ::testing::AssertionFailure()
             << where() << ": " << op_str(op) << " answered " << answer_str(op, ra) << " vs " << answer_str(op, rb);
    }
    if (!stats_eq(a.stats(), b.stats())) {
      return ::testing::AssertionFailure()
             << where() << ": after " << op_str(op) << " the stats differ: " << stats_str(a.stats()) << " vs "
             << stats_str(b.stats());
    }
    switch (op.kind) {
      case OpKind::Update:
        ++t.updates;
        break;
      case OpKind::Nearest:
        ++t.nearest;
        break;
      case OpKind::Nodes:
        ++t.nodes;
        if (op.out_size >= run.entries && ra.nodes.size() == run.entries) ++t.full_lines;
        break;
      case OpKind::Collision:
        ++t.collision;
        break;
      case OpKind::Invalidate:
        ++t.invalidate;
        break;
      case OpKind::Clear:
        t = DifferentialTally{0, 0, 0, 0, 0, t.clears + 1, t.full_lines, t.total};
        break;
    }
  }
  add_stats(t.total, a.stats());
  if (tally) *tally = t;
  return ::testing::AssertionSuccess();
}

/// The run exercised what it is meant to: evictions, invalidations, hits and misses of both kinds of
/// lookup, and nodes() answers that returned a whole line.
inline ::testing::AssertionResult exercised(const DifferentialTally& t) {
  const MemoStats& s = t.total;
  if (s.evictions > 0 && s.invalidations > 0 && s.nn_hits > 0 && s.nn_hits < s.nn_lookups && s.col_hits > 0 &&
      s.col_hits < s.col_lookups && t.full_lines > 0) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "the run did not exercise everything: " << stats_str(s) << ", "
                                       << t.full_lines << " full lines";
}

}  // namespace mortonplan::test
