// MotionValidator and validate_path: every ViolationKind and its one-line reason.

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <random>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/io/commonroad_reader.hpp"

namespace mortonplan {
namespace {

Lanelet square_lanelet(std::int64_t id, double x0, double y0, double x1, double y1) {
  Lanelet l;
  l.id = id;
  l.right_bound = {{x0, y0}, {x1, y0}};
  l.left_bound = {{x0, y1}, {x1, y1}};
  return l;
}

/// Road: two 10 x 4 lanelets side by side ([0, 20] x [0, 4]); obstacle 438: a 2 x 2 box driving
/// along y = 2 from x = 18 (t = 0) to x = 8 (t = 10). Start (1, 2, 0); goal circle at (19, 2), t in [5, 20].
Scenario test_scenario() {
  Scenario sc;
  sc.lanelets = {square_lanelet(1, 0, 0, 10, 4), square_lanelet(2, 10, 0, 20, 4)};
  Obstacle o;
  o.id = 438;
  o.motion = ObstacleMotion::Trajectory;
  o.shape = {Rectangle{2.0, 2.0, {0, 0}, 0.0}};
  for (int k = 0; k <= 10; ++k) o.poses.push_back({{18.0 - k, 2.0}, 0.0});
  sc.obstacles.push_back(o);
  PlanningProblem p;
  p.id = 1;
  p.initial = {1, 2, 0};
  GoalState g;
  g.position = {Circle{1.0, {19, 2}}};
  g.time = {5, 20};
  p.goals.push_back(g);
  sc.problems.push_back(p);
  return sc;
}

TEST(MotionValidator, KindsAndDetails) {
  const Scenario sc = test_scenario();
  Constraints c;
  c.radius = 0.5;
  c.max_speed = 2.0;
  c.road_keeping = true;
  const MotionValidator v(sc, c);
  EXPECT_FALSE(v.check_motion({1, 2, 0}, {2, 2, 1}));
  EXPECT_FALSE(v.check_state({1, 2, 0}));

  auto tv = v.check_motion({1, 2, 1}, {2, 2, 1});
  ASSERT_TRUE(tv);
  EXPECT_EQ(tv->kind, ViolationKind::TimeNotIncreasing);
  EXPECT_EQ(v.check_motion({1, 2, 1}, {2, 2, 0.5})->kind, ViolationKind::TimeNotIncreasing);

  auto sv = v.check_motion({1, 2, 0}, {4.2, 2, 1});
  ASSERT_TRUE(sv);
  EXPECT_EQ(sv->kind, ViolationKind::Speed);
  EXPECT_EQ(sv->detail, "speed 3.2 > max 2 [map units/step]");
  EXPECT_FALSE(v.check_motion({1, 2, 0}, {3, 2, 1}));  // exactly at the limit

  auto rv = v.check_motion({1, 2, 0}, {1, 5, 2});
  ASSERT_TRUE(rv);
  EXPECT_EQ(rv->kind, ViolationKind::OffRoad);
  EXPECT_EQ(rv->detail, "leaves the drivable area");
  EXPECT_EQ(v.check_state({1, 5, 0})->kind, ViolationKind::OffRoad);

  // Obstacle front edge at x = 17 - t; a vehicle standing at x = 12 (reach 12.5) is hit at t = 4.5.
  auto cv = v.check_motion({12, 2, 0}, {12, 2, 6});
  ASSERT_TRUE(cv);
  EXPECT_EQ(cv->kind, ViolationKind::Collision);
  EXPECT_EQ(cv->obstacle_id, 438);
  ASSERT_TRUE(cv->t);
  // check_motion reports a real contact with the first piece found (not necessarily the earliest).
  EXPECT_GE(*cv->t, 4.5 - 1e-9);
  EXPECT_EQ(cv->detail.rfind("collision with obstacle 438 at t=", 0), 0u);
  const auto early = v.collision().earliest_contact({12, 2, 0}, {12, 2, 6});
  ASSERT_TRUE(early);
  EXPECT_NEAR(early->t, 4.5, 1e-9);
  EXPECT_FALSE(v.check_motion_kinematics({12, 2, 0}, {12, 2, 6}));  // no collision query
  EXPECT_EQ(v.check_state({12, 2, 5})->kind, ViolationKind::Collision);

  Scenario bounded = sc;
  bounded.bounds = Aabb2{{0, 0}, {15, 4}};
  const MotionValidator vb(bounded, c);
  auto bv = vb.check_motion({14, 1, 0}, {15.5, 1, 1});
  ASSERT_TRUE(bv);
  EXPECT_EQ(bv->kind, ViolationKind::OutOfBounds);
  EXPECT_EQ(vb.check_state({16, 1, 0})->kind, ViolationKind::OutOfBounds);
  Constraints nob = c;
  nob.keep_in_bounds = false;
  EXPECT_FALSE(MotionValidator(bounded, nob).check_motion({14, 0.2, 0}, {15.5, 0.2, 1}));

  Constraints free = c;
  free.road_keeping = false;
  free.max_speed = 0.0;
  EXPECT_FALSE(MotionValidator(sc, free).check_motion({1, 2, 0}, {1, 50, 1}));
}

// The planners' message-free checks give exactly the kind of the full checks, on random states and
// motions that break every rule (backwards time, speed, bounds, road, lane direction, a lane's speed
// limit, a red light, the moving obstacle).
TEST(MotionValidator, FaultKindsAgreeWithFullChecks) {
  Scenario sc = test_scenario();
  sc.bounds = Aabb2{{-2, -2}, {18, 7}};  // wider than the road except at x > 18
  Constraints c;
  c.radius = 0.5;
  c.max_speed = 2.0;
  c.road_keeping = true;
  c.lane_direction = true;  // both lanelets run east
  sc.dt = 0.1;
  sc.lanelets[0].speed_limit = 10.0;  // 1 map unit per step, below max_speed
  c.speed_limits = true;
  TrafficLight light;  // at the end of lanelet 1 (x = 10), red on [3, 6], [9, 12], ...
  light.id = 7;
  light.cycle = {{3, LightColor::Green}, {3, LightColor::Red}};
  sc.traffic_lights = {light};
  sc.lanelets[0].traffic_light_refs = {7};
  c.traffic_lights = true;
  const MotionValidator v(sc, c);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ux(-1, 21), uy(-1, 6), ut(0, 12);
  auto kind = [](const std::optional<Violation>& x) { return x ? std::optional(x->kind) : std::nullopt; };
  constexpr int kKinds = static_cast<int>(ViolationKind::Collision) + 1;  // those of a motion
  std::array<int, kKinds> seen{};
  for (int i = 0; i < 20000; ++i) {
    const StateXYT a{ux(rng), uy(rng), ut(rng)};
    const StateXYT b{a.x + (ux(rng) - 10) * 0.3, a.y + (uy(rng) - 2.5) * 0.3, a.t + (ut(rng) - 1) * 0.3};
    const auto full = kind(v.check_motion(a, b));
    ASSERT_EQ(v.motion_fault(a, b), full) << "motion " << i;
    ASSERT_EQ(v.kinematic_fault(a, b), kind(v.check_motion_kinematics(a, b))) << "motion " << i;
    ASSERT_EQ(v.state_fault(a), kind(v.check_state(a))) << "state " << i;
    if (full && static_cast<int>(*full) < kKinds) ++seen[static_cast<std::size_t>(*full)];
  }
  for (int k = 0; k < kKinds; ++k) EXPECT_GT(seen[static_cast<std::size_t>(k)], 50) << "violation kind " << k;
}

TEST(MotionValidator, RedLightNamesTheStopLineAndTheLight) {
  Scenario sc = test_scenario();
  TrafficLight light;
  light.id = 7;
  light.cycle = {{3, LightColor::Green}, {2, LightColor::Yellow}, {3, LightColor::Red}};
  sc.traffic_lights = {light};
  sc.lanelets[0].traffic_light_refs = {7};  // its stop line: the lanelet's end, x = 10
  Constraints c;                            // the motions below run at y = 0.5, beside obstacle 438
  c.traffic_lights = true;
  const MotionValidator v(sc, c);
  EXPECT_FALSE(v.check_motion({8, 0.5, 0}, {12, 0.5, 2}));     // across at t = 1: green
  const auto red = v.check_motion({8, 0.5, 4}, {12, 0.5, 8});  // across at t = 6: red
  ASSERT_TRUE(red);
  EXPECT_EQ(red->kind, ViolationKind::RedLight);
  EXPECT_EQ(red->detail, "on the stop line of lanelet 1 while traffic light 7 shows red at t=6");
  EXPECT_FALSE(v.check_motion({8, 0.5, 2}, {12, 0.5, 6}));  // across at t = 4: yellow does not bind ...
  c.stop_at_yellow = true;
  const auto yellow = MotionValidator(sc, c).check_motion({8, 0.5, 2}, {12, 0.5, 6});  // ... unless asked
  ASSERT_TRUE(yellow);
  EXPECT_EQ(yellow->detail, "on the stop line of lanelet 1 while traffic light 7 shows yellow at t=4");
  EXPECT_EQ(MotionValidator(sc, c).check_state({10, 0.5, 7})->kind, ViolationKind::RedLight);
  c.traffic_lights = false;
  EXPECT_TRUE(MotionValidator(sc, c).stop_lines().empty());
}

TEST(MotionValidator, LaneDirectionNamesTheLaneletAndTheAngle) {
  const Scenario sc = test_scenario();
  Constraints c;
  c.road_keeping = true;
  c.lane_direction = true;
  const MotionValidator v(sc, c);
  EXPECT_FALSE(v.check_motion({1, 1, 0}, {2, 1, 1}));  // east, with the lanelets
  const auto w = v.check_motion({14, 1, 0}, {12, 1, 1});
  ASSERT_TRUE(w);
  EXPECT_EQ(w->kind, ViolationKind::WrongWay);
  EXPECT_EQ(w->detail, "drives against lanelet 2 at (13, 1) (180 deg from its direction, at most 90 allowed)");
  EXPECT_FALSE(v.check_motion({1, 1, 0}, {1, 3, 1}));  // across: 90 degrees
  Constraints wide = c;
  wide.lane_angle_deg = 180.0;
  EXPECT_FALSE(MotionValidator(sc, wide).check_motion({14, 1, 0}, {12, 1, 1}));
  Constraints off = c;
  off.lane_direction = false;
  EXPECT_FALSE(MotionValidator(sc, off).check_motion({14, 1, 0}, {12, 1, 1}));
  EXPECT_TRUE(MotionValidator(sc, off).lane_rules().empty());
}

TEST(ValidatePath, GoalSpeedAndHeading) {
  Scenario sc = test_scenario();
  sc.dt = 0.1;
  GoalState& g = sc.problems[0].goals[0];
  g.velocity = Interval{5, 15};         // [m/s]: 0.5 .. 1.5 map units per step
  g.orientation = Interval{-0.2, 0.2};  // [rad]
  Constraints c;
  c.goal_velocity = c.goal_orientation = true;
  const MotionValidator v(sc, c);
  const PlanningProblem& p = sc.problems[0];
  // Below obstacle 438 (y in [1, 3], gone after t = 10), then east into the goal at 7.5 m/s.
  Path path = {{1, 2, 0}, {1, 0.5, 1}, {17.5, 0.5, 10.5}, {17.5, 2, 11}, {19, 2, 13}};
  EXPECT_TRUE(validate_path(v, p, path).valid) << validate_path(v, p, path).reason;
  // Then waiting in the goal: 0 m/s.
  path.push_back({19, 2, 15});
  ValidationReport r = validate_path(v, p, path);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.violation->kind, ViolationKind::GoalNotReached);
  EXPECT_NE(r.reason.find("arrives at 0 m/s, not in [5, 15] m/s"), std::string::npos) << r.reason;
  // A goal that asks to stop accepts it; the heading is still the drive's (east).
  sc.problems[0].goals[0].velocity = Interval{0, 1};
  EXPECT_TRUE(validate_path(MotionValidator(sc, c), sc.problems[0], path).valid);
  // Entering northward.
  path = {{1, 2, 0}, {1, 0.5, 1}, {19, 0.5, 11}, {19, 2, 13}};
  sc.problems[0].goals[0].velocity = Interval{5, 15};
  r = validate_path(MotionValidator(sc, c), sc.problems[0], path);
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.reason.find("arrives heading 1.5708 rad, not in [-0.2, 0.2] rad"), std::string::npos) << r.reason;
  // Without the goal rules both are valid.
  EXPECT_TRUE(validate_path(MotionValidator(sc, Constraints{}), sc.problems[0], path).valid);
}

TEST(ValidatePath, ReasonsForEveryKind) {
  const Scenario sc = test_scenario();
  const PlanningProblem& pb = sc.problems[0];
  Constraints c;
  c.radius = 0.5;
  c.max_speed = 2.0;
  c.road_keeping = true;
  const MotionValidator v(sc, c);

  const Path good{{1, 2, 0}, {3, 0.4, 2}, {7, 0.4, 4}, {11, 0.4, 6}, {15, 0.4, 8}, {18.5, 2, 10}};
  // The obstacle (y in [1, 3]) passes the vehicle at y = 0.4 with radius 0.5: clearance 0.1.
  auto r = validate_path(v, pb, good);
  EXPECT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.reason, "valid (goal 0)");
  EXPECT_EQ(r.goal_index, 0u);

  r = validate_path(v, pb, Path{});
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.violation->kind, ViolationKind::Empty);
  EXPECT_EQ(r.reason, "empty path");

  r = validate_path(v, pb, Path{{1.001, 2, 0}, {3, 2, 1}});
  EXPECT_EQ(r.violation->kind, ViolationKind::NotAtStart);
  EXPECT_EQ(r.waypoint, 0u);
  EXPECT_EQ(r.reason, "waypoint 0 (1.001, 2, t=0) is not the initial state (1, 2, t=0)");
  EXPECT_TRUE(
      validate_path(v, pb, Path{{1 + 1e-10, 2, 0}, {3, 0.4, 2}, {7, 0.4, 4}, {11, 0.4, 6}, {15, 0.4, 8}, {18.5, 2, 10}})
          .valid);

  r = validate_path(v, pb, Path{{1, 2, 0}, {2, 2, 1}, {3, 2, 1}});
  EXPECT_EQ(r.violation->kind, ViolationKind::TimeNotIncreasing);
  EXPECT_EQ(r.waypoint, 1u);
  EXPECT_EQ(r.reason, "waypoint 1 -> 2: time does not increase (t=1 -> 1)");

  r = validate_path(v, pb, Path{{1, 2, 0}, {5.2, 2, 1}});
  EXPECT_EQ(r.violation->kind, ViolationKind::Speed);
  EXPECT_EQ(r.reason, "waypoint 0 -> 1: speed 4.2 > max 2 [map units/step]");

  r = validate_path(v, pb, Path{{1, 2, 0}, {1, 3.8, 1}, {1, 4.6, 2}});
  EXPECT_EQ(r.violation->kind, ViolationKind::OffRoad);
  EXPECT_EQ(r.reason, "waypoint 1 -> 2: leaves the drivable area");

  // Straight down the middle: head-on with obstacle 438 (front edge 17 - t, vehicle reach x + 0.5).
  r = validate_path(v, pb, Path{{1, 2, 0}, {3, 2, 1}, {5, 2, 2}, {7, 2, 3}, {9, 2, 4}, {11, 2, 5}, {13, 2, 6}});
  EXPECT_EQ(r.violation->kind, ViolationKind::Collision);
  EXPECT_EQ(r.waypoint, 5u);  // x + 0.5 = 17 - t with x = 11 + 2 (t - 5): t = 15.5 / 3
  EXPECT_EQ(r.violation->obstacle_id, 438);
  EXPECT_NEAR(*r.violation->t, 15.5 / 3, 1e-9);
  EXPECT_EQ(r.reason, "waypoint 5 -> 6: collision with obstacle 438 at t=5.16667");

  r = validate_path(v, pb, Path{{1, 2, 0}, {3, 0.8, 2}, {7, 0.8, 4}});
  EXPECT_EQ(r.violation->kind, ViolationKind::GoalNotReached);
  EXPECT_EQ(r.waypoint, 2u);
  EXPECT_EQ(r.reason, "last waypoint 2 (7, 0.8, t=4) reaches no goal (goal 0: t=4 not in [5, 20])");
  r = validate_path(v, pb, Path{{1, 2, 0}, {3, 0.8, 2}, {7, 0.8, 4}, {8, 0.8, 5}});
  EXPECT_EQ(r.reason, "last waypoint 3 (8, 0.8, t=5) reaches no goal (goal 0: outside the goal region)");

  Scenario bounded = sc;
  bounded.bounds = Aabb2{{0, 0}, {15, 4}};
  const MotionValidator vb(bounded, c);
  r = validate_path(vb, pb, good);
  EXPECT_EQ(r.violation->kind, ViolationKind::OutOfBounds);
  EXPECT_EQ(r.reason, "waypoint 4 -> 5: leaves the map bounds");

  // A single waypoint that is the start: valid only if the start reaches a goal.
  r = validate_path(v, pb, Path{{1, 2, 0}});
  EXPECT_EQ(r.violation->kind, ViolationKind::GoalNotReached);
  PlanningProblem anywhere = pb;
  anywhere.goals[0].position.clear();
  anywhere.goals[0].time = {0, 1};
  EXPECT_TRUE(validate_path(v, anywhere, Path{{1, 2, 0}}).valid);
  // A start inside an obstacle is a collision at waypoint 0.
  PlanningProblem bad_start = pb;
  bad_start.initial = {17.5, 2, 0};
  r = validate_path(v, bad_start, Path{{17.5, 2, 0}, {18.5, 3, 1}});
  EXPECT_EQ(r.violation->kind, ViolationKind::Collision);
  EXPECT_EQ(r.reason, "waypoint 0: collision with obstacle 438 at t=0");
}

// Optional: a real CommonRoad scenario (skipped when the data or the reader is unavailable).
TEST(CollisionRealScenario, US101BroadPhaseAgreesWithBruteForce) {
  const std::filesystem::path file =
      std::filesystem::path(MORTONPLAN_SHARED_DATA) / "commonroad/scenarios/2018b/USA_US101-20_1_T-1.xml";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no shared data at " << file;
  Scenario sc;
  try {
    sc = read_commonroad(file);
  } catch (const std::exception& e) {
    GTEST_SKIP() << "reader not usable yet: " << e.what();
  }
  if (sc.obstacles.empty()) GTEST_SKIP() << "scenario has no obstacles";
  const CollisionWorld world(sc, 1.0);
  const DrivableArea area(sc.lanelets);
  EXPECT_GT(world.piece_count(), sc.obstacles.size());
  const Aabb2 box = sc.lanelet_bounds();
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> ux(box.lo.x, box.hi.x), uy(box.lo.y, box.hi.y), ut(0, sc.last_obstacle_step());
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    const StateXYT a{ux(g), uy(g), ut(g)};
    const StateXYT b{a.x + std::uniform_real_distribution<double>(-3, 3)(g),
                     a.y + std::uniform_real_distribution<double>(-3, 3)(g), a.t + 1.0};
    const auto fast = world.earliest_contact(a, b), slow = world.earliest_contact_brute_force(a, b);
    ASSERT_EQ(fast.has_value(), slow.has_value());
    if (fast) {
      EXPECT_EQ(fast->obstacle_id, slow->obstacle_id);
      EXPECT_EQ(fast->t, slow->t);
    }
    hits += fast.has_value();
    (void)area.contains_segment(a.xy(), b.xy());
  }
  RecordProperty("hits", hits);
}

}  // namespace
}  // namespace mortonplan
