// OMPL benchmark logs (src/eval/ompl_log.cpp): the exact text for fixed rows (a solved, a failed, an
// error and an invalid run), the file naming, the split by scenario, and every stats counter name.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/eval/ompl_log.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/service/result_json.hpp"
#include "mortonplan/version.hpp"
#include "support/expect_throw.hpp"

namespace mortonplan::test {
namespace {

constexpr const char* kLabel = "dir/l100_T10_N5_s1.xml";

BenchRow row(const std::string& planner, std::uint64_t seed, const ParamSet& params) {
  BenchRow r;
  r.record.scenario = kLabel;
  r.record.benchmark_id = "ZAM_Synthetic-l100_T10_N5_s1";
  r.record.planner = planner;
  r.record.seed = seed;
  r.record.planning_problem = 1;
  r.record.dt = 1.0;
  r.record.params = params;
  r.config = "l100_T10_N5";
  return r;
}

SearchStats search_stats(std::uint64_t base) {
  SearchStats s;
  s.nn_queries = base;
  s.kd_queries = base + 1;
  s.motion_checks = base + 2;
  s.kinematic_rejects = base + 3;
  s.collision_rejects = base + 4;
  s.goal_attempts = base + 5;
  return s;
}

/// rrt: seed 1 solved and valid, seed 2 failed. rrt-morton: seed 1 threw, seed 2 solved but invalid,
/// with a refine group whose time is NaN (written as no value).
std::vector<BenchRow> fixed_rows() {
  ParamSet fast(common_planner_params());
  fast.set("time-limit", "2.5");
  const ParamSet slow(common_planner_params());
  std::vector<BenchRow> rows;

  BenchRow a = row("rrt", 1, fast);
  a.result.status = PlanStatus::Solved;
  a.result.path = {{0, 0, 0}, {3, 4, 5}, {6, 8, 10}};
  a.result.time_ms = 12.5;
  a.result.iterations = 100;
  a.result.tree_nodes = 40;
  a.result.stats.search = search_stats(10);
  a.valid = true;
  rows.push_back(a);

  BenchRow b = row("rrt", 2, fast);
  b.result.time_ms = 7.25;
  b.result.iterations = 200;
  b.result.tree_nodes = 80;
  b.result.stats.search = search_stats(20);
  b.result.message = "iteration limit";
  rows.push_back(b);

  BenchRow c = row("rrt-morton", 1, slow);
  c.error = true;
  c.result.message = "boom";
  rows.push_back(c);

  BenchRow d = row("rrt-morton", 2, slow);
  d.result.status = PlanStatus::Solved;
  d.result.path = {{0, 0, 0}, {1, 0, 1}};
  d.result.time_ms = 0.001;
  d.result.iterations = 3;
  d.result.tree_nodes = 2;
  d.result.stats.search = search_stats(30);
  d.result.stats.refine = RefineRunStats{std::numeric_limits<double>::quiet_NaN(), 4, 2.5, 3.0};
  d.valid = false;
  d.validation = "misses the goal";
  rows.push_back(d);
  return rows;
}

TEST(OmplLog, FixedRowsGiveTheExactText) {
  const std::vector<BenchRow> rows = fixed_rows();
  const OmplLogHeader header{"testhost", "2024-05-06 07:08:09"};
  const std::string total = format_shortest(12.5 / 1000.0 + 7.25 / 1000.0 + 0.001 / 1000.0);
  const std::string constraints = constraints_to_json(Constraints{}, 1.0).dump();
  const std::string expected = std::string("mortonplan version ") + kVersion +
                               "\n"
                               "Experiment l100_T10_N5_s1\n"
                               "0 experiment properties\n"
                               "Running on testhost\n"
                               "Starting at 2024-05-06 07:08:09\n"
                               "<<<|\n"
                               "mortonplan bench\n"
                               "scenario: dir/l100_T10_N5_s1.xml\n"
                               "benchmark id: ZAM_Synthetic-l100_T10_N5_s1\n"
                               "planning problem: 1\n"
                               "dt: 1 s per time step\n"
                               "constraints: " +
                               constraints +
                               "\n"
                               "planners: rrt, rrt-morton\n"
                               "seeds: 1..2 (each run's seed is its \"seed\" property)\n"
                               "|>>>\n"
                               "1 is the random seed\n"
                               "10 seconds per run\n"
                               "0 MB per run\n"
                               "2 runs per planner\n" +
                               total +
                               " seconds spent to collect the data\n"
                               "1 enum type\n"
                               "status|Unknown status|Invalid start|Invalid goal|Unrecognized goal type|Timeout|"
                               "Approximate solution|Exact solution|Crash|Unknown status|Unknown status\n"
                               "2 planners\n"
                               // rrt
                               "geometric_rrt\n"
                               "4 common properties\n"
                               "collision = bvh\n"
                               "max-iterations = 200000\n"
                               "refine = false\n"
                               "time-limit = 2.5\n"
                               "17 properties for each run\n"
                               "collision_rejects INTEGER\n"
                               "correct solution BOOLEAN\n"
                               "goal_attempts INTEGER\n"
                               "graph states INTEGER\n"
                               "iterations INTEGER\n"
                               "kd_queries INTEGER\n"
                               "kinematic_rejects INTEGER\n"
                               "length_xy REAL\n"
                               "length_xyt REAL\n"
                               "motion_checks INTEGER\n"
                               "nn_queries INTEGER\n"
                               "seed INTEGER\n"
                               "solution length REAL\n"
                               "solution segments INTEGER\n"
                               "solved BOOLEAN\n"
                               "status ENUM\n"
                               "time REAL\n"
                               "2 runs\n"
                               "14; 1; 15; 40; 100; 11; 13; 10; 14.142135623730951; 12; 10; 1; 10; 2; 1; 6; 0.0125; \n"
                               "24; ; 25; 80; 200; 21; 23; ; ; 22; 20; 2; ; ; 0; 4; 0.00725; \n"
                               ".\n"
                               // rrt-morton
                               "geometric_rrt-morton\n"
                               "4 common properties\n"
                               "collision = bvh\n"
                               "max-iterations = 200000\n"
                               "refine = false\n"
                               "time-limit = 10\n"
                               "21 properties for each run\n"
                               "collision_rejects INTEGER\n"
                               "correct solution BOOLEAN\n"
                               "goal_attempts INTEGER\n"
                               "graph states INTEGER\n"
                               "iterations INTEGER\n"
                               "kd_queries INTEGER\n"
                               "kinematic_rejects INTEGER\n"
                               "length_xy REAL\n"
                               "length_xy_unrefined REAL\n"
                               "length_xyt REAL\n"
                               "length_xyt_unrefined REAL\n"
                               "motion_checks INTEGER\n"
                               "nn_queries INTEGER\n"
                               "refine_checks INTEGER\n"
                               "refine_ms REAL\n"
                               "seed INTEGER\n"
                               "solution length REAL\n"
                               "solution segments INTEGER\n"
                               "solved BOOLEAN\n"
                               "status ENUM\n"
                               "time REAL\n"
                               "2 runs\n"
                               "; ; ; ; ; ; ; ; ; ; ; ; ; ; ; 1; ; ; 0; 7; ; \n"
                               "34; 0; 35; 2; 3; 31; 33; 1; 2.5; 1.4142135623730951; 3; 32; 30; 4; ; 2; 1; 1; 1; 6; "
                               "1e-06; \n"
                               ".\n";
  EXPECT_EQ(ompl_log_text(rows, header), expected);
}

TEST(OmplLog, UnknownHostAndBlanksInNames) {
  std::vector<BenchRow> rows = fixed_rows();
  for (BenchRow& r : rows) r.record.scenario = "my dir/a b.xml";
  const std::string text = ompl_log_text(rows, OmplLogHeader{"", "2024-01-01 00:00:00"});
  EXPECT_NE(text.find("\nExperiment a_b\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nRunning on UNKNOWN\n"), std::string::npos) << text;
  const std::string spaced = ompl_log_text(rows, OmplLogHeader{"a host", "2024-01-01 00:00:00"});
  EXPECT_NE(spaced.find("\nRunning on a_host\n"), std::string::npos) << spaced;
}

TEST(OmplLog, EveryStatsCounterIsAPlainColumnName) {
  // All groups present: no counter name clashes with a fixed property or needs quoting in SQL.
  BenchRow r = fixed_rows().front();
  r.result.stats.memo = MemoSearchStats{};
  r.result.stats.cam = CamStats{};
  r.result.stats.refine = RefineRunStats{};
  OmplStats o;
  o.invalid_waypoint = 3;
  o.invalid_path_waypoints = 9;
  o.resolution = 0.5;
  o.segment_fraction = 0.01;
  r.result.stats.ompl = o;
  const std::vector<BenchRow> rows{r};
  std::string text;
  ASSERT_NO_THROW(text = ompl_log_text(rows, OmplLogHeader{"h", "d"}));
  EXPECT_NE(text.find("\nstore_capacity INTEGER\n"), std::string::npos);
  EXPECT_NE(text.find("\ncell_size_xy REAL\n"), std::string::npos);
  EXPECT_NE(text.find("\nompl_invalid_waypoint INTEGER\n"), std::string::npos);
}

TEST(OmplLog, FileNamesInsertTheScenarioStem) {
  EXPECT_EQ(ompl_log_file("out/runs.log", "a/l100_T10_N5_s1.xml"),
            std::filesystem::path("out/runs.l100_T10_N5_s1.log"));
  EXPECT_EQ(ompl_log_file("runs.txt", "x.xml"), std::filesystem::path("runs.x.txt"));
  EXPECT_EQ(ompl_log_file("out/runs", "x.xml"), std::filesystem::path("out/runs.x.log"));
  EXPECT_EQ(ompl_log_file("runs.log", "ZAM_Synthetic-l100_T10_N5_s1"),
            std::filesystem::path("runs.ZAM_Synthetic-l100_T10_N5_s1.log"));
  EXPECT_EQ(ompl_log_file("runs.log", "my dir/a b.xml"), std::filesystem::path("runs.a_b.log"));

  const std::vector<std::string> distinct{"a/x.xml", "a/y.xml", "a/x.xml"};  // the same scenario twice is fine
  const auto files = ompl_log_files("r.log", distinct);
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[0], files[2]);
  EXPECT_NE(files[0], files[1]);
  const std::vector<std::string> clash{"a/x.xml", "b/x.xml"};
  EXPECT_THROWS_MESSAGE(ompl_log_files("r.log", clash), InputError, "--ompl-log: scenarios a/x.xml and b/x.xml");
}

TEST(OmplLog, RowsSplitByScenario) {
  std::vector<BenchRow> rows = fixed_rows();
  std::vector<BenchRow> more = fixed_rows();
  for (BenchRow& r : more) r.record.scenario = "dir/other.xml";
  rows.insert(rows.end(), more.begin(), more.end());
  const auto groups = rows_by_scenario(rows);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].size(), 4u);
  EXPECT_EQ(groups[1].size(), 4u);
  EXPECT_EQ(groups[1].front().record.scenario, "dir/other.xml");
  EXPECT_TRUE(rows_by_scenario({}).empty());
  EXPECT_THROW(ompl_log_text(rows, OmplLogHeader{}), std::logic_error);  // two scenarios in one experiment
}

}  // namespace
}  // namespace mortonplan::test
