#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "mortonplan/core/error.hpp"
#include "mortonplan/io/detail/decimal.hpp"
#include "mortonplan/io/synthetic.hpp"

namespace mortonplan {
namespace {

TEST(Synthetic, PaperSuiteHasTwelveConfigs) {
  const auto configs = paper_suite_configs();
  ASSERT_EQ(configs.size(), 12u);
  std::set<std::string> keys;
  for (const SyntheticConfig& c : configs) {
    EXPECT_TRUE(c.map_size == 100.0 || c.map_size == 200.0);
    EXPECT_TRUE(c.time_steps == 10 || c.time_steps == 100);
    EXPECT_TRUE(c.obstacles == 5 || c.obstacles == 10 || c.obstacles == 20);
    EXPECT_EQ(c.seed, SyntheticConfig{}.seed);
    keys.insert(synthetic_config_key(c));
  }
  EXPECT_EQ(keys.size(), 12u);
  EXPECT_EQ(synthetic_config_key(configs.front()), "l100_T10_N5");
  EXPECT_EQ(synthetic_config_key(configs.back()), "l200_T100_N20");
}

TEST(Synthetic, Names) {
  SyntheticConfig c;
  EXPECT_EQ(synthetic_name(c), "ZAM_Synthetic-l100_T10_N5_s1");
  EXPECT_EQ(synthetic_config_key(c), "l100_T10_N5");
  c.map_size = 150.5;
  c.time_steps = 7;
  c.obstacles = 3;
  c.seed = 42;
  EXPECT_EQ(synthetic_name(c), "ZAM_Synthetic-l150.5_T7_N3_s42");
  EXPECT_EQ(generate_synthetic(c).info.benchmark_id, synthetic_name(c));
}

TEST(Synthetic, Deterministic) {
  for (SyntheticConfig c : paper_suite_configs()) {
    EXPECT_TRUE(generate_synthetic(c) == generate_synthetic(c));
    SyntheticConfig d = c;
    d.seed = c.seed + 1;
    EXPECT_FALSE(generate_synthetic(c).obstacles == generate_synthetic(d).obstacles);
  }
}

TEST(Synthetic, GoldenValuesAreThePortableSequence) {
  // std::mt19937_64 is fully specified and the mapping to [0, 1) is ours, so these values are the
  // same on every platform. A change here changes the benchmark suite.
  const Scenario s = generate_synthetic(SyntheticConfig{});
  const auto& r = std::get<Rectangle>(s.obstacles.at(0).shape.at(0));
  std::mt19937_64 rng(1);
  const double u0 = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  const double u1 = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  EXPECT_EQ(r.length, 5.0 + 5.0 * u0);
  EXPECT_EQ(r.width, 5.0 + 5.0 * u1);
  EXPECT_EQ(detail::format_decimal(r.length), "5.669383220062663");
  EXPECT_EQ(detail::format_decimal(s.obstacles[0].poses[0].position.x), "45.12149038445381");
}

TEST(Synthetic, ConstraintsHoldForManySeeds) {
  for (SyntheticConfig c : paper_suite_configs()) {
    for (std::uint64_t seed = 1; seed <= 30; ++seed) {
      c.seed = seed;
      SCOPED_TRACE(synthetic_name(c));
      const Scenario s = generate_synthetic(c);
      const double l = c.map_size;
      const int T = c.time_steps;
      EXPECT_EQ(s.dt, 1.0);
      EXPECT_FALSE(s.bounds.has_value());
      EXPECT_EQ(s.info.version, "2020a");
      ASSERT_EQ(s.lanelets.size(), 1u);
      EXPECT_EQ(s.lanelets[0].polygon().vertices, (std::vector<Vec2>{{0, 0}, {l, 0}, {l, l}, {0, l}}));
      EXPECT_EQ(s.lanelet_bounds(), (Aabb2{{0, 0}, {l, l}}));

      std::set<std::int64_t> ids{s.lanelets[0].id};
      ASSERT_EQ(s.problems.size(), 1u);
      const PlanningProblem& p = s.problems[0];
      ids.insert(p.id);
      EXPECT_EQ(p.initial, (StateXYT{0, 0, 0}));
      ASSERT_EQ(p.goals.size(), 1u);
      EXPECT_EQ(p.goals[0].position, (ShapeSet{Circle{1.0, {l, l}}}));
      EXPECT_EQ(p.goals[0].time, (Interval{0.0, static_cast<double>(T)}));

      ASSERT_EQ(s.obstacles.size(), static_cast<std::size_t>(c.obstacles));
      for (const Obstacle& o : s.obstacles) {
        ids.insert(o.id);
        EXPECT_EQ(o.type, "car");
        EXPECT_EQ(o.motion, ObstacleMotion::Trajectory);
        EXPECT_EQ(o.first_step, 0);
        EXPECT_EQ(o.last_step(), T);
        ASSERT_EQ(o.shape.size(), 1u);
        const Rectangle r = std::get<Rectangle>(o.shape[0]);
        EXPECT_EQ(r.orientation, 0.0);
        EXPECT_EQ(r.center, (Vec2{0, 0}));
        EXPECT_GE(r.length, l / 20);
        EXPECT_LE(r.length, l / 10);
        EXPECT_GE(r.width, l / 20);
        EXPECT_LE(r.width, l / 10);
        ASSERT_EQ(o.poses.size(), static_cast<std::size_t>(T) + 1);
        const Vec2 p0 = o.poses.front().position, p1 = o.poses.back().position;
        for (Vec2 q : {p0, p1}) {
          EXPECT_GE(q.x, 0.0);
          EXPECT_LE(q.x, l);
          EXPECT_GE(q.y, 0.0);
          EXPECT_LE(q.y, l);
        }
        for (int k = 0; k <= T; ++k) {
          EXPECT_EQ(o.poses[k].orientation, 0.0);
          const Vec2 expect = lerp(p0, p1, static_cast<double>(k) / T);
          EXPECT_NEAR(o.poses[k].position.x, expect.x, 1e-9 * l);
          EXPECT_NEAR(o.poses[k].position.y, expect.y, 1e-9 * l);
        }
        EXPECT_FALSE(contains(o.footprint_at(0.0), Vec2{0, 0}));
        EXPECT_FALSE(contains(o.footprint_at(static_cast<double>(T)), Vec2{l, l}));
      }
      EXPECT_EQ(ids.size(), s.obstacles.size() + 2);  // all ids unique
    }
  }
}

TEST(Synthetic, SidesAndPositionsLookUniform) {
  // Mean of U[l/20, l/10] is 0.075 l; of U[0, l] is l / 2 (loose bounds: 2000 samples).
  SyntheticConfig c{100.0, 10, 20, 5};
  double sum_side = 0, sum_pos = 0;
  int n_side = 0, n_pos = 0;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    c.seed = seed;
    for (const Obstacle& o : generate_synthetic(c).obstacles) {
      const Rectangle r = std::get<Rectangle>(o.shape[0]);
      sum_side += r.length + r.width;
      n_side += 2;
      sum_pos += o.poses.back().position.x + o.poses.back().position.y;
      n_pos += 2;
    }
  }
  EXPECT_NEAR(sum_side / n_side, 7.5, 0.1);
  EXPECT_NEAR(sum_pos / n_pos, 50.0, 1.5);
}

TEST(Synthetic, RejectsBadConfigs) {
  EXPECT_THROW(generate_synthetic({0.0, 10, 5, 1}), InputError);
  EXPECT_THROW(generate_synthetic({-5.0, 10, 5, 1}), InputError);
  EXPECT_THROW(generate_synthetic({std::nan(""), 10, 5, 1}), InputError);
  EXPECT_THROW(generate_synthetic({100.0, 0, 5, 1}), InputError);
  EXPECT_THROW(generate_synthetic({100.0, 10, -1, 1}), InputError);
  EXPECT_EQ(generate_synthetic({100.0, 10, 0, 1}).obstacles.size(), 0u);
}

}  // namespace
}  // namespace mortonplan
