// CommonRoad solution files: resampling at integer steps, write -> read round trip, schema
// validity (xmllint against commonroad-io's CommonRoadSolution_schema.xsd) and bad inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include "io_test_util.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/io/commonroad_reader.hpp"
#include "mortonplan/io/commonroad_solution.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "support/expect_throw.hpp"

namespace mortonplan {
namespace {

using ::testing::StrEq;

std::filesystem::path solution_schema() {
  return test::shared_commonroad() / "schema" / "commonroad-io" / "CommonRoadSolution_schema.xsd";
}

bool can_lint() { return test::have_xmllint() && std::filesystem::exists(solution_schema()); }

/// Writes the solution of `path` and runs xmllint on it; "" when it validates.
std::string lint(const Scenario& s, const Path& path) {
  const auto file = test::temp_file("solution");
  write_solution(s, 0, path, file);
  std::string errors = test::xmllint_errors(file, solution_schema());
  std::filesystem::remove(file);
  return errors;
}

/// A path from the problem's initial state: `n` motions of (1.5, -0.5) over 0.7 steps each, then one
/// to a point (3, 4) away, arriving between steps.
Path sample_path(const Scenario& s, int n = 6) {
  StateXYT w = s.problems.at(0).initial;
  Path p{w};
  for (int i = 0; i < n; ++i) {
    w = {w.x + 1.5, w.y - 0.5, w.t + 0.7};
    p.push_back(w);
  }
  p.push_back({w.x + 3.0, w.y + 4.0, w.t + 1.25});
  return p;
}

// ---- resampling ------------------------------------------------------------------------------

TEST(SolutionStates, AStraightPathAtIntegerSteps) {
  const Path p{{0, 0, 2}, {10, 0, 4}, {10, 5, 5}};
  const auto s = solution_states(p, 0.5);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[0], (SolutionState{2, 0, 0, 10, 0}));  // 5 per step = 10 per second
  EXPECT_EQ(s[1], (SolutionState{3, 5, 0, 10, 0}));
  EXPECT_EQ(s[2], (SolutionState{4, 10, 0, 0, 10}));  // a waypoint: the motion that starts there
  EXPECT_EQ(s[3], (SolutionState{5, 10, 5, 0, 10}));  // the end: the motion that arrives
}

TEST(SolutionStates, AnEndBetweenStepsWaitsAtTheLastPositionUntilTheNextStep) {
  const Path p{{0, 0, 0}, {2, 0, 0.5}, {6, 0, 1.5}};
  const auto s = solution_states(p, 1.0);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0], (SolutionState{0, 0, 0, 4, 0}));
  EXPECT_EQ(s[1], (SolutionState{1, 4, 0, 4, 0}));
  EXPECT_EQ(s[2], (SolutionState{2, 6, 0, 0, 0}));  // waiting at the end: velocity 0
  EXPECT_EQ(solution_path(s), (Path{{0, 0, 0}, {4, 0, 1}, {6, 0, 2}}));
}

TEST(SolutionStates, OneWaypointIsOneStateAtRest) {
  const auto s = solution_states({{4, 5, 7}}, 0.1);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0], (SolutionState{7, 4, 5, 0, 0}));
}

// Hundreds of random paths against a direct evaluation: every state is the path's position at its
// step (within 1e-9; exactly at waypoints and after the end), every velocity the segment's.
TEST(SolutionStates, RandomPathsMatchADirectEvaluation) {
  std::mt19937_64 rng(20240501);
  const auto uniform = [&](double a, double b) { return a + (b - a) * double(rng() >> 11) * 0x1p-53; };
  int checked = 0;
  for (int c = 0; c < 500; ++c) {
    const double dt = c % 3 == 0 ? 1.0 : uniform(0.01, 2.0);
    Path p{{uniform(-100, 100), uniform(-100, 100), double(rng() % 30)}};
    const int n = int(rng() % 9);
    for (int i = 0; i < n; ++i) {
      const double gap = rng() % 3 == 0 ? double(1 + rng() % 3) : uniform(0.01, 3.0);  // some at whole steps
      p.push_back({p.back().x + uniform(-20, 20), p.back().y + uniform(-20, 20), p.back().t + gap});
    }
    const auto states = solution_states(p, dt);
    const long long first = std::llround(p.front().t), last = static_cast<long long>(std::ceil(p.back().t));
    ASSERT_EQ(states.size(), std::size_t(last - first + 1)) << c;
    for (std::size_t j = 0; j < states.size(); ++j) {
      const SolutionState& s = states[j];
      ASSERT_EQ(s.step, first + static_cast<long long>(j));
      const double k = double(s.step);
      double x = p.back().x, y = p.back().y, vx = 0, vy = 0;
      bool exact = k >= p.back().t;
      for (std::size_t i = 0; i + 1 < p.size(); ++i) {
        const StateXYT &a = p[i], &b = p[i + 1];
        const double sx = (b.x - a.x) / (b.t - a.t) / dt, sy = (b.y - a.y) / (b.t - a.t) / dt;
        if (a.t <= k && k < b.t) {
          const StateXYT at = lerp(a, b, (k - a.t) / (b.t - a.t));
          x = at.x, y = at.y, vx = sx, vy = sy;
          exact = k == a.t;
          if (exact) x = a.x, y = a.y;
        }
        if (i + 2 == p.size() && k == b.t) vx = sx, vy = sy;  // the end at a step: the arriving motion
      }
      if (exact) {
        EXPECT_EQ(s.x, x) << c << " " << j;
        EXPECT_EQ(s.y, y) << c << " " << j;
      } else {
        EXPECT_NEAR(s.x, x, 1e-9) << c << " " << j;
        EXPECT_NEAR(s.y, y, 1e-9) << c << " " << j;
      }
      EXPECT_NEAR(s.vx, vx, 1e-9 * std::max(1.0, std::abs(vx))) << c << " " << j;
      EXPECT_NEAR(s.vy, vy, 1e-9 * std::max(1.0, std::abs(vy))) << c << " " << j;
      ++checked;
    }
  }
  EXPECT_GT(checked, 3000);
}

TEST(SolutionStates, BadPathsAreRefused) {
  EXPECT_THROWS_MESSAGE(solution_states({}, 1.0), InputError,
                        StrEq("solution: the path is empty; expected at least one waypoint"));
  EXPECT_THROWS_MESSAGE(solution_states({{0, 0, 0.5}, {1, 1, 2}}, 1.0), InputError,
                        StrEq("solution: the path starts at t=0.5, not at a whole time step"));
  EXPECT_THROWS_MESSAGE(solution_states({{0, 0, 0}, {NAN, 1, 2}}, 1.0), InputError,
                        StrEq("solution: waypoint 1: expected finite x, y and t"));
  EXPECT_THROWS_MESSAGE(solution_states({{0, 0, 0}, {1, 1, INFINITY}}, 1.0), InputError,
                        StrEq("solution: waypoint 1: expected finite x, y and t"));
  EXPECT_THROWS_MESSAGE(solution_states({{0, 0, 1}, {1, 1, 1}}, 1.0), InputError,
                        StrEq("solution: waypoint 1: t=1 does not follow t=1 (times must strictly increase)"));
  EXPECT_THROWS_MESSAGE(solution_states({{0, 0, -1}, {1, 1, 2}}, 1.0), InputError,
                        StrEq("solution: the path's steps -1..2 leave xs:int's [0, 2147483647]"));
  EXPECT_THROWS_MESSAGE(solution_states({{0, 0, 0}, {1, 1, 3e9}}, 1.0), InputError,
                        StrEq("solution: the path's steps 0..3000000000 leave xs:int's [0, 2147483647]"));
  EXPECT_THROWS_MESSAGE(solution_states({{0, 0, 0}, {1, 1, 2e7}}, 1.0), InputError,
                        StrEq("solution: the path spans 20000001 time steps; at most 10000000 states are written"));
  EXPECT_THROWS_MESSAGE(solution_states({{0, 0, 0}}, 0.0), InputError,
                        StrEq("solution: dt 0: expected a positive finite number"));
}

// ---- writing and reading ---------------------------------------------------------------------

TEST(Solution, RoundTripIsExact) {
  const Scenario s = generate_synthetic({100.0, 10, 5, 1});
  const Path p = {{0, 0, 0}, {0.1, 1.0 / 3.0, 0.7}, {12.345678901234567, -0.0, 3}, {99.5, 99.9, 9.25}};
  const std::string xml = write_solution_string(s, 0, p);
  const SolutionFile f = read_solution_string(xml, "rt.xml");
  EXPECT_EQ(f.benchmark_id, s.info.benchmark_id);
  EXPECT_EQ(f.benchmark_attribute, "PM1:JB1:" + s.info.benchmark_id + ":2020a");
  EXPECT_EQ(f.vehicle, "PM1");
  EXPECT_EQ(f.cost_function, "JB1");
  EXPECT_EQ(f.version, "2020a");
  EXPECT_EQ(f.date.size(), 19u) << f.date;  // YYYY-MM-DDTHH:MM:SS
  ASSERT_EQ(f.trajectories.size(), 1u);
  const SolutionTrajectory& t = f.trajectories[0];
  EXPECT_EQ(t.kind, "pmTrajectory");
  EXPECT_EQ(t.planning_problem, s.problems[0].id);
  EXPECT_EQ(f.find(s.problems[0].id), &t);
  EXPECT_EQ(f.find(s.problems[0].id + 1), nullptr);
  const auto states = solution_states(p, s.dt);
  EXPECT_EQ(t.path, solution_path(states));  // bit for bit
  ASSERT_EQ(t.velocity.size(), states.size());
  for (std::size_t i = 0; i < states.size(); ++i) {
    EXPECT_EQ(t.velocity[i].x, states[i].vx);
    EXPECT_EQ(t.velocity[i].y, states[i].vy);
  }
  EXPECT_EQ(t.path.front(), p.front());
  EXPECT_EQ(t.path.back(), (StateXYT{99.5, 99.9, 10}));
  EXPECT_TRUE(std::signbit(t.path[3].y));  // -0 at the waypoint of step 3
  EXPECT_FALSE(std::regex_search(xml, std::regex("[0-9.]e[-+0-9]"))) << "no exponent notation";
}

TEST(Solution, RoundTripOnAFixtureWithItsDt) {
  const Scenario s = read_commonroad(test::fixture("io_minimal_2020a.xml"));
  const Path p = sample_path(s);
  const SolutionFile f = read_solution_string(write_solution_string(s, 0, p), "fx.xml");
  EXPECT_EQ(f.benchmark_id, "ZAM_Test-1_1_T-1");
  ASSERT_EQ(f.trajectories.size(), 1u);
  EXPECT_EQ(f.trajectories[0].path, solution_path(solution_states(p, s.dt)));
  EXPECT_NEAR(f.trajectories[0].velocity[0].x, 1.5 / 0.7 / s.dt, 1e-9);
}

TEST(Solution, WriteAndReadFiles) {
  const Scenario s = generate_synthetic({50.0, 10, 2, 4});
  const auto file = test::temp_file("solution_file");
  write_solution(s, 0, sample_path(s, 3), file);
  EXPECT_EQ(read_solution(file).trajectories.at(0).path.size(), 5u);  // steps 0..4 (the end at 3.35)
  std::filesystem::remove(file);
  EXPECT_THROWS_MESSAGE(read_solution(file), InputError,
                        StrEq(file.string() + ":0: file: cannot be opened for reading (No such file or directory)"));
  const auto dir = std::filesystem::temp_directory_path();
  EXPECT_THROWS_MESSAGE(read_solution(dir), InputError,
                        StrEq(dir.string() + ":0: file: is a directory, expected a CommonRoad solution file"));
  EXPECT_THROWS_MESSAGE(write_solution(s, 0, sample_path(s), dir), InputError,
                        StrEq("cannot write " + dir.string() + " (it is a directory)"));
}

TEST(Solution, WriterRefusesWhatItCannotWrite) {
  Scenario s = generate_synthetic({50.0, 10, 2, 4});
  EXPECT_THROWS_MESSAGE(write_solution_string(s, 1, sample_path(s)), InputError,
                        StrEq("write_solution: planning problem index 1 is out of range (the scenario has 1)"));
  EXPECT_THROWS_MESSAGE(write_solution_string(s, 0, {}), InputError,
                        StrEq("solution: the path is empty; expected at least one waypoint"));
  s.info.benchmark_id = "";
  EXPECT_THROWS_MESSAGE(write_solution_string(s, 0, sample_path(s)), InputError,
                        StrEq("write_solution: the scenario has no benchmark id"));
  s.info.benchmark_id = "A:B";
  EXPECT_THROWS_MESSAGE(write_solution_string(s, 0, sample_path(s)), InputError,
                        StrEq("write_solution: benchmark id 'A:B' holds ':', which separates the solution's fields"));
  s.info.benchmark_id = "ZAM_X-1";
  s.dt = 1.0;  // [s]
  // Finite waypoints whose velocity, or interpolated position, a double cannot hold.
  EXPECT_THROWS_MESSAGE(write_solution_string(s, 0, {{-1e308, 0.0, 0.0}, {1e308, 0.0, 1.0}}), InputError,
                        StrEq("solution: the state at step 0 (between waypoints 0 and 1) has a position or velocity "
                              "beyond the range of a double"));
  EXPECT_THROWS_MESSAGE(write_solution_string(s, 0, {{0.0, 0.0, 0.0}, {0.0, 1e308, 0.5}, {0.0, -1e308, 1.0}}),
                        InputError,
                        StrEq("solution: the state at step 0 (between waypoints 0 and 1) has a position or velocity "
                              "beyond the range of a double"));
  EXPECT_THROWS_MESSAGE(write_solution_string(s, 0, {{0.0, 0.0, 0.0}, {-1e308, 0.0, 1.0}, {1e308, 0.0, 2.0}}),
                        InputError,
                        StrEq("solution: the state at step 1 (between waypoints 1 and 2) has a position or velocity "
                              "beyond the range of a double"));
}

TEST(Solution, ReadsTheOtherTrajectoryKindsAndTheOneFieldBenchmarkId) {
  const std::string xml = R"(<CommonRoadSolution benchmark_id="ZAM_X-1">
  <pmInputVectorLike/>
  <ksTrajectory planningProblem="7">
    <ksState><x>1</x><y>2</y><orientation>0</orientation><velocity>3</velocity><steeringAngle>0</steeringAngle><time>4</time></ksState>
    <ksState><x>1.5</x><y>2</y><orientation>0</orientation><velocity>3</velocity><steeringAngle>0</steeringAngle><time>5</time></ksState>
  </ksTrajectory>
  <stTrajectory planningProblem="8"><stState><x>0</x><y>0</y><time>0</time></stState></stTrajectory>
  <mbTrajectory planningProblem="9"><mbState><x>0</x><y>1e1</y><time>3</time></mbState></mbTrajectory>
</CommonRoadSolution>)";
  const SolutionFile f = read_solution_string(xml, "k.xml");
  EXPECT_EQ(f.benchmark_id, "ZAM_X-1");
  EXPECT_EQ(f.vehicle, "");
  ASSERT_EQ(f.trajectories.size(), 3u);
  EXPECT_EQ(f.trajectories[0].kind, "ksTrajectory");
  EXPECT_EQ(f.trajectories[0].path, (Path{{1, 2, 4}, {1.5, 2, 5}}));
  EXPECT_TRUE(f.trajectories[0].velocity.empty());
  EXPECT_EQ(f.find(8)->kind, "stTrajectory");
  EXPECT_EQ(f.find(9)->path, (Path{{0, 10, 3}}));
}

TEST(Solution, LooksLikeXml) {
  EXPECT_TRUE(looks_like_xml("<?xml version=\"1.0\"?><a/>"));
  EXPECT_TRUE(looks_like_xml("\xEF\xBB\xBF \n <CommonRoadSolution/>"));
  EXPECT_FALSE(looks_like_xml(" {\"path\": []}"));
  EXPECT_FALSE(looks_like_xml(""));
}

// A file is judged by its first character after a byte-order mark and white space, however much
// white space comes first; what is not a readable regular file is not XML.
TEST(Solution, FileLooksLikeXml) {
  const auto file = test::temp_file("looks_like_xml");
  const auto write = [&](const std::string& text) { std::ofstream(file, std::ios::binary) << text; };
  write("<a/>");
  EXPECT_TRUE(file_looks_like_xml(file));
  write("\xEF\xBB\xBF" + std::string(10000, ' ') + "\n\t<CommonRoadSolution/>");
  EXPECT_TRUE(file_looks_like_xml(file));
  write(std::string(10000, '\n') + "{\"path\": []}");
  EXPECT_FALSE(file_looks_like_xml(file));
  write("\xEF\xBB");
  EXPECT_FALSE(file_looks_like_xml(file));
  write("");
  EXPECT_FALSE(file_looks_like_xml(file));
  std::filesystem::remove(file);
  EXPECT_FALSE(file_looks_like_xml(file));
  EXPECT_FALSE(file_looks_like_xml(std::filesystem::temp_directory_path()));
}

// ---- schema validity -------------------------------------------------------------------------

TEST(SolutionSchema, SyntheticAndFixtureSolutionsValidate) {
  if (!can_lint()) GTEST_SKIP() << "xmllint or " << solution_schema() << " is absent";
  for (const SyntheticConfig& c : {SyntheticConfig{100.0, 10, 5, 1}, SyntheticConfig{200.0, 100, 20, 3}}) {
    const Scenario s = generate_synthetic(c);
    EXPECT_EQ(lint(s, sample_path(s)), "") << s.info.benchmark_id;
    EXPECT_EQ(lint(s, {s.problems[0].initial}), "") << s.info.benchmark_id;
    // Awkward numbers: -0, many digits, large and small magnitudes.
    const Path odd{{0, 0, 0}, {-0.0, 1.0 / 3.0, 0.3}, {123456789.125, -1e-7, 2}, {1e15, 2.5e-12, 2.5}};
    EXPECT_EQ(lint(s, odd), "") << s.info.benchmark_id;
  }
  for (const char* name : {"io_minimal_2020a.xml", "io_traffic_2020a.xml", "io_uncertain_2018b.xml"}) {
    const Scenario s = read_commonroad(test::fixture(name));
    EXPECT_EQ(lint(s, sample_path(s)), "") << name;
  }
}

TEST(SolutionSchema, SharedScenarioSolutionsValidate) {
  if (!can_lint()) GTEST_SKIP() << "xmllint or " << solution_schema() << " is absent";
  int linted = 0;
  for (const char* name : {"USA_US101-3_5_T-1.xml", "DEU_Flensburg-16_1_T-1.xml", "ZAM_Urban-4_1_S-1.xml"}) {
    const auto file = test::shared_commonroad() / "scenarios" / "2020a" / name;
    if (!std::filesystem::exists(file)) continue;
    const Scenario s = read_commonroad(file);
    const Path p = sample_path(s, 20);
    EXPECT_EQ(lint(s, p), "") << name;
    const SolutionFile f = read_solution_string(write_solution_string(s, 0, p), name);
    EXPECT_EQ(f.benchmark_id, s.info.benchmark_id);
    EXPECT_EQ(f.trajectories.at(0).planning_problem, s.problems[0].id);
    ++linted;
  }
  if (linted == 0) GTEST_SKIP() << "no shared CommonRoad scenarios";
}

// ---- bad input -------------------------------------------------------------------------------

constexpr const char* kGood = R"(<?xml version="1.0" encoding="UTF-8"?>
<CommonRoadSolution benchmark_id="PM1:JB1:ZAM_Test-1_1_T-1:2020a" date="2024-01-01T00:00:00">
  <pmTrajectory planningProblem="100">
    <pmState>
      <x>1</x>
      <y>2</y>
      <xVelocity>3</xVelocity>
      <yVelocity>4</yVelocity>
      <time>0</time>
    </pmState>
    <pmState>
      <x>1.5</x>
      <y>2.5</y>
      <xVelocity>0</xVelocity>
      <yVelocity>0</yVelocity>
      <time>1</time>
    </pmState>
  </pmTrajectory>
</CommonRoadSolution>
)";

struct BadSolution {
  const char* name;
  const char* find;  ///< text of kGood replaced (its first occurrence)
  const char* replace;
  const char* expected;  ///< the whole message
};

const BadSolution kBadSolutions[] = {
    {"no benchmark_id", " benchmark_id=\"PM1:JB1:ZAM_Test-1_1_T-1:2020a\"", "",
     "s.xml:2: CommonRoadSolution: missing attribute benchmark_id"},
    {"empty benchmark_id", "PM1:JB1:ZAM_Test-1_1_T-1:2020a", "",
     "s.xml:2: CommonRoadSolution: benchmark_id=\"\": expected VEHICLE:COST:SCENARIO:VERSION (e.g. "
     "PM1:JB1:USA_US101-20_1_T-1:2020a) or a scenario's benchmark id"},
    {"three-field benchmark_id", "PM1:JB1:ZAM_Test-1_1_T-1:2020a", "PM1:ZAM_Test-1_1_T-1:2020a",
     "s.xml:2: CommonRoadSolution: benchmark_id=\"PM1:ZAM_Test-1_1_T-1:2020a\": expected "
     "VEHICLE:COST:SCENARIO:VERSION (e.g. PM1:JB1:USA_US101-20_1_T-1:2020a) or a scenario's benchmark id"},
    {"an empty field", "PM1:JB1:ZAM_Test-1_1_T-1:2020a", "PM1::ZAM_Test-1_1_T-1:2020a",
     "s.xml:2: CommonRoadSolution: benchmark_id=\"PM1::ZAM_Test-1_1_T-1:2020a\": expected "
     "VEHICLE:COST:SCENARIO:VERSION (e.g. PM1:JB1:USA_US101-20_1_T-1:2020a) or a scenario's benchmark id"},
    {"malformed XML", "</CommonRoadSolution>", "</CommonRoadSolutio>",
     "s.xml:19: document: malformed XML: Start-end tags mismatch"},
    {"text after the root", "</CommonRoadSolution>\n", "</CommonRoadSolution>\njunk",
     "s.xml:20: document: malformed XML: text outside the root element"},
    {"NaN", "<x>1</x>", "<x>NaN</x>", "s.xml:5: pmTrajectory/pmState[1]/x: expected a finite number, found \"NaN\""},
    {"INF", "<y>2</y>", "<y>INF</y>", "s.xml:6: pmTrajectory/pmState[1]/y: expected a finite number, found \"INF\""},
    {"inf velocity", "<xVelocity>3</xVelocity>", "<xVelocity>-inf</xVelocity>",
     "s.xml:7: pmTrajectory/pmState[1]/xVelocity: expected a finite number, found \"-inf\""},
    {"too large", "<x>1.5</x>", "<x>1e400</x>",
     "s.xml:12: pmTrajectory/pmState[2]/x: \"1e400\" is out of range (a double's magnitude is at most 1.79769e+308)"},
    {"non-numeric", "<y>2.5</y>", "<y>two</y>",
     "s.xml:13: pmTrajectory/pmState[2]/y: expected a finite number, found \"two\""},
    {"fractional time", "<time>1</time>", "<time>1.5</time>",
     "s.xml:16: pmTrajectory/pmState[2]/time: expected an integer, found \"1.5\""},
    {"a step skipped", "<time>1</time>", "<time>2</time>",
     "s.xml:16: pmTrajectory/pmState[2]/time: expected time 1 (one step after the previous state), found 2"},
    {"out of order", "<time>0</time>", "<time>5</time>",
     "s.xml:16: pmTrajectory/pmState[2]/time: expected time 6 (one step after the previous state), found 1"},
    {"negative time", "<time>0</time>", "<time>-1</time>",
     "s.xml:9: pmTrajectory/pmState[1]/time: expected a time step in [0, 2147483647] (xs:int), found \"-1\""},
    {"time beyond xs:int", "<time>0</time>", "<time>2147483648</time>",
     "s.xml:9: pmTrajectory/pmState[1]/time: expected a time step in [0, 2147483647] (xs:int), found "
     "\"2147483648\""},
    {"time beyond 64 bits", "<time>0</time>", "<time>99999999999999999999</time>",
     "s.xml:9: pmTrajectory/pmState[1]/time: \"99999999999999999999\" is out of range (an integer here lies in "
     "[-9223372036854775808, 9223372036854775807])"},
    {"no x", "<x>1</x>", "", "s.xml:4: pmTrajectory/pmState[1]/x: missing; expected a number"},
    {"no time", "<time>1</time>", "", "s.xml:11: pmTrajectory/pmState[2]/time: missing; expected an integer time step"},
    {"no velocity", "<yVelocity>4</yVelocity>", "",
     "s.xml:4: pmTrajectory/pmState[1]/yVelocity: missing; expected a number"},
    {"two y", "<y>2</y>", "<y>2</y><y>3</y>",
     "s.xml:6: pmTrajectory/pmState[1]/y[2]: a second <y>: at most one is allowed"},
    {"an empty trajectory", "<pmTrajectory planningProblem=\"100\">",
     "<pmTrajectory planningProblem=\"99\"/><pmTrajectory planningProblem=\"100\">",
     "s.xml:3: pmTrajectory[1]: expected at least one <pmState>"},
    {"two trajectories for one problem", "</pmTrajectory>",
     "</pmTrajectory>\n  <pmTrajectory planningProblem=\"100\"><pmState><x>0</x><y>0</y><xVelocity>0</xVelocity>"
     "<yVelocity>0</yVelocity><time>0</time></pmState></pmTrajectory>",
     "s.xml:19: pmTrajectory[2]: a second trajectory for planning problem 100 (the first is pmTrajectory[1]); "
     "expected one per planning problem"},
    {"no planningProblem", "<pmTrajectory planningProblem=\"100\">", "<pmTrajectory>",
     "s.xml:3: pmTrajectory: missing attribute planningProblem"},
    {"a planningProblem that is no id", "planningProblem=\"100\"", "planningProblem=\"p100\"",
     "s.xml:3: pmTrajectory: planningProblem=\"p100\": expected an integer (a planning problem id)"},
    {"an input vector", "</pmTrajectory>", "</pmTrajectory>\n  <pmInputVector planningProblem=\"100\"/>",
     "s.xml:19: pmInputVector: input vectors are not read (they carry no positions); expected a trajectory: "
     "pmTrajectory, ksTrajectory, stTrajectory or mbTrajectory"},
    {"another state kind", "<pmTrajectory planningProblem=\"100\">", "<pmTrajectory planningProblem=\"100\"><ksState/>",
     "s.xml:3: pmTrajectory/ksState: unexpected element; expected <pmState>"},
};

TEST(SolutionBadInput, EveryRowIsRefusedWithItsMessage) {
  for (const BadSolution& c : kBadSolutions) {
    std::string xml = kGood;
    const std::size_t at = xml.find(c.find);
    ASSERT_NE(at, std::string::npos) << c.name;
    xml.replace(at, std::string_view(c.find).size(), c.replace);
    EXPECT_THROWS_MESSAGE(read_solution_string(xml, "s.xml"), InputError, StrEq(c.expected)) << c.name;
  }
}

TEST(SolutionBadInput, NoTrajectoryAtAll) {
  EXPECT_THROWS_MESSAGE(read_solution_string("<CommonRoadSolution benchmark_id=\"A\">\n</CommonRoadSolution>", "e.xml"),
                        InputError,
                        StrEq("e.xml:1: pmTrajectory: missing; expected at least one trajectory (pmTrajectory, "
                              "ksTrajectory, stTrajectory or mbTrajectory)"));
  EXPECT_THROWS_MESSAGE(read_solution_string("", "e.xml"), InputError, ::testing::StartsWith("e.xml:1: document: "));
  // A scenario is not a solution.
  const auto scenario = test::fixture("io_minimal_2020a.xml");
  EXPECT_THROWS_MESSAGE(
      read_solution(scenario), InputError,
      ::testing::AllOf(::testing::StartsWith(scenario.string() + ":"),
                       ::testing::EndsWith(": commonRoad: expected the root element <CommonRoadSolution>")));
}

TEST(SolutionBadInput, TheGoodBaseReads) {
  const SolutionFile f = read_solution_string(kGood, "s.xml");
  ASSERT_EQ(f.trajectories.size(), 1u);
  EXPECT_EQ(f.trajectories[0].planning_problem, 100);
  EXPECT_EQ(f.trajectories[0].path, (Path{{1, 2, 0}, {1.5, 2.5, 1}}));
  EXPECT_EQ(f.trajectories[0].velocity, (std::vector<Vec2>{{3, 4}, {0, 0}}));
  EXPECT_EQ(f.date, "2024-01-01T00:00:00");
}

// Random bytes and random cuts of a good file: refused with one line, never a crash or a hang.
TEST(SolutionBadInput, MutatedFilesNeverCrash) {
  std::mt19937_64 rng(7);
  const std::string good = kGood;
  int refused = 0;
  for (int i = 0; i < 2000; ++i) {
    std::string xml = good;
    const int edits = 1 + int(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = rng() % xml.size();
      switch (rng() % 3) {
        case 0:
          xml[at] = static_cast<char>(rng() % 128);
          break;
        case 1:
          xml.erase(at, 1 + rng() % 8);
          break;
        default:
          xml.insert(at, std::string(1 + rng() % 3, "<>/0-.e9x:\"&"[rng() % 12]));
      }
      if (xml.empty()) xml.push_back('<');
    }
    try {
      (void)read_solution_string(xml, "m.xml");
    } catch (const InputError& err) {
      EXPECT_EQ(std::string(err.what()).find('\n'), std::string::npos);
      ++refused;
    }
  }
  EXPECT_GT(refused, 1000);
}

}  // namespace
}  // namespace mortonplan
