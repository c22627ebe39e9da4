#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>

#include "io_test_util.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/io/commonroad_reader.hpp"
#include "mortonplan/io/commonroad_solution.hpp"
#include "mortonplan/io/commonroad_writer.hpp"
#include "mortonplan/io/detail/decimal.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "support/expect_throw.hpp"

namespace mortonplan {
namespace {

using detail::format_decimal;
using detail::parse_decimal;

// ---- numbers ----------------------------------------------------------------------------------

void expect_round_trip(double v) {
  const std::string s = format_decimal(v);
  EXPECT_EQ(s.find_first_of("eE"), std::string::npos) << s;
  EXPECT_EQ(s.find_first_not_of("-0123456789."), std::string::npos) << s;
  const auto back = parse_decimal(s);
  ASSERT_TRUE(back) << s;
  EXPECT_EQ(std::bit_cast<std::uint64_t>(back.value), std::bit_cast<std::uint64_t>(v)) << s;
}

TEST(Decimal, KnownValues) {
  EXPECT_EQ(format_decimal(0.0), "0");
  EXPECT_EQ(format_decimal(-0.0), "-0");
  EXPECT_EQ(format_decimal(0.1), "0.1");
  EXPECT_EQ(format_decimal(100.0), "100");
  EXPECT_EQ(format_decimal(-2.5), "-2.5");
  EXPECT_EQ(format_decimal(1e-7), "0.0000001");
  EXPECT_EQ(format_decimal(1e21), "1000000000000000000000");
  for (double v : {0.0, -0.0, 0.1, 1.0 / 3.0, 5e-324, 1.7976931348623157e308, -1e-300, 123456.789, 2.0 / 7.0})
    expect_round_trip(v);
}

TEST(Decimal, RandomBitPatternsRoundTrip) {
  std::mt19937_64 rng(42);
  int tested = 0;
  while (tested < 20000) {
    const double v = std::bit_cast<double>(rng());
    if (!std::isfinite(v)) continue;
    expect_round_trip(v);
    ++tested;
  }
}

TEST(Decimal, RandomCoordinatesRoundTrip) {
  // Typical map coordinates, the values CommonRoad files carry.
  std::mt19937_64 rng(7);
  for (int i = 0; i < 20000; ++i) {
    const double v = (static_cast<double>(rng() >> 11) * 0x1.0p-53 - 0.5) * 2e4;
    expect_round_trip(v);
  }
}

TEST(Decimal, ParseRejects) {
  for (const char* bad : {"", " ", "nan", "NaN", "-nan", "inf", "-inf", "infinity", "1e999", "0x10", "1,5", "1.5m",
                          "--1", "+-1", "++1", "1 2", ".", "-", "e5"})
    EXPECT_FALSE(parse_decimal(bad)) << "'" << bad << "'";
  EXPECT_EQ(parse_decimal(" \n\t+1.5e1\r\n").value, 15.0);
  EXPECT_EQ(parse_decimal(".5").value, 0.5);
  EXPECT_EQ(parse_decimal("-0").value, 0.0);
  EXPECT_EQ(parse_decimal("1e999").fault, NumberFault::OutOfRange);
  EXPECT_EQ(parse_decimal(" -1e-400 ").fault, NumberFault::Underflow);
  EXPECT_EQ(parse_decimal("1e-310").value, 1e-310);  // subnormal: representable
  EXPECT_EQ(parse_decimal("inf").fault, NumberFault::Syntax);
  EXPECT_EQ(detail::parse_integer_text(" 12 ").value, 12);
  EXPECT_FALSE(detail::parse_integer_text("1.0"));
  EXPECT_EQ(detail::parse_integer_text("99999999999999999999").fault, NumberFault::OutOfRange);
}

// ---- scenarios with every shape type ------------------------------------------------------------

Scenario all_shapes_scenario() {
  Scenario s;
  s.info = {"ZAM_Shapes-1_1_T-1", "2020a", "a & b <c>", "\"aff\"", "src", "2021-02-03", "urban critical"};
  s.dt = 0.04;
  Lanelet a;
  a.id = 1;
  a.left_bound = {{0, 3.5}, {10.25, 3.5}, {20.125, 3.75}};
  a.right_bound = {{0, 0}, {10.25, 0}, {20.125, 0.25}};
  a.successors = {2};
  Lanelet b;
  b.id = 2;
  b.left_bound = {{20.125, 3.75}, {40, 4}};
  b.right_bound = {{20.125, 0.25}, {40, 0.5}};
  b.predecessors = {1};
  s.lanelets = {a, b};

  Obstacle st;
  st.id = 10;
  st.type = "parkedVehicle";
  st.motion = ObstacleMotion::Static;
  st.shape = {Rectangle{4.2, 1.8, {0.1, -0.2}, 0.3}, Circle{0.7, {1.5, 0}},
              Polygon{{{0, 0}, {1, 0}, {1.5, 1}, {0.2, 0.9}}}};
  st.static_pose = {{12.3456789, 1.1}, -0.25};
  Obstacle dyn;
  dyn.id = 11;
  dyn.type = "truck";
  dyn.motion = ObstacleMotion::Trajectory;
  dyn.shape = {Polygon{{{-2, -1}, {2, -1}, {2, 1}, {-2, 1}}}, Circle{1.0 / 3.0, {2.5, 0}}};
  for (int k = 0; k < 25; ++k) dyn.poses.push_back({{0.1 * k, 0.01 * k * k}, std::sin(0.1 * k)});
  Obstacle occ;
  occ.id = 12;
  occ.type = "bicycle";
  occ.motion = ObstacleMotion::OccupancySet;
  for (int k = 0; k < 6; ++k)
    occ.occupancies.push_back(ShapeSet{Rectangle{2.0 + k, 1.0, {30.0 + 0.7 * k, 2.0}, 0.05 * k},
                                       Circle{0.5 + 0.1 * k, {31.0 + k, 2.0}},
                                       Polygon{{{30.0 + k, 0.5}, {31.0 + k, 0.5}, {30.5 + k, 1.5}}}});
  Obstacle env;
  env.id = 13;
  env.type = "building";
  env.motion = ObstacleMotion::Static;
  env.shape = {Polygon{{{50, 50}, {60, 50}, {60, 60}, {50, 60}}}};
  s.obstacles = {st, dyn, occ, env};

  PlanningProblem p;
  p.id = 20;
  p.initial = {1.0 / 7.0, 1.75, 0.0};
  p.initial_velocity = 13.41;
  p.initial_orientation = -0.001;
  GoalState g1;
  g1.time = {10, 40};
  g1.position = {Rectangle{5, 3, {35, 2}, 0.1}, Rectangle{2, 2, {38, 2}, 0}};
  g1.velocity = Interval{0, 20.5};
  g1.orientation = Interval{-0.3, 0.3};
  GoalState g2;
  g2.time = {0, 50};
  g2.position = {Circle{2.5, {39, 2}}};
  GoalState g3;
  g3.time = {5, 6};
  g3.position = {Polygon{{{36, 0}, {40, 0}, {40, 4}}}};
  GoalState g4;
  g4.time = {1, 99};
  g4.lanelet_ids = {2};
  g4.position = {b.polygon()};
  GoalState g5;  // no position: anywhere
  g5.time = {3, 4};
  p.goals = {g1, g2, g3, g4, g5};
  s.problems = {p};
  return s;
}

void expect_valid(const std::string& xml, const std::string& stem) {
  if (!test::have_xmllint() || !std::filesystem::exists(test::commonroad_io_schema())) return;
  const auto f = test::temp_file(stem);
  {
    std::ofstream out(f, std::ios::binary);
    out << xml;
  }
  EXPECT_EQ(test::xmllint_errors(f, test::commonroad_io_schema()), "") << stem;
  std::filesystem::remove(f);
}

TEST(Writer, AllShapeTypesRoundTripThroughAFile) {
  const Scenario s = all_shapes_scenario();
  const auto f = test::temp_file("all_shapes");
  write_commonroad(s, f);
  const Scenario back = read_commonroad(f);
  EXPECT_EQ(back.source_file, f.string());
  EXPECT_TRUE(back == s);
  EXPECT_EQ(back.info, s.info);
  EXPECT_EQ(back.lanelets, s.lanelets);
  ASSERT_EQ(back.obstacles.size(), s.obstacles.size());
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) EXPECT_TRUE(back.obstacles[i] == s.obstacles[i]) << i;
  EXPECT_EQ(back.problems, s.problems);
  std::filesystem::remove(f);
}

TEST(Writer, AllShapeTypesValidate) {
  if (!test::have_xmllint() || !std::filesystem::exists(test::commonroad_io_schema()))
    GTEST_SKIP() << "xmllint or the commonroad-io schema is absent";
  expect_valid(write_commonroad_string(all_shapes_scenario()), "all_shapes_valid");
}

TEST(Writer, MixedGoalKindsBecomeAlternatives) {
  Scenario s = all_shapes_scenario();
  GoalState mixed;
  mixed.time = {2, 8};
  mixed.position = {Rectangle{1, 1, {35, 2}, 0}, Circle{1, {37, 2}}, s.lanelets[0].polygon()};
  mixed.lanelet_ids = {1};
  mixed.velocity = Interval{1, 2};
  s.problems[0].goals = {mixed};
  const std::string xml = write_commonroad_string(s);
  expect_valid(xml, "mixed_goal");
  const Scenario back = read_commonroad_string(xml, "mixed.xml");
  const auto& goals = back.problems[0].goals;
  ASSERT_EQ(goals.size(), 3u);
  for (const GoalState& g : goals) {
    EXPECT_EQ(g.time, mixed.time);
    EXPECT_EQ(g.velocity, mixed.velocity);
  }
  EXPECT_EQ(goals[0].position, (ShapeSet{mixed.position[0]}));
  EXPECT_EQ(goals[1].position, (ShapeSet{mixed.position[1]}));
  EXPECT_EQ(goals[2].position, (ShapeSet{mixed.position[2]}));
  EXPECT_EQ(goals[2].lanelet_ids, (std::vector<std::int64_t>{1}));
  // Same accepted end states as the single mixed goal.
  std::mt19937_64 rng(3);
  for (int i = 0; i < 2000; ++i) {
    const StateXYT st{30 + static_cast<double>(rng() % 1000) / 100.0, static_cast<double>(rng() % 500) / 100.0,
                      static_cast<double>(rng() % 10)};
    EXPECT_EQ(mixed.reached(st), back.problems[0].goal_reached(st).has_value()) << st.x << " " << st.y << " " << st.t;
  }
}

TEST(Writer, RejectsUnwritableValues) {
  Scenario s = all_shapes_scenario();
  s.problems[0].goals[0].time.hi = 10.5;
  EXPECT_THROW(write_commonroad_string(s), InputError);
  s = all_shapes_scenario();
  s.obstacles[0].static_pose.position.x = std::nan("");
  EXPECT_THROWS_MESSAGE(
      write_commonroad_string(s), InputError,
      testing::StrEq("write_commonroad: staticObstacle[id=10]/point x: cannot write a non-finite number"));
  s = all_shapes_scenario();
  s.dt = std::numeric_limits<double>::infinity();
  EXPECT_THROW(write_commonroad_string(s), InputError);
  EXPECT_THROW(write_commonroad(all_shapes_scenario(), "/nonexistent/dir/out.xml"), InputError);
  // Text XML cannot hold (not UTF-8, a control character) is refused, never written as a document no
  // reader accepts.
  s = all_shapes_scenario();
  s.info.benchmark_id = "ZAM_\xFF-1_1_T-1";
  EXPECT_THROWS_MESSAGE(write_commonroad_string(s), InputError,
                        "invalid UTF-8 (byte 0xff): a text of the scenario (a name, id or tag) that XML cannot hold");
  EXPECT_THROWS_MESSAGE(write_solution_string(s, 0, {s.problems[0].initial}), InputError,
                        "write_solution: the benchmark id holds invalid UTF-8 (byte 0xff) at byte 4");
  s.info.benchmark_id = "ZAM_Test-1_1_T-1 ";
  EXPECT_THROWS_MESSAGE(write_solution_string(s, 0, {s.problems[0].initial}), InputError,
                        "has surrounding white space, which a reader drops");
  s = all_shapes_scenario();
  s.info.author = "a\x01b";
  EXPECT_THROWS_MESSAGE(write_commonroad_string(s), InputError, "write_commonroad: line 2 of the document:");
  s.info.author = "Zo\xC3\xAB & <co>";  // UTF-8 and markup characters are written escaped and read back
  EXPECT_EQ(read_commonroad_string(write_commonroad_string(s), "w.xml").info.author, s.info.author);
}

TEST(Writer, FixturesRoundTripAndValidate) {
  for (const char* name : {"io_minimal_2020a.xml", "io_uncertain_2018b.xml"}) {
    SCOPED_TRACE(name);
    const Scenario s = read_commonroad(test::fixture(name));
    const std::string xml = write_commonroad_string(s);
    // A dynamic obstacle with only an initial state (2018b obstacle 4) has no 2020a schema form
    // (docs/commonroad.md); validate the scenario without it.
    Scenario without_single = s;
    std::erase_if(without_single.obstacles,
                  [](const Obstacle& o) { return o.motion == ObstacleMotion::Trajectory && o.poses.size() == 1; });
    expect_valid(write_commonroad_string(without_single), "fixture");
    Scenario back = read_commonroad_string(xml, "back.xml");
    if (s.info.version == "2020a") {
      EXPECT_TRUE(back == s);
    } else {
      // Written as 2020a; otherwise the same scenario (the 2018b static "parkedVehicle" type is in the 2020a enum).
      EXPECT_EQ(back.info.version, "2020a");
      back.info.version = s.info.version;
      EXPECT_TRUE(back == s);
    }
  }
}

TEST(Writer, SyntheticScenariosRoundTripAndValidate) {
  for (SyntheticConfig c : paper_suite_configs()) {
    for (std::uint64_t seed : {1u, 2u, 99u}) {
      c.seed = seed;
      SCOPED_TRACE(synthetic_name(c));
      const Scenario s = generate_synthetic(c);
      const std::string xml = write_commonroad_string(s);
      EXPECT_TRUE(read_commonroad_string(xml, "synthetic.xml") == s);
      if (seed == 1) expect_valid(xml, synthetic_name(c));
    }
  }
}

TEST(RealData, Every2020aScenarioRoundTripsAndValidates) {
  const auto files = test::shared_scenarios("2020a");
  if (files.empty()) GTEST_SKIP() << "no shared CommonRoad data at " << MORTONPLAN_SHARED_DATA;
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const Scenario s = read_commonroad(f);
    const std::string xml = write_commonroad_string(s);
    const Scenario back = read_commonroad_string(xml, "back.xml");
    EXPECT_TRUE(back == s);
    EXPECT_EQ(back.info, s.info);
    EXPECT_EQ(back.lanelets, s.lanelets);
    EXPECT_TRUE(back.obstacles == s.obstacles);
    EXPECT_EQ(back.problems, s.problems);
    expect_valid(xml, f.stem().string());
  }
}

TEST(RealData, The2018bScenarioConvertsToValid2020a) {
  const auto files = test::shared_scenarios("2018b");
  if (files.empty()) GTEST_SKIP() << "no shared 2018b data";
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const Scenario s = read_commonroad(f);
    const std::string xml = write_commonroad_string(s);
    expect_valid(xml, f.stem().string() + "_2018b");
    Scenario back = read_commonroad_string(xml, "back.xml");
    EXPECT_EQ(back.lanelets, s.lanelets);
    EXPECT_EQ(back.problems, s.problems);
    ASSERT_EQ(back.obstacles.size(), s.obstacles.size());
  }
}

}  // namespace
}  // namespace mortonplan
