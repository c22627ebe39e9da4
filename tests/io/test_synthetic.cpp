#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "mortonplan/core/error.hpp"
#include "mortonplan/io/commonroad_reader.hpp"
#include "mortonplan/io/commonroad_writer.hpp"
#include "mortonplan/io/detail/decimal.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "support/expect_throw.hpp"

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

/// Whether any obstacle with an id from `first_id` on (the style's walls and doors) covers p at t.
bool walls_cover(const Scenario& s, std::int64_t first_id, Vec2 p, double t) {
  for (const Obstacle& o : s.obstacles)
    if (o.id >= first_id && contains(o.footprint_at(t), p)) return true;
  return false;
}

TEST(SyntheticStyles, KeysNameTheStyleAndWhatDiffers) {
  SyntheticConfig c;
  c.style = SyntheticStyle::Gate;
  EXPECT_EQ(synthetic_name(c), "ZAM_Synthetic-gate-l100_T10_N5_s1");
  c.window = 3;
  c.exact_time_goal = true;
  c.time_steps = 100;
  EXPECT_EQ(synthetic_config_key(c), "gate-l100_T100_N5_w3_exact");
  c.style = SyntheticStyle::Corridor;
  c.window = 0;
  c.gap = 2.5;
  EXPECT_EQ(synthetic_config_key(c), "corridor-l100_T100_N5_g2.5_exact");
}

TEST(SyntheticStyles, KeepThePaperBoxesForTheSeed) {
  for (SyntheticStyle style : {SyntheticStyle::Gate, SyntheticStyle::Corridor}) {
    SyntheticConfig c{200.0, 100, 10, 4};
    const Scenario paper = generate_synthetic(c);
    c.style = style;
    const Scenario styled = generate_synthetic(c);
    ASSERT_GT(styled.obstacles.size(), paper.obstacles.size());
    for (std::size_t i = 0; i < paper.obstacles.size(); ++i) EXPECT_EQ(styled.obstacles[i], paper.obstacles[i]);
  }
}

TEST(SyntheticStyles, GateIsClosedExceptDuringItsWindow) {
  for (int T : {3, 10, 100})
    for (int window : {1, 2, 3})
      for (std::uint64_t seed = 1; seed <= 20; ++seed) {
        if (window > T - 2) continue;
        SyntheticConfig c{200.0, T, 5, seed, SyntheticStyle::Gate, 0.0, window};
        SCOPED_TRACE(synthetic_name(c));
        const Scenario s = generate_synthetic(c);
        const double l = c.map_size, gap = l / 20.0;
        ASSERT_EQ(s.obstacles.size(), 5u + 4u);  // two wall pieces, two doors
        const Obstacle& first_door = s.obstacles[7];
        const int open = first_door.last_step();
        ASSERT_GE(open, 1);
        ASSERT_LE(open + window, T - 1 + 1);
        const double y = first_door.poses[0].position.y;
        // Closed: every point of the wall line is covered at the times outside the window.
        for (double t : {0.0, static_cast<double>(open), open + window + 0.0, open + window + 0.5, T + 0.0}) {
          if (t > T) continue;
          for (int i = 0; i <= 400; ++i) EXPECT_TRUE(walls_cover(s, 8, Vec2{l / 2.0, l * i / 400.0}, t)) << "t=" << t;
          EXPECT_TRUE(walls_cover(s, 8, Vec2{l / 2.0, y - gap / 2.0}, t)) << "t=" << t;  // the seams
          EXPECT_TRUE(walls_cover(s, 8, Vec2{l / 2.0, y + gap / 2.0}, t)) << "t=" << t;
        }
        // Open: below the sliding door, half a step before it closes; wholly open before that.
        EXPECT_FALSE(walls_cover(s, 8, Vec2{l / 2.0, y - gap / 4.0}, open + window - 0.5));
        if (window >= 2) {
          EXPECT_FALSE(walls_cover(s, 8, Vec2{l / 2.0, y + gap / 2.0 - 1e-6}, open + 0.5));
        }
        // The wall is solid away from the gap at every time.
        EXPECT_TRUE(walls_cover(s, 8, Vec2{l / 2.0, y - gap}, open + 0.5));
      }
}

TEST(SyntheticStyles, CorridorHasTwoWallsWithOneGapEach) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    SyntheticConfig c{100.0, 10, 0, seed, SyntheticStyle::Corridor};
    const Scenario s = generate_synthetic(c);
    ASSERT_EQ(s.obstacles.size(), 4u);
    for (double x : {100.0 / 3.0, 200.0 / 3.0}) {
      int free = 0;
      for (int i = 0; i <= 10000; ++i) free += !walls_cover(s, 3, Vec2{x, 100.0 * i / 10000.0}, 5.0);
      EXPECT_NEAR(free, 200, 2) << "x=" << x;  // a gap of l/50 = 2 map units: 200 of the 10 001 points
    }
  }
}

TEST(SyntheticStyles, MixedHasEveryKindAndLeavesStartAndGoalFree) {
  std::set<std::string> kinds;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    SyntheticConfig c{100.0, 20, 10, seed, SyntheticStyle::Mixed};
    SCOPED_TRACE(synthetic_name(c));
    const Scenario s = generate_synthetic(c);
    ASSERT_EQ(s.obstacles.size(), 10u);
    for (const Obstacle& o : s.obstacles) {
      EXPECT_FALSE(contains(o.footprint_at(0.0), Vec2{0, 0}));
      EXPECT_FALSE(contains(o.footprint_at(20.0), Vec2{100, 100}));
      EXPECT_EQ(o.first_step, 0);
      if (o.motion == ObstacleMotion::Static) kinds.insert("static");
      if (o.motion == ObstacleMotion::OccupancySet) kinds.insert("occupancy");
      if (o.motion != ObstacleMotion::Trajectory) continue;
      if (o.last_step() < 20) kinds.insert("leaves early");
      if (o.poses.front().orientation != o.poses.back().orientation) kinds.insert("rotating");
      if (o.shape.size() > 1) kinds.insert("union");
      for (const Shape& sh : o.shape)
        kinds.insert(std::holds_alternative<Circle>(sh)    ? "circle"
                     : std::holds_alternative<Polygon>(sh) ? "polygon"
                                                           : "rectangle");
    }
  }
  EXPECT_EQ(kinds, (std::set<std::string>{"circle", "leaves early", "occupancy", "polygon", "rectangle", "rotating",
                                          "static", "union"}));
}

TEST(SyntheticStyles, RoundTripThroughCommonRoad) {
  for (SyntheticStyle style :
       {SyntheticStyle::Paper, SyntheticStyle::Gate, SyntheticStyle::Corridor, SyntheticStyle::Mixed}) {
    SyntheticConfig c{100.0, 10, 8, 3, style};
    c.exact_time_goal = style == SyntheticStyle::Gate;
    SCOPED_TRACE(synthetic_name(c));
    const Scenario s = generate_synthetic(c);
    EXPECT_EQ(s.problems.at(0).goals.at(0).time, (Interval{c.exact_time_goal ? 10.0 : 0.0, 10.0}));
    const Scenario back = read_commonroad_string(write_commonroad_string(s), "round trip");
    EXPECT_EQ(back.obstacles.size(), s.obstacles.size());
    EXPECT_EQ(back.problems, s.problems);
    EXPECT_EQ(write_commonroad_string(back), write_commonroad_string(s));
  }
}

TEST(SyntheticStyles, RejectOptionsThatDoNotFit) {
  auto cfg = [](SyntheticStyle style, double gap, int window, int T = 10) {
    return SyntheticConfig{100.0, T, 5, 1, style, gap, window};
  };
  EXPECT_THROWS_MESSAGE(generate_synthetic(cfg(SyntheticStyle::Paper, 2.0, 0)), InputError,
                        "synthetic: gap: only for the gate and corridor styles");
  EXPECT_THROWS_MESSAGE(generate_synthetic(cfg(SyntheticStyle::Corridor, 0.0, 2)), InputError,
                        "synthetic: window: only for the gate style");
  EXPECT_THROWS_MESSAGE(generate_synthetic(cfg(SyntheticStyle::Gate, 50.0, 0)), InputError,
                        "synthetic: gap: expected a width in (0, l/2) [map units], got 50");
  EXPECT_THROWS_MESSAGE(
      generate_synthetic(cfg(SyntheticStyle::Gate, 0.0, 9)), InputError,
      "synthetic: window: the gate style needs T >= 3 and a window of 1..T-2 steps, got 9 for T = 10");
  EXPECT_THROW(generate_synthetic(cfg(SyntheticStyle::Gate, 0.0, 0, 2)), InputError);
  EXPECT_THROW(generate_synthetic(cfg(SyntheticStyle::Corridor, -1.0, 0)), InputError);
  EXPECT_THROWS_MESSAGE(generate_synthetic(cfg(SyntheticStyle::Corridor, std::nan(""), 0)), InputError,
                        "synthetic: gap: expected a width in (0, l/2) [map units], got a non-finite value");
  EXPECT_THROWS_MESSAGE(generate_synthetic(cfg(SyntheticStyle::Gate, HUGE_VAL, 0)), InputError,
                        "synthetic: gap: expected a width in (0, l/2) [map units], got a non-finite value");
}

}  // namespace
}  // namespace mortonplan
