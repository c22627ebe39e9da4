// Bench runner: summary statistics against brute-force oracles, determinism across thread counts,
// ordering, validation counting, error rows, and request validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <random>

#include "mortonplan/core/error.hpp"
#include "mortonplan/eval/bench_runner.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "support/expect_throw.hpp"

namespace mortonplan {
namespace {

// An obstacle-free 20x20 world: start (0, 0, 0), goal circle r=1 at (10, 10), t in [0, 100].
Scenario empty_world(const std::string& name) {
  Scenario s;
  s.info.benchmark_id = name;
  s.source_file = name + ".xml";
  s.dt = 0.5;
  PlanningProblem p;
  p.id = 7;
  p.initial = {0, 0, 0};
  GoalState g;
  g.position.push_back(Circle{1.0, {10, 10}});
  g.time = {0, 100};
  p.goals.push_back(g);
  s.problems.push_back(p);
  return s;
}

// Deterministic fake planners. test-fake: time_ms = seed seconds; seed % 4 == 2 fails; seed % 4 == 0 returns a
// path that misses the goal (solved but invalid); else a straight valid path. test-fake2: same with
// time_ms = 2 * seed seconds. test-throw always throws. The times are seconds because run_planner reports the
// longer of the planner's figure and the call's own wall time: a figure of a few milliseconds would be
// overtaken by a slow call (a sanitizer build on a loaded machine).
constexpr double kFakeMsPerSeed = 1000.0;
template <int TimeFactor>
class FakePlanner : public Planner {
 public:
  PlanResult solve(const PlanRequest& r) override {
    PlanResult out;
    out.time_ms = TimeFactor * kFakeMsPerSeed * static_cast<double>(r.seed);
    out.iterations = r.seed * 10;
    out.tree_nodes = r.seed;
    out.stats.search = SearchStats{};
    out.stats.search->goal_attempts = r.seed;  // echoed, to see the stats reach the row
    const StateXYT start = r.scenario->problems[r.problem_index].initial;
    if (r.seed % 4 == 2) {
      out.message = "gave up";
      return out;
    }
    out.status = PlanStatus::Solved;
    const double end = r.seed % 4 == 0 ? 5.0 : 10.0;
    out.path = {start, {end / 2, end / 2, 5.0 + r.seed}, {end, end, 10.0 + r.seed}};
    return out;
  }
};

class ThrowingPlanner : public Planner {
 public:
  PlanResult solve(const PlanRequest&) override { throw std::runtime_error("boom"); }
};

void register_fakes() {
  static std::once_flag once;
  std::call_once(once, [] {
    register_planner(
        {"test-fake", "fake", {}, []() -> std::unique_ptr<Planner> { return std::make_unique<FakePlanner<1>>(); }});
    register_planner({"test-fake2", "fake, twice as slow", {}, []() -> std::unique_ptr<Planner> {
                        return std::make_unique<FakePlanner<2>>();
                      }});
    register_planner(
        {"test-throw", "throws", {}, []() -> std::unique_ptr<Planner> { return std::make_unique<ThrowingPlanner>(); }});
  });
}

TEST(Stats, MedianAndGeometricMeanMatchOracles) {
  std::mt19937_64 rng(42);
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 15);
    std::vector<double> v;
    for (int i = 0; i < n; ++i) v.push_back(std::uniform_real_distribution<double>(0.01, 100.0)(rng));
    if (trial % 3 == 0) v.push_back(v.front());  // ties
    // Oracle median: the value(s) with at most half strictly below and at most half strictly above.
    std::vector<double> mids;
    for (double x : v) {
      std::size_t below = 0, above = 0;
      for (double y : v) below += y<x, above += y> x;
      if (2 * below <= v.size() && 2 * above <= v.size()) mids.push_back(x);
    }
    double lo = *std::min_element(mids.begin(), mids.end()), hi = *std::max_element(mids.begin(), mids.end());
    if (v.size() % 2 == 0) {
      // Even count: mean of the two middle order statistics.
      std::vector<double> s = v;
      std::sort(s.begin(), s.end());
      lo = hi = 0.5 * (s[s.size() / 2 - 1] + s[s.size() / 2]);
    }
    const double m = median(v);
    EXPECT_GE(m, lo - 1e-12);
    EXPECT_LE(m, hi + 1e-12);
    double prod = 1.0;
    for (double x : v) prod *= x;
    EXPECT_NEAR(geometric_mean(v), std::pow(prod, 1.0 / double(v.size())), 1e-9 * geometric_mean(v));
  }
  EXPECT_TRUE(std::isnan(median({})));
  EXPECT_TRUE(std::isnan(geometric_mean({})));
  EXPECT_DOUBLE_EQ(median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_DOUBLE_EQ(median({4.0, 1.0, 2.0, 3.0}), 2.5);
}

TEST(ConfigKey, SyntheticIdsGroupByConfiguration) {
  SyntheticConfig c{200.0, 100, 20, 9};
  EXPECT_EQ(config_key(synthetic_name(c)), "l200_T100_N20");
  EXPECT_EQ(config_key(synthetic_name(c)), synthetic_config_key(c));
  EXPECT_EQ(config_key("synthetic_l100_T10_N5_s3"), "l100_T10_N5");
  EXPECT_EQ(config_key("USA_US101-3_1_T-1"), "USA_US101-3_1_T-1");
  EXPECT_EQ(config_key("", "fallback"), "fallback");
}

TEST(BenchRunner, SummaryMatchesHandComputedValues) {
  register_fakes();
  std::vector<Scenario> sc = {empty_world("B"), empty_world("A")};
  BenchRequest req;
  req.constraints.vehicle = "none";  // the fake planners plan a disc
  req.scenarios = sc;
  req.planners = {"test-fake", "test-fake2"};
  req.seeds = 4;
  req.threads = 3;
  const BenchOutcome out = run_bench(req);
  ASSERT_EQ(out.rows.size(), 2u * 2u * 4u);
  // Sorted by scenario label, then planner in request order, then seed.
  for (std::size_t i = 0; i < out.rows.size(); ++i) {
    const BenchRow& r = out.rows[i];
    EXPECT_EQ(r.record.scenario, i < 8 ? "A.xml" : "B.xml");
    EXPECT_EQ(r.record.planner, (i % 8) < 4 ? "test-fake" : "test-fake2");
    EXPECT_EQ(r.record.seed, i % 4 + 1);
    EXPECT_EQ(r.record.planning_problem, 7);
    EXPECT_EQ(r.config, r.record.scenario == "A.xml" ? "A" : "B");
    const bool solved = r.record.seed % 4 != 2;
    EXPECT_EQ(r.result.status == PlanStatus::Solved, solved);
    EXPECT_EQ(r.valid, solved && r.record.seed % 4 != 0) << r.validation;
    if (solved && !r.valid) {
      EXPECT_NE(r.validation.find("goal"), std::string::npos) << r.validation;
    }
  }
  const BenchSummary& s = out.summary;
  ASSERT_EQ(s.configs, (std::vector<std::string>{"A", "B"}));
  ASSERT_EQ(s.cells.size(), 4u);
  const BenchCell& c = s.cells[0];
  EXPECT_EQ(c.runs, 4u);
  EXPECT_EQ(c.solved, 3u);
  EXPECT_EQ(c.invalid, 1u);
  EXPECT_DOUBLE_EQ(c.success_rate, 0.75);
  EXPECT_DOUBLE_EQ(c.median_time_ms, 2.5 * kFakeMsPerSeed);
  EXPECT_NEAR(c.geomean_time_ms, kFakeMsPerSeed * std::pow(24.0, 0.25), 1e-9);
  // Solved lengths: seeds 1, 3 -> 10*sqrt2, seed 4 -> 5*sqrt2; median 10*sqrt2.
  EXPECT_NEAR(c.median_length_xy, 10 * std::sqrt(2.0), 1e-12);
  EXPECT_DOUBLE_EQ(s.cells[1].median_time_ms, 5.0 * kFakeMsPerSeed);
  EXPECT_DOUBLE_EQ(s.median_time_ratio[0][0], 1.0);
  EXPECT_DOUBLE_EQ(s.median_time_ratio[0][1], 2.0);
  EXPECT_DOUBLE_EQ(s.overall_speedup[1], 2.0);
  EXPECT_EQ(s.invalid, 4u);
  EXPECT_EQ(s.errors, 0u);
  const std::string table = format_summary(s);
  EXPECT_NE(table.find("overall geometric-mean speedup of test-fake over test-fake2: 2.00x"), std::string::npos)
      << table;
  // JSONL rows carry the schema fields.
  const nlohmann::json j = bench_row_to_json(out.rows[3]);
  for (const char* k :
       {"scenario", "planner", "seed", "status", "path", "length_xy", "length_xyt", "time_ms", "iterations",
        "tree_nodes", "stats", "params", "constraints", "planning_problem", "config", "valid", "validation", "error"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["seed"], 4);
  EXPECT_EQ(j["stats"]["goal_attempts"], 4);
  EXPECT_EQ(j["valid"], false);
  EXPECT_DOUBLE_EQ(j["constraints"]["max_speed"].get<double>(), 0.0);
}

TEST(BenchRunner, ParameterOfAnotherPlannerIsRejectedByName) {
  register_fakes();
  EXPECT_THROWS_MESSAGE(planner_params(find_planner("test-fake"), {{"step", "1"}}), InputError,
                        "--step: not a parameter of planner 'test-fake'");
  // In a bench, a parameter is set on the planners that have it and skipped for the others.
  std::vector<Scenario> sc = {empty_world("A")};
  BenchRequest req;
  req.constraints.vehicle = "none";  // the fake planners plan a disc
  req.scenarios = sc;
  req.planners = {"test-fake", "rrt"};
  req.params = {{"step", "2"}, {"max-iterations", "5"}};
  const BenchOutcome out = run_bench(req);
  ASSERT_EQ(out.rows.size(), 2u);
  EXPECT_FALSE(out.rows[0].record.params.has("step"));
  EXPECT_EQ(out.rows[0].record.params.integer("max-iterations"), 5);
  EXPECT_EQ(out.rows[1].record.params.real("step"), 2.0);
  EXPECT_EQ(out.rows[1].record.params.integer("max-iterations"), 5);
}

TEST(BenchRunner, PlannerExceptionsBecomeErrorRows) {
  register_fakes();
  std::vector<Scenario> sc = {empty_world("A")};
  BenchRequest req;
  req.constraints.vehicle = "none";  // the fake planners plan a disc
  req.scenarios = sc;
  req.planners = {"test-throw"};
  req.seeds = 2;
  const BenchOutcome out = run_bench(req);
  ASSERT_EQ(out.rows.size(), 2u);
  for (const BenchRow& r : out.rows) {
    EXPECT_TRUE(r.error);
    EXPECT_EQ(r.result.message, "boom");
    EXPECT_EQ(bench_row_to_json(r)["status"], "error");
  }
  EXPECT_EQ(out.summary.errors, 2u);
  EXPECT_TRUE(std::isnan(out.summary.cells[0].median_time_ms));
}

TEST(BenchRunner, RejectsBadRequestsBeforeRunning) {
  register_fakes();
  std::vector<Scenario> sc = {empty_world("A")};
  auto expect_error = [&](BenchRequest req, const std::string& needle) {
    req.scenarios = sc;
    EXPECT_THROWS_MESSAGE(run_bench(req), InputError, needle);
  };
  BenchRequest r;
  r.planners = {"nope"};
  expect_error(r, "nope");
  r.planners = {"test-fake", "test-fake"};
  expect_error(r, "listed twice");
  r.planners = {"test-fake"};
  r.seeds = 0;
  expect_error(r, "--seeds");
  r.seeds = 1;
  r.params = {{"no-such-param", "1"}};
  expect_error(r, "--no-such-param");
  r.params = {{"max-iterations", "abc"}};
  expect_error(r, "--max-iterations");
  r.params = {};
  r.planning_problem = 99;
  expect_error(r, "99");
  r.planning_problem.reset();
  r.constraints.radius = -1;
  expect_error(r, "--radius");
}

TEST(BenchRunner, RrtResultsIndependentOfThreadCount) {
  std::vector<Scenario> sc;
  for (std::uint64_t seed : {2, 1}) sc.push_back(generate_synthetic({100.0, 10, 5, seed}));
  for (Scenario& s : sc) s.source_file = s.info.benchmark_id;
  BenchRequest req;
  req.constraints.vehicle = "none";  // the fake planners plan a disc
  req.scenarios = sc;
  req.planners = {"rrt"};
  req.seeds = 3;
  req.params = {{"max-iterations", "30000"}, {"time-limit", "1000"}};
  std::size_t progress_calls = 0, last_done = 0;
  req.threads = 1;
  req.progress = [&](std::size_t done, std::size_t total) {
    ++progress_calls;
    EXPECT_EQ(total, 6u);
    EXPECT_EQ(done, last_done + 1);
    last_done = done;
  };
  const BenchOutcome a = run_bench(req);
  EXPECT_EQ(progress_calls, 6u);
  req.progress = nullptr;
  req.threads = 2;
  const BenchOutcome b = run_bench(req);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    nlohmann::json ja = bench_row_to_json(a.rows[i]), jb = bench_row_to_json(b.rows[i]);
    ja.erase("time_ms");
    jb.erase("time_ms");
    EXPECT_EQ(ja, jb) << i;
    EXPECT_TRUE(a.rows[i].result.status != PlanStatus::Solved || a.rows[i].valid) << a.rows[i].validation;
  }
  EXPECT_LT(a.rows[0].record.scenario, a.rows[3].record.scenario);
  EXPECT_EQ(a.summary.invalid, 0u);
}

// --reuse-setup lends each scenario's validator (one per backend asked for) to every run: the rows
// are those of runs that each build their own, but for time_ms and setup_reused.
TEST(BenchRunner, ReusedSetupGivesTheSameRows) {
  std::vector<Scenario> sc;
  for (std::uint64_t seed : {1, 2}) sc.push_back(generate_synthetic({100.0, 100, 10, seed}));
  for (Scenario& s : sc) s.source_file = s.info.benchmark_id;
  BenchRequest req;
  req.constraints.vehicle = "none";  // the fake planners plan a disc
  req.scenarios = sc;
  req.planners = {"rrt", "st-connect", "rrt-star"};
  req.seeds = 2;
  req.threads = 2;
  req.constraints.radius = 0.5;
  req.params = {{"max-iterations", "30000"}, {"time-limit", "1000"}, {"refine", "true"}};
  for (const char* backend : {"bvh", "fcl"}) {
    SCOPED_TRACE(backend);
    req.params.emplace_back("collision", backend);
    req.reuse_setup = false;
    const BenchOutcome own = run_bench(req);
    req.reuse_setup = true;
    const BenchOutcome lent = run_bench(req);
    req.params.pop_back();
    ASSERT_EQ(own.rows.size(), lent.rows.size());
    std::size_t solved = 0;
    for (std::size_t i = 0; i < own.rows.size(); ++i) {
      nlohmann::json a = bench_row_to_json(own.rows[i]), b = bench_row_to_json(lent.rows[i]);
      EXPECT_EQ(a["setup_reused"], false);
      EXPECT_EQ(b["setup_reused"], true);
      for (nlohmann::json* j : {&a, &b}) {
        j->erase("time_ms");
        j->erase("setup_reused");
        (*j)["stats"].erase("refine_ms");
        (*j)["stats"].erase("first_solution_ms");
        if (j->contains("progress"))
          for (nlohmann::json& point : (*j)["progress"]) point[0] = 0;  // its time [ms]
      }
      EXPECT_EQ(a, b) << i;
      solved += own.rows[i].result.status == PlanStatus::Solved;
    }
    EXPECT_GE(solved, own.rows.size() - 2);
    EXPECT_EQ(lent.summary.invalid, 0u);
    EXPECT_EQ(lent.summary.errors, 0u);
  }
}

}  // namespace
}  // namespace mortonplan
