// SetAssociativeStore, in its linear and hashed configurations, against the obviously-correct
// ReferenceStore through the random differential driver (differential.hpp), plus directed tests of the
// line semantics of memo_store.hpp and of the config checks.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <random>
#include <string>
#include <vector>

#include "differential.hpp"
#include "memo_config.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/memo/config_error.hpp"
#include "mortonplan/memo/set_associative_store.hpp"
#include "reference_store.hpp"
#include "support/expect_throw.hpp"

namespace mortonplan {
namespace {

static_assert(MemoStore<SetAssociativeStore>);
static_assert(MemoStore<test::ReferenceStore>);

constexpr CollisionState kFree = CollisionState::NoCollision;
constexpr CollisionState kHit = CollisionState::Collision;
constexpr CollisionState kMiss = CollisionState::Miss;

MemoConfig config(std::size_t lines, std::size_t entries, Replacement r, std::size_t ways = 1, std::uint64_t seed = 1) {
  return test::memo_config(lines, entries, r, ways, seed);
}

test::ReferenceStore one_set_reference(std::size_t lines, std::size_t entries, Replacement r, std::uint64_t seed) {
  return test::ReferenceStore(1, lines, entries, r, seed, [](std::uint64_t) { return std::size_t{0}; });
}

std::string run_name(const char* what, Replacement r, std::size_t lines, std::size_t entries) {
  return std::string(what) + " " + std::string(to_string(r)) + " " + std::to_string(lines) + "x" +
         std::to_string(entries);
}

// ---- random differential runs against the reference model -------------------------------------------

struct Shape {
  std::size_t lines, entries;
};
// Small capacities: evictions, line fills and invalidations are frequent.
const Shape kShapes[] = {{1, 1}, {2, 2}, {3, 1}, {5, 3}, {8, 2}, {16, 4}};
constexpr Replacement kPolicies[] = {Replacement::Lru, Replacement::Fifo, Replacement::Random};
constexpr std::size_t kSteps = 100000;

TEST(SetAssociativeRandom, LinearMatchesFullyAssociativeReference) {
  for (Replacement r : kPolicies) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const Shape sh = kShapes[(seed * 2 + std::size_t(r)) % std::size(kShapes)];
      SetAssociativeStore store(config(sh.lines, sh.entries, r, 1, seed), SetLayout::Linear);
      ASSERT_EQ(store.sets(), 1u);
      ASSERT_EQ(store.ways(), sh.lines);
      auto ref = one_set_reference(sh.lines, sh.entries, r, seed);
      test::DifferentialTally t;
      ASSERT_TRUE(test::run_differential(
          store, ref, {run_name("linear", r, sh.lines, sh.entries), sh.lines, sh.entries, seed, kSteps}, &t));
      EXPECT_TRUE(test::exercised(t)) << run_name("linear", r, sh.lines, sh.entries);
    }
  }
}

TEST(SetAssociativeRandom, LinearManyShapesShorterRuns) {
  for (Replacement r : kPolicies) {
    for (const Shape& sh : kShapes) {
      SetAssociativeStore store(config(sh.lines, sh.entries, r, 1, 42), SetLayout::Linear);
      auto ref = one_set_reference(sh.lines, sh.entries, r, 42);
      test::DifferentialTally t;
      const std::string name = run_name("linear shapes", r, sh.lines, sh.entries);
      ASSERT_TRUE(test::run_differential(store, ref, {name, sh.lines, sh.entries, 42 + sh.lines, 20000}, &t));
      EXPECT_TRUE(test::exercised(t)) << name;
    }
  }
}

TEST(SetAssociativeRandom, HashedOneSetMatchesFullyAssociativeReference) {
  for (Replacement r : kPolicies) {
    for (std::uint64_t seed = 4; seed <= 6; ++seed) {
      const Shape sh = kShapes[(seed + std::size_t(r)) % std::size(kShapes)];
      SetAssociativeStore store(config(sh.lines, sh.entries, r, sh.lines, seed), SetLayout::Hashed);
      ASSERT_EQ(store.sets(), 1u);
      auto ref = one_set_reference(sh.lines, sh.entries, r, seed);
      test::DifferentialTally t;
      const std::string name = run_name("hashed/1", r, sh.lines, sh.entries);
      ASSERT_TRUE(test::run_differential(store, ref, {name, sh.lines, sh.entries, seed, kSteps}, &t));
      EXPECT_TRUE(test::exercised(t)) << name;
    }
  }
}

TEST(SetAssociativeRandom, HashedSeveralSetsMatchPerSetReference) {
  struct HShape {
    std::size_t lines, ways, entries;
  };
  // {18, 4}: 4 sets, 2 lines unused (rounding down); {6, 3}: 2 sets, the smallest shape that needs a set index.
  const HShape shapes[] = {{8, 2, 2}, {12, 3, 1}, {18, 4, 3}, {16, 1, 2}, {6, 3, 2}};
  for (Replacement r : kPolicies) {
    for (std::uint64_t seed = 7; seed <= 9; ++seed) {
      const HShape sh = shapes[(seed + std::size_t(r)) % std::size(shapes)];
      SetAssociativeStore store(config(sh.lines, sh.entries, r, sh.ways, seed), SetLayout::Hashed);
      const std::size_t sets = sh.lines / sh.ways;
      ASSERT_EQ(store.sets(), sets);
      ASSERT_EQ(store.ways(), sh.ways);
      test::ReferenceStore ref(sets, sh.ways, sh.entries, r, seed,
                               [sets](std::uint64_t cell) { return detail::memo_set_index(cell, sets); });
      test::DifferentialTally t;
      const std::string name = run_name("hashed/sets", r, sh.lines, sh.entries);
      ASSERT_TRUE(test::run_differential(store, ref, {name, sets * sh.ways, sh.entries, seed, kSteps}, &t));
      EXPECT_EQ(store.stats().capacity, sets * sh.ways);
      EXPECT_TRUE(test::exercised(t)) << name;
    }
  }
}

// The comparison is not vacuous: a reference with the wrong set function, another policy or another
// Random seed is told apart.
TEST(SetAssociativeRandom, DifferencesAreDetected) {
  {
    SetAssociativeStore store(config(8, 2, Replacement::Lru, 2, 1), SetLayout::Hashed);
    test::ReferenceStore ref(4, 2, 2, Replacement::Lru, 1,
                             [](std::uint64_t cell) { return std::size_t(cell >> 18) % 4; });
    EXPECT_FALSE(test::run_differential(store, ref, {"wrong set function", 8, 2, 1, 20000}));
  }
  struct Case {
    Replacement store, ref;
    std::uint64_t store_seed, ref_seed;
  };
  const Case cases[] = {{Replacement::Random, Replacement::Random, 1, 2},
                        {Replacement::Lru, Replacement::Fifo, 1, 1},
                        {Replacement::Fifo, Replacement::Random, 1, 1}};
  for (SetLayout layout : {SetLayout::Linear, SetLayout::Hashed}) {
    for (const Case& c : cases) {
      SetAssociativeStore store(config(4, 2, c.store, 4, c.store_seed), layout);
      auto ref = one_set_reference(4, 2, c.ref, c.ref_seed);
      EXPECT_FALSE(test::run_differential(store, ref, {"differs", 4, 2, 3, 20000}))
          << to_string(layout) << " " << to_string(c.store) << " vs " << to_string(c.ref);
    }
  }
}

// ---- directed tests, for both configurations ------------------------------------------------------

class StoreTest : public ::testing::TestWithParam<SetLayout> {
 protected:
  // A fully associative store of `lines` lines (hashed: one set of ways == lines).
  SetAssociativeStore make(std::size_t lines, std::size_t entries, Replacement r = Replacement::Lru) const {
    return SetAssociativeStore(config(lines, entries, r, lines), GetParam());
  }
};
INSTANTIATE_TEST_SUITE_P(Layouts, StoreTest, ::testing::Values(SetLayout::Linear, SetLayout::Hashed),
                         [](const ::testing::TestParamInfo<SetLayout>& info) {
                           return std::string(to_string(info.param));
                         });

constexpr std::uint64_t A = 1ull << 18, B = 2ull << 18, C = 3ull << 18, D = 4ull << 18;

TEST_P(StoreTest, MissOnMiss) {
  auto s = make(4, 2);
  EXPECT_EQ(s.nearest(A), std::nullopt);
  EXPECT_EQ(s.collision(A), kMiss);
  const MemoStats st = s.stats();
  EXPECT_EQ(st.nn_lookups, 1u);
  EXPECT_EQ(st.nn_hits, 0u);
  EXPECT_EQ(st.col_lookups, 1u);
  EXPECT_EQ(st.col_hits, 0u);
  EXPECT_EQ(st.occupancy, 0u);
  EXPECT_EQ(st.capacity, 4u);
}

TEST_P(StoreTest, CollisionIsAnOrOverEntries) {
  auto s = make(4, 4);
  s.update(A, 1, kFree);
  EXPECT_EQ(s.collision(A), kFree);
  s.update(A, 2, kHit);
  EXPECT_EQ(s.collision(A), kHit);
  s.update(A, 3, kFree);
  EXPECT_EQ(s.collision(A), kHit);
  EXPECT_EQ(s.nearest(A), 3u);
  EXPECT_EQ(s.stats().col_hits, 3u);
}

TEST_P(StoreTest, NoCollisionOnlyWhenAllEntriesSaySo) {
  auto s = make(4, 4);
  s.update(A, 1, kFree);
  s.update(A, 2, kFree);
  EXPECT_EQ(s.collision(A), kFree);
  s.update(A, 3, kMiss);  // unknown state: the line no longer answers NoCollision
  EXPECT_EQ(s.collision(A), kMiss);
  EXPECT_EQ(s.stats().col_hits, 1u);
  s.update(A, 4, kHit);
  EXPECT_EQ(s.collision(A), kHit);
}

TEST_P(StoreTest, FullLineReplacesItsOldestEntry) {
  auto s = make(2, 2);
  s.update(A, 1, kHit);
  s.update(A, 2, kFree);
  EXPECT_EQ(s.collision(A), kHit);
  s.update(A, 3, kFree);  // drops (1, Collision)
  EXPECT_EQ(s.collision(A), kFree);
  EXPECT_EQ(s.nearest(A), 3u);
  s.update(A, kNoNode, kFree);  // drops (2, .); entries: 3, kNoNode
  EXPECT_EQ(s.nearest(A), 3u);
  s.update(A, kNoNode, kFree);  // drops 3: no node left
  EXPECT_EQ(s.nearest(A), std::nullopt);
  EXPECT_EQ(s.stats().occupancy, 1u);
  EXPECT_EQ(s.stats().evictions, 0u);
}

TEST_P(StoreTest, NoNodeEntriesRecordOnlyAState) {
  auto s = make(4, 4);
  s.update(A, kNoNode, kFree);
  EXPECT_EQ(s.nearest(A), std::nullopt);
  EXPECT_EQ(s.collision(A), kFree);
  s.update(A, 7, kFree);
  s.update(A, kNoNode, kFree);
  EXPECT_EQ(s.nearest(A), 7u);  // the most recent real node
  s.update(A, 9, kFree);
  EXPECT_EQ(s.nearest(A), 9u);
  const MemoStats st = s.stats();
  EXPECT_EQ(st.nn_lookups, 3u);
  EXPECT_EQ(st.nn_hits, 2u);
}

TEST_P(StoreTest, NodesListsTheLineNewestFirst) {
  auto s = make(4, 3);
  std::vector<std::uint32_t> out(8, 0);
  EXPECT_EQ(s.nodes(A, out), 0u);  // miss
  s.update(A, 1, kFree);
  s.update(A, kNoNode, kHit);
  s.update(A, 2, kFree);
  ASSERT_EQ(s.nodes(A, out), 2u);  // the state-only entry is skipped
  EXPECT_EQ(out[0], 2u);
  EXPECT_EQ(out[1], 1u);
  s.update(A, 3, kFree);  // full line (3 entries): replaces the oldest, node 1
  ASSERT_EQ(s.nodes(A, out), 2u);
  EXPECT_EQ(out[0], 3u);
  EXPECT_EQ(out[1], 2u);
  std::vector<std::uint32_t> one(1, 0);
  ASSERT_EQ(s.nodes(A, one), 1u);  // bounded by the output size
  EXPECT_EQ(one[0], 3u);
  EXPECT_EQ(s.nearest(A), std::optional<std::uint32_t>(out[0]));  // nearest() is the newest of nodes()
  const MemoStats st = s.stats();
  EXPECT_EQ(st.nn_lookups, 5u);
  EXPECT_EQ(st.nn_hits, 4u);
}

TEST_P(StoreTest, ReadMissChangesNothing) {
  auto s = make(2, 1, Replacement::Lru);
  s.update(A, 1, kFree);
  s.update(B, 2, kFree);
  EXPECT_EQ(s.nearest(C), std::nullopt);  // read misses: no allocation, no reference
  EXPECT_EQ(s.collision(C), kMiss);
  EXPECT_EQ(s.stats().occupancy, 2u);
  s.update(D, 4, kFree);  // evicts A, still the least recently referenced
  EXPECT_EQ(s.nearest(A), std::nullopt);
  EXPECT_EQ(s.nearest(B), 2u);
  EXPECT_EQ(s.nearest(D), 4u);
  EXPECT_EQ(s.stats().evictions, 1u);
}

TEST_P(StoreTest, ReadHitIsAReferenceForLru) {
  for (bool by_collision : {false, true}) {
    auto s = make(2, 1, Replacement::Lru);
    s.update(A, kNoNode, kFree);
    s.update(B, 2, kFree);
    // A hit counts as a reference even when it returns nothing (A has no node).
    if (by_collision) {
      EXPECT_EQ(s.collision(A), kFree);
    } else {
      EXPECT_EQ(s.nearest(A), std::nullopt);
    }
    s.update(C, 3, kFree);  // evicts B
    EXPECT_EQ(s.collision(A), kFree);
    EXPECT_EQ(s.collision(B), kMiss);
  }
}

TEST_P(StoreTest, LruAndFifoDiffer) {
  auto lru = make(2, 1, Replacement::Lru);
  auto fifo = make(2, 1, Replacement::Fifo);
  for (auto* s : {&lru, &fifo}) {
    s->update(A, 1, kFree);
    s->update(B, 2, kFree);
    EXPECT_EQ(s->nearest(A), 1u);
    s->update(A, 11, kFree);  // a write hit: a reference, not an allocation
    s->update(C, 3, kFree);
  }
  EXPECT_EQ(lru.nearest(A), 11u);  // LRU evicted B
  EXPECT_EQ(lru.nearest(B), std::nullopt);
  EXPECT_EQ(fifo.nearest(A), std::nullopt);  // FIFO evicted A, the oldest allocated
  EXPECT_EQ(fifo.nearest(B), 2u);
  EXPECT_EQ(lru.nearest(C), 3u);
  EXPECT_EQ(fifo.nearest(C), 3u);
}

TEST_P(StoreTest, RandomIsDeterministicFromTheSeed) {
  auto run = [](std::uint64_t seed) {
    SetAssociativeStore s(config(4, 1, Replacement::Random, 4, seed), GetParam());
    std::vector<int> present;
    for (std::uint64_t i = 1; i <= 200; ++i) s.update(i << 18, std::uint32_t(i), kFree);
    for (std::uint64_t i = 1; i <= 200; ++i) present.push_back(s.nearest(i << 18).has_value());
    return present;
  };
  EXPECT_EQ(run(3), run(3));
  EXPECT_NE(run(3), run(4));
}

TEST_P(StoreTest, Invalidate) {
  auto s = make(2, 2);
  s.update(A, 1, kHit);
  s.update(B, 2, kFree);
  s.invalidate(A);
  EXPECT_EQ(s.nearest(A), std::nullopt);
  EXPECT_EQ(s.collision(A), kMiss);
  EXPECT_EQ(s.stats().occupancy, 1u);
  EXPECT_EQ(s.stats().invalidations, 1u);
  s.invalidate(A);  // not present: nothing dropped
  s.invalidate(C);
  EXPECT_EQ(s.stats().invalidations, 1u);
  s.update(C, 3, kFree);  // takes the freed line, no eviction
  EXPECT_EQ(s.stats().evictions, 0u);
  EXPECT_EQ(s.nearest(B), 2u);
  s.update(A, 4, kFree);  // the re-allocated line starts empty (no stale Collision entry)
  EXPECT_EQ(s.stats().evictions, 1u);
  s.update(B, 5, kFree);
  s.update(A, 6, kFree);
  EXPECT_EQ(s.collision(A), kFree);
}

TEST_P(StoreTest, Clear) {
  auto s = make(2, 2, Replacement::Random);
  for (std::uint64_t i = 1; i <= 10; ++i) s.update(i << 18, std::uint32_t(i), kHit);
  s.nearest(A);
  s.invalidate(10ull << 18);
  s.clear();
  const MemoStats st = s.stats();
  EXPECT_TRUE(test::stats_eq(st, MemoStats{0, 0, 0, 0, 0, 0, 0, 0, 2}));
  for (std::uint64_t i = 1; i <= 10; ++i) EXPECT_EQ(s.collision(i << 18), kMiss);
  // After clear the store replays exactly like a fresh one (rng reset too).
  s.clear();
  auto fresh = make(2, 2, Replacement::Random);
  for (std::uint64_t i = 1; i <= 50; ++i) {
    s.update((i % 7 + 1) << 18, std::uint32_t(i), kFree);
    fresh.update((i % 7 + 1) << 18, std::uint32_t(i), kFree);
    ASSERT_EQ(s.nearest((i % 5 + 1) << 18), fresh.nearest((i % 5 + 1) << 18));
  }
}

TEST_P(StoreTest, AllOnesCellIsAnOrdinaryCell) {
  constexpr std::uint64_t kOnes = ~std::uint64_t{0};
  auto s = make(2, 1);
  EXPECT_EQ(s.nearest(kOnes), std::nullopt);
  s.update(A, 1, kFree);
  EXPECT_EQ(s.nearest(kOnes), std::nullopt);
  s.update(kOnes, 5, kHit);
  EXPECT_EQ(s.nearest(kOnes), 5u);
  EXPECT_EQ(s.collision(kOnes), kHit);
  s.invalidate(kOnes);
  EXPECT_EQ(s.nearest(kOnes), std::nullopt);
  EXPECT_EQ(s.nearest(A), 1u);
}

TEST_P(StoreTest, PaperDefaultIs512Lines) {
  SetAssociativeStore s(MemoConfig{}, GetParam());
  EXPECT_EQ(s.stats().capacity, 512u);
  EXPECT_EQ(s.sets() * s.ways(), 512u);
  // 512 distinct cells fit in the linear store without eviction.
  for (std::uint64_t i = 0; i < 512; ++i) s.update(i << 18, std::uint32_t(i), kFree);
  if (GetParam() == SetLayout::Linear) {
    EXPECT_EQ(s.stats().evictions, 0u);
    EXPECT_EQ(s.stats().occupancy, 512u);
  } else {
    EXPECT_EQ(s.stats().occupancy + s.stats().evictions, 512u);
  }
}

// A config and the ConfigError it must raise.
struct BadConfig {
  const char* what;
  std::function<void(MemoConfig&)> edit;  // applied to the paper's default config
  const char* field;
  std::string message;  // the message after "memo config (<layout>): "
};

void expect_rejected(SetLayout layout, const BadConfig& bad) {
  MemoConfig c;
  bad.edit(c);
  const std::string prefix = "memo config (" + std::string(to_string(layout)) + "): ";
  EXPECT_THROWS_MESSAGE(SetAssociativeStore(c, layout), ConfigError, ::testing::StartsWith(prefix + bad.message))
      << bad.what;
  EXPECT_THAT([&] { SetAssociativeStore s(c, layout); },
              ::testing::Throws<ConfigError>(::testing::Property(&ConfigError::field, ::testing::StrEq(bad.field))))
      << bad.what;
}

TEST_P(StoreTest, BadConfigsThrowConfigErrorsNamingTheField) {
  const BadConfig bad[] = {
      {"capacity < one line", [](MemoConfig& c) { c.capacity_bytes = 63; }, "capacity_bytes",
       "capacity_bytes 63 gives 0 lines (expected >= entries_per_line * entry_bytes = 64)"},
      {"capacity 0", [](MemoConfig& c) { c.capacity_bytes = 0; }, "capacity_bytes", "capacity_bytes 0 gives 0 lines"},
      {"no entries", [](MemoConfig& c) { c.entries_per_line = 0; }, "entries_per_line", "entries_per_line is 0"},
      {"0-byte entries", [](MemoConfig& c) { c.entry_bytes = 0; }, "entry_bytes", "entry_bytes is 0"},
      {"2^32 entries",
       [](MemoConfig& c) {
         c.entries_per_line = std::size_t{1} << 32;
         c.capacity_bytes = std::size_t{1} << 36;  // 2 lines
       },
       "entries_per_line", "entries_per_line exceeds 2^32 - 1"},
      {"no policy", [](MemoConfig& c) { c.replacement = Replacement(7); }, "replacement",
       "replacement 7 is not a policy"},
  };
  for (const BadConfig& b : bad) expect_rejected(GetParam(), b);
  EXPECT_NO_THROW(SetAssociativeStore(config(1, 1, Replacement::Lru, 1), GetParam()));
}

TEST(SetAssociativeStore, HashedBadWaysThrow) {
  const BadConfig bad[] = {
      {"0 ways", [](MemoConfig& c) { c = config(8, 2, Replacement::Lru, 0); }, "ways", "ways is 0 (expected 1..lines)"},
      {"ways > lines", [](MemoConfig& c) { c = config(8, 2, Replacement::Lru, 9); }, "ways",
       "ways 9 exceeds the 8 lines (expected 1..lines)"},
      {"2^33 sets", [](MemoConfig& c) { c = config(std::size_t{1} << 33, 8, Replacement::Lru, 1); }, "ways",
       "more than 2^32 sets"},
  };
  for (const BadConfig& b : bad) expect_rejected(SetLayout::Hashed, b);
  EXPECT_NO_THROW(SetAssociativeStore(config(8, 2, Replacement::Lru, 8), SetLayout::Hashed));
  // The linear configuration ignores `ways`.
  for (std::size_t ways : {0, 9}) {
    SetAssociativeStore s(config(8, 2, Replacement::Lru, ways), SetLayout::Linear);
    EXPECT_EQ(s.sets(), 1u);
    EXPECT_EQ(s.ways(), 8u);
  }
}

TEST(SetAssociativeStore, HashedSetsRoundDown) {
  SetAssociativeStore s(config(18, 1, Replacement::Lru, 4), SetLayout::Hashed);
  EXPECT_EQ(s.sets(), 4u);
  EXPECT_EQ(s.ways(), 4u);
  EXPECT_EQ(s.stats().capacity, 16u);
  SetAssociativeStore paper(MemoConfig{}, SetLayout::Hashed);
  EXPECT_EQ(paper.sets(), 64u);
  EXPECT_EQ(paper.ways(), 8u);
  EXPECT_EQ(paper.layout(), SetLayout::Hashed);
}

TEST(SetAssociativeStore, LayoutNames) {
  EXPECT_EQ(to_string(SetLayout::Linear), "linear");
  EXPECT_EQ(to_string(SetLayout::Hashed), "hashed");
}

TEST(MemoConfig, LinesOfTheConfig) {
  EXPECT_EQ(MemoConfig{}.lines(), 512u);
  MemoConfig c;
  c.entries_per_line = 0;  // a 0-byte line holds no line rather than dividing by zero
  EXPECT_EQ(c.lines(), 0u);
  c = MemoConfig{};
  c.entry_bytes = 0;
  EXPECT_EQ(c.lines(), 0u);
}

TEST(SetAssociativeStore, SetIndexSpreadsMaskedCells) {
  // Masked cells (paper: k = 18 low bits zero) of a small region must spread over the sets.
  constexpr std::size_t kSets = 64, kPerSet = 100;
  std::vector<std::size_t> load(kSets, 0);
  for (std::uint64_t i = 0; i < kSets * kPerSet; ++i) {
    const std::size_t s = detail::memo_set_index(i << 18, kSets);
    ASSERT_LT(s, kSets);
    ++load[s];
  }
  for (std::size_t s = 0; s < kSets; ++s) {
    EXPECT_GT(load[s], kPerSet / 2) << s;
    EXPECT_LT(load[s], kPerSet * 2) << s;
  }
  EXPECT_EQ(detail::memo_set_index(12345, 1), 0u);
}

TEST(Replacement, ParseAndToString) {
  for (Replacement r : kPolicies) EXPECT_EQ(parse_choice(kReplacementChoices, to_string(r), "--replacement"), r);
  EXPECT_EQ(to_string(Replacement::Lru), "lru");
  EXPECT_EQ(to_string(Replacement::Fifo), "fifo");
  EXPECT_EQ(to_string(Replacement::Random), "random");
  EXPECT_THROWS_MESSAGE(parse_choice(kReplacementChoices, "LRU2", "--replacement"), InputError,
                        ::testing::StrEq("--replacement: expected one of lru|fifo|random, got 'LRU2'"));
  EXPECT_EQ(find_choice(kReplacementChoices, ""), std::nullopt);
}

}  // namespace
}  // namespace mortonplan
