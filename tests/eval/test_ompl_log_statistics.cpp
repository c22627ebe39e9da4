// `mortonplan bench --ompl-log` against OMPL's own reader: a small real bench (two generated
// scenarios, two planners, some runs failing) writes its logs, OMPL's ompl_benchmark_statistics.py
// (from ../shared/peers/ompl) turns them into its SQLite database, and the database must hold exactly
// the runs of the bench's JSONL. Skipped without ../shared or python3 (with its sqlite3 module).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "mortonplan/eval/process.hpp"
#include "mortonplan/version.hpp"

namespace mortonplan::test {
namespace {

namespace fs = std::filesystem;

// MORTONPLAN_SHARED_DATA is <shared>/data; the peers live beside it.
const fs::path kScript = fs::path(MORTONPLAN_SHARED_DATA).parent_path() / "peers/ompl/ompl_benchmark_statistics.py";

// Dumps the database as one JSON object: the experiments, the runs joined with their experiment and
// planner names, and for each JSONL row (argv[2]) SQLite's own reading of the decimal text of its
// time_ms / 1000. SQLite's text-to-REAL conversion is not always correctly rounded (3.40 misses by one
// ulp on about 1 in 10^4 values), so the database's time is compared with that reading, and that
// reading with time_ms / 1000 to within one ulp.
constexpr const char* kDump = R"PY(
import json, sqlite3, sys
c = sqlite3.connect(sys.argv[1])
out = {"experiments": [], "runs": [], "time_s_as_sqlite_reads_it": [], "best_planners": 0}
for r in c.execute("SELECT name, runcount, version, hostname, timelimit, memorylimit, seed, totaltime "
                   "FROM experiments ORDER BY id"):
    out["experiments"].append(dict(zip(["name", "runcount", "version", "hostname", "timelimit",
                                        "memorylimit", "seed", "totaltime"], r)))
for r in c.execute("SELECT experiments.name, plannerConfigs.name, runs.seed, runs.time, runs.solved, "
                   "runs.status, runs.iterations, runs.graph_states, runs.solution_length, "
                   "runs.correct_solution FROM runs JOIN experiments ON runs.experimentid = experiments.id "
                   "JOIN plannerConfigs ON runs.plannerid = plannerConfigs.id ORDER BY runs.id"):
    out["runs"].append(dict(zip(["experiment", "planner", "seed", "time", "solved", "status", "iterations",
                                 "graph_states", "solution_length", "correct_solution"], r)))
for line in open(sys.argv[2]):
    t = json.loads(line)["time_ms"] / 1000.0
    out["time_s_as_sqlite_reads_it"].append(c.execute("SELECT CAST(? AS REAL)", (repr(t),)).fetchone()[0])
out["best_planners"] = c.execute("SELECT count(*) FROM bestPlannerConfigs").fetchone()[0]
out["planner_configs"] = c.execute("SELECT count(*) FROM plannerConfigs").fetchone()[0]
out["status_enum"] = [r[0] for r in c.execute("SELECT description FROM enums WHERE name = 'status' ORDER BY value")]
print(json.dumps(out))
)PY";

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

class OmplLogStatistics : public testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kScript)) GTEST_SKIP() << "OMPL's statistics script not present: " << kScript;
    dir_ = fs::temp_directory_path() / ("mortonplan-ompl-log-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "scenarios");
    if (!run({"python3", "-c", "import sqlite3"}).exited_with(0)) GTEST_SKIP() << "python3 with sqlite3 not found";
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }

  ProcessStatus run(const std::vector<std::string>& argv) {
    return run_process(argv, dir_ / "stdout.txt", dir_ / "stderr.txt");
  }
  std::string err() const { return slurp(dir_ / "stderr.txt"); }
  std::string p(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

TEST_F(OmplLogStatistics, DatabaseHoldsExactlyTheBenchRuns) {
  for (const char* seed : {"1", "2"}) {
    ASSERT_TRUE(run({MORTONPLAN_CLI, "generate", "--map-size", "100", "--time-steps", "10", "--obstacles", "5",
                     "--seed", seed, "-o", p(std::string("scenarios/s") + seed + ".xml")})
                    .exited_with(0))
        << err();
  }
  // Iterations enough for most runs but not all (here 19 of 24 solve); a generous time limit, so that
  // none stops on the clock.
  const ProcessStatus bench =
      run({MORTONPLAN_CLI, "bench", p("scenarios"), "--planners", "rrt,rrt-morton", "--seeds", "6", "--max-iterations",
           "5000", "--time-limit", "1000", "--json", p("runs.jsonl"), "--ompl-log", p("runs.log")});
  ASSERT_TRUE(bench.exited_with(0)) << bench.describe() << "\n" << err();
  const std::vector<std::string> logs{p("runs.s1.log"), p("runs.s2.log")};
  for (const std::string& l : logs) ASSERT_TRUE(fs::exists(l)) << l;

  std::vector<std::string> stats{"python3", kScript.string()};
  stats.insert(stats.end(), logs.begin(), logs.end());
  stats.insert(stats.end(), {"-d", p("results.db")});
  const ProcessStatus st = run(stats);
  ASSERT_TRUE(st.exited_with(0)) << st.describe() << "\n" << err();

  ASSERT_TRUE(run({"python3", "-c", kDump, p("results.db"), p("runs.jsonl")}).exited_with(0)) << err();
  const nlohmann::json db = nlohmann::json::parse(slurp(dir_ / "stdout.txt"));

  std::vector<nlohmann::json> rows;
  {
    std::ifstream in(dir_ / "runs.jsonl");
    for (std::string line; std::getline(in, line);) rows.push_back(nlohmann::json::parse(line));
  }
  ASSERT_EQ(rows.size(), 2u * 2u * 6u);

  // Experiments: one per scenario, in the order the logs were given.
  ASSERT_EQ(db["experiments"].size(), 2u);
  for (std::size_t e = 0; e < 2; ++e) {
    const nlohmann::json& x = db["experiments"][e];
    EXPECT_EQ(x["name"], e == 0 ? "s1" : "s2");
    EXPECT_EQ(x["runcount"], 6);
    EXPECT_EQ(x["version"], std::string("mortonplan ") + kVersion);
    EXPECT_EQ(x["timelimit"], 1000.0);
    EXPECT_EQ(x["memorylimit"], 0.0);
    EXPECT_EQ(x["seed"], "1");
  }

  // Runs: the JSONL's, in its order (scenario, planner, seed), with the same values.
  const nlohmann::json& runs = db["runs"];
  ASSERT_EQ(runs.size(), rows.size());
  std::size_t solved = 0, failed = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const nlohmann::json& r = rows[i];
    const nlohmann::json& d = runs[i];
    SCOPED_TRACE("run " + std::to_string(i) + ": " + d.dump());
    EXPECT_EQ(d["experiment"], fs::path(r["scenario"].get<std::string>()).stem().string());
    EXPECT_EQ(d["planner"], "geometric_" + r["planner"].get<std::string>());
    EXPECT_EQ(d["seed"], r["seed"]);
    const double t = r["time_ms"].get<double>() / 1000.0;
    const double sqlite_t = db["time_s_as_sqlite_reads_it"][i].get<double>();
    EXPECT_EQ(d["time"].get<double>(), sqlite_t);
    EXPECT_LE(std::abs(sqlite_t - t), std::abs(std::nextafter(t, 1e300) - t));
    EXPECT_EQ(d["iterations"], r["iterations"]);
    EXPECT_EQ(d["graph_states"], r["tree_nodes"]);
    const bool ok = r["status"] == "solved";
    ok ? ++solved : ++failed;
    EXPECT_EQ(d["solved"], ok ? 1 : 0);
    EXPECT_EQ(d["status"], ok ? 6 : 4);  // Exact solution / Timeout
    if (ok) {
      EXPECT_EQ(d["solution_length"].get<double>(), r["length_xy"].get<double>());
      EXPECT_EQ(d["correct_solution"], 1);
    } else {
      EXPECT_TRUE(d["solution_length"].is_null());
      EXPECT_TRUE(d["correct_solution"].is_null());
    }
  }
  EXPECT_GT(solved, 0u);
  EXPECT_GT(failed, 0u) << "the bench was meant to include failed runs; lower --max-iterations";
  EXPECT_EQ(db["planner_configs"], 2);  // one configuration per planner across both logs
  EXPECT_EQ(db["best_planners"], 2);    // the script's views: one best configuration per planner
  ASSERT_GE(db["status_enum"].size(), 8u);
  EXPECT_EQ(db["status_enum"][4], "Timeout");
  EXPECT_EQ(db["status_enum"][6], "Exact solution");
  EXPECT_EQ(db["status_enum"][7], "Crash");
}

}  // namespace
}  // namespace mortonplan::test
