#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "io_test_util.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/io/commonroad_reader.hpp"
#include "mortonplan/io/commonroad_solution.hpp"
#include "mortonplan/io/commonroad_writer.hpp"
#include "support/expect_throw.hpp"

namespace mortonplan {
namespace {

using test::fixture;
using test::slurp;

const Obstacle& by_id(const Scenario& s, std::int64_t id) {
  const auto it = std::find_if(s.obstacles.begin(), s.obstacles.end(), [&](const Obstacle& o) { return o.id == id; });
  if (it == s.obstacles.end()) throw std::runtime_error("no obstacle " + std::to_string(id));
  return *it;
}

TEST(Reader, Minimal2020aFixture) {
  const Scenario s = read_commonroad(fixture("io_minimal_2020a.xml"));
  EXPECT_EQ(s.info.version, "2020a");
  EXPECT_EQ(s.info.benchmark_id, "ZAM_Test-1_1_T-1");
  EXPECT_EQ(s.info.author, "mortonplan tests");
  EXPECT_EQ(s.info.affiliation, "none");
  EXPECT_EQ(s.info.source, "hand-written");
  EXPECT_EQ(s.info.date, "2020-01-01");
  EXPECT_EQ(s.info.tags, "highway critical");
  EXPECT_EQ(s.dt, 0.1);
  EXPECT_FALSE(s.bounds.has_value());
  EXPECT_EQ(s.source_file, fixture("io_minimal_2020a.xml").string());

  ASSERT_EQ(s.lanelets.size(), 2u);
  EXPECT_EQ(s.lanelets[0].id, 10);
  EXPECT_EQ(s.lanelets[0].left_bound, (std::vector<Vec2>{{0, 4}, {50, 4}}));
  EXPECT_EQ(s.lanelets[0].right_bound, (std::vector<Vec2>{{0, 0}, {50, 0}}));
  EXPECT_EQ(s.lanelets[0].successors, (std::vector<std::int64_t>{11}));
  EXPECT_TRUE(s.lanelets[0].predecessors.empty());
  EXPECT_EQ(s.lanelets[1].predecessors, (std::vector<std::int64_t>{10}));

  ASSERT_EQ(s.obstacles.size(), 3u);
  const Obstacle& st = by_id(s, 20);
  EXPECT_EQ(st.motion, ObstacleMotion::Static);
  EXPECT_EQ(st.type, "parkedVehicle");
  EXPECT_EQ(st.static_pose, (Pose{{30, 2}, 0.5}));
  ASSERT_EQ(st.shape.size(), 1u);
  EXPECT_EQ(std::get<Polygon>(st.shape[0]).vertices, (std::vector<Vec2>{{0, 0}, {2, 0}, {1, 1}}));

  const Obstacle& car = by_id(s, 21);
  EXPECT_EQ(car.motion, ObstacleMotion::Trajectory);
  EXPECT_EQ(car.type, "car");
  EXPECT_EQ(car.first_step, 0);
  EXPECT_EQ(car.last_step(), 2);
  ASSERT_EQ(car.shape.size(), 1u);
  EXPECT_EQ(std::get<Rectangle>(car.shape[0]), (Rectangle{4.5, 2.0, {0, 0}, 0.0}));
  EXPECT_EQ(car.poses, (std::vector<Pose>{{{1, 2}, 0.0}, {{2, 2}, 0.1}, {{3, 2}, 0.2}}));

  const Obstacle& ped = by_id(s, 22);
  EXPECT_EQ(ped.motion, ObstacleMotion::OccupancySet);
  EXPECT_EQ(ped.first_step, 0);
  ASSERT_EQ(ped.occupancies.size(), 3u);
  // Step 0: the body shape at the initial pose.
  EXPECT_EQ(ped.occupancies[0], (ShapeSet{Circle{0.5, {60, 3}}}));
  EXPECT_EQ(ped.occupancies[1], (ShapeSet{Circle{0.6, {60, 2.5}}}));
  EXPECT_EQ(ped.occupancies[2], (ShapeSet{Rectangle{2, 1, {60, 2}, 0.3}, Circle{0.5, {61, 2}}}));

  ASSERT_EQ(s.problems.size(), 1u);
  const PlanningProblem& p = s.problems[0];
  EXPECT_EQ(p.id, 30);
  EXPECT_EQ(p.initial, (StateXYT{5, 1, 0}));
  EXPECT_EQ(p.initial_velocity, 8.0);
  EXPECT_EQ(p.initial_orientation, 0.0);
  ASSERT_EQ(p.goals.size(), 2u);
  EXPECT_EQ(p.goals[0].time, (Interval{10, 20}));
  EXPECT_EQ(p.goals[0].lanelet_ids, (std::vector<std::int64_t>{11}));
  ASSERT_EQ(p.goals[0].position.size(), 1u);
  EXPECT_EQ(std::get<Polygon>(p.goals[0].position[0]), s.lanelets[1].polygon());
  EXPECT_EQ(p.goals[0].velocity, (Interval{0, 15}));
  EXPECT_FALSE(p.goals[0].orientation.has_value());
  EXPECT_EQ(p.goals[1].time, (Interval{5, 25}));
  EXPECT_EQ(p.goals[1].position, (ShapeSet{Rectangle{10, 4, {90, 2}, 0}}));
  EXPECT_EQ(p.goals[1].orientation, (Interval{-0.2, 0.2}));
  EXPECT_TRUE(p.goals[1].lanelet_ids.empty());
  // Goal membership through the core semantics.
  EXPECT_TRUE(p.goals[0].reached({75, 2, 15}));
  EXPECT_FALSE(p.goals[0].reached({75, 2, 25}));
  EXPECT_TRUE(p.goals[1].reached({94, 3.9, 25}));
}

TEST(Reader, Uncertain2018bFixtureIsConservative) {
  const Scenario s = read_commonroad(fixture("io_uncertain_2018b.xml"));
  EXPECT_EQ(s.info.version, "2018b");
  EXPECT_EQ(s.info.tags, "highway multi_lane");
  EXPECT_EQ(s.dt, 0.2);
  ASSERT_EQ(s.obstacles.size(), 4u);

  const Obstacle& st = by_id(s, 2);
  EXPECT_EQ(st.motion, ObstacleMotion::Static);
  EXPECT_EQ(st.static_pose, (Pose{{20, 1}, 0}));

  // Obstacle 3: region positions and an orientation interval -> a circle body.
  const Obstacle& o = by_id(s, 3);
  EXPECT_EQ(o.motion, ObstacleMotion::Trajectory);
  ASSERT_EQ(o.poses.size(), 3u);
  EXPECT_EQ(o.poses[0].position, (Vec2{10, 2}));
  EXPECT_EQ(o.poses[1].position, (Vec2{12, 2}));  // rectangle region centre
  EXPECT_EQ(o.poses[1].orientation, 0.0);         // interval midpoint
  EXPECT_EQ(o.poses[2].position, (Vec2{14, 2}));
  ASSERT_EQ(o.shape.size(), 1u);
  const Circle body = std::get<Circle>(o.shape[0]);
  EXPECT_EQ(body.center, (Vec2{0, 0}));
  // body half-diagonal sqrt(2^2 + 1^2) + largest region radius (circle 1.5 > rect half-diagonal 1.118).
  EXPECT_NEAR(body.radius, std::sqrt(5.0) + 1.5, 1e-12);
  // Every placement: original rectangle at any point of the step-1 region and any orientation in
  // [-0.1, 0.1] lies inside the conservative footprint.
  const ShapeSet fp1 = o.footprint_at(1.0);
  for (double px : {11.0, 12.0, 13.0})
    for (double py : {1.5, 2.0, 2.5})
      for (double th : {-0.1, 0.0, 0.1})
        for (Vec2 c : corners(Rectangle{4, 2, {0, 0}, 0}))
          EXPECT_TRUE(contains(fp1, to_world(Pose{{px, py}, th}, c))) << px << " " << py << " " << th;

  // Obstacle 4: dynamic without trajectory -> a trajectory of one pose.
  const Obstacle& b = by_id(s, 4);
  EXPECT_EQ(b.motion, ObstacleMotion::Trajectory);
  EXPECT_EQ(b.poses, (std::vector<Pose>{{{50, 2}, 3.14}}));
  EXPECT_EQ(b.first_step, 0);
  EXPECT_EQ(b.last_step(), 0);

  // Obstacle 5: an occupancy over the interval [1, 3] is repeated at steps 1, 2, 3; the closed
  // polygon ring is stored open.
  const Obstacle& occ = by_id(s, 5);
  EXPECT_EQ(occ.motion, ObstacleMotion::OccupancySet);
  ASSERT_EQ(occ.occupancies.size(), 5u);
  EXPECT_EQ(occ.occupancies[0], (ShapeSet{Rectangle{4, 2, {70, 2}, 0}}));
  for (int k = 1; k <= 3; ++k) EXPECT_EQ(occ.occupancies[k], (ShapeSet{Rectangle{6, 2, {72, 2}, 0}}));
  EXPECT_EQ(std::get<Polygon>(occ.occupancies[4][0]).vertices, (std::vector<Vec2>{{74, 0}, {80, 0}, {80, 4}, {74, 4}}));
  EXPECT_EQ(occ.last_step(), 4);

  ASSERT_EQ(s.problems.size(), 1u);
  EXPECT_EQ(s.problems[0].goals[0].position.size(), 2u);
}

TEST(Reader, AcceptsLenientNumbersAndWhitespace) {
  std::string xml = slurp(fixture("io_minimal_2020a.xml"));
  const auto replace = [&](const std::string& a, const std::string& b) {
    const auto pos = xml.find(a);
    ASSERT_NE(pos, std::string::npos) << a;
    xml.replace(pos, a.size(), b);
  };
  replace("<length>4.5</length>", "<length>\n  4.5e0 </length>");
  replace("<width>2</width>", "<width>+2</width>");
  replace("<x>30</x>", "<x>3.0E1</x>");
  const Scenario s = read_commonroad_string(xml, "lenient.xml");
  EXPECT_EQ(std::get<Rectangle>(by_id(s, 21).shape[0]).length, 4.5);
  EXPECT_EQ(std::get<Rectangle>(by_id(s, 21).shape[0]).width, 2.0);
  EXPECT_EQ(by_id(s, 20).static_pose.position.x, 30.0);
}

// A solution written for a scenario names it as the solution reader reads it back: the benchmark id
// without surrounding white space (found by fuzz_solution_trip: an id ending in a line feed).
TEST(Reader, TheBenchmarkIdIsReadWithoutSurroundingSpace) {
  std::string xml = slurp(fixture("io_minimal_2020a.xml"));
  const std::string id = "benchmarkID=\"ZAM_Test-1_1_T-1\"";
  xml.replace(xml.find(id), id.size(), "benchmarkID=\" ZAM_Test-1_1_T-1\n \"");
  const Scenario s = read_commonroad_string(xml, "spaced.xml");
  EXPECT_EQ(s.info.benchmark_id, "ZAM_Test-1_1_T-1");
  const SolutionFile back = read_solution_string(write_solution_string(s, 0, {s.problems[0].initial}), "sol.xml");
  EXPECT_EQ(back.benchmark_id, s.info.benchmark_id);
}

TEST(Reader, ToleratesUnneededElements) {
  std::string xml = slurp(fixture("io_minimal_2020a.xml"));
  const std::string extra =
      "  <trafficSign id=\"90\"><trafficSignElement><trafficSignID>274</trafficSignID>"
      "<additionalValue>30</additionalValue></trafficSignElement></trafficSign>\n"
      "  <trafficLight id=\"91\"><cycle><cycleElement><duration>5</duration><color>red</color></cycleElement>"
      "</cycle></trafficLight>\n"
      "  <intersection id=\"92\"><incoming id=\"93\"><incomingLanelet ref=\"10\"/></incoming></intersection>\n"
      "  <phantomObstacle id=\"94\"><occupancySet><occupancy><shape><circle><radius>1</radius></circle></shape>"
      "<time><exact>1</exact></time></occupancy></occupancySet></phantomObstacle>\n"
      "  <unknownFutureElement foo=\"bar\"><child/></unknownFutureElement>\n";
  xml.insert(xml.find("  <staticObstacle"), extra);
  const Scenario s = read_commonroad_string(xml, "extra.xml");
  EXPECT_EQ(s.obstacles.size(), 3u);  // phantom obstacles are ignored
}

TEST(Reader, EnvironmentObstacleIsStatic) {
  std::string xml = slurp(fixture("io_minimal_2020a.xml"));
  xml.insert(xml.find("  <planningProblem"),
             "  <environmentObstacle id=\"95\"><type>building</type><shape><rectangle><length>10</length>"
             "<width>10</width><center><x>50</x><y>50</y></center></rectangle></shape></environmentObstacle>\n");
  const Scenario s = read_commonroad_string(xml, "env.xml");
  const Obstacle& b = by_id(s, 95);
  EXPECT_EQ(b.motion, ObstacleMotion::Static);
  EXPECT_EQ(b.type, "building");
  EXPECT_EQ(b.static_pose, Pose{});
  EXPECT_TRUE(contains(b.footprint_at(3.0), Vec2{54, 54}));
}

TEST(Reader, MissingFileIsInputError) {
  EXPECT_THROWS_MESSAGE(read_commonroad("/nonexistent/dir/none.xml"), InputError,
                        "/nonexistent/dir/none.xml:0: file: cannot be opened");
  EXPECT_THROW(read_commonroad(MORTONPLAN_FIXTURES), InputError);  // a directory
}

// ---- real CommonRoad data -------------------------------------------------------------------

class RealScenario : public ::testing::TestWithParam<std::string> {};

void check_sane(const Scenario& s) {
  EXPECT_GT(s.dt, 0.0);
  EXPECT_FALSE(s.info.benchmark_id.empty());
  EXPECT_FALSE(s.lanelets.empty());
  ASSERT_FALSE(s.problems.empty());
  for (const Lanelet& l : s.lanelets) {
    EXPECT_GE(l.left_bound.size(), 2u);
    EXPECT_GE(l.right_bound.size(), 2u);
  }
  for (const Obstacle& o : s.obstacles) {
    if (o.motion == ObstacleMotion::Static) {
      EXPECT_FALSE(o.shape.empty());
    } else if (o.motion == ObstacleMotion::Trajectory) {
      EXPECT_FALSE(o.shape.empty());
      EXPECT_FALSE(o.poses.empty());
    } else {
      EXPECT_GE(o.occupancies.size(), 2u);
    }
    EXPECT_GE(o.first_step, 0);
  }
  for (const PlanningProblem& p : s.problems) {
    EXPECT_FALSE(p.goals.empty());
    for (const GoalState& g : p.goals) EXPECT_LE(g.time.lo, g.time.hi);
  }
}

TEST(RealData, EveryScenarioLoads) {
  // Every *.xml under shared/data/commonroad/scenarios, whatever the subfolder.
  const auto files = test::shared_scenarios("");
  if (files.empty()) GTEST_SKIP() << "no shared CommonRoad data at " << MORTONPLAN_SHARED_DATA;
  int n2020 = 0, n2018 = 0;
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    Scenario s;
    ASSERT_NO_THROW(s = read_commonroad(f));
    EXPECT_TRUE(s.info.version == "2020a" || s.info.version == "2018b") << s.info.version;
    (s.info.version == "2020a" ? n2020 : n2018)++;
    EXPECT_EQ(s.info.benchmark_id, f.stem().string());
    check_sane(s);
  }
  EXPECT_EQ(static_cast<std::size_t>(n2020), test::shared_scenarios("2020a").size());
  EXPECT_EQ(static_cast<std::size_t>(n2018), test::shared_scenarios("2018b").size());
}

// Every shared scenario with its version label swapped (2020a <-> 2018b) is refused: a 2018b file read
// as 2020a once had no obstacles (39 -> 0 on US101) and validated paths through them.
TEST(RealData, AScenarioWhoseLabelDisagreesWithItsContentIsRefused) {
  const auto files = test::shared_scenarios("");
  if (files.empty()) GTEST_SKIP() << "no shared CommonRoad data at " << MORTONPLAN_SHARED_DATA;
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    std::string xml = slurp(f);
    const bool is_2020a = xml.find("commonRoadVersion=\"2020a\"") != std::string::npos;
    const std::string from = is_2020a ? "commonRoadVersion=\"2020a\"" : "commonRoadVersion=\"2018b\"";
    const std::string to = is_2020a ? "commonRoadVersion=\"2018b\"" : "commonRoadVersion=\"2020a\"";
    const std::size_t at = xml.find(from);
    ASSERT_NE(at, std::string::npos);
    xml.replace(at, from.size(), to);
    EXPECT_THROWS_MESSAGE(read_commonroad_string(xml, "swapped.xml"), InputError,
                          std::string("element in a file labelled ") + to + ": the label does not match the content");
  }
}

TEST(RealData, KnownContents) {
  const auto dir = test::shared_commonroad() / "scenarios";
  if (!std::filesystem::exists(dir / "2020a" / "USA_US101-1_1_S-1.xml")) GTEST_SKIP() << "no shared data";
  {
    const Scenario s = read_commonroad(dir / "2020a" / "USA_US101-1_1_S-1.xml");
    EXPECT_EQ(s.lanelets.size(), 6u);
    ASSERT_EQ(s.obstacles.size(), 2u);
    for (const Obstacle& o : s.obstacles) {
      EXPECT_EQ(o.motion, ObstacleMotion::OccupancySet);
      EXPECT_EQ(o.occupancies.size(), 11u);  // initial step + 10 occupancies
    }
    EXPECT_FALSE(s.problems[0].goals[0].lanelet_ids.empty());
  }
  if (std::filesystem::exists(dir / "2020a" / "DEU_Muc-2_1_T-1.xml")) {
    const Scenario s = read_commonroad(dir / "2020a" / "DEU_Muc-2_1_T-1.xml");
    EXPECT_EQ(std::count_if(s.obstacles.begin(), s.obstacles.end(),
                            [](const Obstacle& o) { return o.motion == ObstacleMotion::Static; }),
              1);
  }
  if (std::filesystem::exists(dir / "2018b" / "USA_US101-20_1_T-1.xml")) {
    const Scenario a = read_commonroad(dir / "2018b" / "USA_US101-20_1_T-1.xml");
    EXPECT_EQ(a.obstacles.size(), 39u);
    EXPECT_EQ(a.lanelets.size(), 12u);
    EXPECT_EQ(a.info.tags, "highway multi_lane no_oncoming_traffic parallel_lanes slip_road lane_change comfort");
  }
}

// ---- bad inputs -----------------------------------------------------------------------------

struct BadCase {
  const char* name;
  const char* find;             ///< text of the fixture to replace (first occurrence)
  const char* replace;          ///< replacement
  const char* expected;         ///< substring of the message
  const char* anchor;           ///< text in the mutated XML whose line must be the reported line ("" = no check)
  const char* find2 = nullptr;  ///< optional second replacement (to keep the XML well-formed)
  const char* replace2 = nullptr;
  const char* base = "io_minimal_2020a.xml";  ///< the fixture mutated
};

constexpr const char* kTraffic = "io_traffic_2020a.xml";
constexpr const char* k2018b = "io_uncertain_2018b.xml";

// Mutations of io_minimal_2020a.xml. docs/bad-inputs-io.md is generated from this table
// (MORTONPLAN_BAD_INPUTS_MD=<file> ./test_io --gtest_filter=BadInputs.*).
const BadCase kBadCases[] = {
    {"malformed XML (unclosed root)", "</commonRoad>", "", "document: malformed XML", ""},
    {"mismatched tag", "<width>2</width>", "<width>2</wdth>", "malformed XML: Start-end tags mismatch", ""},
    {"text before the root element", "<commonRoad commonRoadVersion", "garbage<commonRoad commonRoadVersion",
     "document: malformed XML: text outside the root element", ""},
    {"text after the root element", "</commonRoad>", "</commonRoad>\ntrailing words", "text outside the root element",
     ""},
    {"two root elements", "</commonRoad>", "</commonRoad><commonRoad/>", "malformed XML: more than one root element",
     ""},
    {"empty document", "<commonRoad commonRoadVersion", "<!--<commonRoad commonRoadVersion", "malformed XML", "",
     "</commonRoad>", "</commonRoad>-->"},
    {"wrong root element", "<commonRoad commonRoadVersion", "<commonroad commonRoadVersion",
     "expected the root element <commonRoad>", "", "</commonRoad>", "</commonroad>"},
    {"missing commonRoadVersion", "commonRoadVersion=\"2020a\" ", "",
     "commonRoad: missing attribute commonRoadVersion (expected 2020a or 2018b)", "<commonRoad "},
    {"unknown commonRoadVersion", "commonRoadVersion=\"2020a\"", "commonRoadVersion=\"2017a\"",
     "commonRoadVersion=\"2017a\": expected 2020a or 2018b", "<commonRoad "},
    // A label that disagrees with the content once read a scenario without its obstacles.
    {"2020a content labelled 2018b", "commonRoadVersion=\"2020a\"", "commonRoadVersion=\"2018b\" tags=\"\"",
     "location: a CommonRoad 2020a element in a file labelled commonRoadVersion=\"2018b\": the label does not match "
     "the content",
     "<location>"},
    {"2018b content labelled 2020a", "commonRoadVersion=\"2018b\"", "commonRoadVersion=\"2020a\"",
     "obstacle[id=2]: a CommonRoad 2018b element in a file labelled commonRoadVersion=\"2020a\"", "<obstacle id=\"2\">",
     nullptr, nullptr, k2018b},
    {"2018b speed limit in a 2020a lanelet", "<laneletType>highway</laneletType>",
     "<laneletType>highway</laneletType><speedLimit>10</speedLimit>",
     "lanelet[id=10]/speedLimit: a CommonRoad 2018b element in a file labelled commonRoadVersion=\"2020a\"", ""},
    // What XML forbids and pugixml reads anyway.
    {"invalid UTF-8", "author=\"mortonplan tests\"", "author=\"mortonplan \xFF tests\"",
     "document: malformed XML: invalid UTF-8 (byte 0xff)", "author="},
    {"overlong UTF-8", "author=\"mortonplan tests\"", "author=\"\xC0\xAF\"", "invalid UTF-8 (byte 0xc0)", ""},
    {"control character", "<width>2</width>", "<width>2\x01</width>", "character U+0001, which XML 1.0 does not allow",
     "<width>2\x01"},
    {"undefined entity", "<type>car</type>", "<type>&car;</type>", "entity &car; (only &lt; &gt; &amp; &apos; &quot;",
     "<type>&car;"},
    {"external entity", "<commonRoad commonRoadVersion",
     "<!DOCTYPE commonRoad [<!ENTITY e SYSTEM \"file:///etc/passwd\">]>\n<commonRoad commonRoadVersion",
     "entity &e; (only", "", "author=\"mortonplan tests\"", "author=\"&e;\""},
    {"bad character reference", "<type>car</type>", "<type>&#xZZ;</type>",
     "character reference &#xZZ; to no XML character", "<type>&#xZZ;"},
    {"character reference to NUL", "<type>car</type>", "<type>&#0;</type>",
     "character reference &#0; to no XML character", ""},
    {"bare ampersand", "<type>car</type>", "<type>car & truck</type>", "'&' that begins no reference", ""},
    {"'<' in an attribute value", "author=\"mortonplan tests\"", "author=\"a<b\"",
     "malformed XML: '<' in an attribute value (write &lt;)", "author="},
    {"misplaced XML declaration", "<commonRoad commonRoadVersion",
     "<!-- x -->\n<?xml version=\"1.0\"?>\n<commonRoad commonRoadVersion",
     "malformed XML: an XML declaration (<?xml ...?>) that is not at the very start of the document",
     "<?xml version=\"1.0\"?>\n<commonRoad"},
    {"missing benchmarkID", "benchmarkID=\"ZAM_Test-1_1_T-1\" ", "", "missing attribute benchmarkID", ""},
    {"missing timeStepSize", " timeStepSize=\"0.1\"", "", "missing attribute timeStepSize", ""},
    {"non-numeric timeStepSize", "timeStepSize=\"0.1\"", "timeStepSize=\"fast\"",
     "timeStepSize=\"fast\": expected a positive finite number", ""},
    {"zero timeStepSize", "timeStepSize=\"0.1\"", "timeStepSize=\"0\"", "expected a positive finite number", ""},
    {"lanelet bound with 1 point", "      <point><x>50</x><y>4</y></point>\n    </leftBound>", "    </leftBound>",
     "lanelet[id=10]/leftBound: expected at least 2 <point>s, found 1", "<leftBound>"},
    {"lanelet whose bounds cross", "<point><x>50</x><y>4</y></point>\n    </leftBound>",
     "<point><x>50</x><y>-2</y></point>\n    </leftBound>",
     "lanelet[id=10]/leftBound: crosses <rightBound> (its segment 0 and the right bound's segment 0 cross at "
     "(33.3333333, 0)): not a lanelet",
     "<leftBound>"},
    {"lanelet without rightBound", "<rightBound>\n      <point><x>0</x>", "<rightBoundX>\n      <point><x>0</x>",
     "lanelet[id=10]/rightBound: missing", "", "</rightBound>", "</rightBoundX>"},
    {"dangling successor ref", "<successor ref=\"11\"/>", "<successor ref=\"12\"/>",
     "lanelet[id=10]/successor: ref=12: no lanelet with that id", "<successor ref=\"12\"/>"},
    {"non-integer lanelet id", "<lanelet id=\"10\">", "<lanelet id=\"ten\">", "id=\"ten\": expected a positive integer",
     ""},
    {"zero obstacle id", "<staticObstacle id=\"20\">", "<staticObstacle id=\"0\">",
     "staticObstacle[id=0]: id=\"0\": expected a positive integer", "<staticObstacle id=\"0\">"},
    {"negative lanelet id", "<lanelet id=\"11\">", "<lanelet id=\"-11\">",
     "lanelet[id=-11]: id=\"-11\": expected a positive integer", "<lanelet id=\"-11\">"},
    {"two obstacles with one id", "<dynamicObstacle id=\"22\">", "<dynamicObstacle id=\"21\">",
     "dynamicObstacle[id=21]: id 21 is already the id of dynamicObstacle[id=21] (ids must be unique)", ""},
    {"obstacle reusing a lanelet id", "<staticObstacle id=\"20\">", "<staticObstacle id=\"10\">",
     "staticObstacle[id=10]: id 10 is already the id of lanelet[id=10] (ids must be unique)",
     "<staticObstacle id=\"10\">"},
    {"planning problem reusing an obstacle id", "<planningProblem id=\"30\">", "<planningProblem id=\"22\">",
     "planningProblem[id=22]: id 22 is already the id of dynamicObstacle[id=22] (ids must be unique)",
     "<planningProblem id=\"22\">"},
    {"missing point x", "<point><x>1</x><y>2</y></point>", "<point><y>2</y></point>",
     "dynamicObstacle[id=21]/initialState/position/point/x: missing; expected a number", "<point><y>2</y>"},
    {"non-numeric orientation", "<exact>0.1</exact>", "<exact>abc</exact>",
     "dynamicObstacle[id=21]/trajectory/state[1]/orientation/exact: expected a finite number, found \"abc\"",
     "<exact>abc</exact>"},
    {"empty number", "<exact>0.2</exact>", "<exact></exact>",
     "dynamicObstacle[id=21]/trajectory/state[2]/orientation/exact: expected a finite number, found \"\"", ""},
    {"NaN length", "<length>4.5</length>", "<length>nan</length>",
     "dynamicObstacle[id=21]/shape/rectangle/length: expected a finite number, found \"nan\"", "<length>nan"},
    {"obstacle id beyond 64 bits", "<staticObstacle id=\"20\">", "<staticObstacle id=\"99999999999999999999\">",
     "id=\"99999999999999999999\" is out of range (an integer here lies in [-9223372036854775808, "
     "9223372036854775807])",
     "<staticObstacle id=\"99999999999999999999\">"},
    {"overflowing length", "<length>4.5</length>", "<length>1e400</length>",
     "dynamicObstacle[id=21]/shape/rectangle/length: \"1e400\" is out of range (a double's magnitude is at most "
     "1.79769e+308)",
     "<length>1e400"},
    {"underflowing orientation", "<exact>0.1</exact>", "<exact> 1e-400 </exact>",
     "dynamicObstacle[id=21]/trajectory/state[1]/orientation/exact: \"1e-400\" underflows (a nonzero double's "
     "magnitude is at least 4.9e-324; write 0 if 0 is meant)",
     "<exact> 1e-400"},
    {"infinite radius", "<radius>0.5</radius>", "<radius>inf</radius>", "expected a finite number, found \"inf\"", ""},
    {"huge value (out of double range)", "<x>60</x><y>3</y>", "<x>1e999</x><y>3</y>",
     "point/x: \"1e999\" is out of range (a double's magnitude is at most 1.79769e+308)", ""},
    {"trailing junk in number", "<x>2</x><y>2</y>", "<x>2m</x><y>2</y>", "expected a finite number, found \"2m\"", ""},
    {"negative length", "<length>4.5</length>", "<length>-4.5</length>",
     "dynamicObstacle[id=21]/shape/rectangle/length: expected a positive number, found \"-4.5\"", ""},
    {"zero radius", "<radius>0.5</radius>", "<radius>0</radius>",
     "dynamicObstacle[id=22]/shape/circle/radius: expected a positive number", ""},
    {"zero width", "<width>1</width>", "<width>0.0</width>", "expected a positive number, found \"0.0\"", ""},
    {"polygon with 2 points", "        <point><x>1</x><y>1</y></point>\n", "",
     "staticObstacle[id=20]/shape/polygon: expected a polygon of at least 3 distinct <point>s, found 2", ""},
    {"unknown shape element", "<circle><radius>0.5</radius></circle>", "<ellipse><a>1</a></ellipse>",
     "dynamicObstacle[id=22]/shape/ellipse: unexpected element; expected <rectangle>, <circle> or <polygon>", ""},
    {"empty shape", "<rectangle><length>4.5</length><width>2</width></rectangle>", "",
     "dynamicObstacle[id=21]/shape: expected at least one <rectangle>, <circle> or <polygon>", ""},
    {"missing obstacle shape",
     "<shape>\n      <rectangle><length>4.5</length><width>2</width></rectangle>\n    </shape>", "",
     "dynamicObstacle[id=21]/shape: missing", ""},
    {"missing obstacle id", "<dynamicObstacle id=\"21\">", "<dynamicObstacle>", "missing attribute id",
     "<dynamicObstacle>"},
    {"missing obstacle type", "<type>car</type>", "", "dynamicObstacle[id=21]/type: missing", ""},
    {"missing state orientation", "<orientation><exact>0.1</exact></orientation>", "",
     "dynamicObstacle[id=21]/trajectory/state[1]/orientation: missing", ""},
    {"orientation without exact or interval", "<orientation><exact>0.1</exact></orientation>",
     "<orientation></orientation>", "expected <exact> or <intervalStart> and <intervalEnd>", ""},
    {"interval without end", "<orientation><exact>0.1</exact></orientation>",
     "<orientation><intervalStart>0</intervalStart></orientation>", "orientation/intervalEnd: missing", ""},
    {"missing state time", "<time><exact>1</exact></time>\n      </state>", "</state>",
     "dynamicObstacle[id=21]/trajectory/state[1]/time: missing", ""},
    {"time step skipped", "<time><exact>2</exact></time>\n      </state>", "<time><exact>3</exact></time>\n</state>",
     "dynamicObstacle[id=21]/trajectory/state[2]/time: expected time 2 (one step after the previous state), found 3",
     "<exact>3</exact>"},
    {"trajectory repeats the initial time", "<time><exact>1</exact></time>\n      </state>",
     "<time><exact>0</exact></time>\n      </state>", "state[1]/time: expected time 1", ""},
    {"non-integer time", "<time><exact>1</exact></time>\n      </state>", "<time><exact>1.5</exact></time></state>",
     "state[1]/time/exact: expected an integer, found \"1.5\"", ""},
    {"trajectory state with time interval", "<time><exact>1</exact></time>\n      </state>",
     "<time><intervalStart>1</intervalStart><intervalEnd>2</intervalEnd></time></state>",
     "state[1]/time: expected an exact time (<exact>); time intervals are only supported in occupancy sets", ""},
    {"negative initial time", "<time><exact>0</exact></time>\n      <velocity>",
     "<time><exact>-1</exact></time><velocity>",
     "dynamicObstacle[id=21]/initialState/time/exact: expected a time step >= 0", ""},
    {"empty trajectory", "<trajectory>", "<trajectory/><oldTrajectory>",
     "dynamicObstacle[id=21]/trajectory: expected at least one <state>", "", "</trajectory>", "</oldTrajectory>"},
    {"occupancy time skipped", "<time><exact>2</exact></time>\n      </occupancy>",
     "<time><exact>5</exact></time></occupancy>",
     "dynamicObstacle[id=22]/occupancySet/occupancy[2]/time: expected time 2", ""},
    {"occupancy interval reversed", "<time><exact>1</exact></time>\n      </occupancy>",
     "<time><intervalStart>2</intervalStart><intervalEnd>1</intervalEnd></time></occupancy>",
     "occupancy[1]/time: interval start 2 > end 1", ""},
    // Refused before any copy is made (a 1-KB file once took 3 s and gigabytes to be refused).
    {"occupancy interval too long", "<time><exact>1</exact></time>\n      </occupancy>",
     "<time><intervalStart>1</intervalStart><intervalEnd>1000000000</intervalEnd></time></occupancy>",
     "occupancy[1]/time: occupancy set too long", ""},
    {"position without point or region", "<position><point><x>2</x><y>2</y></point></position>", "<position/>",
     "state[1]/position: expected <point>, <rectangle>, <circle>, <polygon> or <lanelet>", ""},
    {"state position with dangling lanelet", "<position><point><x>2</x><y>2</y></point></position>",
     "<position><lanelet ref=\"77\"/></position>", "state[1]/position/lanelet: ref=77: no lanelet with that id", ""},
    {"planning problem initial position is a region", "<position><point><x>5</x><y>1</y></point></position>",
     "<position><circle><radius>1</radius></circle></position>",
     "planningProblem[id=30]/initialState/position: expected an exact <point>: planning-problem initial states must be "
     "exact",
     ""},
    {"planning problem velocity interval", "<velocity><exact>8</exact></velocity>",
     "<velocity><intervalStart>7</intervalStart><intervalEnd>9</intervalEnd></velocity>",
     "planningProblem[id=30]/initialState/velocity: expected an exact value", ""},
    {"planning problem time interval", "<time><exact>0</exact></time>\n    </initialState>\n    <goalState>",
     "<time><intervalStart>0</intervalStart><intervalEnd>1</intervalEnd></time></initialState><goalState>",
     "planningProblem[id=30]/initialState/time: expected an exact time", ""},
    {"planning problem without initial state", "<initialState>\n      <position><point><x>5</x>",
     "<initialStateX>\n      <position><point><x>5</x>", "planningProblem[id=30]/initialState: missing", "",
     "</initialState>\n    <goalState>", "</initialStateX>\n    <goalState>"},
    {"planning problem without goal", "<goalState>", "<goalStateX>", "", ""},  // filled below: all goals renamed
    {"goal time interval start > end", "<intervalStart>10</intervalStart>", "<intervalStart>30</intervalStart>",
     "planningProblem[id=30]/goalState[1]/time: interval start 30 > end 20", "<intervalStart>30"},
    {"goal without time", "<time><intervalStart>10</intervalStart><intervalEnd>20</intervalEnd></time>", "",
     "planningProblem[id=30]/goalState[1]/time: missing", ""},
    {"non-integer goal time", "<intervalEnd>20</intervalEnd>", "<intervalEnd>20.5</intervalEnd>",
     "goalState[1]/time/intervalEnd: expected an integer, found \"20.5\"", ""},
    {"dangling goal lanelet ref", "<lanelet ref=\"11\"/>", "<lanelet ref=\"99\"/>",
     "planningProblem[id=30]/goalState[1]/position/lanelet: ref=99: no lanelet with that id", "<lanelet ref=\"99\"/>"},
    {"goal point beside a lanelet", "<position><lanelet ref=\"11\"/></position>",
     "<position><lanelet ref=\"11\"/><point><x>1</x><y>1</y></point></position>",
     "goalState[1]/position/point: a goal <point> must be the only element of its <position>", ""},
    {"goal position element unknown", "<position><lanelet ref=\"11\"/></position>", "<position><ellipse/></position>",
     "goalState[1]/position/ellipse: unexpected element; expected <point>, <rectangle>, <circle>, <polygon> or "
     "<lanelet>",
     ""},
    {"empty goal position", "<position><lanelet ref=\"11\"/></position>", "<position></position>",
     "goalState[1]/position: expected <point>, <rectangle>, <circle>, <polygon> or <lanelet>", ""},
    // Traffic signs, lights and lane relations (io_traffic_2020a.xml).
    {"unknown light colour", "<color>yellow</color>", "<color>amber</color>",
     "trafficLight[id=31]/cycle/cycleElement[2]/color: \"amber\": expected red, redYellow, green, yellow or inactive",
     "<color>amber</color>", nullptr, nullptr, kTraffic},
    {"light phase of zero steps", "<duration>5</duration>", "<duration>0</duration>",
     "cycleElement[2]/duration: expected a duration in [1, 10^12] time steps, found \"0\"", "<duration>0</duration>",
     nullptr, nullptr, kTraffic},
    {"light without phases",
     "<cycleElement><duration>20</duration><color>green</color></cycleElement>\n      "
     "<cycleElement><duration>5</duration><color>yellow</color></cycleElement>\n      "
     "<cycleElement><duration>30</duration><color>red</color></cycleElement>",
     "", "trafficLight[id=31]/cycle/cycleElement: missing; expected at least one <cycleElement>", "", nullptr, nullptr,
     kTraffic},
    {"negative light offset", "<timeOffset>7</timeOffset>", "<timeOffset>-7</timeOffset>",
     "cycle/timeOffset: expected a time offset in [0, 10^12] time steps, found \"-7\"", "<timeOffset>-7</timeOffset>",
     nullptr, nullptr, kTraffic},
    {"light direction unknown", "<direction>all</direction>", "<direction>up</direction>",
     "trafficLight[id=31]/direction: \"up\": expected right, straight, left", "", nullptr, nullptr, kTraffic},
    {"light active not a boolean", "<active>true</active>", "<active>yes</active>",
     "trafficLight[id=31]/active: expected true or false, found \"yes\"", "", nullptr, nullptr, kTraffic},
    {"speed limit not a number", "<additionalValue>13.8889</additionalValue>",
     "<additionalValue>fast</additionalValue>", "trafficSignElement/additionalValue: expected a finite number",
     "<additionalValue>fast</additionalValue>", nullptr, nullptr, kTraffic},
    {"speed limit not positive", "<additionalValue>13.8889</additionalValue>", "<additionalValue>0</additionalValue>",
     "expected a positive speed limit [m/s], found \"0\"", "", nullptr, nullptr, kTraffic},
    {"speed limit without value", "<additionalValue>13.8889</additionalValue>", "",
     "trafficSign[id=30]/trafficSignElement/additionalValue: missing; expected the speed limit [m/s] of sign 274", "",
     nullptr, nullptr, kTraffic},
    {"sign without elements",
     "<trafficSignElement>\n      <trafficSignID>274</trafficSignID>\n      "
     "<additionalValue>13.8889</additionalValue>\n    </trafficSignElement>",
     "", "trafficSign[id=30]/trafficSignElement: missing; expected at least one <trafficSignElement>", "", nullptr,
     nullptr, kTraffic},
    {"dangling traffic sign ref", "<trafficSignRef ref=\"30\"/>", "<trafficSignRef ref=\"99\"/>",
     "lanelet[id=10]/trafficSignRef: ref=99: no traffic sign with that id", "<trafficSignRef ref=\"99\"/>", nullptr,
     nullptr, kTraffic},
    {"dangling traffic light ref on a stop line", "<trafficLightRef ref=\"31\"/>", "<trafficLightRef ref=\"77\"/>",
     "lanelet[id=10]/stopLine/trafficLightRef: ref=77: no traffic light with that id", "", nullptr, nullptr, kTraffic},
    {"traffic light ref naming a sign",
     "<laneletType>urban</laneletType>\n    <trafficSignRef ref=\"30\"/>\n    "
     "<trafficLightRef ref=\"31\"/>",
     "<laneletType>urban</laneletType>\n    <trafficSignRef ref=\"30\"/>\n    <trafficLightRef ref=\"30\"/>",
     "lanelet[id=10]/trafficLightRef: ref=30: no traffic light with that id", "", nullptr, nullptr, kTraffic},
    {"stop line of one point", "<point><x>90</x><y>0</y></point>\n      <point><x>90</x><y>4</y></point>",
     "<point><x>90</x><y>0</y></point>", "lanelet[id=10]/stopLine: expected 0 or 2 <point>s (the line's ends), found 1",
     "", nullptr, nullptr, kTraffic},
    {"stop line of one repeated point", "<point><x>90</x><y>4</y></point>\n      <lineMarking>",
     "<point><x>90</x><y>0</y></point>\n      <lineMarking>", "stopLine: its two <point>s are the same point", "",
     nullptr, nullptr, kTraffic},
    {"driving direction unknown", "drivingDir=\"same\"", "drivingDir=\"forward\"",
     "lanelet[id=10]/adjacentLeft: drivingDir=\"forward\": expected same or opposite", "", nullptr, nullptr, kTraffic},
    {"driving direction missing", "<adjacentLeft ref=\"11\" drivingDir=\"same\"/>", "<adjacentLeft ref=\"11\"/>",
     "lanelet[id=10]/adjacentLeft: missing attribute drivingDir", "", nullptr, nullptr, kTraffic},
    {"two left neighbours", "<adjacentLeft ref=\"11\" drivingDir=\"same\"/>",
     "<adjacentLeft ref=\"11\" drivingDir=\"same\"/><adjacentLeft ref=\"12\" drivingDir=\"same\"/>",
     "lanelet[id=10]/adjacentLeft[2]: a second <adjacentLeft>: at most one is allowed", "", nullptr, nullptr, kTraffic},
    {"sign id reused by a light", "<trafficLight id=\"31\">", "<trafficLight id=\"30\">",
     "trafficLight[id=30]: id 30 is already the id of trafficSign[id=30]", "", nullptr, nullptr, kTraffic},
};

std::string mutate(std::string xml, const BadCase& c) {
  if (std::string(c.name) == "planning problem without goal") {
    for (std::size_t pos; (pos = xml.find("<goalState>")) != std::string::npos;) xml.replace(pos, 11, "<goalStateX>");
    for (std::size_t pos; (pos = xml.find("</goalState>")) != std::string::npos;) xml.replace(pos, 12, "</goalStateX>");
    return xml;
  }
  const std::size_t pos = xml.find(c.find);
  if (pos == std::string::npos) throw std::runtime_error(std::string("fixture lacks: ") + c.find);
  xml.replace(pos, std::strlen(c.find), c.replace);
  if (c.find2 != nullptr) {
    const std::size_t pos2 = xml.find(c.find2);
    if (pos2 == std::string::npos) throw std::runtime_error(std::string("fixture lacks: ") + c.find2);
    xml.replace(pos2, std::strlen(c.find2), c.replace2);
  }
  return xml;
}

int line_of(const std::string& xml, const std::string& anchor) {
  const std::size_t pos = xml.find(anchor);
  if (pos == std::string::npos) return -1;
  return 1 + static_cast<int>(std::count(xml.begin(), xml.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

std::string escape_md(std::string s) {
  std::string out;
  for (char c : s) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n')
      out += "\\n";
    else if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x80) {
      char b[8];  // a byte of a bad-input case as \xNN: the table stays UTF-8 text
      std::snprintf(b, sizeof b, "\\x%02X", static_cast<unsigned char>(c));
      out += b;
    } else
      out += c;
  }
  return out;
}

TEST(BadInputs, EachIsRejectedWithALocatedOneLineMessage) {
  std::string table;
  for (const BadCase& c : kBadCases) {
    SCOPED_TRACE(c.name);
    const std::string base = slurp(fixture(c.base));
    ASSERT_NO_THROW(read_commonroad_string(base, "base.xml"));
    const std::string xml = mutate(base, c);
    std::string msg;
    try {
      read_commonroad_string(xml, "bad.xml");
    } catch (const InputError& e) {
      msg = e.what();
    }
    ASSERT_FALSE(msg.empty()) << "accepted: " << c.name;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    EXPECT_EQ(msg.rfind("bad.xml:", 0), 0u) << msg;
    const std::string expected = std::string(c.name) == "planning problem without goal"
                                     ? "planningProblem[id=30]/goalState: missing; expected at least one <goalState>"
                                     : c.expected;
    EXPECT_NE(msg.find(expected), std::string::npos) << "message: " << msg << "\nexpected: " << expected;
    // "bad.xml:LINE: ..." with LINE >= 1.
    const int line = std::atoi(msg.c_str() + 8);
    EXPECT_GE(line, 1) << msg;
    if (*c.anchor) {
      EXPECT_EQ(line, line_of(xml, c.anchor)) << msg;
    }
    const auto replacement = [](const char* r) { return *r ? std::string("`") + r + "`" : std::string("(removed)"); };
    std::string input = std::string("`") + c.find + "` -> " + replacement(c.replace);
    if (c.find2 != nullptr) input += std::string(" and `") + c.find2 + "` -> " + replacement(c.replace2);
    if (std::string(c.name) == "planning problem without goal") input = "every `<goalState>` renamed";
    if (std::string(c.base) != "io_minimal_2020a.xml") input = std::string("(") + c.base + ") " + input;
    table += "| " + escape_md(c.name) + " | " + escape_md(input) + " | `" + escape_md(msg) + "` |\n";
  }
  if (const char* md = std::getenv("MORTONPLAN_BAD_INPUTS_MD")) {
    std::ofstream out(md);
    out << table;
  }
}

TEST(BadInputs, Uncertain2018bIsAcceptedButBadRoleIsNot) {
  std::string xml = slurp(fixture("io_uncertain_2018b.xml"));
  ASSERT_NO_THROW(read_commonroad_string(xml, "u.xml"));
  xml.replace(xml.find("<role>static</role>"), 19, "<role>parked</role>");
  EXPECT_THROWS_MESSAGE(read_commonroad_string(xml, "u.xml"), InputError,
                        "obstacle[id=2]/role: role \"parked\": expected static or dynamic");
}

// Found by fuzz_commonroad: a carriage return inside a number was quoted as it was (only line
// feeds were replaced), making the message two lines.
TEST(BadInputs, ControlCharactersInAQuotedValueStayOneLine) {
  std::string xml = slurp(fixture("io_minimal_2020a.xml"));
  const std::size_t at = xml.find("<width>");
  ASSERT_NE(at, std::string::npos);
  xml.insert(at + 7, "1\r");  // <width>1\r2</width>
  EXPECT_THROWS_MESSAGE(read_commonroad_string(xml, "cr.xml"), InputError,
                        testing::AllOf(testing::StartsWith("cr.xml:"), testing::HasSubstr("expected a finite number")));
}

TEST(BadInputs, EveryTruncationIsRejectedOrConsistent) {
  // Cutting the fixture anywhere must give InputError (never a crash or another exception type).
  const std::string base = slurp(fixture("io_minimal_2020a.xml"));
  for (std::size_t n = 0; n < base.size(); n += 7) {
    EXPECT_THROW(read_commonroad_string(base.substr(0, n), "cut.xml"), InputError) << n;
  }
}

/// The 2020a fixture with the first `from` replaced by `to` (the test fails when `from` is absent).
std::string minimal_with(const std::string& from, const std::string& to) {
  std::string xml = slurp(fixture("io_minimal_2020a.xml"));
  const auto at = xml.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) xml.replace(at, from.size(), to);
  return xml;
}

TEST(Reader, GoalPointIsARegionOfZeroAreaAndWritesBackAsAPoint) {
  const std::string xml = minimal_with("<position><lanelet ref=\"11\"/></position>",
                                       "<position>\n <point><x> 88.25 </x><y>1.5</y></point> </position>");
  const Scenario s = read_commonroad_string(xml, "point-goal.xml");
  const GoalState& g = s.problems.at(0).goals.at(0);
  ASSERT_EQ(g.position.size(), 1u);
  EXPECT_TRUE(is_point(g.position[0]));
  EXPECT_EQ(center_of(g.position[0]), (Vec2{88.25, 1.5}));
  EXPECT_TRUE(g.lanelet_ids.empty());
  EXPECT_TRUE(g.reached({88.25, 1.5, 15.0}));
  EXPECT_FALSE(g.reached({88.25, std::nextafter(1.5, 2.0), 15.0}));
  // Written as a <point> and read back the same; two points become two goal states.
  const std::string written = write_commonroad_string(s);
  const auto g0 = written.find("<goalState>");
  ASSERT_NE(g0, std::string::npos);
  const std::string goal_xml = written.substr(g0, written.find("</goalState>", g0) - g0);
  EXPECT_NE(goal_xml.find("<point>"), std::string::npos) << goal_xml;
  EXPECT_EQ(goal_xml.find("<circle>"), std::string::npos) << goal_xml;
  EXPECT_EQ(read_commonroad_string(written, "again.xml").problems, s.problems);
  Scenario two = s;
  two.problems[0].goals[0].position.push_back(point_region({80.0, 2.0}));
  const Scenario back = read_commonroad_string(write_commonroad_string(two), "two.xml");
  ASSERT_EQ(back.problems[0].goals.size(), 3u);
  EXPECT_EQ(back.problems[0].goals[0].position, ShapeSet{point_region({88.25, 1.5})});
  EXPECT_EQ(back.problems[0].goals[1].position, ShapeSet{point_region({80.0, 2.0})});
}

// Found by fuzz_commonroad (long run): a ring closed twice (the first point repeated twice at the
// end) lost one copy per read, so writing it back changed the text a second time.
TEST(Reader, APolygonClosedTwiceReadsAsClosedOnceAndWritesBackTheSame) {
  const std::string xml = minimal_with("<point><x>1</x><y>1</y></point>\n      </polygon>",
                                       "<point><x>1</x><y>1</y></point><point><x>0</x><y>0</y></point><point><x>0</"
                                       "x><y>0</y></point>\n      </polygon>");
  const Scenario s = read_commonroad_string(xml, "closed-twice.xml");
  const auto& poly = std::get<Polygon>(by_id(s, 20).shape.at(0));
  EXPECT_EQ(poly.vertices, (std::vector<Vec2>{{0, 0}, {2, 0}, {1, 1}}));
  const std::string once = write_commonroad_string(s);
  EXPECT_EQ(write_commonroad_string(read_commonroad_string(once, "once.xml")), once);
}

TEST(Reader, BoundsThatOnlyTouchAreALanelet) {
  // A lane that ends in a point (its bounds share their last point) is legal CommonRoad.
  const std::string xml = minimal_with("<point><x>50</x><y>4</y></point>\n    </leftBound>",
                                       "<point><x>50</x><y>0</y></point>\n    </leftBound>");
  EXPECT_EQ(read_commonroad_string(xml, "taper.xml").lanelets.at(0).left_bound.back(), (Vec2{50, 0}));
}

// ---- traffic signs, lights and lane relations ------------------------------------------------

TEST(Reader, TrafficSignsLightsAndLaneRelations) {
  const Scenario s = read_commonroad(fixture("io_traffic_2020a.xml"));
  ASSERT_EQ(s.lanelets.size(), 3u);
  const Lanelet& a = s.lanelets[0];
  ASSERT_TRUE(a.adjacent_left.has_value());
  EXPECT_EQ(*a.adjacent_left, (AdjacentLanelet{11, true}));
  EXPECT_FALSE(a.adjacent_right.has_value());
  ASSERT_TRUE(a.stop_line.has_value());
  EXPECT_EQ(a.stop_line->points, (std::vector<Vec2>{{90, 0}, {90, 4}}));
  EXPECT_EQ(a.stop_line->line_marking, "solid");
  EXPECT_TRUE(a.stop_line->traffic_sign_refs.empty());
  EXPECT_EQ(a.stop_line->traffic_light_refs, (std::vector<std::int64_t>{31}));
  EXPECT_EQ(a.traffic_sign_refs, (std::vector<std::int64_t>{30}));
  EXPECT_EQ(a.traffic_light_refs, (std::vector<std::int64_t>{31}));
  EXPECT_FALSE(a.speed_limit.has_value());
  const Lanelet& b = s.lanelets[1];
  EXPECT_EQ(*b.adjacent_left, (AdjacentLanelet{12, false}));
  EXPECT_EQ(*b.adjacent_right, (AdjacentLanelet{10, true}));
  EXPECT_FALSE(b.stop_line.has_value());
  EXPECT_TRUE(b.traffic_light_refs.empty());

  ASSERT_EQ(s.traffic_signs.size(), 1u);
  const TrafficSign& sign = s.traffic_signs[0];
  EXPECT_EQ(sign.id, 30);
  ASSERT_EQ(sign.elements.size(), 1u);
  EXPECT_EQ(sign.elements[0].sign_id, "274");
  EXPECT_EQ(sign.elements[0].additional_values, (std::vector<std::string>{"13.8889"}));
  EXPECT_EQ(sign.position, (Vec2{1, -1}));
  EXPECT_FALSE(sign.is_virtual);

  ASSERT_EQ(s.traffic_lights.size(), 1u);
  const TrafficLight& light = s.traffic_lights[0];
  EXPECT_EQ(light.id, 31);
  EXPECT_EQ(light.cycle,
            (std::vector<LightPhase>{{20, LightColor::Green}, {5, LightColor::Yellow}, {30, LightColor::Red}}));
  EXPECT_EQ(light.time_offset, 7);
  EXPECT_EQ(light.position, (Vec2{91, -1}));
  EXPECT_EQ(light.direction, "all");
  EXPECT_TRUE(light.active);
  EXPECT_EQ(light.color_at(7), LightColor::Green);
  EXPECT_EQ(light.color_at(27), LightColor::Yellow);
  EXPECT_EQ(light.color_at(32), LightColor::Red);
  EXPECT_EQ(light.color_at(6), LightColor::Red);  // before the offset: the cycle's end
}

TEST(Reader, TrafficElementsRoundTripAndValidate) {
  const Scenario s = read_commonroad(fixture("io_traffic_2020a.xml"));
  const std::string xml = write_commonroad_string(s);
  EXPECT_TRUE(read_commonroad_string(xml, "again.xml") == s);
  if (!test::have_xmllint()) GTEST_SKIP() << "xmllint is absent";
  const auto schema = test::shared_commonroad() / "schema" / "XML_commonRoad_XSD_2020a.xsd";
  if (!std::filesystem::exists(schema)) GTEST_SKIP() << "no shared 2020a schema";
  const auto f = test::temp_file("traffic");
  {
    std::ofstream out(f, std::ios::binary);
    out << xml;
  }
  EXPECT_EQ(test::xmllint_errors(f, schema), "");
  std::filesystem::remove(f);
}

TEST(Reader, SpeedLimitOf2018bIsWrittenAsAVirtualSign) {
  const std::string xml = slurp(fixture("io_uncertain_2018b.xml"));
  std::string with = xml;
  const std::string end_of_bounds = "<point><x>100</x><y>0</y></point>\n    </rightBound>\n";
  const auto at = with.find(end_of_bounds);
  ASSERT_NE(at, std::string::npos);
  with.insert(at + end_of_bounds.size(), "    <speedLimit>22.5</speedLimit>\n");
  const Scenario s = read_commonroad_string(with, "limit.xml");
  ASSERT_EQ(s.lanelets.size(), 1u);
  EXPECT_EQ(s.lanelets[0].speed_limit, 22.5);
  const Scenario back = read_commonroad_string(write_commonroad_string(s), "back.xml");
  ASSERT_EQ(back.traffic_signs.size(), 1u);
  const TrafficSign& sign = back.traffic_signs[0];
  EXPECT_TRUE(sign.is_virtual);
  ASSERT_EQ(sign.elements.size(), 1u);
  EXPECT_EQ(sign.elements[0].sign_id, "274");
  EXPECT_EQ(sign.elements[0].additional_values, (std::vector<std::string>{"22.5"}));
  EXPECT_EQ(back.lanelets[0].traffic_sign_refs, (std::vector<std::int64_t>{sign.id}));
  for (const Obstacle& o : back.obstacles) EXPECT_NE(o.id, sign.id);
  EXPECT_NE(back.lanelets[0].id, sign.id);
  EXPECT_THROWS_MESSAGE(read_commonroad_string(with.replace(with.find("22.5"), 4, "-1"), "neg.xml"), InputError,
                        "lanelet[id=1]/speedLimit: expected a positive speed limit [m/s], found \"-1\"");
}

TEST(RealData, TrafficLightsAndSignsOfLankershim) {
  const auto file = test::shared_commonroad() / "scenarios" / "2020a" / "USA_Lanker-1_2_T-1.xml";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no shared data";
  const Scenario s = read_commonroad(file);
  EXPECT_EQ(s.traffic_lights.size(), 8u);
  EXPECT_EQ(s.traffic_signs.size(), 95u);
  std::size_t stop_lines = 0, light_refs = 0, limits = 0;
  for (const Lanelet& l : s.lanelets) {
    stop_lines += l.stop_line.has_value();
    light_refs += l.traffic_light_refs.size() + (l.stop_line ? l.stop_line->traffic_light_refs.size() : 0);
  }
  for (const TrafficSign& t : s.traffic_signs)
    for (const TrafficSignElement& e : t.elements) limits += is_speed_limit_sign(e.sign_id);
  EXPECT_EQ(stop_lines, 17u);
  EXPECT_GT(light_refs, 0u);
  EXPECT_GT(limits, 0u);
  const TrafficLight& first = s.traffic_lights[0];  // id 11521: 170 green, 30 yellow, 800 red
  EXPECT_EQ(first.id, 11521);
  EXPECT_EQ(first.cycle_length(), 1000);
  EXPECT_EQ(first.color_at(first.time_offset + 169), LightColor::Green);
  EXPECT_EQ(first.color_at(first.time_offset + 170), LightColor::Yellow);
  EXPECT_EQ(first.color_at(first.time_offset + 200), LightColor::Red);
  // Written back and read again, the same scenario.
  EXPECT_TRUE(read_commonroad_string(write_commonroad_string(s), "lanker.xml") == s);
}

}  // namespace
}  // namespace mortonplan
