// The exact nearest-neighbour indexes (KdTreeIndex, ClassicKdIndex) against the linear-scan
// oracle (LinearIndex, and a brute loop over the points for the random add/remove sequences).
#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "mortonplan/nn/classic_kd_index.hpp"
#include "mortonplan/nn/kd_tree_index.hpp"
#include "mortonplan/nn/linear_index.hpp"

namespace mortonplan::test {
namespace {

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * (double(rng() >> 11) * 0x1.0p-53);
}

StateXYT random_state(std::mt19937_64& rng, double l, double T) {
  return {uniform(rng, 0, l), uniform(rng, 0, l), uniform(rng, 0, T)};
}

// The index must return a point at the oracle's distance (up to the rounding of its scaled time
// coordinate: near-ties may pick either point), with t < q.t, reporting distance2_xyt of that point.
template <class Index>
void expect_same(const Index& index, const LinearIndex& lin, const StateXYT& q, const std::vector<StateXYT>& pts,
                 double w) {
  const auto a = index.nearest_before(q);
  const auto b = lin.nearest_before(q);
  ASSERT_EQ(a.has_value(), b.has_value());
  if (!a) return;
  EXPECT_NEAR(a->distance2, b->distance2, 1e-9 * (1.0 + b->distance2));
  ASSERT_LT(a->index, pts.size());
  EXPECT_EQ(a->distance2, distance2_xyt(pts[a->index], q, w));
  EXPECT_LT(pts[a->index].t, q.t);
}

template <class Index>
class NearestIndexTest : public testing::Test {};

using Indexes = testing::Types<KdTreeIndex, ClassicKdIndex>;
struct IndexName {
  template <class T>
  static std::string GetName(int) {
    return std::is_same_v<T, KdTreeIndex> ? "KdTreeIndex" : "ClassicKdIndex";
  }
};
TYPED_TEST_SUITE(NearestIndexTest, Indexes, IndexName);

TYPED_TEST(NearestIndexTest, MatchesLinearScanOnRandomQueries) {
  for (double w : {1.0, 0.1, 5.0}) {
    std::mt19937_64 rng(42);
    TypeParam index(w);
    LinearIndex lin(w);
    std::vector<StateXYT> pts;
    for (int i = 0; i < 3000; ++i) {
      const StateXYT s = random_state(rng, 100, 50);
      pts.push_back(s);
      EXPECT_EQ(index.add(s), lin.add(s));
      if (i % 3 == 0) expect_same(index, lin, random_state(rng, 100, 50), pts, w);
    }
    EXPECT_EQ(index.size(), pts.size());
    for (int i = 0; i < 3000; ++i) expect_same(index, lin, random_state(rng, 120, 60), pts, w);
  }
}

TYPED_TEST(NearestIndexTest, ForwardTimeIsStrict) {
  TypeParam index(1.0);
  index.add({0, 0, 5});
  EXPECT_FALSE(index.nearest_before({0, 0, 5}).has_value());
  EXPECT_FALSE(index.nearest_before({0, 0, 4}).has_value());
  index.add({10, 10, 1});
  const auto r = index.nearest_before({0, 0, 5});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->index, 1u);  // the closer point at t = 5 is not before t = 5
}

// The first point is the classic tree's root; it must win whenever it is the nearest earlier point,
// also when other earlier points lie in the subtree the search descends first.
TYPED_TEST(NearestIndexTest, FindsTheFirstPointWhenItIsNearest) {
  TypeParam index(1.0);
  index.add({50, 50, 1});
  index.add({60, 50, 2});  // right of the root in x: where a query at x > 50 descends
  index.add({40, 50, 2});
  index.add({70, 80, 3});
  const auto r = index.nearest_before({52, 50, 4});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->index, 0u);
  EXPECT_EQ(r->distance2, distance2_xyt({50, 50, 1}, {52, 50, 4}, 1.0));
  index.remove(0);
  const auto s = index.nearest_before({52, 50, 4});
  ASSERT_TRUE(s);
  EXPECT_EQ(s->index, 1u);
}

TYPED_TEST(NearestIndexTest, RemovedPointsAreSkipped) {
  std::mt19937_64 rng(7);
  TypeParam index(1.0);
  LinearIndex lin(1.0);
  std::vector<StateXYT> pts;
  for (int i = 0; i < 500; ++i) {
    pts.push_back(random_state(rng, 50, 20));
    index.add(pts.back());
    lin.add(pts.back());
  }
  for (std::uint32_t i = 0; i < 500; i += 2) {
    index.remove(i);
    lin.remove(i);
  }
  for (int i = 0; i < 1000; ++i) expect_same(index, lin, random_state(rng, 50, 20), pts, 1.0);
  for (std::uint32_t i = 1; i < 500; i += 2) index.remove(i);
  EXPECT_FALSE(index.nearest_before({25, 25, 100}).has_value());  // everything removed
}

TYPED_TEST(NearestIndexTest, EmptyAndClusteredData) {
  TypeParam index(1.0);
  EXPECT_FALSE(index.nearest_before({1, 1, 1}).has_value());
  LinearIndex lin(1.0);
  std::vector<StateXYT> pts;
  // Many duplicates and points on a line: degenerate splits.
  for (int i = 0; i < 400; ++i) {
    pts.push_back({double(i % 4), 0.0, double(i % 7)});
    index.add(pts.back());
    lin.add(pts.back());
  }
  std::mt19937_64 rng(3);
  for (int i = 0; i < 500; ++i) expect_same(index, lin, random_state(rng, 5, 8), pts, 1.0);
}

// Thousands of random sequences of additions, removals and queries against a brute loop: times on
// a coarse grid (ties in t, queries at exactly a stored time), positions often on a grid (equal
// distances, duplicate points), queries before every point (empty results), removals of points
// the search would otherwise return, time weights and split scales of every size.
TYPED_TEST(NearestIndexTest, RandomAddRemoveQuerySequencesMatchABruteLoop) {
  std::size_t queries = 0, empty = 0;
  for (std::uint64_t seq = 0; seq < 2000; ++seq) {
    std::mt19937_64 rng(seq);
    const double w = std::vector<double>{1.0, 0.05, 3.0, 40.0}[seq % 4];
    const double scale = std::vector<double>{0.0, 1.0, 25.0}[seq % 3];
    const bool grid = seq % 2 == 0;
    auto coordinate = [&](double l) { return grid ? double(rng() % 8) * (l / 8) : uniform(rng, 0, l); };
    auto state = [&] { return StateXYT{coordinate(30), coordinate(30), double(rng() % 12)}; };
    TypeParam index(w, scale);
    std::vector<StateXYT> pts;
    std::vector<bool> removed;
    const int ops = 20 + int(rng() % 120);
    for (int op = 0; op < ops; ++op) {
      const auto r = rng() % 10;
      if (r < 4 || pts.empty()) {
        const StateXYT s = state();
        ASSERT_EQ(index.add(s), pts.size());
        pts.push_back(s);
        removed.push_back(false);
        continue;
      }
      if (r < 6) {
        const auto i = std::uint32_t(rng() % pts.size());
        index.remove(i);
        removed[i] = true;
        continue;
      }
      StateXYT q = state();
      if (r == 6) q.t = pts[rng() % pts.size()].t;  // ties with a stored time
      if (r == 7) q.t = -1.0 + double(rng() % 2);   // before every point, or with only t = 0 ones
      if (r == 8) q.t += 0.5;
      ++queries;
      std::optional<double> best;
      for (std::size_t i = 0; i < pts.size(); ++i)
        if (!removed[i] && pts[i].t < q.t) {
          const double d = distance2_xyt(pts[i], q, w);
          if (!best || d < *best) best = d;
        }
      const auto got = index.nearest_before(q);
      ASSERT_EQ(got.has_value(), best.has_value()) << "sequence " << seq << " op " << op;
      if (!got) {
        ++empty;
        continue;
      }
      ASSERT_LT(got->index, pts.size());
      EXPECT_FALSE(removed[got->index]) << "sequence " << seq;
      EXPECT_LT(pts[got->index].t, q.t) << "sequence " << seq;
      EXPECT_EQ(got->distance2, distance2_xyt(pts[got->index], q, w));
      EXPECT_NEAR(got->distance2, *best, 1e-9 * (1.0 + *best)) << "sequence " << seq << " op " << op;
    }
    EXPECT_EQ(index.size(), pts.size());
  }
  EXPECT_GT(queries, 20000u);
  EXPECT_GT(empty, queries / 50);  // the empty case is exercised
}

// Range queries (RangeIndex): the same set of points as a brute loop over the points, whatever their
// time, through insertions (some before enable_range_queries, as a planner may enable it late),
// removals, radii from 0 to beyond the map and queries on stored points; distances as distance2_xyt.
TYPED_TEST(NearestIndexTest, RangeQueriesMatchABruteLoop) {
  for (double w : {1.0, 0.2, 4.0}) {
    std::mt19937_64 rng(7 + static_cast<std::uint64_t>(w * 10));
    TypeParam index(w);
    std::vector<StateXYT> pts;
    std::vector<bool> removed;
    auto check = [&](const StateXYT& q, double r) {
      std::vector<NearestResult> got;
      index.within(q, r, got);
      std::vector<std::uint32_t> a, b;
      for (const NearestResult& n : got) {
        a.push_back(n.index);
        ASSERT_LT(n.index, pts.size());
        EXPECT_EQ(n.distance2, distance2_xyt(pts[n.index], q, w));
      }
      for (std::uint32_t i = 0; i < pts.size(); ++i)
        if (!removed[i] && distance2_xyt(pts[i], q, w) <= r * r) b.push_back(i);
      std::sort(a.begin(), a.end());
      ASSERT_EQ(a, b) << "q (" << q.x << ", " << q.y << ", " << q.t << ") r " << r << " w " << w;
    };
    for (int i = 0; i < 2500; ++i) {
      const StateXYT s = random_state(rng, 100, 50);
      pts.push_back(s);
      removed.push_back(false);
      index.add(s);
      if (i == 40) index.enable_range_queries();
      if (i > 40 && rng() % 7 == 0) {
        const std::uint32_t k = static_cast<std::uint32_t>(rng() % pts.size());
        if (!removed[k]) index.remove(k), removed[k] = true;
      }
      if (i > 40 && i % 5 == 0) {
        const double r = std::vector<double>{0.0, 0.5, 3.0, 10.0, 200.0}[rng() % 5];
        check(rng() % 2 ? random_state(rng, 110, 55) : pts[rng() % pts.size()], r);
      }
    }
    // A query at a stored point with radius 0 finds that point (when not removed).
    const std::uint32_t k = static_cast<std::uint32_t>(rng() % pts.size());
    check(pts[k], 0.0);
  }
}

}  // namespace
}  // namespace mortonplan::test
