// The stress engine (eval/stress.hpp): the draw is a function of (seed, index) alone, every
// planner and store gets drawn, a small run finds nothing wrong, and the tallies and the
// reproduction record say what they should.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>

#include "mortonplan/core/error.hpp"
#include "mortonplan/eval/stress.hpp"
#include "support/expect_throw.hpp"

namespace mortonplan::test {
namespace {

StressOptions small(std::uint64_t runs) {
  StressOptions o;
  o.runs = runs;
  o.seed = 7;
  o.threads = 2;
  o.time_limit_s = 0.05;
  o.max_iterations = 2000;
  return o;
}

TEST(Stress, DrawDependsOnSeedAndIndexOnly) {
  const StressOptions o = small(1);
  const auto planners = stress_planners(o);
  const auto stores = stress_stores(o);
  for (std::uint64_t i : {0ULL, 1ULL, 99ULL, 123456789ULL}) {
    const StressCase a = draw_stress_case(o, planners, stores, i);
    const StressCase b = draw_stress_case(o, planners, stores, i);
    EXPECT_EQ(a.planner, b.planner);
    EXPECT_EQ(a.plan_seed, b.plan_seed);
    EXPECT_EQ(a.scenario.seed, b.scenario.seed);
    EXPECT_EQ(a.params.values(), b.params.values());
    EXPECT_EQ(a.constraints.radius, b.constraints.radius);
  }
  StressOptions other = o;
  other.seed = 8;
  int same = 0;
  for (std::uint64_t i = 0; i < 50; ++i)
    same +=
        draw_stress_case(o, planners, stores, i).plan_seed == draw_stress_case(other, planners, stores, i).plan_seed;
  EXPECT_LT(same, 3);
}

TEST(Stress, DrawsCoverEveryPlannerStoreRadiusAndLimit) {
  const StressOptions o = small(1);
  const auto planners = stress_planners(o);
  const auto stores = stress_stores(o);
  std::set<std::string> seen_planners, seen_stores;
  std::set<double> radii_per_l100;
  std::set<SyntheticStyle> styles;
  int tiny = 0, speed = 0, exact = 0;
  for (std::uint64_t i = 0; i < 3000; ++i) {
    const StressCase c = draw_stress_case(o, planners, stores, i);
    seen_planners.insert(c.planner);
    if (c.params.has("store")) seen_stores.insert(c.params.text("store"));
    radii_per_l100.insert(c.constraints.radius / c.scenario.map_size * 100.0);
    styles.insert(c.scenario.style);
    exact += c.scenario.exact_time_goal;
    EXPECT_NO_THROW(generate_synthetic(c.scenario)) << i;  // every drawn config is one the generator takes
    tiny += c.tiny_limit;
    speed += c.constraints.max_speed > 0;
    EXPECT_EQ(c.params.real("time-limit"), c.tiny_limit ? o.tiny_time_limit_s : o.time_limit_s);
    EXPECT_EQ(c.params.integer("max-iterations"), o.max_iterations);
  }
  EXPECT_EQ(seen_planners.size(), planners.size());
  EXPECT_EQ(seen_stores, (std::set<std::string>{"none", "linear", "hashed", "cam"}));
  EXPECT_EQ(radii_per_l100.size(), 3u);
  EXPECT_EQ(styles.size(), kSyntheticStyleChoices.size());
  EXPECT_GT(exact, 500);
  EXPECT_GT(tiny, 200);  // 10 % of 3000
  EXPECT_LT(tiny, 400);
  EXPECT_GT(speed, 1200);
}

TEST(Stress, SmallRunFindsNothingWrong) {
  // No wall-clock limit in play (the iteration cap bounds every run), so the counts are the same on
  // every machine.
  StressOptions o = small(150);
  o.time_limit_s = 86400;
  o.tiny_fraction = 0;
  const StressReport rep = run_stress(o);
  EXPECT_EQ(rep.total.runs, 150u);
  EXPECT_EQ(rep.total.invalid, 0u);
  EXPECT_EQ(rep.total.rejected, 0u);
  EXPECT_EQ(rep.total.errors, 0u);
  EXPECT_GT(rep.total.solved, 30u);
  EXPECT_EQ(rep.total.at_limit, 0u);
  EXPECT_EQ(rep.total.solved + rep.total.failed + rep.total.errors, rep.total.runs);
  EXPECT_TRUE(rep.notable.empty());
  std::uint64_t sum = 0;
  for (const auto& [name, t] : rep.by_planner) sum += t.runs;
  EXPECT_EQ(sum, 150u);
  const std::string table = format_stress_report(rep);
  EXPECT_NE(table.find("total"), std::string::npos);
  EXPECT_NE(table.find("worst over ms"), std::string::npos);
  const nlohmann::json j = stress_report_to_json(rep);
  EXPECT_EQ(j["total"]["runs"], 150);
  EXPECT_TRUE(j["total"].contains("worst_overrun_ms"));
}

TEST(Stress, ARunReproducesFromItsIndex) {
  StressOptions o = small(1);
  o.planners = {"rrt", "rrt-morton"};
  const auto planners = stress_planners(o);
  const auto stores = stress_stores(o);
  for (std::uint64_t i = 0; i < 10; ++i) {
    const StressCase c = draw_stress_case(o, planners, stores, i);
    StressCase no_deadline = c;  // the deadline aside, a run is deterministic
    no_deadline.params.set("time-limit", "86400");
    const StressRun a = run_stress_case(no_deadline), b = run_stress_case(no_deadline);
    EXPECT_EQ(a.status, b.status) << i;
    EXPECT_EQ(a.iterations, b.iterations) << i;
    EXPECT_EQ(a.waypoints, b.waypoints) << i;
    const nlohmann::json j = stress_run_to_json(a, o);
    EXPECT_EQ(j["run"], i);
    EXPECT_NE(j["reproduce"].get<std::string>().find("--first " + std::to_string(i) + " --runs 1"), std::string::npos);
    EXPECT_NE(j["reproduce"].get<std::string>().find("--planners rrt,rrt-morton"), std::string::npos);
    EXPECT_NE(j["plan"].get<std::string>().find("--planner " + c.planner), std::string::npos);
  }
}

TEST(Stress, TallyCountsTheLimitAndTheJudges) {
  StressTally t;
  StressRun r;
  r.c.time_limit_s = 0.01;
  r.status = PlanStatus::Failed;
  r.message = "time limit reached after 123 iterations";
  r.time_ms = 13.5;
  r.cpu_ms = 9.0;
  r.c.index = 7;
  t.add(r);
  r.c.index = 8;
  r.time_ms = 4.0;
  r.message = "iteration limit reached";
  t.add(r);
  r.status = PlanStatus::Solved;
  r.validator_ok = true;
  r.dense_ok = false;
  t.add(r);  // invalid
  r.validator_ok = false;
  r.dense_ok = true;
  t.add(r);  // rejected and a disagreement
  r.error = true;
  t.add(r);
  EXPECT_EQ(t.runs, 5u);
  EXPECT_EQ(t.failed, 2u);
  EXPECT_EQ(t.solved, 2u);
  EXPECT_EQ(t.invalid, 1u);
  EXPECT_EQ(t.rejected, 1u);
  EXPECT_EQ(t.disagreements, 1u);
  EXPECT_EQ(t.errors, 1u);
  EXPECT_EQ(t.at_limit, 1u);
  EXPECT_DOUBLE_EQ(t.worst_overrun_ms, 3.5);
  EXPECT_EQ(t.worst_overrun_run, 7u);
  EXPECT_DOUBLE_EQ(t.worst_cpu_overrun_ms, -1.0);  // CPU time stayed under the limit
  EXPECT_EQ(t.worst_cpu_overrun_run, 7u);
  EXPECT_DOUBLE_EQ(t.worst_time_ms, 13.5);
  EXPECT_EQ(t.failed_by_reason.at("time limit reached after # iterations"), 1u);
}

TEST(Stress, BadOptionsNameTheirFlag) {
  StressOptions o = small(1);
  o.planners = {"nope"};
  EXPECT_THROWS_MESSAGE(check_stress_options(o), InputError, "--planners: unknown planner 'nope'");
  o = small(1);
  o.stores = {"hashed", "hashed"};
  EXPECT_THROWS_MESSAGE(check_stress_options(o), InputError, "--store: 'hashed' listed twice");
  o = small(1);
  o.stores = {"ram"};
  EXPECT_THROWS_MESSAGE(check_stress_options(o), InputError, "--store: ");
  o = small(0);
  EXPECT_THROWS_MESSAGE(check_stress_options(o), InputError, "--runs: ");
  o = small(1);
  o.tiny_fraction = 1.5;
  EXPECT_THROWS_MESSAGE(check_stress_options(o), InputError, "--tiny-fraction: ");
}

}  // namespace
}  // namespace mortonplan::test
