// LaneRules: the lane-direction rule and the speed limits on hand-made roads, and both against a
// point-sampling oracle that works on the lanelets' quads directly (no triangles, no clipping):
// every point of a motion that lies in a quad the motion disagrees with must lie in one it agrees with.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "mortonplan/collision/detail/geometry.hpp"
#include "mortonplan/collision/lane_rules.hpp"

namespace mortonplan {
namespace {

Lanelet strip(std::int64_t id, Vec2 from, Vec2 to, double width, int points = 2) {
  Lanelet l;
  l.id = id;
  const Vec2 d = to - from;
  const Vec2 n = Vec2{-d.y, d.x} * (0.5 * width / norm(d));
  for (int i = 0; i < points; ++i) {
    const Vec2 c = lerp(from, to, double(i) / (points - 1));
    l.left_bound.push_back(c + n);
    l.right_bound.push_back(c - n);
  }
  return l;
}

LaneRules::Options angle(double deg) {
  LaneRules::Options o;
  o.max_angle_deg = deg;
  return o;
}

TEST(LaneRules, OneWayRoad) {
  const std::vector<Lanelet> road = {strip(1, {0, 2}, {100, 2}, 4)};  // eastbound, y in [0, 4]
  const LaneRules lanes(road, {}, angle(90));
  EXPECT_FALSE(lanes.empty());
  EXPECT_TRUE(lanes.allows({10, 2}, {20, 2}, 1.0));    // with the lane
  EXPECT_FALSE(lanes.allows({20, 2}, {10, 2}, 1.0));   // against it
  EXPECT_TRUE(lanes.allows({10, 1}, {10, 3}, 1.0));    // across it: 90 degrees agrees
  EXPECT_TRUE(lanes.allows({10, 1}, {10, 1}, 1.0));    // standing still
  EXPECT_TRUE(lanes.allows({20, 10}, {10, 10}, 1.0));  // off the road: free
  EXPECT_TRUE(lanes.allows({10, 1}, {12, 3}, 1.0));    // 45 degrees
  EXPECT_FALSE(lanes.allows({12, 1}, {10, 3}, 1.0));   // 135 degrees
  // Westward from the road onto the verge: only the part on the road counts, and it is long.
  EXPECT_FALSE(lanes.allows({20, 3}, {10, 8}, 1.0));
  // ... unless it is shorter than the seam tolerance.
  EXPECT_TRUE(lanes.allows({20, 4 - 1e-6}, {10, 8}, 1.0));
  const auto b = lanes.breach({20, 2}, {10, 2}, 1.0);
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->lanelet, 1);
  EXPECT_NEAR(b->angle_deg, 180.0, 1e-9);
  EXPECT_GE(b->s, 0.0);
  EXPECT_LE(b->s, 1.0);
  EXPECT_FALSE(lanes.breach({10, 2}, {20, 2}, 1.0).has_value());

  const LaneRules strict(road, {}, angle(45));
  EXPECT_FALSE(strict.allows({10, 1}, {10, 3}, 1.0));  // across: 90 > 45
  EXPECT_TRUE(strict.allows({10, 1}, {13, 2}, 1.0));   // about 18 degrees
  const LaneRules any(road, {}, angle(180));
  EXPECT_TRUE(any.allows({20, 2}, {10, 2}, 1.0));
}

TEST(LaneRules, LaneChangesAndTheOncomingLane) {
  std::vector<Lanelet> road = {strip(1, {0, 2}, {100, 2}, 4), strip(2, {0, 6}, {100, 6}, 4),
                               strip(3, {100, 10}, {0, 10}, 4)};  // 3 runs west
  road[0].adjacent_left = AdjacentLanelet{2, true};
  road[1].adjacent_right = AdjacentLanelet{1, true};
  road[1].adjacent_left = AdjacentLanelet{3, false};
  road[2].adjacent_left = AdjacentLanelet{2, false};
  const LaneRules lanes(road, {}, angle(90));
  EXPECT_TRUE(lanes.allows({10, 2}, {30, 6}, 1.0));    // a lane change to the left
  EXPECT_FALSE(lanes.allows({10, 6}, {30, 10}, 1.0));  // onto the oncoming lane, eastward
  EXPECT_TRUE(lanes.allows({30, 10}, {10, 10}, 1.0));  // the oncoming lane, westward
  EXPECT_EQ(lanes.breach({10, 6}, {40, 10}, 1.0)->lanelet, 3);
  LaneRules::Options o = angle(90);
  o.opposite_both_ways = true;  // overtaking on the oncoming lane
  const LaneRules overtaking(road, {}, o);
  EXPECT_TRUE(overtaking.allows({10, 6}, {30, 10}, 1.0));
  EXPECT_TRUE(overtaking.allows({30, 10}, {50, 10}, 1.0));
  EXPECT_FALSE(overtaking.allows({30, 2}, {10, 2}, 1.0));  // lane 1 has no opposite neighbour
}

TEST(LaneRules, CurvedLaneletWithDifferentPointCounts) {
  // A quarter circle turning left from east to north, radii 10 (left) and 14 (right).
  Lanelet l;
  l.id = 7;
  for (int i = 0; i <= 16; ++i) {
    const double a = -std::numbers::pi / 2 + i * (std::numbers::pi / 2) / 16;
    l.left_bound.push_back(Vec2{10 * std::cos(a), 10 * std::sin(a)});
  }
  for (int i = 0; i <= 5; ++i) {
    const double a = -std::numbers::pi / 2 + i * (std::numbers::pi / 2) / 5;
    l.right_bound.push_back(Vec2{14 * std::cos(a), 14 * std::sin(a)});
  }
  const std::vector<Lanelet> road = {l};
  const LaneRules lanes(road, {}, angle(90));
  EXPECT_GT(lanes.stretch_count(), 30u);
  // Along the curve (centre radius 12), counter-clockwise, in short steps: agrees.
  for (int i = 0; i < 20; ++i) {
    const double a0 = -std::numbers::pi / 2 + i * 0.07, a1 = a0 + 0.07;
    const Vec2 p{12 * std::cos(a0), 12 * std::sin(a0)}, q{12 * std::cos(a1), 12 * std::sin(a1)};
    EXPECT_TRUE(lanes.allows(p, q, 1.0)) << i;
    EXPECT_FALSE(lanes.allows(q, p, 1.0)) << i;
  }
}

// ---- against the oracle -------------------------------------------------------------------------

/// p in the closed simple quad (parity, or within 1e-9 of an edge).
bool in_quad(const std::array<Vec2, 4>& q, Vec2 p, double margin) {
  for (int k = 0; k < 4; ++k)
    if (detail::point_segment_d2(p, q[k], q[(k + 1) % 4]) <= margin * margin) return margin >= 0;
  return detail::point_in_polygon_parity(q.data(), 4, p);
}

TEST(LaneRules, AgreesWithPointSamplingOnRandomRoads) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int breaches = 0, allowed = 0, speed_breaches = 0;
  for (int trial = 0; trial < 200; ++trial) {
    // A few gently curving lanelets with random directions over a 60 x 60 map.
    std::vector<Lanelet> road;
    struct Quad {
      std::array<Vec2, 4> v;
      Vec2 dir;
      double limit;  // [map units per step]; +inf: none
    };
    const bool limits = trial % 2 == 1;
    std::vector<Quad> quads;
    const int n = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < n; ++k) {
      Lanelet l;
      l.id = k + 1;
      Vec2 c{60 * u(rng), 60 * u(rng)};
      double heading = 2 * std::numbers::pi * u(rng);
      const double w = 2 + 4 * u(rng);
      const int pts = 2 + static_cast<int>(rng() % 6);
      std::vector<Vec2> centre;
      for (int i = 0; i < pts; ++i) {
        centre.push_back(c);
        heading += 0.3 * (u(rng) - 0.5);
        c = c + Vec2{std::cos(heading), std::sin(heading)} * (3 + 6 * u(rng));
      }
      for (int i = 0; i < pts; ++i) {
        const Vec2 t = i + 1 < pts ? centre[i + 1] - centre[i] : centre[i] - centre[i - 1];
        const Vec2 nrm = Vec2{-t.y, t.x} * (0.5 * w / norm(t));
        l.left_bound.push_back(centre[i] + nrm);
        l.right_bound.push_back(centre[i] - nrm);
      }
      // Some lanelets have a limit [m/s]; dt = 0.5 s per step below.
      if (u(rng) < 0.6) l.speed_limit = 1.0 + 5.0 * u(rng);
      const double limit = limits && l.speed_limit ? *l.speed_limit * 0.5 : std::numeric_limits<double>::infinity();
      for (int i = 0; i + 1 < pts; ++i) {
        const Vec2 m0 = (l.left_bound[i] + l.right_bound[i]) * 0.5;
        const Vec2 m1 = (l.left_bound[i + 1] + l.right_bound[i + 1]) * 0.5;
        quads.push_back(
            {{l.right_bound[i], l.right_bound[i + 1], l.left_bound[i + 1], l.left_bound[i]}, m1 - m0, limit});
      }
      road.push_back(std::move(l));
    }
    // With speed limits, every fourth trial allows every direction, so that the limits decide.
    const double limit = trial % 3 == 0 ? 60.0 : (limits && trial % 4 == 1 ? 180.0 : 90.0);
    const double cos_max = limit == 90.0 ? 0.0 : limit == 180.0 ? -1.0 : std::cos(limit * std::numbers::pi / 180.0);
    LaneRules::Options o = angle(limit);
    o.speed_limits = limits;
    o.dt = 0.5;
    const LaneRules lanes(road, {}, o);
    for (int m = 0; m < 40; ++m) {
      const Vec2 a{60 * u(rng), 60 * u(rng)};
      const Vec2 b = a + Vec2{20 * (u(rng) - 0.5), 20 * (u(rng) - 0.5)};
      const Vec2 d = b - a;
      const double dt = 1.0 + 9.0 * u(rng);  // [time steps]
      const auto agrees = [&](const Quad& q) {
        return dot(d, q.dir) >= norm(d) * norm(q.dir) * cos_max && norm(d) <= q.limit * dt + 1e-9;
      };
      // A point is bad when it lies well inside a disagreeing quad and well outside every agreeing one.
      const auto bad = [&](Vec2 p, double margin) {
        bool in_bad = false;
        for (const Quad& q : quads) {
          if (agrees(q)) {
            if (in_quad(q.v, p, margin)) return false;
          } else if (in_quad(q.v, p, -margin)) {
            in_bad = true;
          }
        }
        return in_bad;
      };
      const auto found = lanes.breach(a, b, dt);
      ASSERT_EQ(found.has_value(), !lanes.allows(a, b, dt));
      if (found) {
        ++breaches;
        speed_breaches += found->rule == LaneRules::Rule::SpeedLimit;
        // The witness breaks the rule (up to the rounding of clipping).
        EXPECT_TRUE(bad(a + d * found->s, -1e-7)) << "trial " << trial << " motion " << m;
      } else {
        ++allowed;
        // No sampled point well inside a disagreeing quad and away from every agreeing one.
        for (int i = 0; i <= 1000; ++i) {
          const Vec2 p = a + d * (i / 1000.0);
          ASSERT_FALSE(bad(p, 1e-6)) << "trial " << trial << " motion " << m << " at " << i;
        }
      }
    }
  }
  EXPECT_GT(breaches, 150) << allowed;
  EXPECT_GT(speed_breaches, 50) << breaches;
  EXPECT_GT(allowed, 1000) << breaches;
}

TEST(LaneRules, SpeedLimitsFromSignsAnd2018b) {
  Lanelet l = strip(1, {0, 2}, {100, 2}, 4);
  const std::vector<TrafficSign> signs = {
      {5, {{"274", {"13.8889"}}}, std::nullopt, false},
      {6, {{"206", {}}, {"R2-1", {" 8.5 "}}}, std::nullopt, false},  // a stop sign and a US limit
      {7, {{"274", {"30"}}}, std::nullopt, false},
  };
  EXPECT_FALSE(lanelet_speed_limit_mps(l, signs).has_value());
  l.traffic_sign_refs = {5};
  EXPECT_EQ(lanelet_speed_limit_mps(l, signs), 13.8889);
  l.traffic_sign_refs = {7, 6, 5};
  EXPECT_EQ(lanelet_speed_limit_mps(l, signs), 8.5);  // the lowest
  l.traffic_sign_refs = {7};
  l.speed_limit = 20.0;  // 2018b's
  EXPECT_EQ(lanelet_speed_limit_mps(l, signs), 20.0);
  l.traffic_sign_refs = {99};  // a dangling reference (the reader refuses it) binds nothing
  EXPECT_EQ(lanelet_speed_limit_mps(l, signs), 20.0);
}

TEST(LaneRules, SpeedLimitOnALane) {
  // Lane 1 (y in [0, 4]) at 10 m/s, lane 2 above it unlimited, both eastbound; dt 0.1 s: the limit is
  // 1 map unit per step.
  std::vector<Lanelet> road = {strip(1, {0, 2}, {100, 2}, 4), strip(2, {0, 6}, {100, 6}, 4)};
  road[0].speed_limit = 10.0;
  LaneRules::Options o;
  o.direction = false;
  o.speed_limits = true;
  o.dt = 0.1;
  const LaneRules limits(road, {}, o);
  EXPECT_EQ(limits.limited_lanelets(), 1u);
  EXPECT_TRUE(limits.allows({10, 2}, {20, 2}, 10.0));   // 1 unit per step
  EXPECT_FALSE(limits.allows({10, 2}, {20, 2}, 9.0));   // faster
  EXPECT_TRUE(limits.allows({20, 2}, {10, 2}, 10.0));   // the direction rule is off
  EXPECT_TRUE(limits.allows({10, 6}, {90, 6}, 1.0));    // the unlimited lane
  EXPECT_TRUE(limits.allows({10, 4}, {90, 4}, 1.0));    // on the shared bound: lane 2 allows it
  EXPECT_FALSE(limits.allows({10, 3}, {90, 5}, 1.0));   // leaves lane 1 only after 40 units
  EXPECT_TRUE(limits.allows({10, 10}, {90, 10}, 1.0));  // off the road
  const auto b = limits.breach({10, 2}, {20, 2}, 5.0);
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->rule, LaneRules::Rule::SpeedLimit);
  EXPECT_EQ(b->lanelet, 1);
  EXPECT_DOUBLE_EQ(b->speed, 2.0);
  EXPECT_DOUBLE_EQ(b->limit, 1.0);
  EXPECT_DOUBLE_EQ(limits.speed_bound({10, 2}, {20, 6}), 1.0);
  EXPECT_EQ(limits.speed_bound({10, 6}, {20, 6}), std::numeric_limits<double>::infinity());

  // Both rules: a slow motion against the lane breaks the direction, a fast one with it the limit.
  o.direction = true;
  const LaneRules both(road, {}, o);
  EXPECT_EQ(both.breach({20, 2}, {10, 2}, 100.0)->rule, LaneRules::Rule::Direction);
  EXPECT_EQ(both.breach({10, 2}, {20, 2}, 1.0)->rule, LaneRules::Rule::SpeedLimit);
  // Speed limits alone on a road without any: nothing binds.
  road[0].speed_limit.reset();
  o.direction = false;
  EXPECT_TRUE(LaneRules(road, {}, o).empty());
}

TEST(LaneRules, SteeringTurnsIntoTheLane) {
  std::vector<Lanelet> road = {strip(1, {0, 2}, {100, 2}, 4)};  // eastbound
  const LaneRules lanes(road, {}, angle(90));
  const Vec2 east{3, 0}, west{-3, 0.5};
  EXPECT_EQ(lanes.steer_direction({10, 2}, east), east);   // agrees: kept
  EXPECT_EQ(lanes.steer_direction({10, 20}, west), west);  // off the road: kept
  const Vec2 turned = lanes.steer_direction({10, 2}, west);
  EXPECT_NEAR(norm(turned), norm(west), 1e-12);                                      // the length is kept
  EXPECT_NEAR(std::atan2(turned.y, turned.x) * 180 / std::numbers::pi, 81.0, 1e-9);  // 0.9 x 90, on west's side
  EXPECT_TRUE(lanes.allows({10, 2}, Vec2{10, 2} + turned, 1.0));
  EXPECT_NEAR(lanes.steer_direction({10, 2}, {-3, -0.5}).y / norm(west), -std::sin(81 * std::numbers::pi / 180), 1e-9);
  const LaneRules strict(road, {}, angle(0));
  const Vec2 along = strict.steer_direction({10, 2}, west);
  EXPECT_NEAR(along.x, norm(west), 1e-12);
  EXPECT_EQ(along.y, 0.0);
}

}  // namespace
}  // namespace mortonplan
