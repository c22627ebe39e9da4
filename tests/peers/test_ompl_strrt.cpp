// Tests of the OMPL peer planner ompl-strrt (src/peers/ompl_strrt.cpp, OMPL >= 1.6 only: this file
// is compiled only where the peer is built). Scenarios: the paper's synthetic generator.
// Oracle: validate_path (exact semantics) re-run independently on every Solved path.

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "mortonplan/peers/ompl_rrt.hpp"
#include "mortonplan/planner/planner.hpp"
#include "support/expect_throw.hpp"
#include "support/plan.hpp"

namespace mortonplan::test {
namespace {

Constraints road_constraints() {
  Constraints c;
  c.road_keeping = true;  // the synthetic map is one square lanelet
  return c;
}

PlanResult plan(const Scenario& s, std::uint64_t seed, const Constraints& c, const ParamOverrides& params = {}) {
  register_ompl_planners();
  return test::plan(s, "ompl-strrt", seed, c, params);
}

const OmplStats& ompl_stats(const PlanResult& r) {
  EXPECT_TRUE(r.stats.ompl.has_value());
  static const OmplStats none;
  return r.stats.ompl ? *r.stats.ompl : none;
}

/// Generous limits: the runs end at the first solution long before them.
const ParamOverrides kLimits = {{"max-iterations", "1000000"}, {"time-limit", "300"}};

ParamOverrides with(ParamOverrides extra) {
  ParamOverrides p = kLimits;
  p.insert(p.end(), extra.begin(), extra.end());
  return p;
}

/// A Solved result: exactly valid (independent re-validation), starts at the initial state, ends in
/// the goal inside its time interval.
void expect_valid_solution(const Scenario& s, const Constraints& c, const PlanResult& r, const std::string& what) {
  ASSERT_EQ(r.status, PlanStatus::Solved) << what << ": " << r.message;
  EXPECT_TRUE(r.message.empty()) << what;
  ASSERT_GE(r.path.size(), 2u) << what;
  EXPECT_EQ(r.path.front(), s.problems[0].initial) << what;
  EXPECT_TRUE(s.problems[0].goal_reached(r.path.back()).has_value()) << what;
  const ValidationReport report = validate_path(MotionValidator(s, c), s.problems[0], r.path);
  EXPECT_TRUE(report.valid) << what << ": " << report.reason;
  EXPECT_FALSE(ompl_stats(r).invalid_path) << what;
  EXPECT_EQ(ompl_stats(r).solutions.value_or(0), 1u) << what;  // first-solution mode
  EXPECT_EQ(ompl_stats(r).arrival_t.value_or(-1.0), r.path.back().t) << what;
  EXPECT_EQ(ompl_stats(r).first_arrival_t.value_or(-1.0), r.path.back().t) << what;
}

TEST(OmplStrrt, RegistersBesideOmplRrtWithItsParams) {
  register_ompl_planners();
  register_ompl_planners();  // idempotent
  int strrt = 0;
  int rrt = 0;
  for (const PlannerInfo& p : planner_table()) {
    strrt += p.name == "ompl-strrt";
    rrt += p.name == "ompl-rrt";
  }
  EXPECT_EQ(strrt, 1);
  EXPECT_EQ(rrt, 1);
  const ParamSet params = default_params(find_planner("ompl-strrt"));
  EXPECT_DOUBLE_EQ(params.real("range"), 1.0);
  EXPECT_DOUBLE_EQ(params.real("segment-length"), 0.05);
  EXPECT_EQ(params.text("time-bounds"), "goal");
  EXPECT_DOUBLE_EQ(params.real("anytime"), 0.0);
  EXPECT_TRUE(params.has("time-limit"));
  EXPECT_TRUE(params.has("max-iterations"));
}

TEST(OmplStrrt, UnknownTimeBoundsIsAnInputError) {
  const Scenario s = generate_synthetic({100.0, 10, 5, 1});
  EXPECT_THROWS_MESSAGE(plan(s, 1, road_constraints(), {{"time-bounds", "forever"}}), InputError,
                        "--time-bounds: expected one of goal|unbounded, got 'forever'");
}

// Generated scenarios of the paper's suite (both map sizes, both horizons), several seeds each: most
// solve, every Solved path is exactly valid, and a Failed run is a path the sampling motion validator
// let through (reported, never returned).
TEST(OmplStrrt, EndsExactlyOnAGoalPoint) {
  // A goal of zero area: only goal samples (the point itself) can reach it.
  const Constraints c = road_constraints();
  Scenario s = generate_synthetic(SyntheticConfig{100.0, 100, 10, 2});
  const Vec2 goal{97.3, 98.1};
  s.problems[0].goals[0].position = {point_region(goal)};
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const PlanResult r = plan(s, seed, c, kLimits);
    if (r.status == PlanStatus::Failed && ompl_stats(r).invalid_path) continue;  // as above: honest failure
    expect_valid_solution(s, c, r, "seed " + std::to_string(seed));
    if (r.path.empty()) continue;
    EXPECT_EQ(r.path.back().xy(), goal);
  }
}

TEST(OmplStrrt, SolvesGeneratedScenariosWithExactlyValidPaths) {
  const Constraints c = road_constraints();
  int solved = 0;
  int runs = 0;
  for (const SyntheticConfig& cfg : {SyntheticConfig{100.0, 10, 5, 1}, SyntheticConfig{100.0, 100, 10, 2},
                                     SyntheticConfig{200.0, 100, 20, 3}, SyntheticConfig{200.0, 10, 10, 4}}) {
    const Scenario s = generate_synthetic(cfg);
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const std::string what = synthetic_name(cfg) + " seed " + std::to_string(seed);
      const PlanResult r = plan(s, seed, c, kLimits);
      ++runs;
      EXPECT_GT(r.iterations, 0u) << what;
      EXPECT_GE(r.tree_nodes, 2u) << what;
      if (r.status == PlanStatus::Failed) {
        EXPECT_TRUE(r.path.empty()) << what;
        EXPECT_TRUE(ompl_stats(r).invalid_path) << what << ": " << r.message;
        EXPECT_EQ(r.message.rfind("OMPL path invalid under exact semantics: ", 0), 0u) << what << ": " << r.message;
        continue;
      }
      ++solved;
      expect_valid_solution(s, c, r, what);
    }
  }
  EXPECT_GE(solved, runs * 3 / 4);
}

TEST(OmplStrrt, DeterministicForASeedWithinOneProcess) {
  const Scenario s = generate_synthetic({100.0, 100, 10, 1});
  const PlanResult a = plan(s, 5, road_constraints(), kLimits);
  const PlanResult other = plan(s, 6, road_constraints(), kLimits);
  const PlanResult b = plan(s, 5, road_constraints(), kLimits);
  ASSERT_EQ(a.status, PlanStatus::Solved) << a.message;
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.tree_nodes, b.tree_nodes);
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(double(ompl_stats(a).validity_checks), double(ompl_stats(b).validity_checks));
  EXPECT_EQ(double(ompl_stats(a).goal_samples), double(ompl_stats(b).goal_samples));
  EXPECT_NE(a.path, other.path);
}

// l = 100 in T = 100 steps: the diagonal needs >= 1.42 units per step; 3 binds (ST-RRT*'s vMax is
// the limit) and still solves.
TEST(OmplStrrt, HonoursMaxSpeed) {
  const Scenario s = generate_synthetic({100.0, 100, 10, 1});
  Constraints c = road_constraints();
  c.max_speed = 3.0;  // [map units per time step]
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const PlanResult r = plan(s, seed, c, kLimits);
    expect_valid_solution(s, c, r, "seed " + std::to_string(seed));
    for (std::size_t i = 1; i < r.path.size(); ++i) {
      EXPECT_GT(r.path[i].t, r.path[i - 1].t);
      EXPECT_LE(norm(r.path[i].xy() - r.path[i - 1].xy()), c.max_speed * (r.path[i].t - r.path[i - 1].t) * (1 + 1e-12));
    }
    // Nothing arrives before the straight line at full speed allows.
    EXPECT_GE(r.path.back().t, (std::hypot(99.0, 99.0) / c.max_speed) * (1 - 1e-12));
  }
}

// The goal at one exact time step: ST-RRT* draws goal times from a continuous interval and never
// hits t = T, so every connection is refused by the goal's time check and the run fails honestly.
TEST(OmplStrrt, GoalAtOneExactTimeStepFailsWithTheReason) {
  Scenario s = generate_synthetic({100.0, 100, 5, 1});
  s.problems[0].goals[0].time = {100.0, 100.0};
  const PlanResult r = plan(s, 1, road_constraints(), {{"max-iterations", "3000"}, {"time-limit", "300"}});
  EXPECT_EQ(r.status, PlanStatus::Failed);
  EXPECT_TRUE(r.path.empty());
  EXPECT_EQ(r.iterations, 3000u);
  EXPECT_NE(r.message.find("max-iterations 3000"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("outside its time interval"), std::string::npos) << r.message;
  EXPECT_GT(double(ompl_stats(r).goal_time_rejections.value_or(0)), 0.0);
  EXPECT_EQ(ompl_stats(r).solutions.value_or(99), 0u);
  EXPECT_FALSE(ompl_stats(r).invalid_path);
}

// A goal interval that is a part of the horizon: the solutions arrive inside it; goal samples whose
// time ST-RRT* put before it are refused.
TEST(OmplStrrt, ArrivesInsideAPartialGoalTimeInterval) {
  Scenario s = generate_synthetic({100.0, 100, 5, 1});
  s.problems[0].goals[0].time = {60.0, 100.0};
  const Constraints c = road_constraints();
  double rejections = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const PlanResult r = plan(s, seed, c, kLimits);
    expect_valid_solution(s, c, r, "seed " + std::to_string(seed));
    EXPECT_GE(r.path.back().t, 60.0);
    EXPECT_LE(r.path.back().t, 100.0);
    rejections += double(ompl_stats(r).goal_time_rejections.value_or(0));
  }
  EXPECT_GT(rejections, 0.0);  // some connections reached the goal before t = 60
}

TEST(OmplStrrt, UnboundedTimeSolvesWithASpeedLimit) {
  const Scenario s = generate_synthetic({100.0, 100, 10, 2});
  Constraints c = road_constraints();
  c.max_speed = 5.0;
  for (std::uint64_t seed = 1; seed <= 2; ++seed) {
    const PlanResult r = plan(s, seed, c, with({{"time-bounds", "unbounded"}}));
    expect_valid_solution(s, c, r, "seed " + std::to_string(seed));
  }
}

// Anytime: keeps improving until the budget; the reported arrival is never later than the first.
TEST(OmplStrrt, AnytimeReportsTheFinalCost) {
  const Scenario s = generate_synthetic({100.0, 100, 10, 1});
  const Constraints c = road_constraints();
  const PlanResult r = plan(s, 1, c, with({{"anytime", "300"}}));
  ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
  EXPECT_TRUE(validate_path(MotionValidator(s, c), s.problems[0], r.path).valid);
  const OmplStats& st = ompl_stats(r);
  EXPECT_GE(st.solutions.value_or(0), 1u);
  ASSERT_TRUE(st.first_arrival_t && st.arrival_t && st.first_solution_ms);
  EXPECT_EQ(*st.arrival_t, r.path.back().t);
  EXPECT_LE(*st.arrival_t, *st.first_arrival_t);
  EXPECT_LE(*st.first_solution_ms, r.time_ms);
}

// A coarse resolution lets edges cut obstacle corners between the checked states: such paths must
// come back Failed ("OMPL path invalid ..."), and the Solved ones stay exactly valid.
TEST(OmplStrrt, CoarseResolutionNeverReportsAnInvalidPathSolved) {
  const Scenario s = generate_synthetic({100.0, 100, 20, 3});
  const Constraints c = road_constraints();
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const PlanResult r = plan(s, seed, c, with({{"segment-length", "20"}, {"range", "20"}}));
    if (r.status == PlanStatus::Solved) {
      EXPECT_TRUE(validate_path(MotionValidator(s, c), s.problems[0], r.path).valid) << "seed " << seed;
    } else {
      EXPECT_TRUE(r.path.empty());
      if (ompl_stats(r).invalid_path) {
        EXPECT_EQ(r.message.rfind("OMPL path invalid under exact semantics: ", 0), 0u) << r.message;
      }
    }
  }
}

TEST(OmplStrrt, StartInsideTheGoalIsAOneWaypointPath) {
  Scenario s = generate_synthetic({100.0, 10, 5, 1});
  s.problems[0].goals[0].position = {Circle{2.0, {0.0, 0.0}}};
  const PlanResult r = plan(s, 1, road_constraints(), kLimits);
  ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
  EXPECT_EQ(r.path, Path{s.problems[0].initial});
}

TEST(OmplStrrt, BadProblemIndexIsAnInputError) {
  const Scenario s = generate_synthetic({100.0, 10, 5, 1});
  register_ompl_planners();
  const PlannerInfo& info = find_planner("ompl-strrt");
  PlanRequest req;
  req.scenario = &s;
  req.problem_index = 3;
  req.params = default_params(info);
  EXPECT_THROW(info.make()->solve(req), InputError);
}

}  // namespace
}  // namespace mortonplan::test
