// Result JSON round trips and malformed result files; constraints from options.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "mortonplan/core/error.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/service/result_json.hpp"
#include "mortonplan/service/run_config.hpp"
#include "support/expect_throw.hpp"

namespace mortonplan {
namespace {

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("mortonplan-service-test-" + std::to_string(::getpid()) + "-" + name);
}

void write(const std::filesystem::path& f, const std::string& text) { std::ofstream(f, std::ios::binary) << text; }

TEST(ResultJson, RoundTripsPathsAndConstraintsExactly) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  const auto file = temp_file("roundtrip.json");
  for (int trial = 0; trial < 200; ++trial) {
    PlanResult r;
    r.status = trial % 2 ? PlanStatus::Solved : PlanStatus::Failed;
    const int n = static_cast<int>(rng() % 20);
    double t = u(rng);
    for (int i = 0; i < n; ++i) r.path.push_back({u(rng), u(rng), t += std::abs(u(rng)) * 1e-7 + 1e-300});
    r.stats.refine = RefineRunStats{u(rng), rng() % 100, u(rng), u(rng)};
    RunRecord rec;
    rec.scenario = "s.xml";
    rec.planner = "rrt";
    rec.seed = rng();
    rec.planning_problem = static_cast<std::int64_t>(rng() % 1000) - 500;
    rec.dt = 0.1;
    rec.constraints = Constraints{.radius = std::abs(u(rng)),
                                  .clearance = trial % 7 == 0 ? std::abs(u(rng)) : 0.0,
                                  .max_speed = std::abs(u(rng)),
                                  .road_keeping = trial % 3 == 0,
                                  .keep_in_bounds = trial % 5 == 0,
                                  .lane_direction = trial % 4 == 0,
                                  .lane_angle_deg = 180.0 * std::abs(std::sin(u(rng))),
                                  .opposite_lanes = trial % 6 == 0,
                                  .speed_limits = trial % 8 < 3,
                                  .traffic_lights = trial % 9 < 4,
                                  .stop_at_yellow = trial % 10 < 3,
                                  .goal_velocity = trial % 11 < 5,
                                  .goal_orientation = trial % 12 < 7};
    rec.params = default_params(find_planner("rrt"));
    write(file, run_to_json(r, rec).dump());
    const ResultFile back = read_result_file(file);
    ASSERT_EQ(back.path, r.path);
    ASSERT_TRUE(back.constraints);
    EXPECT_EQ(back.constraints->radius, rec.constraints.radius);
    EXPECT_EQ(back.constraints->max_speed, rec.constraints.max_speed);
    EXPECT_EQ(back.constraints->road_keeping, rec.constraints.road_keeping);
    EXPECT_EQ(back.constraints->keep_in_bounds, rec.constraints.keep_in_bounds);
    EXPECT_EQ(back.constraints->lane_direction, rec.constraints.lane_direction);
    EXPECT_EQ(back.constraints->lane_angle_deg, rec.constraints.lane_angle_deg);
    EXPECT_EQ(back.constraints->opposite_lanes, rec.constraints.opposite_lanes);
    EXPECT_EQ(back.constraints->speed_limits, rec.constraints.speed_limits);
    EXPECT_EQ(back.constraints->traffic_lights, rec.constraints.traffic_lights);
    EXPECT_EQ(back.constraints->stop_at_yellow, rec.constraints.stop_at_yellow);
    EXPECT_EQ(back.constraints->goal_velocity, rec.constraints.goal_velocity);
    EXPECT_EQ(back.constraints->goal_orientation, rec.constraints.goal_orientation);
    EXPECT_EQ(back.planning_problem, rec.planning_problem);
    EXPECT_EQ(back.status, trial % 2 ? "solved" : "failed");
    EXPECT_EQ(read_result_path(file), r.path);
  }
  std::filesystem::remove(file);
}

TEST(ResultJson, CoreFieldsAndLengths) {
  PlanResult r;
  r.status = PlanStatus::Solved;
  r.path = {{0, 0, 0}, {3, 4, 1}};
  r.time_ms = 1.5;
  r.iterations = 10;
  r.tree_nodes = 5;
  r.stats.refine = RefineRunStats{};
  r.stats.refine->length_xy_unrefined = std::nan("");
  const nlohmann::json j = result_to_json(r, "a.xml", "rrt", 3, 2.0);
  EXPECT_EQ(j["status"], "solved");
  EXPECT_DOUBLE_EQ(j["length_xy"].get<double>(), 5.0);
  EXPECT_DOUBLE_EQ(j["length_xyt"].get<double>(), std::sqrt(25.0 + 4.0));
  EXPECT_TRUE(j["stats"]["length_xy_unrefined"].is_null());
  EXPECT_EQ(j["stats"]["refine_checks"], 0);
  EXPECT_EQ(j["seed"], 3);
  EXPECT_EQ(j["path"].size(), 2u);
}

TEST(ResultJson, MalformedFilesNameTheFile) {
  const auto file = temp_file("bad.json");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{", "malformed JSON"},
      {"[1, 2]", "object"},
      {"{}", "missing \"path\""},
      {R"({"path": 3})", "\"path\""},
      {R"({"path": [[0, 0]]})", "path[0]"},
      {R"({"path": [[0, 0, 0], [1, "x", 2]]})", "path[1]"},
      {R"({"path": [[0, 0, 0], [NaN, 1, 2]]})", "malformed JSON"},
      {R"({"path": [[0, 0, 0], [null, 1, 2]]})", "path[1]"},
      {R"({"path": [[0, 0, 1e999]]})", "bad.json"},
      {R"({"path": [], "constraints": {"radius": -1}})", "constraints.radius"},
      {R"({"path": [], "constraints": {"road_keeping": 1}})", "constraints.road_keeping"},
      {R"({"path": [], "constraints": 5})", "constraints"},
      {R"({"path": [], "planning_problem": "x"})", "planning_problem"},
  };
  for (const auto& [text, needle] : cases) {
    write(file, text);
    EXPECT_THROWS_MESSAGE(read_result_file(file), InputError,
                          testing::AllOf(testing::HasSubstr(file.filename().string()), testing::HasSubstr(needle)))
        << text;
  }
  std::filesystem::remove(file);
  EXPECT_THROW(read_result_file(file), InputError);  // missing file
}

TEST(RunConfig, ConstraintsFromOptions) {
  Scenario s = generate_synthetic({100.0, 10, 5, 1});
  s.dt = 0.25;
  Constraints c = default_constraints(s);
  EXPECT_TRUE(c.road_keeping);
  ConstraintOptions o;
  o.radius = 1.5;
  o.max_speed_mps = 8.0;
  o.off_road = true;
  c = apply_constraint_options(c, s, o);
  EXPECT_EQ(c.radius, 1.5);
  EXPECT_EQ(c.max_speed, 2.0);
  EXPECT_FALSE(c.road_keeping);
  ConstraintOptions bad;
  bad.radius = std::nan("");
  EXPECT_THROW(apply_constraint_options(c, s, bad), InputError);
  bad = {};
  bad.max_speed_mps = -1.0;
  EXPECT_THROW(apply_constraint_options(c, s, bad), InputError);
  bad = {};
  bad.clearance = -1.0;
  EXPECT_THROW(apply_constraint_options(c, s, bad), InputError);
  bad = {};
  bad.lane_angle_deg = 180.5;
  EXPECT_THROW(apply_constraint_options(c, s, bad), InputError);
  // The traffic rules: off for the synthetic scenario (its lanelet is the map, not a road) ...
  EXPECT_FALSE(default_constraints(s).lane_direction);
  EXPECT_FALSE(default_constraints(s).speed_limits);
  // ... on for a road network, speed limits only where a lanelet has one.
  Scenario road = s;
  road.info.author = "someone";
  EXPECT_TRUE(default_constraints(road).lane_direction);
  EXPECT_FALSE(default_constraints(road).speed_limits);
  road.lanelets[0].speed_limit = 13.9;
  EXPECT_TRUE(default_constraints(road).speed_limits);
  EXPECT_FALSE(default_constraints(road).traffic_lights);
  road.lanelets[0].traffic_light_refs = {7};
  EXPECT_TRUE(default_constraints(road).traffic_lights);
  ConstraintOptions lanes;
  lanes.lane_angle_deg = 30.0;
  lanes.opposite_lanes = true;
  c = apply_constraint_options(default_constraints(road), road, lanes);
  EXPECT_TRUE(c.lane_direction);
  EXPECT_TRUE(c.speed_limits);
  EXPECT_EQ(c.lane_angle_deg, 30.0);
  EXPECT_TRUE(c.opposite_lanes);
  ConstraintOptions ignore;
  ignore.ignore_lane_direction = true;
  c = apply_constraint_options(default_constraints(road), road, ignore);
  EXPECT_FALSE(c.lane_direction);
  EXPECT_TRUE(c.speed_limits);
  ignore = {};
  ignore.ignore_speed_limits = true;
  c = apply_constraint_options(default_constraints(road), road, ignore);
  EXPECT_TRUE(c.lane_direction);
  EXPECT_FALSE(c.speed_limits);
  ignore = {};
  ignore.ignore_traffic_lights = true;
  ignore.stop_at_yellow = true;
  c = apply_constraint_options(default_constraints(road), road, ignore);
  EXPECT_FALSE(c.traffic_lights);
  EXPECT_TRUE(c.stop_at_yellow);
  EXPECT_TRUE(c.speed_limits);
  ignore = {};
  ignore.ignore_traffic_rules = true;
  c = apply_constraint_options(default_constraints(road), road, ignore);
  EXPECT_FALSE(c.lane_direction);
  EXPECT_FALSE(c.speed_limits);
  EXPECT_FALSE(c.traffic_lights);
  EXPECT_TRUE(c.road_keeping);  // not a traffic rule
  const PlannerInfo& rrt = find_planner("rrt");
  EXPECT_EQ(planner_params(rrt, {{"step", "2.5"}}).real("step"), 2.5);
  EXPECT_THROW(planner_params(rrt, {{"nope", "1"}}), InputError);
  EXPECT_THROW(planner_params(rrt, {{"step", "-1"}}), InputError);
  EXPECT_NO_THROW(planner_params_lenient(rrt, {{"nope", "1"}}));
}

}  // namespace
}  // namespace mortonplan
