// check_solution_criteria: one hand case per CommonRoad criterion (the reason names the one that
// fails) and an accepted trajectory; and a brute-force oracle for criterion (2), "some constant
// input |a| <= a_max reproduces the next state within the tolerance", over a grid of inputs.
//
// Units as the function takes them: positions [m], times [time steps], velocities [m/s]; dt 0.1 s
// unless a case says otherwise.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "mortonplan/collision/solution_check.hpp"
#include "mortonplan/core/vehicle.hpp"

namespace mortonplan {
namespace {

/// A straight road [0, 100] x [0, 8] (one lanelet) with a static 1 x 1 box (obstacle 9) at (25, 4).
/// Problem 1: start (10, 4) at step 0, 10 m/s heading 0; goal a circle of radius 1.5 at (16, 4) for
/// steps [5, 20].
Scenario road_scenario(double dt = 0.1) {
  Scenario sc;
  sc.dt = dt;
  Lanelet l;
  l.id = 1;
  l.right_bound = {{0, 0}, {100, 0}};
  l.left_bound = {{0, 8}, {100, 8}};
  sc.lanelets = {l};
  Obstacle box;
  box.id = 9;
  box.motion = ObstacleMotion::Static;
  box.shape = {Rectangle{1.0, 1.0, {0, 0}, 0.0}};
  box.static_pose = {{25, 4}, 0.0};
  sc.obstacles.push_back(box);
  PlanningProblem p;
  p.id = 1;
  p.initial = {10, 4, 0};
  p.initial_velocity = 10.0;
  p.initial_orientation = 0.0;
  GoalState g;
  g.position = {Circle{1.5, {16, 4}}};
  g.time = {5, 20};
  p.goals.push_back(g);
  sc.problems.push_back(p);
  return sc;
}

Constraints type1(double dt, bool road_keeping) {
  Constraints c = with_vehicle_type({}, *vehicle_type(1), dt);
  c.road_keeping = road_keeping;
  return c;
}

/// A trajectory at constant velocity `v` [m/s] from `p0` at step `t0`, `n` states, dt [s per step].
struct Trajectory {
  std::vector<StateXYT> path;
  std::vector<Vec2> velocity;
};
Trajectory constant_velocity(Vec2 p0, Vec2 v, int n, double dt, double t0 = 0.0) {
  Trajectory tr;
  for (int k = 0; k < n; ++k) {
    const Vec2 p = p0 + v * (k * dt);
    tr.path.push_back({p.x, p.y, t0 + k});
    tr.velocity.push_back(v);
  }
  return tr;
}

SolutionVerdict check(const Scenario& sc, const Constraints& c, const Trajectory& tr,
                      const PlanningProblem* problem = nullptr) {
  const MotionValidator v(sc, c);
  return check_solution_criteria(v, problem ? *problem : sc.problems[0], tr.path, tr.velocity);
}

TEST(SolutionCriteria, AcceptsAConsistentTrajectory) {
  const Scenario sc = road_scenario();
  const Trajectory tr = constant_velocity({10, 4}, {10, 0}, 11, 0.1);  // x = 10 .. 20
  const SolutionVerdict r = check(sc, type1(0.1, true), tr);
  EXPECT_TRUE(r.accepted) << r.reason;
  EXPECT_EQ(r.reason, "accepted (goal 0 at state 5)");  // x = 15 at step 5: the first state in the circle
  EXPECT_EQ(r.state, 5u);
  EXPECT_EQ(r.goal, 0u);
  // Within every tolerance: 0.09 m off the start, 1.9 m/s slower, 0.09 rad off the heading.
  Trajectory off = constant_velocity({10.09, 4}, {8.1 * std::cos(0.09), 8.1 * std::sin(0.09)}, 2, 0.1);
  PlanningProblem no_goal = sc.problems[0];
  no_goal.goals.clear();
  const SolutionVerdict o = check(sc, type1(0.1, true), off, &no_goal);
  EXPECT_TRUE(o.accepted) << o.reason;
  EXPECT_EQ(o.reason, "accepted (no goal)");
}

TEST(SolutionCriteria, InitialTime) {
  const Scenario sc = road_scenario();
  const Trajectory tr = constant_velocity({10, 4}, {10, 0}, 11, 0.1, 1.0);
  const SolutionVerdict r = check(sc, type1(0.1, true), tr);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.state, 0u);
  EXPECT_EQ(r.reason, "state 0: at time step 1, not the initial time step 0");
}

TEST(SolutionCriteria, InitialPosition) {
  const Scenario sc = road_scenario();
  const Trajectory tr = constant_velocity({10.15, 4}, {10, 0}, 11, 0.1);
  const SolutionVerdict r = check(sc, type1(0.1, true), tr);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.state, 0u);
  EXPECT_EQ(r.reason, "state 0: 0.15 m from the initial position (at most 0.1)");
}

TEST(SolutionCriteria, InitialSpeed) {
  const Scenario sc = road_scenario();
  const Trajectory tr = constant_velocity({10, 4}, {12.5, 0}, 11, 0.1);
  const SolutionVerdict r = check(sc, type1(0.1, true), tr);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.state, 0u);
  EXPECT_EQ(r.reason, "state 0: speed 12.5 m/s, the initial velocity is 10 (at most 2 apart)");
}

TEST(SolutionCriteria, InitialHeading) {
  const Scenario sc = road_scenario();
  const Trajectory tr = constant_velocity({10, 4}, {10 * std::cos(0.15), 10 * std::sin(0.15)}, 11, 0.1);
  const SolutionVerdict r = check(sc, type1(0.1, true), tr);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.state, 0u);
  EXPECT_EQ(r.reason, "state 0: heading 0.15 rad, 0.15 from the initial orientation 0 (at most 0.1)");
  // At rest (initial velocity 0 and the state's speed <= 0.1 m/s) the heading is not judged.
  PlanningProblem rest = sc.problems[0];
  rest.initial_velocity = 0.0;
  rest.goals.clear();
  const Trajectory still = constant_velocity({10, 4}, {0.0, 0.05}, 2, 0.1);
  const SolutionVerdict s = check(sc, type1(0.1, true), still, &rest);
  EXPECT_TRUE(s.accepted) << s.reason;
}

TEST(SolutionCriteria, StepNeedsTooMuchAcceleration) {
  const Scenario sc = road_scenario();
  Trajectory tr = constant_velocity({10, 4}, {10, 0}, 11, 0.1);
  // Step 3 -> 4 accelerates at 20 m/s^2: v 10 -> 12, x + 1.1; the later states keep 12 m/s.
  for (std::size_t k = 4; k < tr.path.size(); ++k) {
    tr.velocity[k] = {12, 0};
    tr.path[k].x = 13.0 + 1.1 + 1.2 * double(k - 4);
  }
  const SolutionVerdict r = check(sc, type1(0.1, true), tr);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.state, 3u);
  // The least |a| that meets both tolerances: the velocity asks a in [19.8, 20.2], the position [16, 24].
  EXPECT_EQ(r.reason, "step 3 -> 4: needs |a| = 19.8 m/s^2 > 11.5");
}

TEST(SolutionCriteria, StepThatNoConstantInputReproduces) {
  const Scenario sc = road_scenario();
  Trajectory tr = constant_velocity({10, 4}, {10, 0}, 11, 0.1);
  for (std::size_t k = 2; k < tr.path.size(); ++k) tr.path[k].x += 0.5;  // a jump at 2 without a change of speed
  const SolutionVerdict r = check(sc, type1(0.1, true), tr);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.state, 1u);
  EXPECT_EQ(r.reason, "step 1 -> 2: no constant input reproduces the next state within 0.02");
  // States not one time step apart.
  Trajectory gap = constant_velocity({10, 4}, {10, 0}, 11, 0.1);
  for (std::size_t k = 6; k < gap.path.size(); ++k) gap.path[k].t += 1.0;
  const SolutionVerdict g = check(sc, type1(0.1, true), gap);
  EXPECT_FALSE(g.accepted);
  EXPECT_EQ(g.state, 5u);
  EXPECT_EQ(g.reason, "step 5 -> 6: time steps 5 -> 7 (one apart expected)");
}

TEST(SolutionCriteria, SpeedAboveVMax) {
  const Scenario sc = road_scenario(0.02);  // 47 m/s is 0.94 m per step
  PlanningProblem fast = sc.problems[0];
  fast.initial_velocity = 47.0;  // type 1's v_max is 45.8 m/s
  fast.goals.clear();
  const Trajectory tr = constant_velocity({10, 4}, {47, 0}, 5, 0.02);
  const SolutionVerdict r = check(sc, type1(0.02, true), tr, &fast);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.state, 0u);
  EXPECT_EQ(r.reason, "state 0: speed 47 m/s > v_max 45.8");
  // Exactly at v_max is accepted.
  fast.initial_velocity = 45.8;
  const SolutionVerdict at = check(sc, type1(0.02, true), constant_velocity({10, 4}, {45.8, 0}, 5, 0.02), &fast);
  EXPECT_TRUE(at.accepted) << at.reason;
}

TEST(SolutionCriteria, NoStateInAGoal) {
  const Scenario sc = road_scenario();
  const Trajectory short_one = constant_velocity({10, 4}, {10, 0}, 4, 0.1);  // ends at x = 13
  const SolutionVerdict r = check(sc, type1(0.1, true), short_one);
  EXPECT_FALSE(r.accepted);
  EXPECT_FALSE(r.state);
  EXPECT_EQ(r.reason, "no state lies in a goal state (time step, position, speed and orientation)");
  // In the region, but under the goal rules too slow for the goal's velocity interval, or heading wrong.
  Scenario rules = sc;
  rules.problems[0].goals[0].velocity = Interval{20, 30};
  const Trajectory tr = constant_velocity({10, 4}, {10, 0}, 11, 0.1);
  Constraints c = type1(0.1, true);
  EXPECT_TRUE(check(rules, c, tr).accepted);  // the rule is off
  c.goal_velocity = true;
  EXPECT_EQ(check(rules, c, tr).reason, "no state lies in a goal state (time step, position, speed and orientation)");
  rules.problems[0].goals[0].velocity = Interval{9, 11};
  EXPECT_TRUE(check(rules, c, tr).accepted);
  rules.problems[0].goals[0].orientation = Interval{1.0, 2.0};
  c.goal_orientation = true;
  EXPECT_FALSE(check(rules, c, tr).accepted);
  rules.problems[0].goals[0].orientation = Interval{-0.1, 0.1};
  EXPECT_TRUE(check(rules, c, tr).accepted);
}

TEST(SolutionCriteria, Collision) {
  const Scenario sc = road_scenario();
  const Trajectory tr = constant_velocity({10, 4}, {10, 0}, 21, 0.1);  // x = 10 .. 30, through the box at 25
  const SolutionVerdict r = check(sc, type1(0.1, true), tr);
  EXPECT_FALSE(r.accepted);
  ASSERT_TRUE(r.state);
  // The body reaches 2.6 m ahead of its centre at most (the box's near face is x = 24.5): the first
  // state in contact is at x >= 21.9; it is a state before the centre reaches the box.
  EXPECT_GE(*r.state, 11u);
  EXPECT_LE(*r.state, 15u);
  const std::string k = std::to_string(*r.state);
  EXPECT_EQ(r.reason, "state " + k + ": collides with obstacle 9 at time step " + k);
  // The same trajectory with a lateral offset of 3.5 m passes the box.
  const Trajectory beside = constant_velocity({10, 1.5}, {10, 0}, 21, 0.1);
  Scenario moved = sc;
  moved.problems[0].initial = {10, 1.5, 0};
  moved.problems[0].goals[0].position = {Circle{1.5, {16, 1.5}}};
  const SolutionVerdict b = check(moved, type1(0.1, true), beside);
  EXPECT_TRUE(b.accepted) << b.reason;
}

TEST(SolutionCriteria, RectangleOffTheRoad) {
  // At y = 0.6 the centre is on the road but the rectangle (width 1.674) reaches y = -0.237.
  Scenario sc = road_scenario();
  sc.problems[0].initial = {10, 0.6, 0};
  sc.problems[0].goals[0].position = {Circle{1.5, {16, 0.6}}};
  const Trajectory tr = constant_velocity({10, 0.6}, {10, 0}, 11, 0.1);
  const SolutionVerdict r = check(sc, type1(0.1, true), tr);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.state, 0u);
  EXPECT_EQ(r.reason, "state 0: the vehicle's rectangle leaves the drivable area");
  // Off road is allowed without road keeping; at y = 0.9 (reach 0.063) the rectangle is on the road.
  EXPECT_TRUE(check(sc, type1(0.1, false), tr).accepted);
  sc.problems[0].initial = {10, 0.9, 0};
  sc.problems[0].goals[0].position = {Circle{1.5, {16, 0.9}}};
  const SolutionVerdict on = check(sc, type1(0.1, true), constant_velocity({10, 0.9}, {10, 0}, 11, 0.1));
  EXPECT_TRUE(on.accepted) << on.reason;
}

// Criterion (5) judges each state against the vehicle's own discs (constraints.radius), as CommonRoad
// does: a state whose rectangle is 0.5 m beside obstacle 9 (dt 1 s: the validator's collision world
// grows its discs by the sweep margin a_max / 8 = 1.44 m and more, for its steps) collides with nothing.
TEST(SolutionCriteria, StatesAreJudgedWithoutTheSweepMargin) {
  Scenario sc = road_scenario(1.0);
  const double y = 3.5 - 0.5 * vehicle_type(1)->width - 0.5;  // the box's face is at y = 3.5
  sc.problems[0].initial = {5, y, 0};
  sc.problems[0].goals.clear();
  const Trajectory tr = constant_velocity({5, y}, {10, 0}, 3, 1.0);  // state 2 at x = 25, beside the box
  const SolutionVerdict r = check(sc, type1(1.0, false), tr);
  EXPECT_TRUE(r.accepted) << r.reason;
}

/// Criterion (2) by brute force: whether some input a on a grid of spacing h [m/s^2] satisfies
/// |a| <= amax and simulates (x0, v0) over dt to (x1, v1) within `tol_v` [m/s] and `tol_p` [m] per
/// coordinate. Only a window around (v1 - v0) / dt is searched: an input farther than tol_v / dt from
/// it in a coordinate misses the velocity there.
bool grid_feasible(Vec2 x0, Vec2 v0, Vec2 x1, Vec2 v1, double dt, double amax, double tol_p, double tol_v, double h) {
  const Vec2 centre = (v1 - v0) / dt;
  const double half = tol_v / dt + 2 * h;
  const int n = static_cast<int>(std::ceil(half / h));
  for (int i = -n; i <= n; ++i) {
    const double ax = centre.x + i * h;
    if (std::abs(v0.x + ax * dt - v1.x) > tol_v || std::abs(x0.x + v0.x * dt + 0.5 * ax * dt * dt - x1.x) > tol_p)
      continue;
    for (int j = -n; j <= n; ++j) {
      const double ay = centre.y + j * h;
      if (ax * ax + ay * ay > amax * amax) continue;
      if (std::abs(v0.y + ay * dt - v1.y) <= tol_v && std::abs(x0.y + v0.y * dt + 0.5 * ay * dt * dt - x1.y) <= tol_p)
        return true;
    }
  }
  return false;
}

// Thousands of random state pairs near the boundary of feasibility (|a| near a_max, each coordinate
// perturbed by up to 1.5 times the tolerance): the exact decision (a box against the disc) agrees
// with the grid, except where the grid misses a feasible set thinner than its cell (then the grid
// with the tolerances and a_max grown by one cell finds it). A grid point that is feasible is a
// witness: the exact decision must accept then.
TEST(SolutionCriteria, ConstantInputDecisionMatchesGridSearch) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  const double dts[] = {0.1, 0.05, 0.2};
  const double tol = 0.02;
  int cases = 0, accepted = 0, refused = 0, within_cell = 0;
  for (int i = 0; i < 3000; ++i) {
    const double dt = dts[i % 3];
    const double amax = 11.5;
    Scenario sc;
    sc.dt = dt;
    Constraints c = with_vehicle_type({}, *vehicle_type(1), dt);
    c.max_speed = 0.0;  // criterion (3) off: only (1) and (2) can fail, and (1) passes by construction
    const Vec2 x0{u(rng) * 50, u(rng) * 50}, v0{u(rng) * 20, u(rng) * 20};
    const double mag = amax * (0.97 + 0.06 * u01(rng)), ang = u(rng) * 3.2;
    const Vec2 a{mag * std::cos(ang), mag * std::sin(ang)};
    Vec2 x1 = x0 + v0 * dt + a * (0.5 * dt * dt), v1 = v0 + a * dt;
    x1 = x1 + Vec2{u(rng), u(rng)} * (1.5 * tol);
    v1 = v1 + Vec2{u(rng), u(rng)} * (1.5 * tol);
    PlanningProblem p;
    p.initial = {x0.x, x0.y, 0};
    p.initial_velocity = norm(v0);
    p.initial_orientation = pm_orientation(v0);
    const std::vector<StateXYT> path{{x0.x, x0.y, 0}, {x1.x, x1.y, 1}};
    const std::vector<Vec2> velocity{v0, v1};
    const MotionValidator validator(sc, c);
    const SolutionVerdict r = check_solution_criteria(validator, p, path, velocity);
    if (!r.accepted) {
      ASSERT_EQ(r.state, 0u) << r.reason;
      ASSERT_EQ(r.reason.rfind("step 0 -> 1: ", 0), 0u) << r.reason;  // criterion (2), not (1)
    }
    const double h = tol / dt / 25.0;  // 25 cells across the tolerance's width in a
    const bool grid = grid_feasible(x0, v0, x1, v1, dt, amax, tol, tol, h);
    if (grid) {
      // A witness (with a little slack for rounding) that the exact decision cannot refuse.
      if (grid_feasible(x0, v0, x1, v1, dt, amax * (1 - 1e-9), tol * (1 - 1e-9), tol * (1 - 1e-9), h)) {
        ASSERT_TRUE(r.accepted) << "case " << i << ": the grid finds an input, the check refuses: " << r.reason;
      }
    } else if (r.accepted) {
      // Only a feasible set thinner than the grid's cell may be missed.
      const double dp = 0.5 * h * dt * dt, dv = h * dt;
      ASSERT_TRUE(grid_feasible(x0, v0, x1, v1, dt, amax + h, tol + dp, tol + dv, h))
          << "case " << i << ": accepted, but no input near the grid either";
      ++within_cell;
    }
    ++cases;
    (r.accepted ? accepted : refused)++;
  }
  EXPECT_EQ(cases, 3000);
  // Near the boundary: both answers are common.
  EXPECT_GT(accepted, 300);
  EXPECT_GT(refused, 300);
  EXPECT_LT(within_cell, cases / 50);
  std::printf("[ constant input ] %d cases: %d accepted, %d refused, %d within a grid cell of the boundary\n", cases,
              accepted, refused, within_cell);
}

}  // namespace
}  // namespace mortonplan
