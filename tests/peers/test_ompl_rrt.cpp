// Tests of the OMPL peer planner ompl-rrt (src/peers/ompl_rrt.cpp) on scenarios built in code.
// Oracle: validate_path (exact semantics) re-run independently on every Solved path.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/peers/ompl_rrt.hpp"
#include "mortonplan/planner/planner.hpp"
#include "support/plan.hpp"

namespace mortonplan {
namespace {

constexpr double kMap = 100.0;

/// An axis-aligned box of size (lx, ly) moving linearly from c0 at step 0 to c1 at step `steps`.
Obstacle moving_box(std::int64_t id, Vec2 c0, Vec2 c1, double lx, double ly, int steps) {
  Obstacle o;
  o.id = id;
  o.type = "car";
  o.motion = ObstacleMotion::Trajectory;
  o.shape = {Rectangle{lx, ly, {0.0, 0.0}, 0.0}};
  o.first_step = 0;
  for (int k = 0; k <= steps; ++k) o.poses.push_back({lerp(c0, c1, double(k) / steps), 0.0});
  return o;
}

/// The map [0, 100]^2 as one square lanelet, start (0, 0) at t = 0, goal a circle of radius 1 at
/// (100, 100) for t in [0, goal_t1], plus four boxes crossing the map over 100 steps.
Scenario synthetic_scenario(double goal_t1 = 100.0) {
  Scenario s;
  s.info.benchmark_id = "ompl_peer_test";
  s.dt = 0.1;
  Lanelet square;
  square.id = 1;
  square.right_bound = {{0.0, 0.0}, {kMap, 0.0}};
  square.left_bound = {{0.0, kMap}, {kMap, kMap}};
  s.lanelets.push_back(square);
  s.obstacles.push_back(moving_box(10, {30, 80}, {70, 20}, 8, 6, 100));
  s.obstacles.push_back(moving_box(11, {20, 20}, {80, 80}, 6, 9, 100));
  s.obstacles.push_back(moving_box(12, {90, 40}, {10, 60}, 10, 5, 100));
  s.obstacles.push_back(moving_box(13, {50, 50}, {50, 50}, 7, 7, 100));  // parked in the middle
  PlanningProblem p;
  p.id = 100;
  p.initial = {0.0, 0.0, 0.0};
  GoalState g;
  g.position = {Circle{1.0, {kMap, kMap}}};
  g.time = {0.0, goal_t1};
  p.goals.push_back(g);
  s.problems.push_back(p);
  return s;
}

Constraints road_constraints() {
  Constraints c;
  c.road_keeping = true;  // the square lanelet is the map
  return c;
}

PlanResult plan(const Scenario& s, std::uint64_t seed, Constraints c, const test::ParamOverrides& params = {}) {
  register_ompl_planners();
  return test::plan(s, "ompl-rrt", seed, c, params);
}

/// The OMPL group of a result's statistics (every ompl-rrt result has it).
const OmplStats& ompl_stats(const PlanResult& r) {
  EXPECT_TRUE(r.stats.ompl.has_value());
  static const OmplStats none;
  return r.stats.ompl ? *r.stats.ompl : none;
}

TEST(OmplRrt, RegistersOnceWithItsParams) {
  register_ompl_planners();
  register_ompl_planners();  // idempotent
  int count = 0;
  for (const PlannerInfo& p : planner_table()) count += p.name == "ompl-rrt";
  EXPECT_EQ(count, 1);
  const ParamSet params = default_params(find_planner("ompl-rrt"));
  EXPECT_DOUBLE_EQ(params.real("step"), 1.0);
  EXPECT_DOUBLE_EQ(params.real("goal-bias"), 0.05);
  EXPECT_DOUBLE_EQ(params.real("time-weight"), 1.0);
  EXPECT_DOUBLE_EQ(params.real("segment-fraction"), 0.0);  // auto: step / 20
  EXPECT_TRUE(params.has("time-limit"));
  EXPECT_TRUE(params.has("max-iterations"));
}

// Several seeds: most solve, and every Solved path is exactly valid (independent re-validation);
// a Failed run is either the iteration cap or a path the sampling validator let through.
TEST(OmplRrt, SolvesSyntheticScenarioAndSolvedPathsAreExactlyValid) {
  const Scenario s = synthetic_scenario();
  const Constraints c = road_constraints();
  const MotionValidator validator(s, c);
  int solved = 0;
  const int runs = 8;
  for (std::uint64_t seed = 1; seed <= runs; ++seed) {
    const PlanResult r = plan(s, seed, c, {{"max-iterations", "200000"}, {"time-limit", "120"}});
    EXPECT_GT(r.iterations, 0u);
    EXPECT_EQ(double(r.iterations), double(ompl_stats(r).motion_checks));
    EXPECT_GE(double(ompl_stats(r).validity_checks), double(ompl_stats(r).motions_rejected_state));
    if (r.status != PlanStatus::Solved) {
      EXPECT_TRUE(r.path.empty());
      EXPECT_FALSE(r.message.empty());
      continue;
    }
    ++solved;
    EXPECT_TRUE(r.message.empty()) << r.message;
    EXPECT_FALSE(ompl_stats(r).invalid_path);
    ASSERT_GE(r.path.size(), 2u);
    EXPECT_EQ(r.path.front(), s.problems[0].initial);
    EXPECT_TRUE(s.problems[0].goal_reached(r.path.back()).has_value());
    EXPECT_GE(r.tree_nodes, r.path.size());
    const ValidationReport report = validate_path(validator, s.problems[0], r.path);
    EXPECT_TRUE(report.valid) << "seed " << seed << ": " << report.reason;
  }
  EXPECT_GE(solved, runs * 3 / 4);
}

TEST(OmplRrt, EndsExactlyOnAGoalPoint) {
  // A goal of zero area: only the goal bias (samples at the point itself) can reach it.
  Scenario s = synthetic_scenario();
  const Vec2 goal{97.3, 98.1};
  s.problems[0].goals[0].position = {point_region(goal)};
  const Constraints c = road_constraints();
  int solved = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const PlanResult r = plan(s, seed, c, {{"max-iterations", "200000"}, {"time-limit", "120"}});
    if (r.status != PlanStatus::Solved) continue;
    ++solved;
    EXPECT_EQ(r.path.back().xy(), goal);
    EXPECT_TRUE(validate_path(MotionValidator(s, c), s.problems[0], r.path).valid);
  }
  EXPECT_GE(solved, 3);
}

TEST(OmplRrt, DeterministicForASeedWithinOneProcess) {
  const Scenario s = synthetic_scenario();
  const std::vector<std::pair<std::string, std::string>> params = {{"max-iterations", "200000"}, {"time-limit", "120"}};
  const PlanResult a = plan(s, 5, road_constraints(), params);
  const PlanResult other = plan(s, 6, road_constraints(), params);
  const PlanResult b = plan(s, 5, road_constraints(), params);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.tree_nodes, b.tree_nodes);
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(double(ompl_stats(a).validity_checks), double(ompl_stats(b).validity_checks));
  EXPECT_NE(a.iterations, other.iterations);
}

// Its validity checks run on PlanningSpace's validator, so the common `collision` parameter
// reaches them; every backend gives the same answers, hence the same run.
TEST(OmplRrt, SameRunWithEveryCollisionBackend) {
  const Scenario s = synthetic_scenario();
  const PlanResult a = plan(s, 5, road_constraints(), {{"max-iterations", "200000"}, {"time-limit", "120"}});
  for (const char* backend : {"fcl", "brute"}) {
    const PlanResult b =
        plan(s, 5, road_constraints(), {{"max-iterations", "200000"}, {"time-limit", "120"}, {"collision", backend}});
    EXPECT_EQ(a.status, b.status) << backend;
    EXPECT_EQ(a.iterations, b.iterations) << backend;
    EXPECT_EQ(a.path, b.path) << backend;
    EXPECT_EQ(double(ompl_stats(a).validity_checks), double(ompl_stats(b).validity_checks)) << backend;
  }
}

// A speed limit that binds (RRT edges of length 1 in (x, y, t) can have any planar speed) but that
// OMPL's RRT still solves here. Tighter limits (2 .. 4 units per step) make plain-nearest RRT
// reject ~90% of its extensions for backward time and fail at 400k iterations; docs/ompl-peer.md.
TEST(OmplRrt, HonoursMaxSpeed) {
  const Scenario s = synthetic_scenario();
  Constraints c = road_constraints();
  c.max_speed = 10.0;  // [map units per time step]
  const PlanResult r = plan(s, 1, c, {{"max-iterations", "300000"}, {"time-limit", "120"}});
  ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
  EXPECT_GT(double(ompl_stats(r).motions_rejected_speed), 0.0);
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    EXPECT_GT(r.path[i].t, r.path[i - 1].t);
    EXPECT_LE(norm(r.path[i].xy() - r.path[i - 1].xy()), c.max_speed * (r.path[i].t - r.path[i - 1].t) * (1 + 1e-12));
  }
  EXPECT_TRUE(validate_path(MotionValidator(s, c), s.problems[0], r.path).valid);
}

// The goal needs 141 units in at most 10 steps at speed <= 1: unreachable. Time and speed are
// checked exactly by the sampling validator, so OMPL cannot find a path.
TEST(OmplRrt, UnreachableGoalFailsAtTheIterationCap) {
  const Scenario s = synthetic_scenario(10.0);
  Constraints c = road_constraints();
  c.max_speed = 1.0;
  const PlanResult r = plan(s, 1, c, {{"max-iterations", "3000"}, {"time-limit", "600"}});
  EXPECT_EQ(r.status, PlanStatus::Failed);
  EXPECT_TRUE(r.path.empty());
  EXPECT_EQ(r.iterations, 3000u);
  EXPECT_NE(r.message.find("max-iterations"), std::string::npos) << r.message;
  EXPECT_FALSE(ompl_stats(r).invalid_path);
}

TEST(OmplRrt, UnreachableGoalFailsAtTheTimeLimit) {
  const Scenario s = synthetic_scenario(10.0);
  Constraints c = road_constraints();
  c.max_speed = 1.0;
  const PlanResult r = plan(s, 2, c, {{"max-iterations", "1000000000000"}, {"time-limit", "0.2"}});
  EXPECT_EQ(r.status, PlanStatus::Failed);
  EXPECT_TRUE(r.path.empty());
  EXPECT_NE(r.message.find("time-limit"), std::string::npos) << r.message;
  EXPECT_LT(r.iterations, 1000000000000ull);
  EXPECT_LT(r.time_ms, 5000.0);  // generous: only that the deadline ends the run
}

// A static wall 0.02 units thick across the whole map: no valid path exists, but the sampling
// validator (states ~1.7 units apart, RRT edges <= 1) steps over it. The exact re-validation must
// catch that and report Failed, never Solved.
TEST(OmplRrt, PathThroughAThinWallIsCaughtByExactValidation) {
  Scenario s = synthetic_scenario();
  s.obstacles.clear();
  Obstacle wall;
  wall.id = 7;
  wall.motion = ObstacleMotion::Static;
  wall.shape = {Rectangle{0.02, 3 * kMap, {0.0, 0.0}, 0.0}};
  wall.static_pose = {{kMap / 2, kMap / 2}, 0.0};
  s.obstacles.push_back(wall);
  int caught = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const PlanResult r = plan(s, seed, road_constraints(), {{"max-iterations", "200000"}, {"time-limit", "120"}});
    ASSERT_EQ(r.status, PlanStatus::Failed) << "seed " << seed;
    EXPECT_TRUE(r.path.empty());
    if (ompl_stats(r).invalid_path) {
      ++caught;
      EXPECT_EQ(r.message.rfind("OMPL path invalid under exact semantics: ", 0), 0u) << r.message;
      EXPECT_NE(r.message.find("collision"), std::string::npos) << r.message;
    }
  }
  EXPECT_GE(caught, 2);
}

// OMPL's literal default resolution (segment-fraction 0.01: states 1.73 apart in this 100 x 100 x
// 100 space, longer than an RRT edge) checks only edge end states, so RRT cuts obstacle corners.
// Those paths must come back Failed with ompl_invalid_path = 1; Solved ones stay exactly valid.
TEST(OmplRrt, LiteralOmplResolutionLetsInvalidPathsThroughButNeverReportsThemSolved) {
  const Scenario s = synthetic_scenario();
  const Constraints c = road_constraints();
  const MotionValidator validator(s, c);
  int invalid = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const PlanResult r =
        plan(s, seed, c, {{"segment-fraction", "0.01"}, {"max-iterations", "200000"}, {"time-limit", "120"}});
    EXPECT_NEAR(ompl_stats(r).resolution.value_or(-1.0), 0.01 * std::sqrt(3.0) * kMap, 1e-9);
    if (r.status == PlanStatus::Solved) {
      EXPECT_TRUE(validate_path(validator, s.problems[0], r.path).valid) << "seed " << seed;
    } else if (ompl_stats(r).invalid_path) {
      ++invalid;
      EXPECT_TRUE(r.path.empty());
      EXPECT_EQ(r.message.rfind("OMPL path invalid under exact semantics: ", 0), 0u) << r.message;
    }
  }
  EXPECT_GE(invalid, 1);
}

TEST(OmplRrt, InvalidStartFails) {
  Scenario s = synthetic_scenario();
  s.obstacles.push_back(moving_box(99, {0, 0}, {0, 0}, 4, 4, 100));
  const PlanResult r = plan(s, 1, road_constraints(), {{"max-iterations", "1000"}});
  EXPECT_EQ(r.status, PlanStatus::Failed);
  EXPECT_NE(r.message.find("initial state"), std::string::npos) << r.message;
}

TEST(OmplRrt, StartInsideTheGoalIsAOneWaypointPath) {
  Scenario s = synthetic_scenario();
  s.problems[0].goals[0].position = {Circle{2.0, {0.0, 0.0}}};
  const PlanResult r = plan(s, 1, road_constraints(), {{"max-iterations", "1000"}});
  ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
  EXPECT_EQ(r.path, Path{s.problems[0].initial});
}

TEST(OmplRrt, BadProblemIndexIsAnInputError) {
  const Scenario s = synthetic_scenario();
  register_ompl_planners();
  const PlannerInfo& info = find_planner("ompl-rrt");
  PlanRequest req;
  req.scenario = &s;
  req.problem_index = 3;
  req.params = default_params(info);
  EXPECT_THROW(info.make()->solve(req), InputError);
}

}  // namespace
}  // namespace mortonplan
