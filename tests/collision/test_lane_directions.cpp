// LaneDirections: the lane-direction rule on hand-made roads, and against a point-sampling oracle
// that works on the lanelets' quads directly (no triangles, no clipping): every point of a motion
// that lies in a quad the motion disagrees with must lie in one it agrees with.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "mortonplan/collision/detail/geometry.hpp"
#include "mortonplan/collision/lane_directions.hpp"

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

LaneDirections::Options angle(double deg) {
  LaneDirections::Options o;
  o.max_angle_deg = deg;
  return o;
}

TEST(LaneDirections, OneWayRoad) {
  const std::vector<Lanelet> road = {strip(1, {0, 2}, {100, 2}, 4)};  // eastbound, y in [0, 4]
  const LaneDirections lanes(road, angle(90));
  EXPECT_FALSE(lanes.empty());
  EXPECT_TRUE(lanes.allows({10, 2}, {20, 2}));    // with the lane
  EXPECT_FALSE(lanes.allows({20, 2}, {10, 2}));   // against it
  EXPECT_TRUE(lanes.allows({10, 1}, {10, 3}));    // across it: 90 degrees agrees
  EXPECT_TRUE(lanes.allows({10, 1}, {10, 1}));    // standing still
  EXPECT_TRUE(lanes.allows({20, 10}, {10, 10}));  // off the road: free
  EXPECT_TRUE(lanes.allows({10, 1}, {12, 3}));    // 45 degrees
  EXPECT_FALSE(lanes.allows({12, 1}, {10, 3}));   // 135 degrees
  // Westward from the road onto the verge: only the part on the road counts, and it is long.
  EXPECT_FALSE(lanes.allows({20, 3}, {10, 8}));
  // ... unless it is shorter than the seam tolerance.
  EXPECT_TRUE(lanes.allows({20, 4 - 1e-6}, {10, 8}));
  const auto b = lanes.breach({20, 2}, {10, 2});
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->lanelet, 1);
  EXPECT_NEAR(b->angle_deg, 180.0, 1e-9);
  EXPECT_GE(b->s, 0.0);
  EXPECT_LE(b->s, 1.0);
  EXPECT_FALSE(lanes.breach({10, 2}, {20, 2}).has_value());

  const LaneDirections strict(road, angle(45));
  EXPECT_FALSE(strict.allows({10, 1}, {10, 3}));  // across: 90 > 45
  EXPECT_TRUE(strict.allows({10, 1}, {13, 2}));   // about 18 degrees
  const LaneDirections any(road, angle(180));
  EXPECT_TRUE(any.allows({20, 2}, {10, 2}));
}

TEST(LaneDirections, LaneChangesAndTheOncomingLane) {
  std::vector<Lanelet> road = {strip(1, {0, 2}, {100, 2}, 4), strip(2, {0, 6}, {100, 6}, 4),
                               strip(3, {100, 10}, {0, 10}, 4)};  // 3 runs west
  road[0].adjacent_left = AdjacentLanelet{2, true};
  road[1].adjacent_right = AdjacentLanelet{1, true};
  road[1].adjacent_left = AdjacentLanelet{3, false};
  road[2].adjacent_left = AdjacentLanelet{2, false};
  const LaneDirections lanes(road, angle(90));
  EXPECT_TRUE(lanes.allows({10, 2}, {30, 6}));    // a lane change to the left
  EXPECT_FALSE(lanes.allows({10, 6}, {30, 10}));  // onto the oncoming lane, eastward
  EXPECT_TRUE(lanes.allows({30, 10}, {10, 10}));  // the oncoming lane, westward
  EXPECT_EQ(lanes.breach({10, 6}, {40, 10})->lanelet, 3);
  LaneDirections::Options o = angle(90);
  o.opposite_both_ways = true;  // overtaking on the oncoming lane
  const LaneDirections overtaking(road, o);
  EXPECT_TRUE(overtaking.allows({10, 6}, {30, 10}));
  EXPECT_TRUE(overtaking.allows({30, 10}, {50, 10}));
  EXPECT_FALSE(overtaking.allows({30, 2}, {10, 2}));  // lane 1 has no opposite neighbour
}

TEST(LaneDirections, CurvedLaneletWithDifferentPointCounts) {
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
  const LaneDirections lanes(road, angle(90));
  EXPECT_GT(lanes.stretch_count(), 30u);
  // Along the curve (centre radius 12), counter-clockwise, in short steps: agrees.
  for (int i = 0; i < 20; ++i) {
    const double a0 = -std::numbers::pi / 2 + i * 0.07, a1 = a0 + 0.07;
    const Vec2 p{12 * std::cos(a0), 12 * std::sin(a0)}, q{12 * std::cos(a1), 12 * std::sin(a1)};
    EXPECT_TRUE(lanes.allows(p, q)) << i;
    EXPECT_FALSE(lanes.allows(q, p)) << i;
  }
}

// ---- against the oracle -------------------------------------------------------------------------

/// p in the closed simple quad (parity, or within 1e-9 of an edge).
bool in_quad(const std::array<Vec2, 4>& q, Vec2 p, double margin) {
  for (int k = 0; k < 4; ++k)
    if (detail::point_segment_d2(p, q[k], q[(k + 1) % 4]) <= margin * margin) return margin >= 0;
  return detail::point_in_polygon_parity(q.data(), 4, p);
}

TEST(LaneDirections, AgreesWithPointSamplingOnRandomRoads) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int breaches = 0, allowed = 0;
  for (int trial = 0; trial < 120; ++trial) {
    // A few gently curving lanelets with random directions over a 60 x 60 map.
    std::vector<Lanelet> road;
    struct Quad {
      std::array<Vec2, 4> v;
      Vec2 dir;
    };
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
      for (int i = 0; i + 1 < pts; ++i) {
        const Vec2 m0 = (l.left_bound[i] + l.right_bound[i]) * 0.5;
        const Vec2 m1 = (l.left_bound[i + 1] + l.right_bound[i + 1]) * 0.5;
        quads.push_back({{l.right_bound[i], l.right_bound[i + 1], l.left_bound[i + 1], l.left_bound[i]}, m1 - m0});
      }
      road.push_back(std::move(l));
    }
    const double limit = trial % 3 == 0 ? 60.0 : 90.0;
    const double cos_max = limit == 90.0 ? 0.0 : std::cos(limit * std::numbers::pi / 180.0);
    const LaneDirections lanes(road, angle(limit));
    for (int m = 0; m < 40; ++m) {
      const Vec2 a{60 * u(rng), 60 * u(rng)};
      const Vec2 b = a + Vec2{20 * (u(rng) - 0.5), 20 * (u(rng) - 0.5)};
      const Vec2 d = b - a;
      const auto agrees = [&](const Quad& q) { return dot(d, q.dir) >= norm(d) * norm(q.dir) * cos_max; };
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
      const auto found = lanes.breach(a, b);
      ASSERT_EQ(found.has_value(), !lanes.allows(a, b));
      if (found) {
        ++breaches;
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
  EXPECT_GT(allowed, 1000) << breaches;
}

}  // namespace
}  // namespace mortonplan
