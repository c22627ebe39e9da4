// Tests of the OMPL peer planner ompl-sst (src/peers/ompl_sst.cpp; built where mortonplan_ompl
// defines MORTONPLAN_HAVE_OMPL_SST). Scenarios: the paper's synthetic generator with the point-mass
// model of CommonRoad's vehicle type 1. Oracle: validate_trajectory (exact semantics) re-run
// independently on every Solved trajectory.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/core/vehicle.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "mortonplan/peers/ompl_rrt.hpp"
#include "mortonplan/planner/planner.hpp"
#include "support/expect_throw.hpp"
#include "support/plan.hpp"

namespace mortonplan::test {
namespace {

#ifndef MORTONPLAN_HAVE_OMPL_SST
TEST(OmplSst, NotBuilt) { GTEST_SKIP() << "ompl-sst is not built (MORTONPLAN_HAVE_OMPL_SST undefined)"; }
#else

/// The point-mass model of vehicle type 1 (a_max 11.5 m/s^2, v_max 45.8 m/s, 4.298 x 1.674 m) for
/// scenario `s`; no road keeping (the synthetic start (0, 0) is the map's corner, where the
/// rectangle would leave the square lanelet).
Constraints pm_constraints(const Scenario& s) { return with_vehicle_type(Constraints{}, *vehicle_type(1), s.dt); }

/// The generated scenario of `cfg` with its goal disc (radius 1 at (l, l)) widened to radius 4: SST's
/// random accelerations then hit it within thousands of iterations instead of up to ~10^5, which
/// keeps the tests short; the radius-1 scenarios solve too (docs/ompl-peer.md, "ompl-sst").
Scenario widened_goal(const SyntheticConfig& cfg) {
  Scenario s = generate_synthetic(cfg);
  s.problems[0].goals[0].position = {Circle{4.0, {cfg.map_size, cfg.map_size}}};
  return s;
}

PlanResult plan(const Scenario& s, std::uint64_t seed, const Constraints& c, const ParamOverrides& params = {}) {
  register_ompl_planners();
  ParamOverrides p = {{"max-iterations", "1000000"}, {"time-limit", "120"}};
  p.insert(p.end(), params.begin(), params.end());
  return test::plan(s, "ompl-sst", seed, c, p);
}

const OmplStats& ompl_stats(const PlanResult& r) {
  EXPECT_TRUE(r.stats.ompl.has_value());
  static const OmplStats none;
  return r.stats.ompl ? *r.stats.ompl : none;
}

/// A Solved result: a state at every time step from the initial state and velocity, exactly valid
/// (independent re-validation).
void expect_valid_trajectory(const Scenario& s, const Constraints& c, const PlanResult& r, const std::string& what) {
  ASSERT_EQ(r.status, PlanStatus::Solved) << what << ": " << r.message;
  EXPECT_TRUE(r.message.empty()) << what;
  ASSERT_EQ(r.velocity.size(), r.path.size()) << what;
  ASSERT_GE(r.path.size(), 2u) << what;
  EXPECT_EQ(r.path.front(), s.problems[0].initial) << what;
  for (std::size_t i = 1; i < r.path.size(); ++i) EXPECT_EQ(r.path[i].t, r.path[i - 1].t + 1.0) << what;
  const ValidationReport report = validate_trajectory(MotionValidator(s, c), s.problems[0], r.path, r.velocity);
  EXPECT_TRUE(report.valid) << what << ": " << report.reason;
  EXPECT_FALSE(ompl_stats(r).invalid_path) << what;
  EXPECT_EQ(ompl_stats(r).arrival_t.value_or(-1.0), r.path.back().t) << what;
  EXPECT_GE(r.tree_nodes, 1u) << what;
  EXPECT_GE(ompl_stats(r).solutions.value_or(0), 1u) << what;
}

TEST(OmplSst, RegistersWithItsParamsAndCapabilities) {
  register_ompl_planners();
  register_ompl_planners();  // idempotent
  int count = 0;
  for (const PlannerInfo& p : planner_table()) count += p.name == "ompl-sst";
  EXPECT_EQ(count, 1);
  const PlannerInfo& info = find_planner("ompl-sst");
  EXPECT_TRUE(info.capabilities.point_mass);
  EXPECT_TRUE(info.capabilities.anytime);
  const ParamSet params = default_params(info);
  EXPECT_DOUBLE_EQ(params.real("goal-bias"), 0.05);  // OMPL's defaults
  EXPECT_DOUBLE_EQ(params.real("selection-radius"), 0.2);
  EXPECT_DOUBLE_EQ(params.real("pruning-radius"), 0.1);
  EXPECT_EQ(params.integer("max-control-steps"), 10);
  EXPECT_DOUBLE_EQ(params.real("time-weight"), 1.0);
  EXPECT_DOUBLE_EQ(params.real("velocity-weight"), 1.0);
  EXPECT_DOUBLE_EQ(params.real("anytime"), 0.0);
  EXPECT_TRUE(params.has("time-limit"));
  EXPECT_TRUE(params.has("max-iterations"));
}

TEST(OmplSst, RefusesToPlanWithoutThePointMassModel) {
  register_ompl_planners();
  const Scenario s = generate_synthetic({100.0, 10, 5, 1});
  PlanRequest req;
  req.scenario = &s;
  req.params = default_params(find_planner("ompl-sst"));
  EXPECT_THROWS_MESSAGE(find_planner("ompl-sst").make()->solve(req), InputError,
                        "--vehicle: planner 'ompl-sst' plans with the point-mass model only; give --vehicle pm");
  EXPECT_THROWS_MESSAGE(plan(s, 1, Constraints{}), InputError, "give --vehicle pm");
}

TEST(OmplSst, SolvesGeneratedScenariosWithExactlyValidTrajectories) {
  for (const SyntheticConfig cfg : {SyntheticConfig{100.0, 10, 5, 1}, SyntheticConfig{100.0, 20, 10, 2}}) {
    const Scenario s = widened_goal(cfg);
    const Constraints c = pm_constraints(s);
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const std::string what = synthetic_name(cfg) + " seed " + std::to_string(seed);
      const PlanResult r = plan(s, seed, c);
      expect_valid_trajectory(s, c, r, what);
      EXPECT_GT(r.iterations, 0u) << what;
      EXPECT_LE(double(ompl_stats(r).motions_rejected_time + ompl_stats(r).motions_rejected_speed +
                       ompl_stats(r).motions_rejected_state + ompl_stats(r).motions_rejected_rules),
                double(ompl_stats(r).motion_checks))
          << what;
      for (const Vec2& v : r.velocity) EXPECT_LE(norm(v), c.max_speed + 1e-9) << what;
    }
  }
}

TEST(OmplSst, StartsWithTheInitialVelocityAndHonoursTheGoalSpeed) {
  Scenario s = generate_synthetic({100.0, 10, 5, 1});
  s.problems[0].initial_velocity = 5.0;  // [m/s], dt = 1 s
  s.problems[0].initial_orientation = 0.7;
  s.problems[0].goals[0].velocity = Interval{0.0, 25.0};
  Constraints c = pm_constraints(s);
  c.goal_velocity = true;
  const PlanResult r = plan(s, 1, c);
  expect_valid_trajectory(s, c, r, "goal speed");
  if (r.status != PlanStatus::Solved) return;
  EXPECT_NEAR(r.velocity.front().x, 5.0 * std::cos(0.7), 1e-12);
  EXPECT_NEAR(r.velocity.front().y, 5.0 * std::sin(0.7), 1e-12);
  EXPECT_LE(norm(r.velocity.back()), 25.0 + 1e-9);
}

TEST(OmplSst, DeterministicForASeedWithinOneProcess) {
  const Scenario s = widened_goal({100.0, 10, 5, 1});
  const Constraints c = pm_constraints(s);
  const PlanResult a = plan(s, 2, c);
  const PlanResult other = plan(s, 4, c);  // another seed in between
  const PlanResult b = plan(s, 2, c);
  ASSERT_EQ(a.status, PlanStatus::Solved) << a.message;
  ASSERT_EQ(b.status, PlanStatus::Solved) << b.message;
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(a.velocity, b.velocity);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(ompl_stats(a).motion_checks, ompl_stats(b).motion_checks);
}

TEST(OmplSst, MaxIterationsCapsTheRunExactly) {
  // A goal that no trajectory reaches: 141 map units from the start at rest, within 2 steps, where
  // a_max = 11.5 [map units per step^2] reaches 11.5 * 2^2 / 2 = 23 at most.
  Scenario s = generate_synthetic({100.0, 10, 5, 1});
  s.problems[0].goals[0].time = {1.0, 2.0};
  const Constraints c = pm_constraints(s);
  const PlanResult r = plan(s, 1, c, {{"max-iterations", "3000"}});
  EXPECT_EQ(r.status, PlanStatus::Failed);
  EXPECT_EQ(r.iterations, 3000u);
  EXPECT_NE(r.message.find("max-iterations 3000"), std::string::npos) << r.message;
  EXPECT_TRUE(r.path.empty());
  EXPECT_TRUE(r.velocity.empty());
}

TEST(OmplSst, AnytimeGoesOnToMaxIterationsAndKeepsAValidTrajectory) {
  const Scenario s = widened_goal({100.0, 10, 5, 1});
  const Constraints c = pm_constraints(s);
  const PlanResult first = plan(s, 2, c);
  ASSERT_EQ(first.status, PlanStatus::Solved) << first.message;
  EXPECT_EQ(ompl_stats(first).solutions.value_or(0), 1u);  // first-solution mode stops at it
  EXPECT_TRUE(ompl_stats(first).first_solution_ms.has_value());
  // Anytime with a budget far beyond the iteration cap: the run ends at the cap, with the best
  // solution found by then.
  const std::size_t cap = first.iterations + 10000;
  const PlanResult r =
      plan(s, 2, c, {{"anytime", "1e7"}, {"time-limit", "1e4"}, {"max-iterations", std::to_string(cap)}});
  expect_valid_trajectory(s, c, r, "anytime");
  EXPECT_EQ(r.iterations, cap);
  EXPECT_GE(ompl_stats(r).solutions.value_or(0), 1u);
}

TEST(OmplSst, StartInsideTheGoalIsAOneStateTrajectory) {
  Scenario s = generate_synthetic({100.0, 10, 5, 1});
  s.problems[0].goals[0].position = {Circle{1.0, {0.0, 0.0}}};
  const Constraints c = pm_constraints(s);
  const PlanResult r = plan(s, 1, c);
  ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
  ASSERT_EQ(r.path.size(), 1u);
  ASSERT_EQ(r.velocity.size(), 1u);
  EXPECT_EQ(r.path.front(), s.problems[0].initial);
  EXPECT_EQ(r.velocity.front(), initial_velocity_vector(s.problems[0], s.dt));
  EXPECT_TRUE(validate_trajectory(MotionValidator(s, c), s.problems[0], r.path, r.velocity).valid);
}

TEST(OmplSst, BadProblemIndexIsAnInputError) {
  register_ompl_planners();
  const Scenario s = generate_synthetic({100.0, 10, 5, 1});
  PlanRequest req;
  req.scenario = &s;
  req.problem_index = 7;
  req.constraints = pm_constraints(s);
  req.params = default_params(find_planner("ompl-sst"));
  EXPECT_THROW(run_planner(find_planner("ompl-sst"), req), InputError);
}

#endif

}  // namespace
}  // namespace mortonplan::test
