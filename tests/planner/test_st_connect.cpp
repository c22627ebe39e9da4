// st-connect: every solved path exactly valid (judged by the dense-sampling oracle, independent of
// the validator the planner runs) with every store, index and constraint; exact-time goals; the
// same paths for a seed and for both exact indexes; the memo's deferred checks exercised.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "mortonplan/core/error.hpp"
#include "mortonplan/io/commonroad_reader.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "mortonplan/planner/planner.hpp"
#include "support/expect_throw.hpp"
#include "support/oracle.hpp"
#include "support/path_oracle.hpp"
#include "support/plan.hpp"

namespace mortonplan::test {
namespace {

/// A scenario whose single goal must be reached at exactly one time step.
Scenario with_exact_goal_time(Scenario s, double t) {
  for (GoalState& g : s.problems[0].goals) g.time = {t, t};
  return s;
}

TEST(StConnect, EverySolvedPathIsExactlyValid) {
  int runs = 0, solved = 0, deferred = 0, repaired = 0, connects = 0;
  for (std::uint64_t s = 1; s <= 40; ++s) {
    const SyntheticConfig cfg{s % 2 ? 30.0 : 60.0, s % 3 ? 20 : 60, int(3 + s % 12), s};
    const Scenario scenario = generate_synthetic(cfg);
    Constraints c;
    c.road_keeping = true;
    if (s % 4 == 0) c.max_speed = 2.5 * cfg.map_size / cfg.time_steps;  // [map units per time step]: feasible
    if (s % 5 == 0) c.radius = 0.5;
    // Every store; with the paper's shared cells and final-check-only verification once, and with
    // huge cells (most collision checks deferred, so that repairs happen).
    const std::vector<ParamOverrides> variants = {
        {{"store", "none"}},
        {{"store", "hashed"}},
        {{"store", "linear"}, {"memo-nn", "newest"}, {"col-mask-bits", "-1"}, {"verify", "goal"}},
        {{"store", "cam"}},
        {{"store", "hashed"}, {"resolution", "2"}, {"col-mask-bits", "-1"}, {"verify", "goal"}},
    };
    for (const ParamOverrides& v : variants) {
      ParamOverrides p = v;
      p.push_back({"max-iterations", "20000"});
      ++runs;
      const PlanResult r = plan(scenario, "st-connect", s, c, p);
      if (r.stats.memo) {
        deferred += r.stats.memo->collision_memo_hits > 0;
        repaired += r.stats.memo->final_check_failures > 0;
      }
      ASSERT_TRUE(r.stats.search);
      connects += r.stats.search->goal_attempts > 0;
      if (r.status != PlanStatus::Solved) continue;
      ++solved;
      const auto bad = oracle_path_violation(scenario, scenario.problems[0], c, r.path);
      EXPECT_FALSE(bad) << synthetic_name(cfg) << " " << v.front().second << ": " << *bad;
    }
  }
  EXPECT_GE(solved, runs * 95 / 100);
  EXPECT_GT(deferred, 0) << "the memo never skipped a collision check";
  EXPECT_GT(repaired, 0) << "a deferred check never failed: the repair path was never exercised";
  EXPECT_EQ(connects, runs);
}

TEST(StConnect, ReachesGoalsAtOneExactTimeStep) {
  int runs = 0, solved = 0;
  for (std::uint64_t s = 1; s <= 20; ++s) {
    const SyntheticConfig cfg{50.0, 30, int(2 + s % 8), s + 100};
    const double t_goal = double(10 + s % 20);
    const Scenario scenario = with_exact_goal_time(generate_synthetic(cfg), t_goal);
    Constraints c;
    c.road_keeping = true;
    if (s % 2) c.max_speed = 6.0;
    for (const char* store : {"none", "hashed"}) {
      ++runs;
      const PlanResult r = plan(scenario, "st-connect", 1, c, {{"store", store}, {"max-iterations", "50000"}});
      if (r.status != PlanStatus::Solved) continue;
      ++solved;
      EXPECT_EQ(r.path.back().t, t_goal) << synthetic_name(cfg);
      const auto bad = oracle_path_violation(scenario, scenario.problems[0], c, r.path);
      EXPECT_FALSE(bad) << synthetic_name(cfg) << " " << store << ": " << *bad;
    }
  }
  EXPECT_GE(solved, runs * 9 / 10);
}

// Deterministic for a seed; nn=classic replaces one exact index by another: the same paths.
TEST(StConnect, SamePathForASeedAndForBothExactIndexes) {
  for (std::uint64_t s = 1; s <= 10; ++s) {
    const Scenario scenario = generate_synthetic({60.0, 40, int(4 + s), s + 300});
    Constraints c;
    c.road_keeping = true;
    for (const char* store : {"none", "hashed", "cam"}) {
      const ParamOverrides p = {{"store", store}};
      ParamOverrides q = p;
      q.push_back({"nn", "classic"});
      const PlanResult a = plan(scenario, "st-connect", s, c, p);
      const PlanResult b = plan(scenario, "st-connect", s, c, p);
      const PlanResult d = plan(scenario, "st-connect", s, c, q);
      ASSERT_EQ(a.status, PlanStatus::Solved) << s << " " << store;
      EXPECT_EQ(a.path, b.path);
      EXPECT_EQ(a.path, d.path) << s << " " << store;
      EXPECT_EQ(a.iterations, d.iterations);
      EXPECT_EQ(a.tree_nodes, d.tree_nodes);
    }
  }
}

TEST(StConnect, RejectsBadParameters) {
  const Scenario scenario = generate_synthetic({30.0, 10, 3, 1});
  EXPECT_THROWS_MESSAGE(plan(scenario, "st-connect", 1, {}, {{"store", "tape"}}), InputError,
                        testing::HasSubstr("store"));
  EXPECT_THROWS_MESSAGE(plan(scenario, "st-connect", 1, {}, {{"step", "0"}}), InputError, testing::HasSubstr("step"));
}

// Real scenarios: every solved path valid by the oracle, and the goal's time interval honoured.
TEST(StConnect, SharedScenariosGiveValidPaths) {
  const std::filesystem::path dir = std::filesystem::path(MORTONPLAN_SHARED_DATA) / "commonroad/scenarios";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "shared data absent";
  int checked = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (e.path().extension() != ".xml") continue;
    const Scenario s = read_commonroad(e.path());
    Constraints c;
    c.road_keeping = !s.lanelets.empty();
    for (const char* store : {"none", "hashed"}) {
      const PlanResult r = plan(s, "st-connect", 1, c, {{"store", store}, {"time-limit", "5"}});
      if (r.status != PlanStatus::Solved) continue;
      ++checked;
      EXPECT_TRUE(s.problems[0].goal_reached(r.path.back())) << e.path();
      const auto bad = oracle_path_violation(s, s.problems[0], c, r.path);
      EXPECT_FALSE(bad) << e.path() << " " << store << ": " << *bad;
    }
  }
  EXPECT_GT(checked, 0);
}

}  // namespace
}  // namespace mortonplan::test
