// LinearStore and HashedStore against the obviously-correct ReferenceStore on long random operation
// sequences, plus directed tests of the line semantics of memo_store.hpp.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <string>
#include <vector>

#include "mortonplan/core/error.hpp"
#include "mortonplan/memo/hashed_store.hpp"
#include "mortonplan/memo/linear_store.hpp"
#include "memo_config.hpp"
#include "reference_store.hpp"

namespace mortonplan {
namespace {

static_assert(MemoStore<LinearStore>);
static_assert(MemoStore<HashedStore>);
static_assert(MemoStore<test::ReferenceStore>);

constexpr CollisionState kFree = CollisionState::NoCollision;
constexpr CollisionState kHit = CollisionState::Collision;
constexpr CollisionState kMiss = CollisionState::Miss;

MemoConfig config(std::size_t lines, std::size_t entries, Replacement r, std::size_t ways = 1, std::uint64_t seed = 1) {
  return test::memo_config(lines, entries, r, ways, seed);
}

void expect_stats_eq(const MemoStats& a, const MemoStats& b, const std::string& where) {
  EXPECT_EQ(a.nn_lookups, b.nn_lookups) << where;
  EXPECT_EQ(a.nn_hits, b.nn_hits) << where;
  EXPECT_EQ(a.col_lookups, b.col_lookups) << where;
  EXPECT_EQ(a.col_hits, b.col_hits) << where;
  EXPECT_EQ(a.updates, b.updates) << where;
  EXPECT_EQ(a.evictions, b.evictions) << where;
  EXPECT_EQ(a.invalidations, b.invalidations) << where;
  EXPECT_EQ(a.occupancy, b.occupancy) << where;
  EXPECT_EQ(a.capacity, b.capacity) << where;
}

bool stats_eq(const MemoStats& a, const MemoStats& b) {
  return a.nn_lookups == b.nn_lookups && a.nn_hits == b.nn_hits && a.col_lookups == b.col_lookups &&
         a.col_hits == b.col_hits && a.updates == b.updates && a.evictions == b.evictions &&
         a.invalidations == b.invalidations && a.occupancy == b.occupancy && a.capacity == b.capacity;
}

// Runs `ops` random operations on `store` and `ref`, comparing every returned value and the stats after
// every operation. Cells come from a pool of about 3x the capacity (masked-looking codes, plus 0 and the
// all-ones value), so misses, evictions, line fills and invalidations are all frequent.
template <class Store>
void run_random(Store& store, test::ReferenceStore& ref, std::size_t capacity_lines, std::uint64_t seed,
                std::size_t ops, const std::string& name, MemoStats* out = nullptr) {
  std::mt19937_64 rng(seed * 7919 + 13);
  std::vector<std::uint64_t> pool;
  const std::size_t n = 3 * capacity_lines + 2;
  for (std::size_t i = 0; i < n; ++i) pool.push_back(std::uint64_t(i + 1) << 18);
  pool.push_back(0);
  pool.push_back(~std::uint64_t{0});
  auto pick = [&](std::size_t m) { return std::size_t(rng() % m); };
  for (std::size_t i = 0; i < ops; ++i) {
    const std::uint64_t cell = pool[pick(pool.size())];
    const std::size_t op = pick(10000);
    const std::string where = name + " seed " + std::to_string(seed) + " op " + std::to_string(i);
    if (op < 4000) {
      const std::uint32_t node = pick(6) == 0 ? kNoNode : std::uint32_t(pick(1000));
      const std::size_t s = pick(10);
      const CollisionState st = s < 6 ? kFree : (s < 9 ? kHit : kMiss);
      store.update(cell, node, st);
      ref.update(cell, node, st);
    } else if (op < 5500) {
      const auto a = store.nearest(cell);
      const auto b = ref.nearest(cell);
      ASSERT_EQ(a, b) << where;
    } else if (op < 6500) {
      std::vector<std::uint32_t> a(1 + pick(4)), b(a.size());
      const std::size_t na = store.nodes(cell, a), nb = ref.nodes(cell, b);
      ASSERT_EQ(na, nb) << where;
      a.resize(na);
      b.resize(nb);
      ASSERT_EQ(a, b) << where;
    } else if (op < 9000) {
      ASSERT_EQ(store.collision(cell), ref.collision(cell)) << where;
    } else if (op < 9998) {
      store.invalidate(cell);
      ref.invalidate(cell);
    } else {
      store.clear();
      ref.clear();
    }
    if (!stats_eq(store.stats(), ref.stats())) {
      expect_stats_eq(store.stats(), ref.stats(), where);
      ADD_FAILURE() << "stats differ at " << where;
      return;
    }
  }
  if (out) *out = store.stats();
}

struct Shape {
  std::size_t lines, entries;
};
// Small capacities: evictions, line fills and invalidations are frequent.
const Shape kShapes[] = {{1, 1}, {2, 2}, {3, 1}, {5, 3}, {8, 2}, {16, 4}};
constexpr Replacement kPolicies[] = {Replacement::Lru, Replacement::Fifo, Replacement::Random};
constexpr std::size_t kOps = 100000;

TEST(LinearStoreRandom, MatchesFullyAssociativeReference) {
  for (Replacement r : kPolicies) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const Shape sh = kShapes[(seed * 2 + std::size_t(r)) % std::size(kShapes)];
      const MemoConfig c = config(sh.lines, sh.entries, r, 1, seed);
      LinearStore store(c);
      test::ReferenceStore ref(1, sh.lines, sh.entries, r, seed, [](std::uint64_t) { return 0; });
      MemoStats st;
      run_random(store, ref, sh.lines, seed, kOps, "linear " + std::string(to_string(r)), &st);
      if (HasFailure()) return;
      // The sequence exercised what it is meant to.
      EXPECT_GT(st.evictions, 0u);
      EXPECT_GT(st.invalidations, 0u);
      EXPECT_GT(st.nn_hits, 0u);
      EXPECT_LT(st.nn_hits, st.nn_lookups);
      EXPECT_GT(st.col_hits, 0u);
    }
  }
}

TEST(LinearStoreRandom, ManyShapesShorterRuns) {
  for (Replacement r : kPolicies) {
    for (const Shape& sh : kShapes) {
      const MemoConfig c = config(sh.lines, sh.entries, r, 1, 42);
      LinearStore store(c);
      test::ReferenceStore ref(1, sh.lines, sh.entries, r, 42, [](std::uint64_t) { return 0; });
      run_random(store, ref, sh.lines, 42 + sh.lines, 20000, "linear shapes " + std::string(to_string(r)));
      if (HasFailure()) return;
    }
  }
}

TEST(HashedStoreRandom, OneSetMatchesFullyAssociativeReference) {
  for (Replacement r : kPolicies) {
    for (std::uint64_t seed = 4; seed <= 6; ++seed) {
      const Shape sh = kShapes[(seed + std::size_t(r)) % std::size(kShapes)];
      const MemoConfig c = config(sh.lines, sh.entries, r, sh.lines, seed);
      HashedStore store(c);
      ASSERT_EQ(store.sets(), 1u);
      test::ReferenceStore ref(1, sh.lines, sh.entries, r, seed, [](std::uint64_t) { return 0; });
      MemoStats st;
      run_random(store, ref, sh.lines, seed, kOps, "hashed/1 " + std::string(to_string(r)), &st);
      if (HasFailure()) return;
      EXPECT_GT(st.evictions, 0u);
      EXPECT_GT(st.invalidations, 0u);
    }
  }
}

TEST(HashedStoreRandom, SeveralSetsMatchPerSetReference) {
  struct HShape {
    std::size_t lines, ways, entries;
  };
  // {18, 4}: 4 sets, 2 lines unused (rounding down).
  const HShape shapes[] = {{8, 2, 2}, {12, 3, 1}, {18, 4, 3}, {16, 1, 2}};
  for (Replacement r : kPolicies) {
    for (std::uint64_t seed = 7; seed <= 9; ++seed) {
      const HShape sh = shapes[(seed + std::size_t(r)) % std::size(shapes)];
      const MemoConfig c = config(sh.lines, sh.entries, r, sh.ways, seed);
      HashedStore store(c);
      const std::size_t sets = sh.lines / sh.ways;
      ASSERT_EQ(store.sets(), sets);
      test::ReferenceStore ref(sets, sh.ways, sh.entries, r, seed,
                               [sets](std::uint64_t cell) { return detail::memo_set_index(cell, sets); });
      MemoStats st;
      run_random(store, ref, sets * sh.ways, seed, kOps, "hashed/sets " + std::string(to_string(r)), &st);
      if (HasFailure()) return;
      EXPECT_EQ(st.capacity, sets * sh.ways);
      EXPECT_GT(st.evictions, 0u);
      EXPECT_GT(st.invalidations, 0u);
    }
  }
}

// A reference that got the set function wrong must be caught: the comparison is not vacuous.
TEST(HashedStoreRandom, WrongSetFunctionIsDetected) {
  const MemoConfig c = config(8, 2, Replacement::Lru, 2, 1);
  HashedStore store(c);
  test::ReferenceStore ref(4, 2, 2, Replacement::Lru, 1,
                           [](std::uint64_t cell) { return std::size_t(cell >> 18) % 4; });
  bool differs = false;
  std::mt19937_64 rng(5);
  for (int i = 0; i < 20000 && !differs; ++i) {
    const std::uint64_t cell = (rng() % 30 + 1) << 18;
    if (rng() % 2) {
      store.update(cell, 1, kFree);
      ref.update(cell, 1, kFree);
    } else {
      differs = store.nearest(cell) != ref.nearest(cell) || !stats_eq(store.stats(), ref.stats());
    }
  }
  EXPECT_TRUE(differs);
}

// ---- directed tests, for both stores ------------------------------------------------------------

template <class S>
class StoreTest : public ::testing::Test {
 protected:
  // A fully associative store of `lines` lines (HashedStore with one set).
  static S make(std::size_t lines, std::size_t entries, Replacement r = Replacement::Lru) {
    return S(config(lines, entries, r, lines));
  }
};
using Stores = ::testing::Types<LinearStore, HashedStore>;
TYPED_TEST_SUITE(StoreTest, Stores);

constexpr std::uint64_t A = 1ull << 18, B = 2ull << 18, C = 3ull << 18, D = 4ull << 18;

TYPED_TEST(StoreTest, MissOnMiss) {
  auto s = TestFixture::make(4, 2);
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

TYPED_TEST(StoreTest, CollisionIsAnOrOverEntries) {
  auto s = TestFixture::make(4, 4);
  s.update(A, 1, kFree);
  EXPECT_EQ(s.collision(A), kFree);
  s.update(A, 2, kHit);
  EXPECT_EQ(s.collision(A), kHit);
  s.update(A, 3, kFree);
  EXPECT_EQ(s.collision(A), kHit);
  EXPECT_EQ(s.nearest(A), 3u);
  EXPECT_EQ(s.stats().col_hits, 3u);
}

TYPED_TEST(StoreTest, NoCollisionOnlyWhenAllEntriesSaySo) {
  auto s = TestFixture::make(4, 4);
  s.update(A, 1, kFree);
  s.update(A, 2, kFree);
  EXPECT_EQ(s.collision(A), kFree);
  s.update(A, 3, kMiss);  // unknown state: the line no longer answers NoCollision
  EXPECT_EQ(s.collision(A), kMiss);
  EXPECT_EQ(s.stats().col_hits, 1u);
  s.update(A, 4, kHit);
  EXPECT_EQ(s.collision(A), kHit);
}

TYPED_TEST(StoreTest, FullLineReplacesItsOldestEntry) {
  auto s = TestFixture::make(2, 2);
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

TYPED_TEST(StoreTest, NoNodeEntriesRecordOnlyAState) {
  auto s = TestFixture::make(4, 4);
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

TYPED_TEST(StoreTest, NodesListsTheLineNewestFirst) {
  auto s = TestFixture::make(4, 3);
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

TYPED_TEST(StoreTest, ReadMissChangesNothing) {
  auto s = TestFixture::make(2, 1, Replacement::Lru);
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

TYPED_TEST(StoreTest, ReadHitIsAReferenceForLru) {
  for (bool by_collision : {false, true}) {
    auto s = TestFixture::make(2, 1, Replacement::Lru);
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

TYPED_TEST(StoreTest, LruAndFifoDiffer) {
  auto lru = TestFixture::make(2, 1, Replacement::Lru);
  auto fifo = TestFixture::make(2, 1, Replacement::Fifo);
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

TYPED_TEST(StoreTest, RandomIsDeterministicFromTheSeed) {
  auto run = [](std::uint64_t seed) {
    TypeParam s(config(4, 1, Replacement::Random, 4, seed));
    std::vector<int> present;
    for (std::uint64_t i = 1; i <= 200; ++i) s.update(i << 18, std::uint32_t(i), kFree);
    for (std::uint64_t i = 1; i <= 200; ++i) present.push_back(s.nearest(i << 18).has_value());
    return present;
  };
  EXPECT_EQ(run(3), run(3));
  EXPECT_NE(run(3), run(4));
}

TYPED_TEST(StoreTest, Invalidate) {
  auto s = TestFixture::make(2, 2);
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

TYPED_TEST(StoreTest, Clear) {
  auto s = TestFixture::make(2, 2, Replacement::Random);
  for (std::uint64_t i = 1; i <= 10; ++i) s.update(i << 18, std::uint32_t(i), kHit);
  s.nearest(A);
  s.invalidate(10ull << 18);
  s.clear();
  const MemoStats st = s.stats();
  EXPECT_TRUE(stats_eq(st, MemoStats{0, 0, 0, 0, 0, 0, 0, 0, 2}));
  for (std::uint64_t i = 1; i <= 10; ++i) EXPECT_EQ(s.collision(i << 18), kMiss);
  // After clear the store replays exactly like a fresh one (rng reset too).
  s.clear();
  auto fresh = TestFixture::make(2, 2, Replacement::Random);
  for (std::uint64_t i = 1; i <= 50; ++i) {
    s.update((i % 7 + 1) << 18, std::uint32_t(i), kFree);
    fresh.update((i % 7 + 1) << 18, std::uint32_t(i), kFree);
    ASSERT_EQ(s.nearest((i % 5 + 1) << 18), fresh.nearest((i % 5 + 1) << 18));
  }
}

TYPED_TEST(StoreTest, AllOnesCellIsAnOrdinaryCell) {
  constexpr std::uint64_t kOnes = ~std::uint64_t{0};
  auto s = TestFixture::make(2, 1);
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

TYPED_TEST(StoreTest, PaperDefaultIs512Lines) {
  TypeParam s{MemoConfig{}};
  EXPECT_EQ(s.stats().capacity, 512u);
  // 512 distinct cells fit in the linear store without eviction.
  for (std::uint64_t i = 0; i < 512; ++i) s.update(i << 18, std::uint32_t(i), kFree);
  if constexpr (std::is_same_v<TypeParam, LinearStore>) {
    EXPECT_EQ(s.stats().evictions, 0u);
    EXPECT_EQ(s.stats().occupancy, 512u);
  } else {
    EXPECT_EQ(s.stats().occupancy + s.stats().evictions, 512u);
  }
}

TYPED_TEST(StoreTest, BadConfigsThrow) {
  MemoConfig c;
  c.capacity_bytes = 63;  // < one 64-byte line
  EXPECT_THROW(TypeParam{c}, InputError);
  c = MemoConfig{};
  c.entries_per_line = 0;
  EXPECT_THROW(TypeParam{c}, InputError);
  c = MemoConfig{};
  c.entry_bytes = 0;
  EXPECT_THROW(TypeParam{c}, InputError);
  try {
    c = MemoConfig{};
    c.capacity_bytes = 0;
    TypeParam s{c};
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("capacity_bytes"), std::string::npos) << e.what();
  }
}

TEST(HashedStore, BadWaysThrow) {
  MemoConfig c = config(8, 2, Replacement::Lru, 0);
  EXPECT_THROW(HashedStore{c}, InputError);
  c.ways = 9;
  EXPECT_THROW(HashedStore{c}, InputError);
  c.ways = 8;
  EXPECT_NO_THROW(HashedStore{c});
  // LinearStore ignores `ways` (HashedStore only).
  c.ways = 0;
  EXPECT_NO_THROW(LinearStore{c});
}

TEST(HashedStore, SetsRoundDown) {
  HashedStore s(config(18, 1, Replacement::Lru, 4));
  EXPECT_EQ(s.sets(), 4u);
  EXPECT_EQ(s.stats().capacity, 16u);
  HashedStore paper{MemoConfig{}};
  EXPECT_EQ(paper.sets(), 64u);
}

TEST(HashedStore, SetIndexSpreadsMaskedCells) {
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
  for (Replacement r : kPolicies) EXPECT_EQ(parse_replacement(to_string(r), "--memo-replacement"), r);
  EXPECT_EQ(to_string(Replacement::Lru), "lru");
  EXPECT_EQ(to_string(Replacement::Fifo), "fifo");
  EXPECT_EQ(to_string(Replacement::Random), "random");
  try {
    parse_replacement("LRU2", "--memo-replacement");
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--memo-replacement"), std::string::npos) << m;
    EXPECT_NE(m.find("LRU2"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
  EXPECT_THROW(parse_replacement("", "x"), InputError);
}

}  // namespace
}  // namespace mortonplan
