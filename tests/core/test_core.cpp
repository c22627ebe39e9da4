#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "mortonplan/core/error.hpp"
#include "mortonplan/core/obstacle.hpp"
#include "mortonplan/core/params.hpp"
#include "mortonplan/core/planning_problem.hpp"
#include "mortonplan/core/scenario.hpp"
#include "support/expect_throw.hpp"

namespace mortonplan {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Pose, InterpolatesOrientationAlongShorterArc) {
  const Pose a{{0, 0}, kPi - 0.1}, b{{2, 4}, -kPi + 0.1};
  const Pose m = interpolate(a, b, 0.5);
  EXPECT_DOUBLE_EQ(m.position.x, 1.0);
  EXPECT_DOUBLE_EQ(m.position.y, 2.0);
  EXPECT_NEAR(std::cos(m.orientation), -1.0, 1e-12);  // through pi, not through 0
  EXPECT_NEAR(wrap_angle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi), kPi, 1e-12);
}

TEST(Shape, RectangleContainsAndDistanceAgreeWithCorners) {
  const Rectangle r{4.0, 2.0, {1.0, 1.0}, kPi / 6};
  for (Vec2 c : corners(r)) {
    EXPECT_TRUE(contains(Shape{r}, c + (r.center - c) * 1e-9));
    EXPECT_NEAR(distance(Shape{r}, c), 0.0, 1e-12);
  }
  EXPECT_TRUE(contains(Shape{r}, r.center));
  // A point 1 beyond the middle of a long side.
  const Vec2 side = r.center + rotate({0.0, 2.0}, r.orientation);
  EXPECT_NEAR(distance(Shape{r}, side), 1.0, 1e-12);
  EXPECT_NEAR(max_distance_from(Shape{r}, r.center), std::hypot(2.0, 1.0), 1e-12);
}

TEST(Shape, PolygonContainsMatchesTriangleFanOnRandomPoints) {
  // Non-convex "L" polygon; compare to its decomposition into two rectangles.
  const Polygon l{{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}};
  const ShapeSet parts{Rectangle{2, 1, {1, 0.5}, 0}, Rectangle{1, 2, {0.5, 1}, 0}};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.5, 2.5);
  for (int i = 0; i < 5000; ++i) {
    const Vec2 p{u(rng), u(rng)};
    EXPECT_EQ(contains(Shape{l}, p), contains(parts, p)) << p.x << "," << p.y;
    EXPECT_NEAR(distance(Shape{l}, p), std::min(distance(parts[0], p), distance(parts[1], p)), 1e-12);
  }
}

TEST(Shape, ClosestPointRealisesTheDistance) {
  const ShapeSet shapes{Rectangle{4.0, 2.0, {1.0, 1.0}, 0.7}, Circle{1.5, {-2, 3}},
                        Polygon{{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}}};
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-6, 6);
  for (const Shape& s : shapes)
    for (int i = 0; i < 3000; ++i) {
      const Vec2 p{u(rng), u(rng)};
      const Vec2 c = closest_point(s, p);
      EXPECT_NEAR(norm(c - p), distance(s, p), 1e-9);
      EXPECT_LE(distance(s, c), 1e-9);
    }
}

TEST(Shape, TransformedMovesAllKinds) {
  const Pose pose{{10, 0}, kPi / 2};
  const Shape c = transformed(Shape{Circle{1, {1, 0}}}, pose);
  EXPECT_NEAR(std::get<Circle>(c).center.x, 10, 1e-12);
  EXPECT_NEAR(std::get<Circle>(c).center.y, 1, 1e-12);
  const Shape r = transformed(Shape{Rectangle{2, 1, {0, 0}, 0.1}}, pose);
  EXPECT_NEAR(std::get<Rectangle>(r).orientation, kPi / 2 + 0.1, 1e-12);
  const Shape p = transformed(Shape{Polygon{{{0, 0}, {1, 0}, {0, 1}}}}, pose);
  EXPECT_NEAR(std::get<Polygon>(p).vertices[1].y, 1, 1e-12);
}

Obstacle moving_box() {
  Obstacle o;
  o.id = 7;
  o.motion = ObstacleMotion::Trajectory;
  o.shape = {Rectangle{2, 1, {}, 0}};
  o.first_step = 3;
  o.poses = {Pose{{0, 0}, 0}, Pose{{10, 0}, 0}, Pose{{10, 10}, kPi / 2}};
  return o;
}

TEST(Obstacle, TrajectoryExistsOnlyOnItsSteps) {
  const Obstacle o = moving_box();
  EXPECT_EQ(o.last_step(), 5);
  EXPECT_FALSE(o.exists_at(2.999));
  EXPECT_TRUE(o.exists_at(3.0));
  EXPECT_TRUE(o.exists_at(5.0));
  EXPECT_FALSE(o.exists_at(5.001));
  EXPECT_TRUE(o.footprint_at(6.0).empty());
  const Pose p = *o.pose_at(3.5);
  EXPECT_DOUBLE_EQ(p.position.x, 5.0);
  const Pose q = *o.pose_at(4.5);
  EXPECT_DOUBLE_EQ(q.position.y, 5.0);
  EXPECT_NEAR(q.orientation, kPi / 4, 1e-12);
  EXPECT_TRUE(contains(o.footprint_at(3.5), {5.9, 0.4}));
  EXPECT_FALSE(contains(o.footprint_at(3.5), {6.1, 0.0}));
}

TEST(Obstacle, OccupancySetUnionsNeighbouringSteps) {
  Obstacle o;
  o.motion = ObstacleMotion::OccupancySet;
  o.first_step = 0;
  o.occupancies = {{Circle{1, {0, 0}}}, {Circle{1, {10, 0}}}, {Circle{1, {20, 0}}}};
  EXPECT_TRUE(contains(o.footprint_at(0.5), {0, 0}));
  EXPECT_TRUE(contains(o.footprint_at(0.5), {10, 0}));
  EXPECT_FALSE(contains(o.footprint_at(0.5), {20, 0}));
  // At an integer step both adjacent intervals apply.
  EXPECT_TRUE(contains(o.footprint_at(1.0), {0, 0}));
  EXPECT_TRUE(contains(o.footprint_at(1.0), {20, 0}));
  EXPECT_FALSE(contains(o.footprint_at(2.5), {20, 0}));
}

TEST(PlanningProblem, GoalAlternativesAndTime) {
  PlanningProblem p;
  p.goals.push_back({{Circle{1, {10, 10}}}, {}, {5, 8}, std::nullopt, std::nullopt});
  p.goals.push_back({{}, {}, {20, 30}, std::nullopt, std::nullopt});  // anywhere, later
  EXPECT_EQ(p.goal_reached({10, 10, 6}), std::optional<std::size_t>(0));
  EXPECT_FALSE(p.goal_reached({10, 10, 9}));
  EXPECT_EQ(p.goal_reached({-50, 3, 25}), std::optional<std::size_t>(1));
  EXPECT_DOUBLE_EQ(p.latest_goal_time(), 30);
}

TEST(PlanningProblem, GoalSpeedAndHeading) {
  GoalState g;
  EXPECT_TRUE(g.speed_ok(1e9));
  EXPECT_TRUE(g.heading_ok(-3.0));
  g.velocity = Interval{5.0, 10.0};
  EXPECT_TRUE(g.speed_ok(5.0));
  EXPECT_TRUE(g.speed_ok(10.0));
  EXPECT_FALSE(g.speed_ok(10.0001));
  EXPECT_FALSE(g.speed_ok(0.0));
  // Intervals beyond [-pi, pi] compare modulo 2 pi (Peach's goal: [-3.2059, -3.0313]).
  const double pi = std::numbers::pi;
  g.orientation = Interval{-3.2059, -3.0313};
  EXPECT_TRUE(g.heading_ok(-3.1));
  EXPECT_TRUE(g.heading_ok(3.1));  // 3.1 - 2 pi = -3.18
  EXPECT_FALSE(g.heading_ok(3.0));
  EXPECT_FALSE(g.heading_ok(-3.0));
  EXPECT_TRUE(g.heading_ok(-3.1 + 4 * pi));
  g.orientation = Interval{2.5394, 3.3248};  // Muc's: across pi
  EXPECT_TRUE(g.heading_ok(pi));
  EXPECT_TRUE(g.heading_ok(-3.0));  // + 2 pi = 3.28
  EXPECT_FALSE(g.heading_ok(-2.9));
  EXPECT_TRUE(g.heading_ok(2.5394));      // the ends are in
  g.orientation = Interval{-10.0, 10.0};  // wider than a turn: every heading
  for (double h = -pi; h <= pi; h += 0.1) EXPECT_TRUE(g.heading_ok(h)) << h;
  // A random differential check against a plain search over k.
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-8.0, 8.0);
  for (int i = 0; i < 20000; ++i) {
    const double lo = u(rng), hi = lo + std::abs(u(rng)) / 2, h = u(rng);
    g.orientation = Interval{lo, hi};
    bool want = false;
    for (int k = -4; k <= 4; ++k) want = want || (lo <= h + 2 * pi * k && h + 2 * pi * k <= hi);
    // Away from the ends, where rounding of h + 2 pi k decides.
    bool near_end = false;
    for (int k = -4; k <= 4; ++k)
      near_end = near_end || std::abs(h + 2 * pi * k - lo) < 1e-9 || std::abs(h + 2 * pi * k - hi) < 1e-9;
    if (!near_end) {
      ASSERT_EQ(g.heading_ok(h), want) << lo << " " << hi << " " << h;
    }
  }
}

TEST(PlanningProblem, ArrivalOfAPath) {
  EXPECT_EQ(arrival_of(std::vector<StateXYT>{{1, 1, 0}}).speed, 0.0);
  EXPECT_FALSE(arrival_of(std::vector<StateXYT>{{1, 1, 0}}).heading);
  const std::vector<StateXYT> drive = {{0, 0, 0}, {3, 4, 2}};
  EXPECT_DOUBLE_EQ(arrival_of(drive).speed, 2.5);
  EXPECT_DOUBLE_EQ(*arrival_of(drive).heading, std::atan2(4.0, 3.0));
  // Driving, then waiting: speed 0, the heading of the drive.
  const std::vector<StateXYT> stop = {{0, 0, 0}, {0, -2, 1}, {0, -2, 5}};
  EXPECT_EQ(arrival_of(stop).speed, 0.0);
  EXPECT_DOUBLE_EQ(*arrival_of(stop).heading, -std::numbers::pi / 2);
}

TEST(Params, ValidatesOnSet) {
  ParamSet set({{"step", "", ParamKind::Real, "1", 0.001, 10, {}},
                {"iters", "", ParamKind::Integer, "5", 1, 100, {}},
                {"store", "", ParamKind::Choice, "linear", 0, 0, {"linear", "hashed"}},
                {"refine", "", ParamKind::Bool, "false", 0, 0, {}}});
  EXPECT_DOUBLE_EQ(set.real("step"), 1.0);
  set.set("step", "2.5");
  EXPECT_DOUBLE_EQ(set.real("step"), 2.5);
  EXPECT_THROW(set.set("step", "nan"), InputError);
  EXPECT_THROW(set.set("step", "inf"), InputError);
  EXPECT_THROW(set.set("step", "1.0x"), InputError);
  EXPECT_THROW(set.set("step", ""), InputError);
  EXPECT_THROW(set.set("step", "-1"), InputError);
  EXPECT_THROW(set.set("iters", "2.5"), InputError);
  EXPECT_THROW(set.set("iters", "0"), InputError);
  EXPECT_THROW(set.set("store", "cam"), InputError);
  EXPECT_THROW(set.set("nosuch", "1"), InputError);
  set.set("store", "hashed");
  set.set("refine", "on");
  EXPECT_EQ(set.text("store"), "hashed");
  EXPECT_TRUE(set.boolean("refine"));
  EXPECT_THROWS_MESSAGE(set.set("step", "abc"), InputError, "--step");
}

TEST(Scenario, ProblemIndexNamesKnownIds) {
  Scenario s;
  s.source_file = "x.xml";
  s.problems.push_back({});
  s.problems.back().id = 12;
  EXPECT_EQ(s.problem_index(12), 0u);
  EXPECT_THROWS_MESSAGE(s.problem_index(3), InputError, "known: 12");
}

}  // namespace
}  // namespace mortonplan
