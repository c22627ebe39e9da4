// Goals of zero area (a CommonRoad goal <point>, read as point_region): every planner ends its path
// exactly on the point, with and without refinement, and the oracle agrees that the path is valid.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/core/shape.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "mortonplan/planner/planner.hpp"
#include "support/oracle.hpp"
#include "support/path_oracle.hpp"
#include "support/plan.hpp"

namespace mortonplan {
namespace {

/// The paper's synthetic style (l = 100, T = 100, N obstacles) with its goal disc replaced by a
/// point inside the map whose coordinates are not short binary fractions.
Scenario point_goal_scenario(int obstacles, std::uint64_t seed, Vec2 goal) {
  Scenario s = generate_synthetic(SyntheticConfig{100.0, 100, obstacles, seed});
  s.problems[0].goals[0].position = {point_region(goal)};
  return s;
}

TEST(PointGoal, TheShapeFunctionsTreatItExactly) {
  const Vec2 p{97.3, 98.1};
  const Shape s = point_region(p);
  EXPECT_TRUE(is_point(s));
  EXPECT_FALSE(is_point(Circle{1e-300, p}));
  EXPECT_TRUE(contains(s, p));
  EXPECT_FALSE(contains(s, Vec2{97.3, std::nextafter(98.1, 99.0)}));
  EXPECT_EQ(closest_point(s, Vec2{0.0, 0.0}), p);
  EXPECT_EQ(closest_point(s, p), p);
  EXPECT_EQ(bounds(s).lo, p);
  EXPECT_EQ(bounds(s).hi, p);
  EXPECT_DOUBLE_EQ(distance(s, Vec2{p.x + 3.0, p.y + 4.0}), 5.0);
}

TEST(PointGoal, EveryPlannerEndsExactlyOnThePoint) {
  const Vec2 goal{97.3, 98.1};
  for (const PlannerInfo& info : planner_table()) {
    int solved = 0;
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const Scenario s = point_goal_scenario(10, seed, goal);
      SCOPED_TRACE(info.name + " seed " + std::to_string(seed));
      Constraints c;
      c.road_keeping = true;
      const PlanResult r = test::plan(s, info.name, seed, c, test::iterations_only(100000, seed % 2 == 0));
      if (r.status != PlanStatus::Solved) continue;
      ++solved;
      ASSERT_FALSE(r.path.empty());
      EXPECT_EQ(r.path.back().x, goal.x);
      EXPECT_EQ(r.path.back().y, goal.y);
      EXPECT_TRUE(s.problems[0].goal_reached(r.path.back()).has_value());
      EXPECT_EQ(test::oracle_path_violation(s, s.problems[0], c, r.path), std::nullopt);
      EXPECT_TRUE(validate_path(MotionValidator(s, c), s.problems[0], r.path).valid);
    }
    // The baseline solves these four every time with a disc goal; a point goal must not be harder
    // for a planner that steers its last motion to the goal point.
    EXPECT_EQ(solved, 4) << info.name;
  }
}

// The start already in a goal (its position, at a goal time from step 0 on): every planner returns
// the one-waypoint path, with and without refinement. st-rrt-star read the start node's parent here,
// which it does not have (a crash).
TEST(StartInGoal, EveryPlannerReturnsTheOneWaypointPath) {
  Scenario s = generate_synthetic(SyntheticConfig{100.0, 100, 10, 3});
  const StateXYT start = s.problems[0].initial;
  s.problems[0].goals[0].position = {Circle{2.0, start.xy()}};
  s.problems[0].goals[0].time = {0.0, 100.0};
  for (const PlannerInfo& info : planner_table()) {
    for (bool refine : {false, true}) {
      SCOPED_TRACE(info.name + (refine ? " refined" : ""));
      const PlanResult r = test::plan(s, info.name, 1, Constraints{}, test::iterations_only(1000, refine));
      ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
      ASSERT_EQ(r.path.size(), 1u);
      EXPECT_EQ(r.path.front(), start);
      EXPECT_TRUE(validate_path(MotionValidator(s, Constraints{}), s.problems[0], r.path).valid);
    }
  }
}

TEST(PointGoal, APathEndingBesideThePointIsNotInTheGoal) {
  const Vec2 goal{97.3, 98.1};
  const Scenario s = point_goal_scenario(0, 1, goal);
  const MotionValidator v(s, Constraints{});
  const Path exact{{0, 0, 0}, {goal.x, goal.y, 50}};
  const Path beside{{0, 0, 0}, {goal.x, std::nextafter(goal.y, 0.0), 50}};
  EXPECT_TRUE(validate_path(v, s.problems[0], exact).valid);
  const ValidationReport r = validate_path(v, s.problems[0], beside);
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.reason.find("goal"), std::string::npos) << r.reason;
}

}  // namespace
}  // namespace mortonplan
