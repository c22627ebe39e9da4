// The rewiring planners (rrt-star, st-rrt-star): every solved path exactly valid (the dense-sampling
// oracle); the cost bookkeeping of rewiring exact (the returned path's length in the metric is the
// reported cost); anytime progress never gets worse and ends at the returned path; deterministic for
// an iteration budget; st-rrt-star reaches goals at one exact time step.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "mortonplan/planner/planner.hpp"
#include "support/expect_throw.hpp"
#include "support/oracle.hpp"
#include "support/path_oracle.hpp"
#include "support/plan.hpp"

namespace mortonplan::test {
namespace {

class Rewiring : public testing::TestWithParam<std::string> {};
INSTANTIATE_TEST_SUITE_P(Planners, Rewiring, testing::Values("rrt-star", "st-rrt-star"),
                         [](const testing::TestParamInfo<std::string>& i) {
                           return i.param == "rrt-star" ? std::string("RrtStar") : std::string("StRrtStar");
                         });

TEST_P(Rewiring, EverySolvedPathIsExactlyValidAndCostsWhatItReports) {
  int runs = 0, solved = 0, rewired = 0, improved = 0;
  for (std::uint64_t s = 1; s <= 24; ++s) {
    const SyntheticConfig cfg{s % 2 ? 30.0 : 50.0, s % 3 ? 20 : 40, int(2 + s % 8), s + 500};
    const Scenario scenario = generate_synthetic(cfg);
    Constraints c;
    c.road_keeping = true;
    if (s % 4 == 0) c.max_speed = 2.5 * cfg.map_size / cfg.time_steps;
    if (s % 5 == 0) c.radius = 0.5;
    for (const char* step : {"2", "4"}) {
      for (const char* store : {"none", "hashed"}) {
        ++runs;
        // An iteration budget (anytime beyond any run's length): deterministic.
        // The bidirectional planner inserts a connection's every step: fewer iterations give it as
        // many motions.
        const ParamOverrides p = {{"step", step},
                                  {"store", store},
                                  {"anytime", "1e7"},
                                  {"max-iterations", GetParam() == "rrt-star" ? "6000" : "800"}};
        const PlanResult r = plan(scenario, GetParam(), s, c, p);
        if (r.status != PlanStatus::Solved) continue;
        ++solved;
        const std::string what = GetParam() + " " + synthetic_name(cfg) + " step " + step + " " + store;
        const auto bad = oracle_path_violation(scenario, scenario.problems[0], c, r.path);
        EXPECT_FALSE(bad) << what << ": " << *bad;
        ASSERT_FALSE(r.progress.empty()) << what;
        for (std::size_t i = 1; i < r.progress.size(); ++i) {
          EXPECT_LT(r.progress[i].cost, r.progress[i - 1].cost) << what;
          EXPECT_GE(r.progress[i].time_ms, r.progress[i - 1].time_ms) << what;
        }
        const double cost = length_xyt(r.path, 1.0);
        EXPECT_NEAR(r.progress.back().cost, cost, 1e-9 * cost) << what;
        EXPECT_NEAR(r.progress.back().length_xy, length_xy(r.path), 1e-9 * cost) << what;
        ASSERT_TRUE(r.stats.anytime) << what;
        rewired += r.stats.anytime->rewires > 0;
        improved += r.stats.anytime->improvements > 0;
        EXPECT_LE(cost, r.stats.anytime->first_cost * (1 + 1e-12)) << what;
      }
    }
  }
  EXPECT_GE(solved, runs * 9 / 10);
  EXPECT_GT(rewired, solved / 2);
  EXPECT_GT(improved, 0);
}

TEST_P(Rewiring, FirstSolutionModeAndDeterminism) {
  const Scenario scenario = generate_synthetic({60.0, 30, 6, 9});
  Constraints c;
  c.road_keeping = true;
  const PlanResult a = plan(scenario, GetParam(), 3, c, {{"step", "3"}});
  const PlanResult b = plan(scenario, GetParam(), 3, c, {{"step", "3"}});
  ASSERT_EQ(a.status, PlanStatus::Solved);
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(a.iterations, b.iterations);
  ASSERT_EQ(a.progress.size(), 1u);  // the first solution, returned at once
  EXPECT_EQ(a.stats.anytime->improvements, 0u);
  // More iterations never give a costlier path (the same tree, grown further).
  const PlanResult longer =
      plan(scenario, GetParam(), 3, c, {{"step", "3"}, {"anytime", "1e7"}, {"max-iterations", "4000"}});
  ASSERT_EQ(longer.status, PlanStatus::Solved);
  EXPECT_LE(longer.progress.back().cost, a.progress.back().cost);
  EXPECT_EQ(longer.progress.front(),
            CostPoint({longer.progress.front().time_ms, a.progress.front().cost, a.progress.front().length_xy}));
}

TEST_P(Rewiring, RejectsBadParameters) {
  const Scenario scenario = generate_synthetic({30.0, 10, 3, 1});
  EXPECT_THROWS_MESSAGE(plan(scenario, GetParam(), 1, {}, {{"anytime", "-1"}}), InputError,
                        testing::HasSubstr("--anytime"));
  EXPECT_THROWS_MESSAGE(plan(scenario, GetParam(), 1, {}, {{"rewire-factor", "0"}}), InputError,
                        testing::HasSubstr("--rewire-factor"));
}

TEST(StRrtStar, ReachesGoalsAtOneExactTimeStepAndImproves) {
  int runs = 0, solved = 0;
  for (std::uint64_t s = 1; s <= 12; ++s) {
    Scenario scenario = generate_synthetic({50.0, 30, int(2 + s % 8), s + 100});
    const double t_goal = double(10 + s % 20);
    for (GoalState& g : scenario.problems[0].goals) g.time = {t_goal, t_goal};
    Constraints c;
    c.road_keeping = true;
    if (s % 2) c.max_speed = 6.0;
    ++runs;
    const PlanResult r =
        plan(scenario, "st-rrt-star", 1, c, {{"step", "2"}, {"anytime", "1e7"}, {"max-iterations", "1500"}});
    if (r.status != PlanStatus::Solved) continue;
    ++solved;
    EXPECT_EQ(r.path.back().t, t_goal);
    const auto bad = oracle_path_violation(scenario, scenario.problems[0], c, r.path);
    EXPECT_FALSE(bad) << s << ": " << *bad;
  }
  EXPECT_GE(solved, runs * 9 / 10);
}

}  // namespace
}  // namespace mortonplan::test
