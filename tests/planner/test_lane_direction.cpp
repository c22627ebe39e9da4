// The lane-direction rule through the planners: a road of two eastbound lanes and one westbound
// lane, start on the first lane heading for a goal on the westbound one. With the rule every
// planner's path is checked by the validator and by an oracle made for this road's axis-aligned
// lanes (eastbound: a motion's x may not decrease while on them; westbound: not increase).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/core/shape.hpp"
#include "mortonplan/planner/planner.hpp"
#include "support/plan.hpp"

namespace mortonplan {
namespace {

Lanelet lane(std::int64_t id, double y0, double y1, bool east) {
  Lanelet l;
  l.id = id;
  const double xa = east ? 0.0 : 100.0, xb = east ? 100.0 : 0.0;
  // Left bound on the left of the direction of travel.
  l.left_bound = {{xa, east ? y1 : y0}, {50.0, east ? y1 : y0}, {xb, east ? y1 : y0}};
  l.right_bound = {{xa, east ? y0 : y1}, {50.0, east ? y0 : y1}, {xb, east ? y0 : y1}};
  return l;
}

Scenario road() {
  Scenario s;
  s.info.benchmark_id = "ZAM_LaneDirection-1_1_T-1";
  s.lanelets = {lane(1, 0, 4, true), lane(2, 4, 8, true), lane(3, 8, 12, false)};
  s.lanelets[0].adjacent_left = AdjacentLanelet{2, true};
  s.lanelets[1].adjacent_right = AdjacentLanelet{1, true};
  s.lanelets[1].adjacent_left = AdjacentLanelet{3, false};
  s.lanelets[2].adjacent_left = AdjacentLanelet{2, false};
  PlanningProblem p;
  p.id = 100;
  p.initial = {80.0, 2.0, 0.0};
  GoalState g;
  g.time = {0.0, 100.0};
  g.position = {Rectangle{8.0, 3.0, {10.0, 10.0}, 0.0}};
  p.goals = {g};
  s.problems = {p};
  return s;
}

/// Length [map units] of the part of the segment p -> q with y in [lo, hi] and x in [0, 100].
double length_within(const StateXYT& p, const StateXYT& q, double lo, double hi) {
  double u0 = 0.0, u1 = 1.0;
  const auto clip = [&](double a, double d, double low, double high) {  // a + u d in [low, high]
    if (d == 0.0) {
      if (a < low || a > high) u1 = -1.0;
      return;
    }
    double s0 = (low - a) / d, s1 = (high - a) / d;
    if (s0 > s1) std::swap(s0, s1);
    u0 = std::max(u0, s0);
    u1 = std::min(u1, s1);
  };
  clip(p.y, q.y - p.y, lo, hi);
  clip(p.x, q.x - p.x, 0.0, 100.0);
  return u1 > u0 ? (u1 - u0) * std::hypot(q.x - p.x, q.y - p.y) : 0.0;
}

/// Where this road's rule breaks along the path, or "": a motion westward for more than the seam
/// tolerance (1e-4) on the eastbound lanes (y in [0, 8), open at 8 where lane 3 begins), or eastward
/// on the westbound one (y in (8, 12]). Computed in closed form for the axis-aligned lanes.
std::string oracle(const Path& path) {
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double dx = path[i + 1].x - path[i].x;
    if (dx < 0.0 && length_within(path[i], path[i + 1], 0.0, 8.0) >= 1e-4 * (1 + 1e-9))
      return "westward on an eastbound lane, motion " + std::to_string(i);
    if (dx > 0.0 && length_within(path[i], path[i + 1], 8.0, 12.0) >= 1e-4 * (1 + 1e-9))
      return "eastward on the westbound lane, motion " + std::to_string(i);
  }
  return "";
}

TEST(LaneDirection, EveryPlannerKeepsToTheLanes) {
  const Scenario s = road();
  Constraints c;
  c.road_keeping = true;
  c.lane_direction = true;
  int solved = 0;
  for (const PlannerInfo& info : planner_table()) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      SCOPED_TRACE(info.name + " seed " + std::to_string(seed));
      const PlanResult r = test::plan(s, info.name, seed, c, test::iterations_only(50000, seed == 2));
      if (r.status != PlanStatus::Solved) continue;
      ++solved;
      EXPECT_TRUE(validate_path(MotionValidator(s, c), s.problems[0], r.path).valid);
      EXPECT_EQ(oracle(r.path), "");
    }
  }
  // The tree planners rarely find the way (docs/semantics.md, "Traffic rules": the nearest node of a
  // sample west of the tree is on an eastbound lane, and extending it westward is refused); st-connect
  // finds it in some seeds. What is tested here is that no returned path breaks the rule.
  EXPECT_GE(solved, 1);
}

TEST(LaneDirection, WithoutTheRuleThePathsDriveBackwards) {
  // The same problem without the rule: the straight way west along lane 1 is open, the planners take
  // it, and the validator with the rule names the lanelet.
  const Scenario s = road();
  Constraints off;
  off.road_keeping = true;
  Constraints on = off;
  on.lane_direction = true;
  int broken = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    PlanRequest req;
    req.scenario = &s;
    req.seed = seed;
    req.constraints = off;
    req.params = default_params(find_planner("rrt"));
    const PlanResult r = run_planner(find_planner("rrt"), req);
    ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
    const ValidationReport v = validate_path(MotionValidator(s, on), s.problems[0], r.path);
    if (v.valid) continue;
    ++broken;
    EXPECT_NE(v.reason.find("drives against lanelet"), std::string::npos) << v.reason;
    EXPECT_NE(oracle(r.path), "");
  }
  EXPECT_GE(broken, 2);
}

TEST(LaneDirection, NoPathWhenTheGoalLiesBehind) {
  // The goal behind the start on a one-way road: no valid path exists, and none is returned.
  Scenario s = road();
  s.lanelets.resize(1);
  s.lanelets[0].adjacent_left.reset();
  s.problems[0].goals[0].position = {Rectangle{6.0, 2.0, {10.0, 2.0}, 0.0}};
  Constraints c;
  c.road_keeping = true;
  c.lane_direction = true;
  for (const char* name : {"rrt", "st-connect"}) {
    PlanRequest req;
    req.scenario = &s;
    req.seed = 1;
    req.constraints = c;
    req.params = default_params(find_planner(name));
    req.params.set("max-iterations", "5000");
    const PlanResult r = run_planner(find_planner(name), req);
    EXPECT_NE(r.status, PlanStatus::Solved) << name;
    // The failure names the rules it was under, and how to plan without them.
    EXPECT_NE(r.message.find("(under the traffic rules: lane direction; --ignore-traffic-rules plans without them)"),
              std::string::npos)
        << r.message;
  }
}

}  // namespace
}  // namespace mortonplan
