// The traffic rules through the planners: a one-way road with a speed limit and a traffic light
// whose red lies across the quickest way to the goal. Every planner's path is checked by the
// validator and by an oracle written for this road's axis-aligned lane in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/core/shape.hpp"
#include "mortonplan/planner/planner.hpp"
#include "support/plan.hpp"

namespace mortonplan {
namespace {

/// Lanelet 1: x in [0, 100], y in [0, 4], eastbound, 10 m/s at dt = 0.1 s (1 map unit per step),
/// a stop line at x = 50 with light 9: red for 40 steps, green for 20 (red on [60k, 60k + 40]).
/// Start (10, 2) at t = 0; goal x in [80, 90] at t in [0, 150].
Scenario light_road() {
  Scenario s;
  s.info.benchmark_id = "ZAM_TrafficRules-1_1_T-1";
  s.info.author = "mortonplan tests";
  s.dt = 0.1;
  Lanelet l;
  l.id = 1;
  l.left_bound = {{0, 4}, {50, 4}, {100, 4}};
  l.right_bound = {{0, 0}, {50, 0}, {100, 0}};
  l.speed_limit = 10.0;
  l.stop_line = StopLine{{{50, 0}, {50, 4}}, "solid", {}, {9}};
  s.lanelets = {l};
  TrafficLight light;
  light.id = 9;
  light.cycle = {{40, LightColor::Red}, {20, LightColor::Green}};
  s.traffic_lights = {light};
  PlanningProblem p;
  p.id = 100;
  p.initial = {10.0, 2.0, 0.0};
  GoalState g;
  g.time = {0.0, 150.0};
  g.position = {Rectangle{10.0, 4.0, {85.0, 2.0}, 0.0}};
  p.goals = {g};
  s.problems = {p};
  return s;
}

/// Where the path breaks this road's rules, or "": westward (the lane runs east), faster than 1
/// unit per step, or at x = 50 while t mod 60 is in [0, 40] (red, closed).
std::string oracle(const Path& path) {
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const StateXYT& a = path[i];
    const StateXYT& b = path[i + 1];
    const std::string at = "motion " + std::to_string(i);
    if (b.x - a.x < -1e-4) return "westward, " + at;
    if (std::hypot(b.x - a.x, b.y - a.y) > (b.t - a.t) + 1e-9) return "too fast, " + at;
    const auto red = [](double t) { return std::fmod(t, 60.0) <= 40.0; };
    if (a.x == 50.0 && b.x == 50.0) {
      if (red(a.t) || red(b.t) || std::floor(a.t / 60) != std::floor(b.t / 60)) return "on the line at red, " + at;
    } else if ((a.x - 50.0) * (b.x - 50.0) <= 0.0) {
      const double t = a.t + (50.0 - a.x) / (b.x - a.x) * (b.t - a.t);
      if (red(t)) return "across the line at red (t=" + std::to_string(t) + "), " + at;
    }
  }
  return "";
}

/// Every planner of the table, seeds 1-3 (refinement on seed 2), 50 000 iterations: each solved
/// path must pass the validator and the oracle, then `check`. Expects all but two runs solved (all
/// of them when written).
template <class Check>
void every_planner(const Scenario& s, const Constraints& c, Check&& check) {
  int solved = 0, runs = 0;
  for (const PlannerInfo& info : planner_table()) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      SCOPED_TRACE(info.name + " seed " + std::to_string(seed));
      ++runs;
      const PlanResult r = test::plan(s, info.name, seed, c, test::iterations_only(50000, seed == 2));
      if (r.status != PlanStatus::Solved) continue;
      ++solved;
      EXPECT_TRUE(validate_path(MotionValidator(s, c), s.problems[0], r.path).valid);
      EXPECT_EQ(oracle(r.path), "");
      check(r.path);
    }
  }
  EXPECT_GE(solved, runs - 2) << solved << " of " << runs;
}

/// Every rule on.
Constraints all_rules() {
  Constraints c;
  c.road_keeping = c.lane_direction = c.speed_limits = c.traffic_lights = true;
  c.goal_velocity = c.goal_orientation = true;
  return c;
}

TEST(TrafficRules, EveryPlannerWaitsForGreenAndKeepsTheLimit) {
  every_planner(light_road(), all_rules(), [](const Path& path) {
    EXPECT_GE(path.back().t, 70.0);  // 40 steps of red, then 30 units at 1 per step
  });
}

TEST(TrafficRules, EveryPlannerArrivesAsTheGoalAsks) {
  // The same road, the goal asking for 5..8 m/s (0.5..0.8 map units per step) and a heading within
  // 0.1 rad of east.
  Scenario s = light_road();
  s.problems[0].goals[0].velocity = Interval{5.0, 8.0};
  s.problems[0].goals[0].orientation = Interval{-0.1, 0.1};
  every_planner(s, all_rules(), [](const Path& path) {
    ASSERT_GE(path.size(), 2u);
    const StateXYT& a = path[path.size() - 2];
    const StateXYT& b = path.back();
    const double mps = std::hypot(b.x - a.x, b.y - a.y) / (b.t - a.t) / 0.1;
    EXPECT_GE(mps, 5.0);
    EXPECT_LE(mps, 8.0);
    EXPECT_LE(std::abs(std::atan2(b.y - a.y, b.x - a.x)), 0.1);
  });
}

TEST(TrafficRules, EveryPlannerStopsWhereTheGoalAsks) {
  // The goal asks for at most 0.5 m/s (0.05 map units per step) heading east: a stop, after driving
  // in eastward.
  Scenario s = light_road();
  s.problems[0].goals[0].velocity = Interval{0.0, 0.5};
  s.problems[0].goals[0].orientation = Interval{-0.1, 0.1};
  every_planner(s, all_rules(), [](const Path& path) {
    ASSERT_GE(path.size(), 3u);
    const StateXYT& a = path[path.size() - 2];
    const StateXYT& b = path.back();
    EXPECT_LE(std::hypot(b.x - a.x, b.y - a.y) / (b.t - a.t) / 0.1, 0.5);
    std::size_t m = path.size() - 1;
    while (m > 0 && path[m].x == path[m - 1].x && path[m].y == path[m - 1].y) --m;
    ASSERT_GT(m, 0u);
    EXPECT_LE(std::abs(std::atan2(path[m].y - path[m - 1].y, path[m].x - path[m - 1].x)), 0.1);
  });
}

TEST(TrafficRules, WithoutTheRulesThePathsRunTheLight) {
  const Scenario s = light_road();
  Constraints off;
  off.road_keeping = true;
  Constraints on = off;
  on.lane_direction = on.speed_limits = on.traffic_lights = true;
  int broken = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const PlanResult r = test::plan(s, "st-connect", seed, off);
    ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
    const ValidationReport v = validate_path(MotionValidator(s, on), s.problems[0], r.path);
    if (v.valid) continue;
    ++broken;
    EXPECT_NE(oracle(r.path), "") << v.reason;
  }
  EXPECT_GE(broken, 2);
}

}  // namespace
}  // namespace mortonplan
