// The dense-sampling judge of `stress` (eval/detail/dense_check.hpp): hand-made paths it must
// reject and near misses it must accept, its geometry against core's on random shapes, and its
// verdicts against validate_path's on random motions in generated scenarios.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mortonplan/collision/motion_validator.hpp"
#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/eval/detail/dense_check.hpp"
#include "mortonplan/io/synthetic.hpp"

namespace mortonplan::test {
namespace {

using detail::dense_check_path;

/// A 20 x 20 map (one square lanelet), start (0, 0) at t = 0, goal circle of radius 1 at (20, 20).
Scenario empty_map() {
  Scenario s;
  s.dt = 1.0;
  Lanelet lane;
  lane.id = 1;
  lane.right_bound = {{0, 0}, {20, 0}};
  lane.left_bound = {{0, 20}, {20, 20}};
  s.lanelets.push_back(lane);
  PlanningProblem p;
  p.id = 2;
  p.initial = {0, 0, 0};
  GoalState g;
  g.position = {Circle{1.0, {20, 20}}};
  g.time = {0, 100};
  p.goals.push_back(g);
  s.problems.push_back(p);
  return s;
}

Obstacle static_box(std::int64_t id, Vec2 at, double length, double width, double theta = 0.0) {
  Obstacle o;
  o.id = id;
  o.motion = ObstacleMotion::Static;
  o.shape = {Rectangle{length, width, {}, 0.0}};
  o.static_pose = {at, theta};
  return o;
}

Constraints on_road(double radius = 0.0) {
  Constraints c;
  c.radius = radius;
  c.road_keeping = true;
  return c;
}

detail::DenseVerdict check(const Scenario& s, const Path& path, const Constraints& c) {
  return dense_check_path(s, s.problems[0], c, path);
}

TEST(DenseCheck, CatchesAPathThroughAStaticObstacleAndAcceptsOneBesideIt) {
  Scenario s = empty_map();
  s.obstacles.push_back(static_box(7, {10, 10}, 4, 4));
  // The diagonal crosses the box's centre.
  const Path through{{0, 0, 0}, {20, 20, 40}};
  const auto v = check(s, through, on_road());
  EXPECT_FALSE(v.ok);
  EXPECT_NE(v.reason.find("obstacle 7"), std::string::npos) << v.reason;
  // Around it: along the bottom edge, then up the right edge, 0.01 clear of nothing (the box spans
  // [8, 12]^2).
  const Path around{{0, 0, 0}, {20, 0, 20}, {20, 20, 40}};
  EXPECT_TRUE(check(s, around, on_road()).ok) << check(s, around, on_road()).reason;
}

TEST(DenseCheck, NearMissIsAcceptedUntilTheRadiusReachesTheObstacle) {
  Scenario s = empty_map();
  s.obstacles.push_back(static_box(3, {10, 10}, 4, 4));  // x in [8, 12]
  // A vertical pass at x = 12.05 clears the box by 0.05.
  const Path near{{0, 0, 0}, {12.05, 0, 10}, {12.05, 20, 30}, {20, 20, 40}};
  EXPECT_TRUE(check(s, near, on_road(0.0)).ok);
  EXPECT_TRUE(check(s, near, on_road(0.04)).ok);
  const auto v = check(s, near, on_road(0.1));
  EXPECT_FALSE(v.ok);
  EXPECT_NE(v.reason.find("obstacle 3"), std::string::npos) << v.reason;
  EXPECT_NE(v.reason.find("waypoint 1 -> 2"), std::string::npos) << v.reason;
}

TEST(DenseCheck, MovingObstacleCollidesOnlyWhenItIsThere) {
  Scenario s = empty_map();
  Obstacle o;
  o.id = 9;
  o.motion = ObstacleMotion::Trajectory;
  o.shape = {Rectangle{2, 2, {}, 0.0}};
  o.first_step = 0;
  // Sweeps along y = 10 from x = 0 (t = 0) to x = 20 (t = 10).
  for (int k = 0; k <= 10; ++k) o.poses.push_back({{2.0 * k, 10.0}, 0.0});
  s.obstacles.push_back(o);
  // Crossing y = 10 at x = 10 at t = 5: the box is there (x in [9, 11]).
  const Path meet{{0, 0, 0}, {10, 0, 1}, {10, 20, 9}, {20, 20, 12}};
  const auto v = check(s, meet, on_road());
  EXPECT_FALSE(v.ok);
  EXPECT_NE(v.reason.find("obstacle 9"), std::string::npos) << v.reason;
  // The same line crossed at t = 11, after the obstacle has left (last step 10).
  const Path late{{0, 0, 0}, {10, 0, 1}, {10, 9.5, 10.5}, {10, 10.5, 11.5}, {10, 20, 19}, {20, 20, 25}};
  EXPECT_TRUE(check(s, late, on_road()).ok) << check(s, late, on_road()).reason;
  // Crossed at t = 1.5 (the box is at x in [2, 4]): before it arrives.
  const Path early{{0, 0, 0}, {10, 9, 1}, {10, 11, 2}, {20, 20, 8}};
  EXPECT_TRUE(check(s, early, on_road()).ok) << check(s, early, on_road()).reason;
}

TEST(DenseCheck, FastObstacleBetweenSamplesIsStillCaught) {
  // A thin fast wall: 0.2 wide, crossing the whole map in one step. The vehicle waits at (10, 10).
  Scenario s = empty_map();
  Obstacle o;
  o.id = 4;
  o.motion = ObstacleMotion::Trajectory;
  o.shape = {Rectangle{0.2, 40, {}, 0.0}};
  o.first_step = 3;
  o.poses = {{{-5, 10}, 0.0}, {{25, 10}, 0.0}};
  s.obstacles.push_back(o);
  const Path wait{{0, 0, 0}, {10, 10, 2}, {10, 10.001, 5}, {20, 20, 8}};
  const auto v = check(s, wait, on_road());
  EXPECT_FALSE(v.ok);
  EXPECT_NE(v.reason.find("obstacle 4"), std::string::npos) << v.reason;
}

TEST(DenseCheck, RotatingRectangleSweepsThePoint) {
  // A 10 x 0.5 bar pinned at (10, 10), rotating a quarter turn from along x to along y in [0, 1].
  Scenario s = empty_map();
  Obstacle o;
  o.id = 5;
  o.motion = ObstacleMotion::Trajectory;
  o.shape = {Rectangle{10, 0.5, {}, 0.0}};
  o.poses = {{{10, 10}, 0.0}, {{10, 10}, std::numbers::pi / 2}};
  s.obstacles.push_back(o);
  // A point at 45 degrees, 3 from the pin, is hit at t = 0.5; waiting there over [0.2, 0.8]. Both
  // paths come in over the top left corner, clear of the bar.
  const Vec2 q{10 + 3 / std::sqrt(2.0), 10 + 3 / std::sqrt(2.0)};
  const Path wait{{0, 0, 0}, {0, 20, 0.05}, {q.x, q.y, 0.2}, {q.x, q.y, 0.8}, {20, 20, 10}};
  Constraints free_speed = on_road();
  const auto v = check(s, wait, free_speed);
  EXPECT_FALSE(v.ok);
  EXPECT_NE(v.reason.find("obstacle 5"), std::string::npos) << v.reason;
  // The same point left at t = 0.1, outward along the 45 degree ray (the bar's edge reaches that
  // ray at about t = 0.45, when the vehicle is beyond the bar's end).
  const Path gone{{0, 0, 0}, {0, 20, 0.05}, {q.x, q.y, 0.1}, {q.x + 3.5, q.y + 3.5, 0.3}, {20, 20, 10}};
  EXPECT_TRUE(check(s, gone, free_speed).ok) << check(s, gone, free_speed).reason;
}

TEST(DenseCheck, OccupancySetsHoldTheirNeighboursAtIntegerSteps) {
  Scenario s = empty_map();
  Obstacle o;
  o.id = 6;
  o.motion = ObstacleMotion::OccupancySet;
  o.first_step = 2;
  o.occupancies = {{Circle{1, {5, 5}}}, {Circle{1, {15, 5}}}, {Circle{1, {15, 15}}}};  // steps 2, 3, 4
  // At t = 3 the sets of steps 2, 3 and 4 all apply.
  EXPECT_EQ(detail::dense_footprint(o, 3.0).size(), 3u);
  EXPECT_EQ(detail::dense_footprint(o, 2.5).size(), 2u);
  EXPECT_EQ(detail::dense_footprint(o, 2.0).size(), 2u);
  EXPECT_TRUE(detail::dense_footprint(o, 1.99).empty());
  EXPECT_TRUE(detail::dense_footprint(o, 4.01).empty());
  s.obstacles.push_back(o);
  // Starting at (5, 5) at t = 3 and leaving: only step 2's set covers (5, 5), and it holds at t = 3
  // exactly (the integer step is a sample), not after.
  s.problems[0].initial = {5, 5, 3};
  const Path leave{{5, 5, 3}, {0, 10, 4}, {20, 20, 30}};
  const auto v = check(s, leave, on_road());
  EXPECT_FALSE(v.ok);
  EXPECT_NE(v.reason.find("obstacle 6 at t=3 "), std::string::npos) << v.reason;
  // One step earlier (sets at steps 1, 2, 3): at t = 3 only (15, 5) and (15, 15) hold.
  s.obstacles[0].first_step = 1;
  EXPECT_TRUE(check(s, leave, on_road()).ok) << check(s, leave, on_road()).reason;
}

TEST(DenseCheck, KinematicRulesAndTheGoal) {
  const Scenario s = empty_map();
  const Constraints c = on_road();
  EXPECT_NE(check(s, {{0.5, 0, 0}, {20, 20, 40}}, c).reason.find("not the start"), std::string::npos);
  EXPECT_NE(check(s, {{0, 0, 0}, {5, 5, 2}, {20, 20, 2}}, c).reason.find("t does not increase"), std::string::npos);
  EXPECT_NE(check(s, {{0, 0, 0}, {20, 20, 40}, {15, 15, 50}}, c).reason.find("no goal"), std::string::npos);
  EXPECT_NE(check(s, {{0, 0, 0}, {20, 20, 140}}, c).reason.find("no goal"), std::string::npos);  // too late
  EXPECT_NE(check(s, {{0, 0, 0}, {0, 25, 10}, {20, 20, 40}}, c).reason.find("off the road"), std::string::npos);
  Constraints off = c;
  off.road_keeping = false;
  EXPECT_TRUE(check(s, {{0, 0, 0}, {0, 25, 10}, {20, 20, 40}}, off).ok);
  Constraints slow = c;
  slow.max_speed = 1.0;  // [map units per step]; the diagonal needs 28.3 / 40 = 0.71
  EXPECT_TRUE(check(s, {{0, 0, 0}, {20, 20, 40}}, slow).ok);
  EXPECT_NE(check(s, {{0, 0, 0}, {20, 20, 20}}, slow).reason.find("speed"), std::string::npos);
  Scenario bounded = s;
  bounded.bounds = Aabb2{{0, 0}, {20, 20}};
  bounded.lanelets.clear();
  EXPECT_NE(check(bounded, {{0, 0, 0}, {-1, 5, 5}, {20, 20, 40}}, c).reason.find("out of bounds"), std::string::npos);
}

TEST(DenseCheck, SignedDistanceAgreesWithCoreOnRandomShapes) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-6, 6), size(0.1, 5), ang(-4, 4);
  for (int i = 0; i < 20000; ++i) {
    Shape s;
    switch (i % 3) {
      case 0:
        s = Rectangle{size(rng), size(rng), {u(rng), u(rng)}, ang(rng)};
        break;
      case 1:
        s = Circle{size(rng), {u(rng), u(rng)}};
        break;
      default: {  // a star-shaped (so simple) polygon around a centre, 3..8 vertices
        Polygon p;
        const int n = 3 + i % 6;
        const Vec2 c{u(rng), u(rng)};
        for (int k = 0; k < n; ++k) {
          const double a = 2 * std::numbers::pi * (k + 0.3 * (u(rng) + 6) / 12) / n;
          const double r = size(rng);
          p.vertices.push_back(c + Vec2{r * std::cos(a), r * std::sin(a)});
        }
        s = p;
      }
    }
    const Vec2 p{u(rng), u(rng)};
    const double d = detail::dense_signed_distance(s, p);
    EXPECT_NEAR(std::max(d, 0.0), distance(s, p), 1e-9) << i;
    if (std::abs(d) > 1e-9) {
      EXPECT_EQ(d < 0, contains(s, p)) << i;
    }
  }
}

TEST(DenseCheck, FootprintAgreesWithCoreOnTrajectories) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-10, 10), ang(-7, 7);
  for (int i = 0; i < 300; ++i) {
    Obstacle o;
    o.motion = ObstacleMotion::Trajectory;
    o.first_step = i % 4;
    o.shape = {Rectangle{2, 1, {0.5, 0.2}, 0.3}, Circle{0.7, {-1, 0}}};
    for (int k = 0; k < 6; ++k) o.poses.push_back({{u(rng), u(rng)}, ang(rng)});
    for (int j = 0; j < 40; ++j) {
      const double t = o.first_step - 0.5 + 6.0 * j / 39.0;
      const ShapeSet mine = detail::dense_footprint(o, t), core = o.footprint_at(t);
      ASSERT_EQ(mine.size(), core.size()) << t;
      for (int q = 0; q < 10; ++q) {
        const Vec2 p{u(rng), u(rng)};
        for (std::size_t k = 0; k < mine.size(); ++k)
          EXPECT_NEAR(std::max(detail::dense_signed_distance(mine[k], p), 0.0), distance(core[k], p), 1e-7)
              << i << " t=" << t;
      }
    }
  }
}

TEST(DenseCheck, NeverRejectsWhatTheValidatorAcceptsOnRandomMotions) {
  std::mt19937_64 rng(3);
  int accepted = 0, both_reject = 0;
  for (int sc = 0; sc < 20; ++sc) {
    SyntheticConfig cfg;
    cfg.map_size = 50;
    cfg.time_steps = 10 + 10 * (sc % 3);
    cfg.obstacles = 10;
    cfg.seed = 100 + sc;
    const Scenario s = generate_synthetic(cfg);
    Constraints c;
    c.road_keeping = true;
    c.radius = (sc % 3) * 0.5;
    const MotionValidator validator(s, c);
    std::uniform_real_distribution<double> xy(0, 50);
    for (int i = 0; i < 100; ++i) {
      // start -> random point -> goal centre at the last step.
      const double t1 = std::uniform_real_distribution<double>(0.1, cfg.time_steps - 0.1)(rng);
      const Path path{{0, 0, 0}, {xy(rng), xy(rng), t1}, {50, 50, double(cfg.time_steps)}};
      const bool valid = validate_path(validator, s.problems[0], path).valid;
      const auto dense = dense_check_path(s, s.problems[0], c, path);
      if (valid) {
        ++accepted;
        EXPECT_TRUE(dense.ok) << "scenario " << sc << " path " << i << ": " << dense.reason;
      } else if (!dense.ok) {
        ++both_reject;
      }
    }
  }
  EXPECT_GT(accepted, 20);  // the case is not vacuous
  EXPECT_GT(both_reject, 200);
}

}  // namespace
}  // namespace mortonplan::test
