#include <gtest/gtest.h>

#include <random>

#include "mortonplan/nn/kd_tree_index.hpp"
#include "mortonplan/nn/linear_index.hpp"

namespace mortonplan {
namespace {

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * (double(rng() >> 11) * 0x1.0p-53);
}

// Time weight of the indexes under test.
double current_w = 1.0;

StateXYT random_state(std::mt19937_64& rng, double l, double T) {
  return {uniform(rng, 0, l), uniform(rng, 0, l), uniform(rng, 0, T)};
}

// The kd-tree must return a point at exactly the linear scan's distance, satisfying t < q.t.
void expect_same(const KdTreeIndex& kd, const LinearIndex& lin, const StateXYT& q, const std::vector<StateXYT>& pts) {
  const auto a = kd.nearest_before(q);
  const auto b = lin.nearest_before(q);
  ASSERT_EQ(a.has_value(), b.has_value());
  if (!a) return;
  // Equal up to rounding of the scaled time coordinate (near-ties may pick either point).
  EXPECT_NEAR(a->distance2, b->distance2, 1e-9 * (1.0 + b->distance2));
  EXPECT_DOUBLE_EQ(a->distance2, distance2_xyt(pts[a->index], q, current_w));
  EXPECT_LT(pts[a->index].t, q.t);
}

TEST(KdTreeIndex, MatchesLinearScanOnRandomQueries) {
  for (double w : {1.0, 0.1, 5.0}) {
    current_w = w;
    std::mt19937_64 rng(42);
    KdTreeIndex kd(w);
    LinearIndex lin(w);
    std::vector<StateXYT> pts;
    for (int i = 0; i < 3000; ++i) {
      const StateXYT s = random_state(rng, 100, 50);
      pts.push_back(s);
      EXPECT_EQ(kd.add(s), lin.add(s));
      if (i % 3 == 0) expect_same(kd, lin, random_state(rng, 100, 50), pts);
    }
    for (int i = 0; i < 3000; ++i) expect_same(kd, lin, random_state(rng, 120, 60), pts);
  }
}

TEST(KdTreeIndex, ForwardTimeIsStrict) {
  current_w = 1.0;
  KdTreeIndex kd(1.0);
  kd.add({0, 0, 5});
  EXPECT_FALSE(kd.nearest_before({0, 0, 5}).has_value());
  EXPECT_FALSE(kd.nearest_before({0, 0, 4}).has_value());
  kd.add({10, 10, 1});
  const auto r = kd.nearest_before({0, 0, 5});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->index, 1u);  // the closer point at t = 5 is not before t = 5
}

TEST(KdTreeIndex, RemovedPointsAreSkipped) {
  current_w = 1.0;
  std::mt19937_64 rng(7);
  KdTreeIndex kd(1.0);
  LinearIndex lin(1.0);
  std::vector<StateXYT> pts;
  for (int i = 0; i < 500; ++i) {
    pts.push_back(random_state(rng, 50, 20));
    kd.add(pts.back());
    lin.add(pts.back());
  }
  for (std::uint32_t i = 0; i < 500; i += 2) {
    kd.remove(i);
    lin.remove(i);
  }
  for (int i = 0; i < 1000; ++i) expect_same(kd, lin, random_state(rng, 50, 20), pts);
}

TEST(KdTreeIndex, EmptyAndClusteredData) {
  current_w = 1.0;
  KdTreeIndex kd(1.0);
  EXPECT_FALSE(kd.nearest_before({1, 1, 1}).has_value());
  LinearIndex lin(1.0);
  std::vector<StateXYT> pts;
  // Many duplicates and points on a line: degenerate splits.
  for (int i = 0; i < 400; ++i) {
    pts.push_back({double(i % 4), 0.0, double(i % 7)});
    kd.add(pts.back());
    lin.add(pts.back());
  }
  std::mt19937_64 rng(3);
  for (int i = 0; i < 500; ++i) expect_same(kd, lin, random_state(rng, 5, 8), pts);
}

}  // namespace
}  // namespace mortonplan
