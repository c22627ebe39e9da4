// The `mortonplan` binary end to end: exit codes, JSON output, validation, bad inputs, bench
// determinism, generate --suite, plot. Fixtures are generated at test time into a temp directory.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "mortonplan/io/commonroad_reader.hpp"

namespace fs = std::filesystem;

namespace {

struct CliRun {
  int rc = -1;
  std::string out, err;
};

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

class Cli : public ::testing::Test {
 protected:
  static fs::path dir;

  static void SetUpTestSuite() {
    dir = fs::temp_directory_path() / ("mortonplan-cli-test-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    ASSERT_EQ(run("generate --map-size 100 --time-steps 10 --obstacles 5 --seed 1 -o " + p("a.xml")).rc, 0);
  }
  static void TearDownTestSuite() { fs::remove_all(dir); }

  static std::string p(const std::string& name) { return (dir / name).string(); }

  /// Runs the CLI with args (shell syntax) and captures stdout/stderr.
  static CliRun run(const std::string& args, const std::string& env = "") {
    static int counter = 0;
    const fs::path out = dir / ("out" + std::to_string(counter) + ".txt");
    const fs::path err = dir / ("err" + std::to_string(counter++) + ".txt");
    const std::string cmd =
        env + " '" MORTONPLAN_CLI "' " + args + " >" + out.string() + " 2>" + err.string() + " </dev/null";
    const int status = std::system(cmd.c_str());
    CliRun r;
    r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }

  static void write(const std::string& name, const std::string& text) {
    std::ofstream(dir / name, std::ios::binary) << text;
  }

  /// Exit 2 and exactly one stderr line "mortonplan: ..." containing needle.
  static void expect_bad(const std::string& args, const std::string& needle) {
    const CliRun r = run(args);
    EXPECT_EQ(r.rc, 2) << args << "\n" << r.err;
    const auto l = lines(r.err);
    ASSERT_EQ(l.size(), 1u) << args << "\n" << r.err;
    EXPECT_EQ(l[0].rfind("mortonplan: ", 0), 0u) << l[0];
    EXPECT_NE(l[0].find(needle), std::string::npos) << args << " -> " << l[0];
  }
};
fs::path Cli::dir;

// The version is CMake's project(mortonplan VERSION ...), passed to this test by tests/CMakeLists.txt.
TEST_F(Cli, VersionIsTheProjectVersion) {
  const CliRun r = run("--version");
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out, "mortonplan " MORTONPLAN_EXPECTED_VERSION "\n");
  EXPECT_EQ(r.err, "");
}

TEST_F(Cli, PlanJsonToStdoutIsOneObjectAndValidates) {
  const CliRun r = run("plan " + p("a.xml") + " --planner rrt --seed 3 --json -");
  ASSERT_EQ(r.rc, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);  // throws on anything but one document
  for (const char* k : {"scenario", "planner", "seed", "status", "path", "length_xy", "length_xyt", "time_ms",
                        "iterations", "tree_nodes", "stats", "params", "constraints", "planning_problem", "message"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["status"], "solved");
  EXPECT_EQ(j["seed"], 3);
  EXPECT_EQ(j["planner"], "rrt");
  EXPECT_EQ(j["constraints"]["road_keeping"], true);
  EXPECT_GE(j["path"].size(), 2u);
  EXPECT_GT(j["length_xy"].get<double>(), 100.0 * std::sqrt(2.0) - 2.0);
  write("r3.json", r.out);
  const CliRun v = run("validate " + p("a.xml") + " " + p("r3.json"));
  EXPECT_EQ(v.rc, 0) << v.out << v.err;
  EXPECT_NE(v.out.find("valid"), std::string::npos);
}

TEST_F(Cli, PlanIsDeterministicForASeed) {
  const CliRun a = run("plan " + p("a.xml") + " --seed 5 --json -");
  const CliRun b = run("plan " + p("a.xml") + " --seed 5 --json -");
  ASSERT_EQ(a.rc, 0);
  ASSERT_EQ(b.rc, 0);
  EXPECT_EQ(nlohmann::json::parse(a.out)["path"], nlohmann::json::parse(b.out)["path"]);
}

TEST_F(Cli, HumanSummaryAndJsonFile) {
  const CliRun r = run("plan " + p("a.xml") + " --json " + p("r1.json"));
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("status       solved"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("iterations"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "r1.json"))["status"], "solved");
}

TEST_F(Cli, NotSolvedExitsOne) {
  const CliRun r = run("plan " + p("a.xml") + " --max-iterations 1 --json -");
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "failed");
}

TEST_F(Cli, MaxSpeedIsConvertedWithDt) {
  const double dt = mortonplan::read_commonroad(p("a.xml")).dt;
  const CliRun r = run("plan " + p("a.xml") + " --max-speed 40 --radius 0.5 --off-road --json -");
  ASSERT_LE(r.rc, 1) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["constraints"]["max_speed"].get<double>(), 40 * dt);
  EXPECT_DOUBLE_EQ(j["constraints"]["radius"].get<double>(), 0.5);
  EXPECT_EQ(j["constraints"]["road_keeping"], false);
  if (r.rc == 0) {
    // The path respects the speed limit in map units per step.
    const auto& path = j["path"];
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      const double dx = path[i + 1][0].get<double>() - path[i][0].get<double>();
      const double dy = path[i + 1][1].get<double>() - path[i][1].get<double>();
      const double dtt = path[i + 1][2].get<double>() - path[i][2].get<double>();
      EXPECT_LE(std::hypot(dx, dy), 40 * dt * dtt * (1 + 1e-9) + 1e-9);
    }
    write("rs.json", r.out);
    // The recorded constraints are used where they ask at least as much as the scenario's defaults:
    // this result was planned off road, which validate refuses unless told so.
    const CliRun strict = run("validate " + p("a.xml") + " " + p("rs.json"));
    EXPECT_EQ(strict.rc, 2);
    EXPECT_NE(strict.err.find("planned under weaker constraints than the scenario's defaults (road keeping off)"),
              std::string::npos)
        << strict.err;
    const CliRun trusted = run("validate " + p("a.xml") + " " + p("rs.json") + " --trust-result-constraints");
    EXPECT_EQ(trusted.rc, 0) << trusted.err;
    EXPECT_NE(trusted.out.find("judged under the result's, trusted (weaker than the scenario's defaults: road "
                               "keeping off): radius 0.5, clearance 0, max speed "),
              std::string::npos)
        << trusted.out;
    const CliRun relaxed = run("validate " + p("a.xml") + " " + p("rs.json") + " --off-road");
    EXPECT_EQ(relaxed.rc, 0) << relaxed.err;
    EXPECT_NE(relaxed.out.find("judged under the result's: radius 0.5, clearance 0, max speed"), std::string::npos)
        << relaxed.out;
  }
}

TEST_F(Cli, ValidateCatchesATamperedPath) {
  const CliRun r = run("plan " + p("a.xml") + " --seed 2 --json -");
  ASSERT_EQ(r.rc, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  const mortonplan::Scenario s = mortonplan::read_commonroad(p("a.xml"));
  // Move a middle waypoint onto the centre of an obstacle at the waypoint's time.
  const std::size_t i = j["path"].size() / 2;
  const double t = j["path"][i][2].get<double>();
  bool moved = false;
  for (const auto& o : s.obstacles) {
    const auto pose = o.pose_at(t);
    if (!pose) continue;
    j["path"][i][0] = pose->position.x;
    j["path"][i][1] = pose->position.y;
    moved = true;
    break;
  }
  ASSERT_TRUE(moved);
  write("tampered.json", j.dump());
  const CliRun v = run("validate " + p("a.xml") + " " + p("tampered.json"));
  EXPECT_EQ(v.rc, 1) << v.out << v.err;
  EXPECT_NE(v.out.find("waypoint"), std::string::npos) << v.out;
  EXPECT_NE(v.out.find("obstacle"), std::string::npos) << v.out;

  // A path that does not start at the initial state.
  j = nlohmann::json::parse(r.out);
  j["path"][0][0] = 3.0;
  write("badstart.json", j.dump());
  const CliRun w = run("validate " + p("a.xml") + " " + p("badstart.json"));
  EXPECT_EQ(w.rc, 1);
  EXPECT_NE(w.out.find("waypoint 0"), std::string::npos) << w.out;

  // A larger radius given on the command line overrides the recorded one.
  write("r2.json", r.out);
  const CliRun x = run("validate " + p("a.xml") + " " + p("r2.json") + " --radius 40");
  EXPECT_EQ(x.rc, 1) << x.out;
}

TEST_F(Cli, BadInputsGiveExitTwoAndOneLine) {
  write("bad.xml", "<commonRoad");
  write("bad.json", "{");
  write("nan.json", R"({"path": [[0, 0, 0], [NaN, 1, 2]]})");
  write("null.json", R"({"path": [[0, 0, 0], [null, 1, 2]]})");
  write("nopath.json", R"({"status": "solved"})");
  const std::string a = p("a.xml");
  expect_bad("plan " + a + " --bogus", "--bogus");
  expect_bad("plan " + a + " --lane-angle 200", "--lane-angle");
  expect_bad("plan " + a + " --lane-angle -1", "--lane-angle");
  expect_bad("plan " + a + " --seed abc", "--seed");
  expect_bad("plan " + a + " --seed -3", "--seed");
  expect_bad("plan " + a + " --step -1", "--step");
  expect_bad("plan " + a + " --step nan", "--step");
  expect_bad("plan " + a + " --step 1e400", "--step");
  expect_bad("plan " + a + " --goal-bias 2", "--goal-bias");
  expect_bad("plan " + a + " --max-iterations 1.5", "--max-iterations");
  expect_bad("plan " + a + " --radius inf", "--radius");
  expect_bad("plan " + a + " --radius -1", "--radius");
  expect_bad("plan " + a + " --max-speed abc", "--max-speed");
  expect_bad("plan " + a + " --planner nope", "nope");
  expect_bad("plan " + a + " --planning-problem 999", "999");
  expect_bad("plan " + a + " --step", "--step");
  expect_bad("plan " + p("missing.xml"), "missing.xml");
  expect_bad("plan " + p("bad.xml"), "bad.xml");
  expect_bad("plan " + dir.string(), dir.string());
  expect_bad("plan", "scenario");
  expect_bad("", "subcommand");
  expect_bad("frobnicate", "frobnicate");
  expect_bad("validate " + a + " " + p("bad.json"), "bad.json");
  expect_bad("validate " + a + " " + p("nan.json"), "nan.json");
  expect_bad("validate " + a + " " + p("null.json"), "path[1]");
  expect_bad("validate " + a + " " + p("nopath.json"), "path");
  expect_bad("validate " + a + " " + p("missing.json"), "missing.json");
  expect_bad("validate " + a + " " + dir.string(), "is a directory, expected a result JSON file");
  write("other.json", R"({"benchmark_id": "USA_Other-1_1_T-1", "path": [[0, 0, 0], [1, 1, 1]]})");
  expect_bad("validate " + a + " " + p("other.json"), "a result for scenario 'USA_Other-1_1_T-1', not for");
  expect_bad("validate " + a, "result");
  expect_bad("info " + p("bad.xml"), "bad.xml");
  expect_bad("generate", "-o");
  expect_bad("generate -o " + p("g.xml") + " --obstacles -1", "--obstacles");
  expect_bad("generate -o " + p("g.xml") + " --map-size 0", "--map-size");
  expect_bad("generate --suite " + p("suite") + " --seeds abc", "--seeds");
  expect_bad("generate --suite " + p("suite") + " -o " + p("g.xml"), "--output");
  expect_bad("generate -o " + p("g.xml") + " --style maze", "--style: expected one of paper|gate|corridor|mixed");
  expect_bad("generate -o " + p("g.xml") + " --window 3", "--window: only with --style gate");
  expect_bad("generate -o " + p("g.xml") + " --style mixed --gap 2", "--gap: only with --style gate or corridor");
  expect_bad("generate -o " + p("g.xml") + " --style gate --time-steps 10 --window 9", "the gate style needs T >= 3");
  expect_bad("generate -o " + p("g.xml") + " --style corridor --gap 60",
             "synthetic: gap: expected a width in (0, l/2)");
  expect_bad("plot " + a + " -o " + p("x.jpg"), "x.jpg");
  expect_bad("bench " + a + " --planners rrt,rrt", "twice");
  expect_bad("bench " + a + " --planners rrt,nope", "nope");
  expect_bad("bench " + a + " --seeds 0", "--seeds");
  expect_bad("bench " + a + " --threads x", "--threads");
  expect_bad("bench " + p("nodir"), "nodir");
  expect_bad("bench " + a + " --step nan", "--step");
  expect_bad("bench " + a + " --ompl-log " + p("nodir/runs.log"), "--ompl-log: cannot write " + p("nodir/runs.a.log"));
  expect_bad("bench " + a + " --ompl-log -", "--ompl-log");
  expect_bad("profile " + a + " --variant nope", "--variant");
  expect_bad("profile " + a + " --variant 'rrt-morton:store'", "KEY=VALUE");
  expect_bad("profile " + a + " --variant rrt --variant rrt", "duplicate");
  expect_bad("profile " + a + " --variant 'm=rrt-morton:store=floppy'", "floppy");
  expect_bad("profile " + a + " --l2 262144,8", "--l2");
  expect_bad("profile " + a + " --l3 300000,16,64", "--l3");
  expect_bad("profile " + a + " --memory-latency -1", "--memory-latency");
  expect_bad("profile " + a + " --clock-ghz nan", "--clock-ghz");
  expect_bad("profile " + a + " --seeds 0", "--seeds");
  expect_bad("profile " + a + " --valgrind /nonexistent/valgrind", "--valgrind");
  expect_bad("profile " + p("nodir"), "nodir");
  expect_bad("profile " + p("bad.xml"), "bad.xml");
  expect_bad("profile " + a + " --free 'nolabel=mortonplan::run*'", "--free");
  expect_bad("profile " + a + " --free rrt", "LABEL=PATTERN");
  // A failed profile leaves no scratch directory behind.
  fs::create_directories(dir / "tmp");
  EXPECT_EQ(run("profile " + a + " --valgrind /nonexistent/valgrind", "TMPDIR=" + p("tmp")).rc, 2);
  EXPECT_TRUE(fs::is_empty(dir / "tmp"));
}

// Outputs are written whole or not at all: a write that fails (here a file-size limit, which fails
// a write as a full disk does) leaves an existing file as it was and no temporary beside it; every
// destination is checked before any work; an output is never one of the inputs.
TEST_F(Cli, OutputsAreWholeOrNotAtAll) {
  const std::string a = p("a.xml");
  fs::create_directories(dir / "full");
  const auto good = [&](const std::string& name) {
    write("full/" + name, "good\n");
    return p("full/" + name);
  };
  const auto untouched = [&](const std::string& name) { EXPECT_EQ(slurp(dir / "full" / name), "good\n") << name; };
  // bash's `ulimit -f` counts 1024-byte blocks; SIGXFSZ ignored, so the write fails with EFBIG.
  const std::string limited = "bash -c \"trap '' XFSZ; ulimit -f 1; exec '" MORTONPLAN_CLI "' ";
  const auto run_limited = [&](const std::string& args) {
    const int st = std::system((limited + args + "\" >/dev/null 2>" + p("full-err.txt")).c_str());
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  };
  EXPECT_EQ(run_limited("generate --map-size 100 --time-steps 30 --obstacles 20 -o " + good("g.xml")), 2);
  untouched("g.xml");
  EXPECT_NE(slurp(p("full-err.txt")).find("-o: cannot write " + p("full/g.xml") + " (File too large)"),
            std::string::npos)
      << slurp(p("full-err.txt"));
  write("big.xml", slurp(dir / "a.xml"));
  EXPECT_EQ(
      run_limited("plan " + a + " --planner st-connect --json " + good("r.json") + " --solution " + good("s.xml")), 2);
  untouched("r.json");
  untouched("s.xml");
  EXPECT_EQ(run_limited("bench " + a + " --seeds 3 --json " + good("b.jsonl")), 2);
  untouched("b.jsonl");
  EXPECT_EQ(run_limited("stress --runs 50 --threads 1 --summary " + good("sum.json")), 2);
  untouched("sum.json");
  EXPECT_EQ(run_limited("generate --suite " + p("full/suite")), 2);
  for (const auto& e : fs::recursive_directory_iterator(dir / "full"))
    EXPECT_EQ(e.path().filename().string().rfind(".tmp-", 0), std::string::npos) << "left behind: " << e.path();

  // Checked before planning: nothing is printed but the one line, nothing is written.
  expect_bad("plan " + a + " --json " + p("nodir/r.json"), "--json: cannot write " + p("nodir/r.json"));
  expect_bad("plan " + a + " --json ''", "--json: expected a file name, found \"\"");
  expect_bad("plan " + a + " --json " + dir.string(), "(it is a directory)");
  expect_bad("plan " + a + " --json " + a, "--json: " + a + " is the scenario too: refusing to overwrite it");
  expect_bad("plan " + a + " --solution " + a, "--solution: " + a + " is the scenario too");
  fs::create_symlink(dir / "a.xml", dir / "link.xml");
  expect_bad("plan " + a + " --json " + p("link.xml"), "is the scenario too");
  expect_bad("plan " + a + " --json " + p("x.json") + " --solution " + p("x.json"),
             "--solution: " + p("x.json") + " is the --json output too");
  EXPECT_FALSE(fs::exists(dir / "x.json"));
  expect_bad("bench " + a + " --json " + a, "is an input scenario too");
  expect_bad("bench " + a + " --json ''", "--json: expected a file name");
  expect_bad("stress --runs 1 --summary " + p("nodir/s.json"), "--summary: cannot write");
  expect_bad("generate -o " + p("nodir/g.xml"), "-o: cannot write " + p("nodir/g.xml") + " (no directory");
  expect_bad("plot " + a + " -o " + p("nodir/x.png"), "-o: cannot write");

  // A failed write to standard output is exit 2, not a success whose output was lost.
  for (const std::string& args : {"plan " + a + " --json -", "info " + a, "generate -o " + p("g2.xml")}) {
    for (const std::string& redirect : {std::string(">/dev/full"), std::string(">&-")}) {
      const std::string cmd = "'" MORTONPLAN_CLI "' " + args + " " + redirect + " 2>" + p("so-err.txt");
      const int st = std::system(cmd.c_str());
      EXPECT_EQ(WIFEXITED(st) ? WEXITSTATUS(st) : -1, 2) << cmd;
      EXPECT_NE(slurp(p("so-err.txt")).find("cannot write standard output"), std::string::npos) << cmd;
    }
  }
  // A symbolic link as the destination is written through (the link stays), /dev/null directly.
  write("target.json", "old\n");
  fs::create_symlink(dir / "target.json", dir / "out-link.json");
  ASSERT_EQ(run("plan " + a + " --json " + p("out-link.json")).rc, 0);
  EXPECT_TRUE(fs::is_symlink(dir / "out-link.json"));
  EXPECT_EQ(slurp(dir / "target.json").front(), '{');
  EXPECT_EQ(run("plan " + a + " --json /dev/null").rc, 0);
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

// Endless or huge inputs are refused at once, with the file and the limit named.
TEST_F(Cli, InputsAreBounded) {
  const std::string a = p("a.xml");
  expect_bad("plan /dev/zero", "/dev/zero:0: file: a NUL byte at offset 0: not a CommonRoad XML file");
  expect_bad("validate " + a + " /dev/zero", "/dev/zero: a NUL byte at offset 0: not a result JSON file");
  expect_bad("info /dev/zero", "/dev/zero:0: file: a NUL byte at offset 0");
  {
    std::ofstream(dir / "sparse.xml");
    fs::resize_file(dir / "sparse.xml", std::uintmax_t{2} << 30);  // 2 GiB, sparse: no disk used
  }
  expect_bad("plan " + p("sparse.xml"),
             "sparse.xml:0: file: 2147483648 bytes, over the input limit of 268435456 bytes (--max-input-bytes)");
  fs::remove(dir / "sparse.xml");
  expect_bad("info " + a + " --max-input-bytes 100", "bytes, over the input limit of 100 bytes (--max-input-bytes)");
  expect_bad("info " + a + " --max-input-bytes 0", "--max-input-bytes: 0 is out of range");
  expect_bad("validate " + a + " " + a + " --max-input-bytes 10", "over the input limit of 10 bytes");
  // A stream without a size (a pipe) is cut at the limit.
  const std::string cmd = "yes '<commonRoad>' | '" MORTONPLAN_CLI "' info /dev/stdin --max-input-bytes 100000 2>" +
                          p("pipe-err.txt") + " >/dev/null";
  const int st = std::system(cmd.c_str());
  EXPECT_EQ(WIFEXITED(st) ? WEXITSTATUS(st) : -1, 2);
  EXPECT_NE(slurp(p("pipe-err.txt")).find("more than 100000 bytes, over the input limit"), std::string::npos)
      << slurp(p("pipe-err.txt"));
  EXPECT_EQ(run("info " + a + " --max-input-bytes " + std::to_string(fs::file_size(dir / "a.xml"))).rc, 0);
}

TEST_F(Cli, StressBadInputsGiveExitTwoAndOneLine) {
  expect_bad("stress --runs 0", "--runs: 0 is out of range");
  expect_bad("stress --runs x", "--runs");
  expect_bad("stress --threads 0", "--threads");
  expect_bad("stress --seed -1", "--seed");
  expect_bad("stress --first x", "--first");
  expect_bad("stress --planners rrt,nope", "--planners: unknown planner 'nope'");
  expect_bad("stress --planners rrt,rrt", "--planners: 'rrt' listed twice");
#ifdef MORTONPLAN_HAVE_OMPL_SST
  expect_bad("stress --planners ompl-sst", "--planners: 'ompl-sst' plans only with the point-mass vehicle");
#endif
  expect_bad("stress --planners rrt,", "--planners: empty name");
  expect_bad("stress --store ram", "--store");
  expect_bad("stress --time-limit 0", "--time-limit");
  expect_bad("stress --tiny-time-limit nan", "--tiny-time-limit");
  expect_bad("stress --tiny-fraction 1.5", "--tiny-fraction");
  expect_bad("stress --max-iterations 0", "--max-iterations");
  expect_bad("stress --runs 1 --json " + p("nodir/f.jsonl"), "--json: cannot write");
  expect_bad("stress --runs 1 --summary " + p("nodir/s.json"), "--summary: cannot write");
  write("plainfile", "x");
  expect_bad("stress --runs 1 --out " + p("plainfile"), "--out: cannot create directory");
  expect_bad("stress --bogus", "--bogus");
}

TEST_F(Cli, StressSmallRunWritesItsSummary) {
  const CliRun r = run("stress --runs 30 --planners rrt,rrt-morton --store hashed,cam --threads 2 --seed 3 --summary " +
                       p("stress.json") + " --json " + p("stress.jsonl"));
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("total"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("failed by reason"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(slurp(dir / "stress.json"));
  EXPECT_EQ(j["total"]["runs"], 30);
  EXPECT_EQ(j["total"]["invalid"], 0);
  EXPECT_EQ(j["planners"].size(), 2u);
  EXPECT_EQ(slurp(dir / "stress.jsonl"), "");  // nothing notable
}

TEST_F(Cli, PlanOptionNotOfTheChosenPlannerIsAnError) {
  // Every planner parameter flag exists; one the chosen planner lacks must be rejected by name.
  // Find a parameter in the help of `plan` that rrt lacks, if any planner registers one.
  const CliRun help = run("plan --help");
  ASSERT_EQ(help.rc, 0);
  const CliRun rrt = run("plan " + p("a.xml") + " --max-iterations 1 --json -");
  const auto params = nlohmann::json::parse(rrt.out)["params"];
  for (const std::string& l : lines(help.out)) {
    const auto pos = l.find("(planner parameter");
    if (pos == std::string::npos) continue;
    const auto b = l.find("--"), e = l.find(' ', l.find("--"));
    const std::string name = l.substr(b + 2, e - b - 2);
    if (params.contains(name)) continue;
    expect_bad("plan " + p("a.xml") + " --" + name + " 1", "--" + name);
  }
}

TEST_F(Cli, InfoDescribesTheScenario) {
  const CliRun r = run("info " + p("a.xml"));
  ASSERT_EQ(r.rc, 0) << r.err;
  for (const char* k : {"benchmark id", "l100_T10_N5_s1", "dt", "lanelets       1", "obstacles      5",
                        "planning problems 1", "goal 0", "circle r=1"})
    EXPECT_NE(r.out.find(k), std::string::npos) << k << "\n" << r.out;
}

TEST_F(Cli, TrafficRulesAreOnByDefaultAndRecorded) {
  // The traffic fixture's lanelets 10 and 11 run east with a 13.8889 m/s limit, lanelet 10's stop line
  // has a traffic light; its goal is on lanelet 10.
  const std::string f = std::string(MORTONPLAN_FIXTURES) + "/io_traffic_2020a.xml";
  const CliRun r = run("plan " + f + " --lane-angle 60 --opposite-lanes --seed 2 --json -");
  ASSERT_EQ(r.rc, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["constraints"]["lane_direction"], true);
  EXPECT_EQ(j["constraints"]["speed_limits"], true);
  EXPECT_EQ(j["constraints"]["lane_angle_deg"], 60.0);
  EXPECT_EQ(j["constraints"]["opposite_lanes"], true);
  const auto constraints = [&](const std::string& flags) {
    const CliRun c = run("plan " + f + " " + flags + " --json -");
    EXPECT_EQ(c.rc, 0) << c.err;
    return nlohmann::json::parse(c.out)["constraints"];
  };
  EXPECT_EQ(constraints("--ignore-lane-direction")["lane_direction"], false);
  EXPECT_EQ(constraints("--ignore-lane-direction")["speed_limits"], true);
  EXPECT_EQ(constraints("--ignore-speed-limits")["speed_limits"], false);
  EXPECT_EQ(constraints("--ignore-traffic-rules")["lane_direction"], false);
  EXPECT_EQ(constraints("--ignore-traffic-rules")["speed_limits"], false);
  // A result that drives west on lanelet 10 is refused by validate under the default rules, and
  // accepted with them off.
  write("west.json", R"({"benchmark_id": "ZAM_Traffic-1_1_T-1", "path": [[5, 2, 0], [60, 2, 60], [40, 2, 90]]})");
  const CliRun v = run("validate " + f + " " + p("west.json") + " --vehicle none");
  EXPECT_EQ(v.rc, 1) << v.out << v.err;
  EXPECT_NE((v.out + v.err).find("drives against lanelet 10"), std::string::npos) << v.out << v.err;
  const CliRun off = run("validate " + f + " " + p("west.json") + " --ignore-traffic-rules" + " --vehicle none");
  EXPECT_EQ(off.rc, 0) << off.out << off.err;
  // Faster than the posted limit: 55 units in 20 steps of 0.1 s is 27.5 m/s.
  write("fast.json", R"({"benchmark_id": "ZAM_Traffic-1_1_T-1", "path": [[5, 2, 0], [60, 2, 20], [70, 2, 60]]})");
  const CliRun fast = run("validate " + f + " " + p("fast.json") + " --vehicle none");
  EXPECT_EQ(fast.rc, 1) << fast.out << fast.err;
  EXPECT_NE((fast.out + fast.err).find("exceeds the speed limit of lanelet 10"), std::string::npos)
      << fast.out << fast.err;
  EXPECT_NE((fast.out + fast.err).find("27.5 > 13.8889 m/s"), std::string::npos) << fast.out << fast.err;
  // Across lanelet 10's stop line (x = 90) at t = 89, red (red on [32, 62], [87, 117], ...), and at
  // t = 85, yellow, which binds only with --stop-at-yellow.
  write("red.json", R"({"benchmark_id": "ZAM_Traffic-1_1_T-1", "path": [[5, 2, 0], [85, 2, 84], [95, 2, 94]]})");
  const CliRun red = run("validate " + f + " " + p("red.json") + " --vehicle none");
  EXPECT_EQ(red.rc, 1) << red.out << red.err;
  EXPECT_NE((red.out + red.err).find("on the stop line of lanelet 10 while traffic light 31 shows red at t=89"),
            std::string::npos)
      << red.out << red.err;
  EXPECT_EQ(run("validate " + f + " " + p("red.json") + " --ignore-traffic-lights" + " --vehicle none").rc, 0);
  write("yellow.json", R"({"benchmark_id": "ZAM_Traffic-1_1_T-1", "path": [[5, 2, 0], [85, 2, 80], [95, 2, 90]]})");
  EXPECT_EQ(run("validate " + f + " " + p("yellow.json") + " --vehicle none").rc, 0);
  EXPECT_EQ(run("validate " + f + " " + p("yellow.json") + " --stop-at-yellow" + " --vehicle none").rc, 1);
  EXPECT_EQ(j["constraints"]["traffic_lights"], true);
  EXPECT_EQ(constraints("--ignore-traffic-rules")["traffic_lights"], false);
}

TEST_F(Cli, InfoCountsTrafficSignsAndLights) {
  const CliRun r = run(std::string("info ") + MORTONPLAN_FIXTURES + "/io_traffic_2020a.xml");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find(
                "traffic        1 signs (1 speed limits), 1 lights, 1 stop lines\ntraffic rules  lane direction, speed "
                "limits, traffic lights"),
            std::string::npos)
      << r.out;
  // A synthetic scenario has no traffic elements and no rules.
  const std::string synthetic = run("info " + p("a.xml")).out;
  EXPECT_EQ(synthetic.find("traffic        "), std::string::npos) << synthetic;
  EXPECT_NE(synthetic.find("traffic rules  none (synthetic: its lanelet is the map)"), std::string::npos) << synthetic;
}

TEST_F(Cli, GenerateSuiteWritesTwelveTimesM) {
  const CliRun r = run("generate --suite " + p("suite2") + " --seeds 2");
  ASSERT_EQ(r.rc, 0) << r.err;
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir / "suite2")) n += e.path().extension() == ".xml";
  EXPECT_EQ(n, 24u);
}

TEST_F(Cli, BenchJsonlIsOrderedAndIndependentOfThreads) {
  fs::create_directories(dir / "bench");
  for (int s : {3, 1, 2})
    ASSERT_EQ(run("generate --seed " + std::to_string(s) + " -o " + p("bench/s" + std::to_string(s) + ".xml")).rc, 0);
  const std::string common = "bench " + p("bench") +
                             " --planners rrt,rrt-linear --seeds 2 --max-iterations 20000 "
                             "--time-limit 1000 --json ";
  const CliRun one = run(common + p("b1.jsonl") + " --threads 1");
  const CliRun two = run(common + p("b2.jsonl") + " --threads 2");
  ASSERT_EQ(one.rc, 0) << one.err << one.out;
  ASSERT_EQ(two.rc, 0) << two.err;
  EXPECT_TRUE(one.err.empty()) << one.err;  // no progress bar when stderr is not a terminal
  const auto l1 = lines(slurp(dir / "b1.jsonl")), l2 = lines(slurp(dir / "b2.jsonl"));
  ASSERT_EQ(l1.size(), 3u * 2u * 2u);
  ASSERT_EQ(l2.size(), l1.size());
  std::vector<std::tuple<std::string, int, int>> keys;
  for (std::size_t i = 0; i < l1.size(); ++i) {
    nlohmann::json a = nlohmann::json::parse(l1[i]), b = nlohmann::json::parse(l2[i]);
    EXPECT_EQ(a["valid"], a["status"] == "solved");
    a.erase("time_ms");
    b.erase("time_ms");
    EXPECT_EQ(a, b) << i;
    keys.emplace_back(a["scenario"], a["planner"] == "rrt" ? 0 : 1, a["seed"].get<int>());
    EXPECT_EQ(a["config"], "l100_T10_N5");
  }
  EXPECT_TRUE(std::is_sorted(keys.begin(), keys.end()));
  EXPECT_NE(one.out.find("l100_T10_N5"), std::string::npos) << one.out;
  EXPECT_NE(one.out.find("overall geometric-mean speedup of rrt over rrt-linear"), std::string::npos) << one.out;
  EXPECT_NE(one.out.find("invalid solved paths: 0"), std::string::npos) << one.out;
}

bool have_matplotlib() {
  return std::system("python3 -c 'import matplotlib' >/dev/null 2>&1") == 0 ||
         std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0;
}

TEST_F(Cli, PlotWritesANonEmptyPng) {
  if (!have_matplotlib()) GTEST_SKIP() << "matplotlib not installed";
  ASSERT_EQ(run("plan " + p("a.xml") + " --json " + p("rp.json")).rc, 0);
  const CliRun r = run("plot " + p("a.xml") + " " + p("rp.json") + " -o " + p("p.png"));
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::string png = slurp(dir / "p.png");
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
}

// bench --anytime-plot: the anytime planners' curves with a first-solution planner beside them; the
// JSONL carries each anytime run's progress.
TEST_F(Cli, BenchDrawsAnytimeCurves) {
  const CliRun bad = run("bench " + p("a.xml") + " --planners st-rrt-star --anytime-plot " + p("c.txt"));
  EXPECT_EQ(bad.rc, 2);
  EXPECT_NE(bad.err.find("--anytime-plot"), std::string::npos) << bad.err;
  if (!have_matplotlib()) GTEST_SKIP() << "matplotlib not installed";
  const CliRun r = run("bench " + p("a.xml") + " --planners st-connect,st-rrt-star,rrt-star --seeds 2 --anytime 20 " +
                       "--json " + p("any.jsonl") + " --anytime-plot " + p("any.png"));
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::string png = slurp(dir / "any.png");
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  int with_progress = 0;
  for (const std::string& l : lines(slurp(dir / "any.jsonl"))) {
    const nlohmann::json j = nlohmann::json::parse(l);
    if (j["planner"] == "st-connect") {
      EXPECT_FALSE(j.contains("progress"));
    } else if (j["status"] == "solved") {
      ASSERT_TRUE(j.contains("progress")) << l.substr(0, 200);
      EXPECT_EQ(j["progress"].back()[2], j["length_xy"]);
      ++with_progress;
    }
  }
  EXPECT_GT(with_progress, 0);
}

TEST_F(Cli, PlotWithoutPythonIsOneLineExitTwo) {
  const CliRun r = run("plot " + p("a.xml") + " -o " + p("q.png"), "MORTONPLAN_PYTHON=/nonexistent/python3");
  EXPECT_EQ(r.rc, 2);
  ASSERT_EQ(lines(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find("python3"), std::string::npos) << r.err;
}

// python3 is run without a shell: its own one-line message comes through, a first interpreter
// without matplotlib (plot.py exits 3) gives way to /usr/bin/python3, and a directory as the
// interpreter cannot be started.
TEST_F(Cli, PlotInterpreterFallbackAndMessages) {
  const fs::path bin = dir / "fake-bin";
  fs::create_directories(bin);
  std::ofstream(bin / "python3") << "#!/bin/sh\necho 'plot.py: no matplotlib here' >&2\nexit 3\n";
  fs::permissions(bin / "python3", fs::perms::owner_all);
  ASSERT_EQ(run("plan " + p("a.xml") + " --json " + p("rf.json")).rc, 0);
  const std::string plot = "plot " + p("a.xml") + " " + p("rf.json") + " -o ";
  const CliRun fake = run(plot + p("f.png"), "MORTONPLAN_PYTHON=" + (bin / "python3").string());
  EXPECT_EQ(fake.rc, 2);
  EXPECT_EQ(fake.err, "mortonplan: plot: plot.py: no matplotlib here\n");
  const CliRun directory = run(plot + p("f.png"), "MORTONPLAN_PYTHON=" + bin.string());
  EXPECT_EQ(directory.rc, 2);
  EXPECT_EQ(directory.err, "mortonplan: plot: cannot start " + bin.string() + " (Permission denied)\n");
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "no matplotlib for /usr/bin/python3";
  const CliRun fallback = run(plot + p("f.png"), "PATH=" + bin.string() + ":$PATH");
  EXPECT_EQ(fallback.rc, 0) << fallback.err;
  EXPECT_GT(fs::file_size(dir / "f.png"), 1000u);
}

TEST_F(Cli, DemoWritesItsFolder) {
  const CliRun r = run("demo --out " + p("demo") + " --seed 1");
  ASSERT_EQ(r.rc, 0) << r.err << r.out;
  EXPECT_NE(r.out.find(p("demo")), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "demo" / "scenario.xml"));
  EXPECT_TRUE(fs::exists(dir / "demo" / "result.json"));
  if (have_matplotlib()) {
    EXPECT_GT(fs::file_size(dir / "demo" / "path.png"), 1000u);
  }
  EXPECT_EQ(run("validate " + p("demo/scenario.xml") + " " + p("demo/result.json")).rc, 0);
}

// ---- CommonRoad solution files (plan --solution, validate on a solution) -------------------------

fs::path solution_schema() {
  return fs::path(MORTONPLAN_SHARED_DATA) / "commonroad/schema/commonroad-io/CommonRoadSolution_schema.xsd";
}

/// "" when xmllint accepts the file against the solution schema, "skip" without xmllint or schema.
std::string lint_solution(const fs::path& file) {
  if (std::system("command -v xmllint >/dev/null 2>&1") != 0 || !fs::exists(solution_schema())) return "skip";
  const fs::path log = file.string() + ".lint";
  const int rc = std::system(("xmllint --noout --schema '" + solution_schema().string() + "' '" + file.string() +
                              "' >'" + log.string() + "' 2>&1")
                                 .c_str());
  return rc == 0 ? std::string() : slurp(log);
}

TEST_F(Cli, PlanSolutionThenValidateTheFile) {
  for (const int seed : {1, 2, 3}) {
    const std::string sol = p("sol" + std::to_string(seed) + ".xml");
    const CliRun r = run("plan " + p("a.xml") + " --seed " + std::to_string(seed) + " --solution " + sol);
    ASSERT_EQ(r.rc, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const auto out = lines(r.out);
    ASSERT_FALSE(out.empty());
    const std::string& line = out.back();
    EXPECT_EQ(line.rfind("solution: " + sol + " (", 0), 0u) << line;
    EXPECT_NE(line.find(" states at steps 0.."), std::string::npos) << line;
    const bool valid_as_written = line.find("; valid as written)") != std::string::npos;
    EXPECT_TRUE(valid_as_written ||
                line.find("; the integer-step trajectory breaks the semantics: ") != std::string::npos)
        << line;
    ASSERT_TRUE(fs::exists(sol));
    const std::string lint = lint_solution(sol);
    if (lint != "skip") {
      EXPECT_EQ(lint, "") << sol;
    }
    // validate reads it back as what plan checked: the same verdict.
    const CliRun v = run("validate " + p("a.xml") + " " + sol);
    EXPECT_EQ(v.rc, valid_as_written ? 0 : 1) << v.out << v.err;
    EXPECT_EQ(v.out.rfind(valid_as_written ? "valid: " : "invalid: ", 0), 0u) << v.out;
    if (valid_as_written) {
      EXPECT_NE(v.out.find(" states, planning problem 1"), std::string::npos) << v.out;
    }
  }
}

TEST_F(Cli, PlanSolutionWithJsonToStdoutKeepsStdoutOneObject) {
  const CliRun r = run("plan " + p("a.xml") + " --seed 4 --json - --solution " + p("sol4.xml"));
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "solved");
  EXPECT_EQ(r.err.rfind("solution: " + p("sol4.xml") + " (", 0), 0u) << r.err;
  EXPECT_EQ(lines(r.err).size(), 1u) << r.err;
}

TEST_F(Cli, ValidateJudgesASolutionFileUnderTheFlags) {
  // A hand-written trajectory: straight to the goal (100, 100) in 10 steps, through the obstacles or
  // not; under --max-speed 1 [m/s] (dt = 1) its 14.1 m per step is too fast, whatever else holds.
  std::string xml =
      "<?xml version=\"1.0\"?>\n<CommonRoadSolution benchmark_id=\"PM1:JB1:ZAM_Synthetic-l100_T10_N5_s1:2020a\">"
      "<pmTrajectory planningProblem=\"1\">";
  for (int k = 0; k <= 10; ++k)
    xml += "<pmState><x>" + std::to_string(10 * k) + "</x><y>" + std::to_string(10 * k) +
           "</y><xVelocity>10</xVelocity><yVelocity>10</yVelocity><time>" + std::to_string(k) + "</time></pmState>";
  xml += "</pmTrajectory></CommonRoadSolution>\n";
  write("hand.xml", xml);
  const CliRun v = run("validate " + p("a.xml") + " " + p("hand.xml") + " --max-speed 1");
  EXPECT_EQ(v.rc, 1) << v.out << v.err;
  EXPECT_EQ(v.out.rfind("invalid: ", 0), 0u) << v.out;
  // Another planning problem than the scenario has: the flag is checked against the scenario.
  expect_bad("validate " + p("a.xml") + " " + p("hand.xml") + " --planning-problem 5", "5");
}

TEST_F(Cli, ValidateRefusesASolutionForAnotherScenario) {
  ASSERT_EQ(run("generate --map-size 100 --time-steps 10 --obstacles 5 --seed 2 -o " + p("other.xml")).rc, 0);
  ASSERT_EQ(run("plan " + p("a.xml") + " --seed 1 --solution " + p("sol-a.xml")).rc, 0);
  expect_bad("validate " + p("other.xml") + " " + p("sol-a.xml"),
             p("sol-a.xml") + ": a solution for scenario 'ZAM_Synthetic-l100_T10_N5_s1', not for " + p("other.xml") +
                 " (benchmark id 'ZAM_Synthetic-l100_T10_N5_s2')");
  // A broken solution file: the reader's one line, naming the file.
  write("broken.xml", "<CommonRoadSolution benchmark_id=\"ZAM_Synthetic-l100_T10_N5_s1\">\n</CommonRoadSolution>\n");
  expect_bad("validate " + p("a.xml") + " " + p("broken.xml"), p("broken.xml") + ":1: pmTrajectory: missing");
}

TEST_F(Cli, BadSolutionPathIsAUsageErrorBeforePlanning) {
  const CliRun r = run("plan " + p("a.xml") + " --solution " + p("no-such-dir/s.xml"));
  EXPECT_EQ(r.out, "");  // nothing planned
  expect_bad("plan " + p("a.xml") + " --solution " + p("no-such-dir/s.xml"),
             "--solution: cannot write " + p("no-such-dir/s.xml") + " (no directory " + p("no-such-dir") + ")");
  expect_bad("plan " + p("a.xml") + " --solution " + dir.string(),
             "--solution: cannot write " + dir.string() + " (it is a directory)");
  expect_bad("plan " + p("a.xml") + " --solution", "--solution");
}

TEST_F(Cli, UnsolvedPlanWritesNoSolution) {
  const CliRun r = run("plan " + p("a.xml") + " --max-iterations 1 --solution " + p("unsolved.xml"));
  EXPECT_EQ(r.rc, 1) << r.out << r.err;
  EXPECT_EQ(r.err, "mortonplan: --solution: " + p("unsolved.xml") + " not written (no path was found)\n");
  EXPECT_FALSE(fs::exists(dir / "unsolved.xml"));
}

// ---- store traces (plan --trace-store) ----------------------------------------------------------

TEST_F(Cli, PlanTraceStoreWritesTheCamsInstructions) {
  for (const char* iterations : {"20000", "1"}) {  // solved or not, the trace is written
    const std::string trace = p(std::string("store-") + iterations + ".trace");
    const std::string json = p(std::string("store-") + iterations + ".json");
    const CliRun r = run("plan " + p("a.xml") + " --planner rrt-morton --store cam --seed 3 --max-iterations " +
                         iterations + " --json " + json + " --trace-store " + trace);
    EXPECT_EQ(r.rc, std::string(iterations) == "1" ? 1 : 0) << r.out << r.err;
    EXPECT_EQ(r.err, "");
    ASSERT_TRUE(fs::exists(trace)) << iterations;
    const auto l = lines(slurp(trace));
    ASSERT_GE(l.size(), 2u);
    EXPECT_EQ(l[0],
              "# mortonplan store trace v1 lines=512 entries=8 mask_bits=18 col_mask_bits=6 latency=2 "
              "replacement=lru");  // rrt-morton's defaults
    EXPECT_EQ(l[1], "# seed=3");
    const nlohmann::json doc = nlohmann::json::parse(slurp(json));
    const std::uint64_t instructions = doc["stats"]["cam_instructions"].get<std::uint64_t>();
    EXPECT_GT(instructions, 0u);
    EXPECT_EQ(l.size(), 2 + instructions);
    std::uint64_t updates = 0;
    for (std::size_t i = 2; i < l.size(); ++i) updates += l[i].rfind("U ", 0) == 0;
    EXPECT_EQ(updates, doc["stats"]["cam_update"].get<std::uint64_t>());
  }
}

TEST_F(Cli, TraceStoreOtherThanRrtMortonCamIsAUsageError) {
  const std::string message = "--trace-store: only --planner rrt-morton with --store cam records a store trace";
  expect_bad("plan " + p("a.xml") + " --planner rrt --trace-store " + p("rrt.trace"), message);
  expect_bad("plan " + p("a.xml") + " --planner rrt-morton --store hashed --trace-store " + p("rrt.trace"), message);
  EXPECT_FALSE(fs::exists(dir / "rrt.trace"));  // checked before planning; the probe leaves no file
  expect_bad("plan " + p("a.xml") + " --planner rrt-morton --store cam --trace-store " + p("no-such-dir/t.trace"),
             "--trace-store: cannot write " + p("no-such-dir/t.trace") + " (no directory " + p("no-such-dir") + ")");
  expect_bad("plan " + p("a.xml") + " --planner rrt-morton --store cam --trace-store " + dir.string(),
             "--trace-store: cannot write " + dir.string() + " (it is a directory)");
}

}  // namespace

namespace {

TEST(CliSharedData, PlanValidateInfoOnARealScenario) {
  const fs::path file = fs::path(MORTONPLAN_SHARED_DATA) / "commonroad/scenarios/2020a/USA_US101-3_5_T-1.xml";
  if (!fs::exists(file)) GTEST_SKIP() << "shared CommonRoad data not present: " << file;
  const fs::path dir = fs::temp_directory_path() / ("mortonplan-cli-shared-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string cli = "'" MORTONPLAN_CLI "'";
  const std::string res = (dir / "r.json").string();
  EXPECT_EQ(std::system((cli + " info '" + file.string() + "' >/dev/null").c_str()), 0);
  const int plan = std::system(
      (cli + " plan '" + file.string() + "' --seed 1 --time-limit 30 --json " + res + " >/dev/null").c_str());
  ASSERT_TRUE(WIFEXITED(plan));
  ASSERT_EQ(WEXITSTATUS(plan), 0);
  const nlohmann::json j = nlohmann::json::parse(slurp(res));
  EXPECT_EQ(j["benchmark_id"], "USA_US101-3_5_T-1");
  EXPECT_EQ(j["planning_problem"], 396);
  EXPECT_EQ(j["constraints"]["road_keeping"], true);
  EXPECT_EQ(std::system((cli + " validate '" + file.string() + "' " + res + " >/dev/null").c_str()), 0);
  fs::remove_all(dir);
}

TEST(CliSharedData, PlanSolutionsOnRealScenariosValidate) {
  const fs::path root = fs::path(MORTONPLAN_SHARED_DATA) / "commonroad/scenarios/2020a";
  if (!fs::exists(root)) GTEST_SKIP() << "shared CommonRoad data not present: " << root;
  const fs::path dir = fs::temp_directory_path() / ("mortonplan-cli-solution-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string cli = "'" MORTONPLAN_CLI "'";
  for (const char* name : {"USA_US101-3_5_T-1.xml", "DEU_Flensburg-16_1_T-1.xml"}) {
    const fs::path file = root / name;
    const fs::path sol = dir / (std::string(name) + ".solution.xml");
    const fs::path out = dir / "out.txt";
    const int plan = std::system((cli + " plan '" + file.string() + "' --seed 1 --time-limit 30 --solution '" +
                                  sol.string() + "' >'" + out.string() + "' 2>&1")
                                     .c_str());
    ASSERT_TRUE(WIFEXITED(plan));
    if (WEXITSTATUS(plan) == 1) continue;  // not solved within the limit: nothing written
    ASSERT_EQ(WEXITSTATUS(plan), 0) << slurp(out);
    const std::string text = slurp(out);
    // A real scenario: the point-mass trajectory, written as it is, meets CommonRoad's criteria.
    EXPECT_NE(text.find("; meets CommonRoad's solution criteria)"), std::string::npos) << text;
    const bool valid_as_written = text.find("; meets CommonRoad's solution criteria)") != std::string::npos;
    EXPECT_NE(text.find("solution: " + sol.string() + " ("), std::string::npos) << text;
    const std::string lint = lint_solution(sol);
    if (lint != "skip") {
      EXPECT_EQ(lint, "") << name;
    }
    const int v =
        std::system((cli + " validate '" + file.string() + "' '" + sol.string() + "' >'" + out.string() + "'").c_str());
    ASSERT_TRUE(WIFEXITED(v));
    EXPECT_EQ(WEXITSTATUS(v), valid_as_written ? 0 : 1) << name << ": " << slurp(out);
  }
  fs::remove_all(dir);
}

}  // namespace
