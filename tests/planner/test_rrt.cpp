#include <gtest/gtest.h>

#include <filesystem>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/io/commonroad_reader.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/planning_space.hpp"
#include "mortonplan/planner/steering.hpp"
#include "support/expect_throw.hpp"
#include "support/plan.hpp"

namespace mortonplan {
namespace {

using test::plan;

Constraints synthetic_constraints() {
  Constraints c;
  c.road_keeping = true;  // the synthetic map bounds are its one lanelet
  return c;
}

TEST(Steering, RespectsStepForwardTimeAndSpeed) {
  std::mt19937_64 rng(9);
  for (int i = 0; i < 10000; ++i) {
    const StateXYT a{unit_uniform(rng) * 10, unit_uniform(rng) * 10, unit_uniform(rng) * 10};
    const StateXYT b{unit_uniform(rng) * 10, unit_uniform(rng) * 10, a.t + 1e-6 + unit_uniform(rng) * 10};
    const SteerParams p{0.5 + unit_uniform(rng), 0.1 + unit_uniform(rng) * 3, i % 2 ? 0.0 : 0.3};
    const StateXYT c = steer(a, b, p);
    EXPECT_GT(c.t, a.t);
    const double d = std::sqrt(norm2(c.xy() - a.xy()) + std::pow((c.t - a.t) * p.time_weight, 2));
    EXPECT_LE(d, p.step * (1 + 1e-12));
    if (p.max_speed > 0) {
      EXPECT_LE(norm(c.xy() - a.xy()), p.max_speed * (c.t - a.t) + 1e-9);  // the validator's tolerance
    }
  }
}

// Found by fuzz_plan: a step that is tiny against a far sample at a late time scaled dt below half
// an ulp of from.t, and the steered state had from's time (st-connect's tree asserts forward time).
TEST(Steering, TimeMovesForwardWhenTheScaledStepRoundsAway) {
  const StateXYT a{0.0, 0.0, 1e9};
  const StateXYT b{1e9, 0.0, 1e9 + 1.0};
  for (double max_speed : {0.0, 2.0}) {
    const StateXYT c = steer(a, b, SteerParams{1.0, 1.0, max_speed});
    EXPECT_GT(c.t, a.t) << max_speed;
    EXPECT_LE(c.t, b.t);
    if (max_speed > 0) {
      EXPECT_LE(norm(c.xy() - a.xy()), max_speed * (c.t - a.t) + 1e-9);
    }
  }
}

// Every solved path on many random synthetic scenarios is exactly valid, and the kd-tree planner
// makes the same decisions as the linear-scan oracle planner (identical paths).
TEST(Rrt, SolvedPathsAreValidAndMatchLinearScanOracle) {
  int solved = 0, runs = 0;
  for (std::uint64_t s = 1; s <= 40; ++s) {
    const SyntheticConfig cfg{s % 2 ? 30.0 : 50.0, s % 3 ? 20 : 40, int(3 + s % 8), s};
    const Scenario scenario = generate_synthetic(cfg);
    const Constraints c = synthetic_constraints();
    const MotionValidator validator(scenario, c);
    for (std::uint64_t seed : {1ull, 2ull}) {
      ++runs;
      const PlanResult a = plan(scenario, "rrt", seed, c, {{"max-iterations", "20000"}});
      const PlanResult b = plan(scenario, "rrt-linear", seed, c, {{"max-iterations", "20000"}});
      ASSERT_EQ(a.status, b.status) << synthetic_name(cfg) << " seed " << seed;
      EXPECT_EQ(a.iterations, b.iterations);
      ASSERT_EQ(a.path.size(), b.path.size());
      for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ(a.path[i], b.path[i]);
      if (a.status != PlanStatus::Solved) continue;
      ++solved;
      const ValidationReport r = validate_path(validator, scenario.problems[0], a.path);
      EXPECT_TRUE(r.valid) << synthetic_name(cfg) << " seed " << seed << ": " << r.reason;
    }
  }
  EXPECT_GE(solved, runs * 9 / 10);
}

// nn=classic (the paper-style unbalanced kd-tree) is another exact index: the same decisions, so
// the same paths, iterations and tree as nn=kd for every seed.
TEST(Rrt, ClassicIndexGivesTheSamePathsAsKd) {
  int solved = 0;
  for (std::uint64_t s = 1; s <= 30; ++s) {
    const SyntheticConfig cfg{s % 2 ? 30.0 : 60.0, s % 3 ? 20 : 40, int(2 + s % 9), s + 100};
    const Scenario scenario = generate_synthetic(cfg);
    const Constraints c = synthetic_constraints();
    for (std::uint64_t seed : {1ull, 2ull, 3ull}) {
      const PlanResult a = plan(scenario, "rrt", seed, c, {{"max-iterations", "20000"}});
      const PlanResult b = plan(scenario, "rrt", seed, c, {{"max-iterations", "20000"}, {"nn", "classic"}});
      ASSERT_EQ(a.status, b.status) << synthetic_name(cfg) << " seed " << seed;
      EXPECT_EQ(a.iterations, b.iterations) << synthetic_name(cfg) << " seed " << seed;
      EXPECT_EQ(a.tree_nodes, b.tree_nodes);
      EXPECT_EQ(a.path, b.path) << synthetic_name(cfg) << " seed " << seed;
      solved += a.status == PlanStatus::Solved;
    }
  }
  EXPECT_GE(solved, 60);
}

TEST(Rrt, NnParameterIsChecked) {
  const Scenario s = generate_synthetic({30.0, 20, 3, 1});
  EXPECT_THROWS_MESSAGE(plan(s, "rrt", 1, synthetic_constraints(), {{"nn", "foo"}}), InputError,
                        testing::StrEq("--nn: expected one of kd|classic, got 'foo'"));
  EXPECT_THROWS_MESSAGE(plan(s, "rrt-morton", 1, synthetic_constraints(), {{"nn", "foo"}}), InputError,
                        testing::StartsWith("--nn: expected one of kd|classic"));
  // The oracle's index is fixed: it refuses to record a run under an index it did not use.
  EXPECT_THROWS_MESSAGE(plan(s, "rrt-linear", 1, synthetic_constraints(), {{"nn", "classic"}}), InputError,
                        testing::StartsWith("--nn: rrt-linear always scans linearly"));
  EXPECT_EQ(plan(s, "rrt-linear", 1, synthetic_constraints(), {{"nn", "kd"}}).path,
            plan(s, "rrt-linear", 1, synthetic_constraints()).path);
}

TEST(Rrt, DeterministicForASeed) {
  const Scenario s = generate_synthetic({100.0, 100, 10, 4});
  const PlanResult a = plan(s, "rrt", 17, synthetic_constraints());
  const PlanResult b = plan(s, "rrt", 17, synthetic_constraints());
  ASSERT_EQ(a.status, PlanStatus::Solved);
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(a.iterations, b.iterations);
  const PlanResult c = plan(s, "rrt", 18, synthetic_constraints());
  EXPECT_NE(a.path, c.path);
}

TEST(Rrt, HonoursMaxSpeed) {
  const Scenario s = generate_synthetic({100.0, 100, 5, 2});
  Constraints c = synthetic_constraints();
  c.max_speed = 2.0;  // map units per time step: 141 units in <= 100 steps needs >= 1.41
  // Bounded by iterations, not the 10 s wall clock: a slow build (the sanitizer one) must not fail it.
  const PlanResult r = plan(s, "rrt", 3, c, {{"time-limit", "86400"}});
  ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
  for (std::size_t i = 1; i < r.path.size(); ++i)
    EXPECT_LE(norm(r.path[i].xy() - r.path[i - 1].xy()), 2.0 * (r.path[i].t - r.path[i - 1].t) + 1e-9);
}

TEST(Rrt, FailsCleanlyWhenUnreachable) {
  const Scenario s = generate_synthetic({100.0, 10, 5, 2});
  Constraints c = synthetic_constraints();
  c.max_speed = 1.0;  // 141 units in 10 steps is impossible
  const PlanResult r = plan(s, "rrt", 1, c, {{"max-iterations", "3000"}});
  EXPECT_EQ(r.status, PlanStatus::Failed);
  EXPECT_TRUE(r.path.empty());
  EXPECT_EQ(r.iterations, 3000u);
}

TEST(Rrt, StopsAtTheDeadline) {
  const Scenario s = generate_synthetic({200.0, 10, 20, 2});
  Constraints c = synthetic_constraints();
  c.max_speed = 1.0;
  const PlanResult r = plan(s, "rrt", 1, c, {{"time-limit", "0.05"}, {"max-iterations", "1000000000"}});
  EXPECT_EQ(r.status, PlanStatus::Failed);
  EXPECT_LT(r.time_ms, 2000.0);
}

TEST(PlannerTable, UnknownPlannerNamesKnownOnes) {
  EXPECT_THROWS_MESSAGE(find_planner("nope"), InputError, testing::StartsWith("unknown planner 'nope' (known: rrt, "));
  EXPECT_THROWS_MESSAGE(find_planner("nope", "--planner"), InputError,
                        testing::StartsWith("--planner: unknown planner 'nope' (known: rrt, "));
}

// USA_US101-20_1_T-1 with a realistic speed limit (40 m/s); skipped without ../shared.
TEST(Rrt, SolvesUS101) {
  const std::filesystem::path file =
      std::filesystem::path(MORTONPLAN_SHARED_DATA) / "commonroad/scenarios/2020a/USA_US101-20_1_T-1.xml";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "shared data absent";
  const Scenario s = read_commonroad(file);
  Constraints c;
  c.road_keeping = true;
  c.max_speed = 40.0 * s.dt;
  const MotionValidator validator(s, c);
  int solved = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const PlanResult r = plan(s, "rrt", seed, c);
    if (r.status != PlanStatus::Solved) continue;
    ++solved;
    EXPECT_TRUE(validate_path(validator, s.problems[0], r.path).valid);
  }
  EXPECT_GE(solved, 10);
}

}  // namespace
}  // namespace mortonplan
