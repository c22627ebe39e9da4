// CamStore, the hardware Morton store model: through the random differential driver (differential.hpp)
// against the obviously-correct ReferenceStore (one set) and the linear configuration of
// SetAssociativeStore, through both its cell interface and its instructions; its instruction interface
// against a bit-by-bit Morton reference, entry words, line semantics, the latency model and config checks.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <functional>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "differential.hpp"
#include "memo_config.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/memo/cam_store.hpp"
#include "mortonplan/memo/config_error.hpp"
#include "mortonplan/memo/set_associative_store.hpp"
#include "mortonplan/morton/morton_code.hpp"
#include "reference_store.hpp"
#include "support/expect_throw.hpp"

namespace mortonplan {
namespace {

using test::stats_eq;
using test::stats_str;

constexpr CollisionState kFree = CollisionState::NoCollision;
constexpr CollisionState kHit = CollisionState::Collision;
constexpr CollisionState kMiss = CollisionState::Miss;
constexpr Replacement kPolicies[] = {Replacement::Lru, Replacement::Fifo, Replacement::Random};

CamConfig cam_config(std::size_t lines, std::size_t entries, Replacement r, std::uint64_t seed = 1,
                     std::uint32_t latency = 2) {
  CamConfig c;
  c.memo = test::memo_config(lines, entries, r, 1, seed);
  c.latency_cycles = latency;
  return c;
}

// The linear configuration of the software store with the CAM's organisation.
SetAssociativeStore linear_twin(const CamConfig& c) { return SetAssociativeStore(c.memo, SetLayout::Linear); }

test::ReferenceStore one_set_reference(std::size_t lines, std::size_t entries, Replacement r, std::uint64_t seed) {
  return test::ReferenceStore(1, lines, entries, r, seed, [](std::uint64_t) { return std::size_t{0}; });
}

bool counts_eq(const CamCounts& a, const CamCounts& b) {
  return a.update == b.update && a.col == b.col && a.nn == b.nn && a.line == b.line && a.inval == b.inval;
}

// The instructions a differential run issued since its last clear(), as CAM counts.
CamCounts counts_of(const test::DifferentialTally& t) {
  return {t.updates, t.collision, t.nearest, t.nodes, t.invalidate};
}

std::string run_name(const char* what, Replacement r, std::size_t lines, std::size_t entries) {
  return std::string(what) + " " + std::string(to_string(r)) + " " + std::to_string(lines) + "x" +
         std::to_string(entries);
}

// The cell interface through the CAM's instructions, for a CAM whose collision cells are its node cells
// (col_mask_bits -1): a cell with its mask bits clear and bit 63 clear is the node cell of its own decoded
// coordinates, so each cell operation is exactly one instruction on those operands.
class InstructionPort {
 public:
  explicit InstructionPort(CamStore& cam) : cam_(cam) {}

  std::optional<std::uint32_t> nearest(std::uint64_t cell) {
    const auto [xy, t] = operands(cell);
    const std::uint64_t a = cam_.morton_nn(xy, t);
    if (a == CamStore::kNoAddress) return std::nullopt;
    return std::uint32_t(a);
  }
  std::size_t nodes(std::uint64_t cell, std::span<std::uint32_t> out) {
    const auto [xy, t] = operands(cell);
    return cam_.morton_line(xy, t, out);
  }
  CollisionState collision(std::uint64_t cell) {
    const auto [xy, t] = operands(cell);
    return static_cast<CollisionState>(cam_.morton_col(xy, t));
  }
  void update(std::uint64_t cell, std::uint32_t node, CollisionState state) {
    const auto [xy, t] = operands(cell);
    cam_.morton_update(xy, t, CamStore::entry_word(node, state));
  }
  void invalidate(std::uint64_t cell) {
    const auto [xy, t] = operands(cell);
    cam_.morton_inval(xy, t);
  }
  void clear() { cam_.clear(); }
  MemoStats stats() const { return cam_.stats(); }

  struct Operands {
    std::uint64_t xy, t;
  };
  static Operands operands(std::uint64_t cell) {
    const MortonCoords c = MortonReference::decode(cell);
    return {CamStore::pack_xy(c.x, c.y), c.t};
  }

 private:
  CamStore& cam_;
};
static_assert(MemoStore<InstructionPort>);

// ---- CAM vs the reference model and vs the linear store ----------------------------------------------

struct Shape {
  std::size_t lines, entries;
};
const Shape kShapes[] = {{1, 1},  {1, 2},  {1, 8},  {3, 1},   {3, 2},   {3, 8},
                         {16, 1}, {16, 2}, {16, 8}, {512, 1}, {512, 2}, {512, 8}};

TEST(CamStoreRandom, MatchesOneSetReference) {
  constexpr std::size_t kStepsPerShape = 20000;  // 12 shapes: 240k operations per policy (512 lines: 60k)
  for (Replacement r : kPolicies) {
    std::size_t total = 0;
    for (const Shape& sh : kShapes) {
      const std::uint64_t seed = 11 + sh.lines * 3 + sh.entries;
      CamStore cam(cam_config(sh.lines, sh.entries, r, seed));
      auto ref = one_set_reference(sh.lines, sh.entries, r, seed);
      const std::string name = run_name("cells", r, sh.lines, sh.entries);
      const std::size_t steps = sh.lines == 512 ? 3 * kStepsPerShape : kStepsPerShape;
      test::DifferentialTally t;
      ASSERT_TRUE(test::run_differential(cam, ref, {name, sh.lines, sh.entries, seed, steps}, &t));
      total += steps;
      EXPECT_TRUE(test::exercised(t)) << name;
      EXPECT_TRUE(counts_eq(cam.counts(), counts_of(t))) << name;
    }
    EXPECT_GE(total, 100000u);
  }
}

// The same through the instructions (morton_update / _nn / _line / _col / _inval).
TEST(CamStoreRandom, InstructionsMatchOneSetReference) {
  for (Replacement r : kPolicies) {
    for (const Shape& sh : kShapes) {
      const std::uint64_t seed = 23 + sh.lines * 5 + sh.entries;
      CamStore cam(cam_config(sh.lines, sh.entries, r, seed));
      ASSERT_EQ(cam.config().col_mask_bits, -1);
      InstructionPort port(cam);
      auto ref = one_set_reference(sh.lines, sh.entries, r, seed);
      const std::string name = run_name("instructions", r, sh.lines, sh.entries);
      const test::DifferentialRun run{name, sh.lines, sh.entries, seed, sh.lines == 512 ? 60000u : 20000u, false};
      const test::OpGenerator gen(run);
      for (const std::uint64_t cell : gen.pool()) {
        const auto [xy, t] = InstructionPort::operands(cell);
        ASSERT_EQ(cam.node_cell(xy, t), cell) << name;  // the operands address exactly the cell
        ASSERT_EQ(cam.col_cell(xy, t), cell) << name;
      }
      test::DifferentialTally t;
      ASSERT_TRUE(test::run_differential(port, ref, run, &t));
      EXPECT_TRUE(test::exercised(t)) << name;
      EXPECT_TRUE(counts_eq(cam.counts(), counts_of(t))) << name;
    }
  }
}

TEST(CamStoreRandom, MatchesLinearConfiguration) {
  const Shape shapes[] = {{1, 8}, {3, 2}, {16, 8}, {512, 8}};
  for (Replacement r : kPolicies) {
    for (const Shape& sh : shapes) {
      const std::uint64_t seed = 5 + sh.lines;
      const CamConfig c = cam_config(sh.lines, sh.entries, r, seed);
      CamStore cam(c);
      SetAssociativeStore lin = linear_twin(c);
      const std::string name = run_name("vs linear", r, sh.lines, sh.entries);
      test::DifferentialTally t;
      ASSERT_TRUE(
          test::run_differential(cam, lin, {name, sh.lines, sh.entries, seed, sh.lines == 512 ? 60000u : 20000u}, &t));
      EXPECT_TRUE(test::exercised(t)) << name;
      EXPECT_TRUE(stats_eq(cam.stats(), lin.stats())) << name;
    }
  }
  // The paper's defaults on both sides.
  CamStore cam{CamConfig{}};
  SetAssociativeStore lin(MemoConfig{}, SetLayout::Linear);
  EXPECT_TRUE(test::run_differential(cam, lin, {"vs linear paper defaults", 512, 8, 99, 60000}));
  EXPECT_EQ(cam.stats().capacity, 512u);
}

// The comparison is not vacuous: a reference with another Random seed, or another policy, is told apart.
TEST(CamStoreRandom, DifferencesAreDetected) {
  struct Case {
    Replacement cam, ref;
    std::uint64_t cam_seed, ref_seed;
  };
  const Case cases[] = {{Replacement::Random, Replacement::Random, 1, 2},
                        {Replacement::Lru, Replacement::Fifo, 1, 1},
                        {Replacement::Fifo, Replacement::Random, 1, 1}};
  for (const Case& c : cases) {
    CamStore cam(cam_config(4, 2, c.cam, c.cam_seed));
    auto ref = one_set_reference(4, 2, c.ref, c.ref_seed);
    EXPECT_FALSE(test::run_differential(cam, ref, {"differs", 4, 2, 3, 20000}))
        << to_string(c.cam) << " vs " << to_string(c.ref);
  }
}

// ---- the instruction interface ---------------------------------------------------------------------

std::uint64_t ref_node_cell(std::uint32_t x, std::uint32_t y, std::uint32_t t, int k) {
  return morton_cell(MortonReference::encode(x, y, t), k);
}
std::uint64_t ref_col_cell(std::uint32_t x, std::uint32_t y, std::uint32_t t, int k, int kc) {
  return kc < 0 ? ref_node_cell(x, y, t, k)
                : (morton_cell(MortonReference::encode(x, y, t), kc) | (std::uint64_t{1} << 63));
}

TEST(CamInstructions, CellsMatchBitByBitReference) {
  std::mt19937_64 rng(17);
  std::vector<std::array<std::uint32_t, 3>> coords = {{0, 0, 0},
                                                      {kMortonAxisMax, kMortonAxisMax, kMortonAxisMax},
                                                      {kMortonAxisMax, 0, 0},
                                                      {0, kMortonAxisMax, 0},
                                                      {0, 0, kMortonAxisMax},
                                                      {1, 2, 4}};
  for (int i = 0; i < 2000; ++i) {
    coords.push_back({std::uint32_t(rng()) & kMortonAxisMax, std::uint32_t(rng()) & kMortonAxisMax,
                      std::uint32_t(rng()) & kMortonAxisMax});
  }
  for (int k : {0, 3, 18, 30, 63}) {
    for (int kc : {-1, 0, 3, 6, 18, 63}) {
      CamConfig c;
      c.mask_bits = k;
      c.col_mask_bits = kc;
      const CamStore cam(c);
      for (const auto& [x, y, t] : coords) {
        const std::uint64_t xy = CamStore::pack_xy(x, y);
        ASSERT_EQ(cam.node_cell(xy, t), ref_node_cell(x, y, t, k)) << x << "," << y << "," << t << " k " << k;
        ASSERT_EQ(cam.col_cell(xy, t), ref_col_cell(x, y, t, k, kc)) << x << "," << y << "," << t << " kc " << kc;
        // Bits above the 21 of each axis are ignored.
        const std::uint32_t hx = x | (std::uint32_t(rng()) << 21), hy = y | (std::uint32_t(rng()) << 21);
        const std::uint64_t ht = t | (rng() << 21);
        ASSERT_EQ(cam.node_cell(CamStore::pack_xy(hx, hy), ht), cam.node_cell(xy, t));
        ASSERT_EQ(cam.col_cell(CamStore::pack_xy(hx, hy), ht), cam.col_cell(xy, t));
      }
    }
  }
  // The extremes by hand: all 63 code bits set; bit 63 only on separate collision cells.
  CamConfig c;
  c.mask_bits = 0;
  c.col_mask_bits = 0;
  const CamStore cam(c);
  const std::uint64_t max_xy = CamStore::pack_xy(kMortonAxisMax, kMortonAxisMax);
  EXPECT_EQ(cam.node_cell(max_xy, kMortonAxisMax), 0x7fff'ffff'ffff'ffffULL);
  EXPECT_EQ(cam.col_cell(max_xy, kMortonAxisMax), ~std::uint64_t{0});
  EXPECT_EQ(cam.node_cell(CamStore::pack_xy(1, 0), 0), 1u);
  EXPECT_EQ(cam.node_cell(CamStore::pack_xy(0, 1), 0), 2u);
  EXPECT_EQ(cam.node_cell(0, 1), 4u);
}

// Instructions on one store, the cell interface with reference cells on a twin: same answers, same
// stats, same counts.
TEST(CamInstructions, MatchCellInterfaceOnTwin) {
  struct Case {
    int k, kc;
    std::size_t lines, entries;
    Replacement r;
  };
  const Case cases[] = {{18, -1, 16, 8, Replacement::Lru},  {18, 6, 16, 8, Replacement::Lru},
                        {18, 6, 8, 2, Replacement::Random}, {3, 0, 32, 4, Replacement::Fifo},
                        {0, -1, 4, 1, Replacement::Lru},    {63, 63, 2, 2, Replacement::Lru}};
  for (const Case& c : cases) {
    CamConfig cfg = cam_config(c.lines, c.entries, c.r, 3);
    cfg.mask_bits = c.k;
    cfg.col_mask_bits = c.kc;
    CamStore cam(cfg), twin(cfg);
    const std::string name = "k " + std::to_string(c.k) + " kc " + std::to_string(c.kc);
    std::mt19937_64 rng(c.k * 100 + c.kc + 7);
    const int side = c.k / 3 >= 21 ? 21 : c.k / 3;  // node cell side: 2^side quanta per axis
    auto coord = [&]() -> std::uint32_t {
      // One of two node cells along the axis (the first and the last, which reaches kMortonAxisMax), at
      // one of a few offsets inside it (its first quanta, its middle, its last quantum, anywhere), so that
      // the finer collision cells repeat too.
      const std::uint32_t base = rng() % 2 == 0 ? 0 : (kMortonAxisMax >> side) << side;
      const std::uint32_t span = (1u << side) - 1;
      const std::uint32_t offsets[] = {0, 1, 3, span / 2, span, std::uint32_t(rng())};
      return base + (offsets[rng() % std::size(offsets)] & span);
    };
    std::vector<std::uint32_t> oa(c.entries + 1), ob(c.entries + 1);
    for (int i = 0; i < 20000; ++i) {
      const std::uint32_t x = coord(), y = coord(), t = coord();
      const std::uint64_t xy = CamStore::pack_xy(x, y);
      const std::uint64_t nc = ref_node_cell(x, y, t, c.k), cc = ref_col_cell(x, y, t, c.k, c.kc);
      const std::size_t op = rng() % 100;
      if (op < 40) {
        const std::uint32_t node = rng() % 3 == 0 ? kNoNode : std::uint32_t(rng() % 500);
        const CollisionState st = CollisionState(rng() % 3);
        cam.morton_update(xy, t, CamStore::entry_word(node, st));
        twin.update(node == kNoNode ? cc : nc, node, st);
      } else if (op < 55) {
        const std::uint64_t a = cam.morton_nn(xy, t);
        const auto b = twin.nearest(nc);
        ASSERT_EQ(a, b ? std::uint64_t{*b} : CamStore::kNoAddress) << name << " op " << i;
      } else if (op < 65) {
        const std::size_t na = cam.morton_line(xy, t, oa), nb = twin.nodes(nc, ob);
        ASSERT_EQ(na, nb) << name << " op " << i;
        for (std::size_t k = 0; k < na; ++k) ASSERT_EQ(oa[k], ob[k]) << name << " op " << i;
      } else if (op < 95) {
        ASSERT_EQ(cam.morton_col(xy, t), std::uint64_t(twin.collision(cc))) << name << " op " << i;
      } else {
        cam.morton_inval(xy, t);
        twin.invalidate(cc);
      }
      ASSERT_TRUE(stats_eq(cam.stats(), twin.stats()))
          << name << " op " << i << ": " << stats_str(cam.stats()) << " vs " << stats_str(twin.stats());
      ASSERT_TRUE(counts_eq(cam.counts(), twin.counts())) << name << " op " << i;
    }
    const MemoStats st = cam.stats();
    EXPECT_GT(st.nn_hits, 0u) << name;
    EXPECT_GT(st.col_hits, 0u) << name;
    EXPECT_GT(st.updates, 0u) << name;
    EXPECT_GT(st.invalidations, 0u) << name;
  }
}

// ---- entry words -------------------------------------------------------------------------------------

static_assert(CamStore::entry_word(5, CollisionState::Collision) == ((1ull << 56) | 5));
static_assert(CamStore::entry_word(kNoNode, CollisionState::NoCollision) == CamStore::kNoAddress);
static_assert(CamStore::entry_node(CamStore::kNoAddress) == kNoNode);
static_assert(CamStore::pack_xy(3, 4) == (3ull | (4ull << 32)));

TEST(CamEntryWord, RoundTrips) {
  for (std::uint32_t node : {0u, 1u, 12345u, 0x7fffffffu, 0xfffffffeu, kNoNode}) {
    for (CollisionState st : {kFree, kHit, kMiss}) {
      const std::uint64_t w = CamStore::entry_word(node, st);
      EXPECT_EQ(w >> 56, std::uint64_t(st)) << node;  // the state in the top 8 bits
      EXPECT_EQ(w & CamStore::kNoAddress, node == kNoNode ? CamStore::kNoAddress : std::uint64_t{node});
      EXPECT_EQ(CamStore::entry_node(w), node);
      EXPECT_EQ(CamStore::entry_state(w), st);
    }
  }
  // Addresses that are not node indices read as kNoNode; unknown state bytes read as Miss.
  EXPECT_EQ(CamStore::entry_node(0xffffffffULL), kNoNode);
  EXPECT_EQ(CamStore::entry_node(0x1'0000'0000ULL), kNoNode);
  EXPECT_EQ(CamStore::entry_state(3ull << 56), kMiss);
  EXPECT_EQ(CamStore::entry_state(0xffull << 56), kMiss);
  EXPECT_EQ(CamStore::pack_xy(0xffffffffu, 0), 0xffffffffULL);
  EXPECT_EQ(CamStore::pack_xy(0, 0xffffffffu), 0xffffffff00000000ULL);
}

TEST(CamEntryWord, NonNodeAddressesAreStateOnlyEntries) {
  CamConfig c = cam_config(4, 2, Replacement::Lru);
  c.col_mask_bits = 6;  // state-only entries go to the (separate) collision cells
  CamStore cam(c);
  const std::uint64_t xy = CamStore::pack_xy(100, 200);
  cam.morton_update(xy, 7, (std::uint64_t{1} << 56) | 0xffffffffULL);  // not a node index: a state-only entry
  EXPECT_EQ(cam.morton_nn(xy, 7), CamStore::kNoAddress);               // nothing in the node cell
  EXPECT_EQ(cam.morton_col(xy, 7), std::uint64_t(kHit));
  EXPECT_EQ(cam.collision(cam.col_cell(xy, 7)), kHit);
  cam.morton_update(xy, 7, (std::uint64_t{9} << 56) | 42);  // unknown state byte: stored as Miss
  EXPECT_EQ(cam.morton_nn(xy, 7), 42u);
  EXPECT_EQ(cam.collision(cam.node_cell(xy, 7)), kMiss);
}

// ---- line semantics through the instructions -------------------------------------------------------

// Coordinates inside one k = 18 node cell (64 quanta per axis): entry i of a line.
std::uint64_t xy_in_cell(int i) { return CamStore::pack_xy(64 * 5 + std::uint32_t(i), 64 * 9 + std::uint32_t(i) * 3); }
constexpr std::uint64_t kT = 64 * 2 + 1;

TEST(CamLine, NineUpdatesKeepTheNewestEight) {
  CamStore cam{CamConfig{}};
  ASSERT_EQ(cam.config().entries_per_line(), 8u);
  const std::uint64_t cell = cam.node_cell(xy_in_cell(0), kT);
  for (int i = 1; i <= 9; ++i) {
    ASSERT_EQ(cam.node_cell(xy_in_cell(i), kT), cell);
    cam.morton_update(xy_in_cell(i), kT, CamStore::entry_word(std::uint32_t(100 + i), kFree));
  }
  EXPECT_EQ(cam.morton_nn(xy_in_cell(0), kT), 109u);  // the newest
  std::vector<std::uint32_t> out(16, 0);
  ASSERT_EQ(cam.morton_line(xy_in_cell(0), kT, out), 8u);
  for (std::size_t k = 0; k < 8; ++k) EXPECT_EQ(out[k], 109 - k);  // 109..102; 101 was replaced
  const MemoStats st = cam.stats();
  EXPECT_EQ(st.occupancy, 1u);
  EXPECT_EQ(st.evictions, 0u);
  EXPECT_EQ(st.nn_lookups, 2u);
  EXPECT_EQ(st.nn_hits, 2u);
}

TEST(CamLine, CollisionIsAnOr) {
  CamStore cam{CamConfig{}};
  const std::uint64_t xy = xy_in_cell(0);
  EXPECT_EQ(cam.morton_col(xy, kT), std::uint64_t(kMiss));  // miss
  cam.morton_update(xy_in_cell(1), kT, CamStore::entry_word(1, kFree));
  EXPECT_EQ(cam.morton_col(xy, kT), std::uint64_t(kFree));
  cam.morton_update(xy_in_cell(2), kT, CamStore::entry_word(kNoNode, kHit));
  EXPECT_EQ(cam.morton_col(xy, kT), std::uint64_t(kHit));
  for (int i = 0; i < 6; ++i) cam.morton_update(xy_in_cell(3), kT, CamStore::entry_word(2, kFree));
  EXPECT_EQ(cam.morton_col(xy, kT), std::uint64_t(kHit));     // one Collision among eight entries
  cam.morton_update(xy, kT, CamStore::entry_word(3, kFree));  // replaces the oldest, (1, NoCollision)
  EXPECT_EQ(cam.morton_col(xy, kT), std::uint64_t(kHit));
  cam.morton_update(xy, kT, CamStore::entry_word(4, kFree));  // replaces the Collision entry
  EXPECT_EQ(cam.morton_col(xy, kT), std::uint64_t(kFree));
  EXPECT_EQ(cam.stats().col_hits, 5u);
}

TEST(CamLine, NoCollisionOnlyWhenAllEntriesSaySo) {
  CamStore cam{CamConfig{}};
  const std::uint64_t xy = xy_in_cell(0);
  cam.morton_update(xy, kT, CamStore::entry_word(1, kFree));
  cam.morton_update(xy, kT, CamStore::entry_word(2, kFree));
  EXPECT_EQ(cam.morton_col(xy, kT), std::uint64_t(kFree));
  cam.morton_update(xy, kT, CamStore::entry_word(3, kMiss));  // unknown
  EXPECT_EQ(cam.morton_col(xy, kT), std::uint64_t(kMiss));
  EXPECT_EQ(cam.morton_nn(xy, kT), 3u);
  EXPECT_EQ(cam.stats().col_hits, 1u);
  EXPECT_EQ(cam.stats().col_lookups, 2u);
}

TEST(CamLine, ReadMissChangesNothing) {
  CamStore cam(cam_config(2, 1, Replacement::Lru));
  const CamStore probe(cam_config(2, 1, Replacement::Lru));
  const std::uint64_t a = CamStore::pack_xy(0, 0), b = CamStore::pack_xy(64, 0), c = CamStore::pack_xy(128, 0),
                      d = CamStore::pack_xy(192, 0);
  ASSERT_NE(probe.node_cell(a, 0), probe.node_cell(b, 0));
  cam.morton_update(a, 0, CamStore::entry_word(1, kFree));
  cam.morton_update(b, 0, CamStore::entry_word(2, kFree));
  std::vector<std::uint32_t> out(4);
  EXPECT_EQ(cam.morton_nn(c, 0), CamStore::kNoAddress);  // read misses: no allocation, no reference
  EXPECT_EQ(cam.morton_col(c, 0), std::uint64_t(kMiss));
  EXPECT_EQ(cam.morton_line(c, 0, out), 0u);
  cam.morton_inval(c, 0);  // not present: nothing dropped
  EXPECT_EQ(cam.stats().occupancy, 2u);
  EXPECT_EQ(cam.stats().invalidations, 0u);
  cam.morton_update(d, 0, CamStore::entry_word(4, kFree));  // evicts a, still the least recently referenced
  EXPECT_EQ(cam.morton_nn(a, 0), CamStore::kNoAddress);
  EXPECT_EQ(cam.morton_nn(b, 0), 2u);
  EXPECT_EQ(cam.morton_nn(d, 0), 4u);
  EXPECT_EQ(cam.stats().evictions, 1u);
}

TEST(CamLine, ReadHitIsAnLruReference) {
  const std::uint64_t a = CamStore::pack_xy(0, 0), b = CamStore::pack_xy(64, 0), c = CamStore::pack_xy(128, 0);
  for (int how = 0; how < 3; ++how) {
    CamStore cam(cam_config(2, 1, Replacement::Lru));
    cam.morton_update(a, 0, CamStore::entry_word(kNoNode, kFree));
    cam.morton_update(b, 0, CamStore::entry_word(2, kFree));
    // A hit is a reference even when it returns no node (a holds only a state).
    std::vector<std::uint32_t> out(2);
    if (how == 0) {
      EXPECT_EQ(cam.morton_nn(a, 0), CamStore::kNoAddress);
    }
    if (how == 1) {
      EXPECT_EQ(cam.morton_col(a, 0), std::uint64_t(kFree));
    }
    if (how == 2) {
      EXPECT_EQ(cam.morton_line(a, 0, out), 0u);
    }
    cam.morton_update(c, 0, CamStore::entry_word(3, kFree));  // evicts b
    EXPECT_EQ(cam.morton_col(a, 0), std::uint64_t(kFree)) << how;
    EXPECT_EQ(cam.morton_col(b, 0), std::uint64_t(kMiss)) << how;
    EXPECT_EQ(cam.morton_nn(c, 0), 3u) << how;
  }
  // Without the read, a is the victim; FIFO ignores the read.
  for (Replacement r : {Replacement::Lru, Replacement::Fifo}) {
    CamStore cam(cam_config(2, 1, r));
    cam.morton_update(a, 0, CamStore::entry_word(1, kFree));
    cam.morton_update(b, 0, CamStore::entry_word(2, kFree));
    if (r == Replacement::Fifo) {
      EXPECT_EQ(cam.morton_nn(a, 0), 1u);
    }
    cam.morton_update(c, 0, CamStore::entry_word(3, kFree));
    EXPECT_EQ(cam.morton_nn(a, 0), CamStore::kNoAddress) << to_string(r);
    EXPECT_EQ(cam.morton_nn(b, 0), 2u) << to_string(r);
  }
}

TEST(CamLine, InvalidateDropsTheCollisionCellLine) {
  CamConfig cfg = cam_config(4, 2, Replacement::Lru);
  cfg.col_mask_bits = 6;
  CamStore cam(cfg);
  const std::uint64_t xy = CamStore::pack_xy(100, 200);
  cam.morton_update(xy, 5, CamStore::entry_word(7, kMiss));        // node cell
  cam.morton_update(xy, 5, CamStore::entry_word(kNoNode, kFree));  // collision cell
  EXPECT_EQ(cam.stats().occupancy, 2u);
  cam.morton_inval(xy, 5);
  EXPECT_EQ(cam.morton_col(xy, 5), std::uint64_t(kMiss));
  EXPECT_EQ(cam.morton_nn(xy, 5), 7u);  // the node line stays
  EXPECT_EQ(cam.stats().occupancy, 1u);
  EXPECT_EQ(cam.stats().invalidations, 1u);
}

// ---- timing ------------------------------------------------------------------------------------------

TEST(CamTiming, EveryOperationCostsTheLatency) {
  for (std::uint32_t lat : {0u, 1u, 2u, 7u, 100u}) {
    CamStore cam(cam_config(2, 2, Replacement::Lru, 1, lat));
    EXPECT_EQ(cam.config().latency_cycles, lat);
    std::vector<std::uint32_t> out(4);
    const std::uint64_t xy = CamStore::pack_xy(3, 4), cell = cam.node_cell(xy, 5);
    // Each operation, on a miss and on a hit (the store holds cell after the first update).
    using Op = std::function<void()>;
    const std::pair<const char*, Op> ops[] = {
        {"morton_nn", [&] { cam.morton_nn(xy, 5); }},
        {"morton_col", [&] { cam.morton_col(xy, 5); }},
        {"morton_line", [&] { cam.morton_line(xy, 5, out); }},
        {"nearest", [&] { cam.nearest(cell); }},
        {"collision", [&] { cam.collision(cell); }},
        {"nodes", [&] { cam.nodes(cell, out); }},
        {"morton_update", [&] { cam.morton_update(xy, 5, CamStore::entry_word(1, kFree)); }},
        {"update", [&] { cam.update(cell, 2, kHit); }},
        {"morton_inval", [&] { cam.morton_inval(xy, 5); }},
        {"invalidate", [&] { cam.invalidate(cell); }},
        {"update (miss)", [&] { cam.update(cell, 3, kFree); }},
        {"nearest (hit)", [&] { cam.nearest(cell); }},
        {"morton_col (hit)", [&] { cam.morton_col(xy, 5); }},
        {"morton_line (hit)", [&] { cam.morton_line(xy, 5, out); }},
        {"invalidate (hit)", [&] { cam.invalidate(cell); }},
    };
    for (const auto& [what, op] : ops) {
      const std::uint64_t before = cam.cycles();
      const CamCounts cb = cam.counts();
      op();
      EXPECT_EQ(cam.cycles() - before, lat) << what << " latency " << lat;
      EXPECT_EQ(cam.counts().total(), cb.total() + 1) << what;
    }
    // Free: queries of the model itself.
    const std::uint64_t before = cam.cycles();
    (void)cam.stats();
    (void)cam.counts();
    (void)cam.node_cell(xy, 5);
    (void)cam.col_cell(xy, 5);
    EXPECT_EQ(cam.cycles(), before);
  }
}

TEST(CamTiming, CountsPerKind) {
  CamStore cam(cam_config(2, 2, Replacement::Lru, 1, 3));
  std::vector<std::uint32_t> out(4);
  const std::uint64_t xy = CamStore::pack_xy(3, 4), cell = cam.node_cell(xy, 5);
  cam.morton_update(xy, 5, CamStore::entry_word(1, kFree));
  cam.update(cell, 2, kFree);
  cam.update(cell + (1ull << 18), 2, kFree);
  cam.morton_col(xy, 5);
  cam.collision(cell);
  cam.morton_nn(xy, 5);
  cam.nearest(cell);
  cam.nearest(cell);
  cam.morton_line(xy, 5, out);
  cam.nodes(cell, out);
  cam.morton_inval(xy, 5);
  const CamCounts c = cam.counts();
  EXPECT_EQ(c.update, 3u);
  EXPECT_EQ(c.col, 2u);
  EXPECT_EQ(c.nn, 3u);
  EXPECT_EQ(c.line, 2u);
  EXPECT_EQ(c.inval, 1u);
  EXPECT_EQ(c.total(), 11u);
  EXPECT_EQ(cam.cycles(), 33u);
}

TEST(CamTiming, RandomSequenceAndClear) {
  for (std::uint32_t lat : {0u, 1u, 2u, 7u, 100u}) {
    const CamConfig c = cam_config(8, 2, Replacement::Lru, 1, lat);
    CamStore cam(c);
    SetAssociativeStore lin = linear_twin(c);
    test::DifferentialTally t;
    ASSERT_TRUE(test::run_differential(cam, lin, {"timing", 8, 2, lat + 1, 5000}, &t));
    EXPECT_TRUE(counts_eq(cam.counts(), counts_of(t))) << lat;
    EXPECT_EQ(cam.cycles(), cam.counts().total() * lat);
    EXPECT_GT(cam.counts().total(), 0u);
    cam.clear();
    EXPECT_TRUE(counts_eq(cam.counts(), CamCounts{}));
    EXPECT_EQ(cam.cycles(), 0u);
    EXPECT_TRUE(stats_eq(cam.stats(), MemoStats{0, 0, 0, 0, 0, 0, 0, 0, 8}));
  }
}

TEST(CamStore, ClearReplaysLikeAFreshStore) {
  CamStore cam(cam_config(3, 2, Replacement::Random, 7));
  for (std::uint64_t i = 1; i <= 40; ++i) cam.update(i << 18, std::uint32_t(i), kHit);
  cam.clear();
  for (std::uint64_t i = 1; i <= 40; ++i) EXPECT_EQ(cam.collision(i << 18), kMiss);
  cam.clear();
  CamStore fresh(cam_config(3, 2, Replacement::Random, 7));
  for (std::uint64_t i = 1; i <= 200; ++i) {
    cam.update((i % 9 + 1) << 18, std::uint32_t(i), kFree);
    fresh.update((i % 9 + 1) << 18, std::uint32_t(i), kFree);
    ASSERT_EQ(cam.nearest((i % 5 + 1) << 18), fresh.nearest((i % 5 + 1) << 18)) << i;
  }
  EXPECT_TRUE(stats_eq(cam.stats(), fresh.stats()));
  EXPECT_GT(cam.stats().evictions, 0u);
}

// ---- configuration -----------------------------------------------------------------------------------

TEST(CamConfigCheck, PaperDefaults) {
  const CamConfig c;
  EXPECT_EQ(c.lines(), 512u);
  EXPECT_EQ(c.entries_per_line(), 8u);
  EXPECT_EQ(c.latency_cycles, 2u);
  EXPECT_EQ(c.mask_bits, 18);
  EXPECT_EQ(c.col_mask_bits, -1);
  EXPECT_EQ(c.memo.replacement, Replacement::Lru);
  EXPECT_EQ(c.memo.entry_bytes, 8u);
  EXPECT_EQ(c.line_bytes(), 64u);
  CamStore cam(c);
  EXPECT_EQ(cam.stats().capacity, 512u);
  // 512 distinct cells fit without eviction.
  for (std::uint64_t i = 0; i < 512; ++i) cam.update(i << 18, std::uint32_t(i), kFree);
  EXPECT_EQ(cam.stats().evictions, 0u);
  EXPECT_EQ(cam.stats().occupancy, 512u);
  cam.update(512ull << 18, 512, kFree);
  EXPECT_EQ(cam.stats().evictions, 1u);
  EXPECT_EQ(cam.nearest(0), std::nullopt);  // the least recently referenced
}

// A config and the ConfigError it must raise.
struct BadConfig {
  const char* what;
  std::function<void(CamConfig&)> edit;  // applied to the paper's default config
  const char* field;
  std::string message;  // the message after "cam config: "
};

TEST(CamConfigCheck, BadConfigsThrowConfigErrorsNamingTheField) {
  const BadConfig bad[] = {
      {"no entries", [](CamConfig& c) { c.memo.entries_per_line = 0; }, "entries_per_line",
       "entries_per_line is 0 (expected >= 1)"},
      {"4-byte entries", [](CamConfig& c) { c.memo.entry_bytes = 4; }, "entry_bytes",
       "entry_bytes 4 is not the 8-byte entry word (expected 8)"},
      {"0-byte entries", [](CamConfig& c) { c.memo.entry_bytes = 0; }, "entry_bytes", "entry_bytes 0 is not"},
      {"2^32 entries",
       [](CamConfig& c) {
         c.memo.entries_per_line = std::size_t{1} << 32;
         c.memo.capacity_bytes = std::size_t{1} << 36;  // 2 lines
       },
       "entries_per_line", "entries_per_line exceeds 2^32 - 1"},
      {"capacity < one line", [](CamConfig& c) { c.memo.capacity_bytes = 63; }, "capacity_bytes",
       "capacity_bytes 63 gives 0 lines (expected >= entries_per_line * entry_bytes = 64)"},
      {"capacity 0", [](CamConfig& c) { c.memo.capacity_bytes = 0; }, "capacity_bytes",
       "capacity_bytes 0 gives 0 lines"},
      {"2^31 + 1 lines", [](CamConfig& c) { c.memo.capacity_bytes = ((std::size_t{1} << 31) + 1) * 64; },
       "capacity_bytes", "capacity_bytes 137438953536 gives 2147483649 lines (expected at most 2^31)"},
      {"no policy", [](CamConfig& c) { c.memo.replacement = Replacement(7); }, "replacement",
       "replacement 7 is not a policy (expected lru, fifo or random)"},
      {"mask_bits 64", [](CamConfig& c) { c.mask_bits = 64; }, "mask_bits",
       "mask_bits 64 is out of range (expected 0..63)"},
      {"mask_bits -1", [](CamConfig& c) { c.mask_bits = -1; }, "mask_bits", "mask_bits -1 is out of range"},
      {"col_mask_bits -2", [](CamConfig& c) { c.col_mask_bits = -2; }, "col_mask_bits",
       "col_mask_bits -2 is out of range (expected -1 for the node cells, or 0..63)"},
      {"col_mask_bits 64", [](CamConfig& c) { c.col_mask_bits = 64; }, "col_mask_bits",
       "col_mask_bits 64 is out of range"},
  };
  for (const BadConfig& b : bad) {
    CamConfig c;
    b.edit(c);
    EXPECT_THROWS_MESSAGE(CamStore{c}, ConfigError, ::testing::StartsWith("cam config: " + b.message)) << b.what;
    EXPECT_THAT([&] { CamStore s(c); },
                ::testing::Throws<ConfigError>(::testing::Property(&ConfigError::field, ::testing::StrEq(b.field))))
        << b.what;
  }
  // The edges are accepted.
  CamConfig c;
  for (int k : {0, 63}) {
    c = CamConfig{};
    c.mask_bits = k;
    c.col_mask_bits = k;
    EXPECT_NO_THROW(CamStore{c});
  }
  c = CamConfig{};
  c.memo.ways = 0;  // unused by the CAM
  EXPECT_NO_THROW(CamStore{c});
  c = cam_config(1, 1, Replacement::Lru);  // one line of one entry
  c.latency_cycles = 0;
  EXPECT_NO_THROW(CamStore{c});
  EXPECT_EQ(c.lines(), 1u);
  EXPECT_EQ(c.entries_per_line(), 1u);
  EXPECT_EQ(c.line_bytes(), 8u);
  c.memo.entries_per_line = 0;
  EXPECT_EQ(c.lines(), 0u);
}

}  // namespace
}  // namespace mortonplan
