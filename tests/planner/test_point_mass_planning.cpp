// Planning with the point-mass vehicle model (Constraints::point_mass): rrt, rrt-linear and rrt-morton
// on small synthetic scenarios give trajectories that start at the problem's state and velocity, hold
// a state per time step, keep |a| <= a_max, and pass validate_trajectory and CommonRoad's criteria;
// the planners without the model refuse it; and the CLI's vehicle options.
//
// Units: positions in map units (metres), t in time steps, PlanResult::velocity in map units per step.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/collision/solution_check.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/core/vehicle.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/search_params.hpp"
#include "mortonplan/service/constraint_options.hpp"
#include "mortonplan/service/run_config.hpp"
#include "support/expect_throw.hpp"
#include "support/plan.hpp"

namespace mortonplan {
namespace {

using test::plan;

/// Small synthetic scenarios (the paper's boxes), with dt [s per step] set so that the vehicle's
/// limits matter on the map: at dt 0.25 s type 1 has a_max 0.72 per step^2 and v_max 11.45 per step.
/// The last two start moving (6 m/s at 0.7 rad) on a lanelet 10 wider than the map on every side,
/// where they keep the road (Scenario::info.tags "road").
std::vector<Scenario> scenarios() {
  std::vector<Scenario> out;
  for (const SyntheticConfig& cfg :
       {SyntheticConfig{30.0, 20, 3, 1}, SyntheticConfig{40.0, 30, 5, 2}, SyntheticConfig{30.0, 30, 6, 3},
        SyntheticConfig{50.0, 40, 10, 4}, SyntheticConfig{30.0, 20, 4, 5}, SyntheticConfig{40.0, 30, 8, 6}}) {
    Scenario sc = generate_synthetic(cfg);
    sc.dt = 0.25;
    if (cfg.seed >= 5) {
      const double l = cfg.map_size;
      sc.lanelets[0].right_bound = {{-10, -10}, {l + 10, -10}};
      sc.lanelets[0].left_bound = {{-10, l + 10}, {l + 10, l + 10}};
      sc.problems[0].initial_velocity = 6.0;
      sc.problems[0].initial_orientation = 0.7;
      sc.info.tags = "road";
    }
    out.push_back(std::move(sc));
  }
  return out;
}

/// Vehicle type 1; road keeping only where the lanelet holds the start's rectangle (the synthetic
/// map's lanelet starts at the start's corner, where the rectangle is mostly off it).
Constraints point_mass(const Scenario& sc) {
  Constraints c = with_vehicle_type({}, *vehicle_type(1), sc.dt);
  c.road_keeping = sc.info.tags == "road";
  return c;
}

test::ParamOverrides params(bool refine, const char* store = nullptr) {
  test::ParamOverrides p = test::iterations_only(4000, refine);
  if (store) p.emplace_back("store", store);
  return p;
}

/// Every property a solved point-mass result must have; the name in the messages says which run.
void expect_valid_trajectory(const Scenario& sc, const Constraints& c, const PlanResult& r, const std::string& name) {
  const PlanningProblem& problem = sc.problems[0];
  ASSERT_EQ(r.velocity.size(), r.path.size()) << name;
  ASSERT_FALSE(r.path.empty()) << name;
  EXPECT_EQ(r.path[0].x, problem.initial.x) << name;
  EXPECT_EQ(r.path[0].y, problem.initial.y) << name;
  const Vec2 v0 = initial_velocity_vector(problem, sc.dt);
  EXPECT_EQ(r.velocity[0].x, v0.x) << name;
  EXPECT_EQ(r.velocity[0].y, v0.y) << name;
  for (std::size_t k = 0; k < r.path.size(); ++k) {
    EXPECT_EQ(r.path[k].t, problem.initial.t + double(k)) << name << " state " << k;
    EXPECT_LE(norm(r.velocity[k]), c.max_speed + 1e-9) << name << " state " << k;
    if (k == 0) continue;
    EXPECT_LE(norm(r.velocity[k] - r.velocity[k - 1]), c.max_accel * (1 + 1e-12)) << name << " step " << k;
    const Vec2 mid = r.path[k - 1].xy() + (r.velocity[k - 1] + r.velocity[k]) * 0.5;
    EXPECT_LE(norm(r.path[k].xy() - mid), MotionValidator::kPmStepTolerance) << name << " step " << k;
  }
  const MotionValidator fresh(sc, c);
  const ValidationReport report = validate_trajectory(fresh, problem, r.path, r.velocity);
  EXPECT_TRUE(report.valid) << name << ": " << report.reason;
  // CommonRoad's acceptance criteria, velocities in m/s.
  std::vector<Vec2> mps;
  for (const Vec2 v : r.velocity) mps.push_back(v / sc.dt);
  const SolutionVerdict verdict = check_solution_criteria(fresh, problem, r.path, mps);
  EXPECT_TRUE(verdict.accepted) << name << ": " << verdict.reason;
}

// rrt, rrt-linear and rrt-morton (stores hashed, linear, cam) with the point-mass model, seeds 1-5,
// with and without refinement: every solved trajectory is valid; rrt and rrt-linear build the same
// tree (exact nearest neighbours), so they give the same trajectory.
TEST(PointMassPlanning, SolvedTrajectoriesAreValid) {
  int runs = 0, solved = 0, refined_shorter = 0;
  std::size_t states = 0;
  for (const Scenario& sc : scenarios()) {
    const Constraints c = point_mass(sc);
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      for (const bool refine : {false, true}) {
        const std::string tag = sc.info.benchmark_id + " seed " + std::to_string(seed) + (refine ? " refined" : "");
        const PlanResult rrt = plan(sc, "rrt", seed, c, params(refine));
        const PlanResult linear = plan(sc, "rrt-linear", seed, c, params(refine));
        ++runs;
        ASSERT_EQ(rrt.status, linear.status) << tag;
        if (rrt.status == PlanStatus::Solved) {
          ++solved;
          states += rrt.path.size();
          expect_valid_trajectory(sc, c, rrt, "rrt " + tag);
          EXPECT_EQ(rrt.path, linear.path) << tag;
          EXPECT_EQ(rrt.velocity, linear.velocity) << tag;
          if (refine && rrt.stats.refine && rrt.stats.refine->length_xy_unrefined > length_xy(rrt.path) + 1e-9)
            ++refined_shorter;
        } else {
          EXPECT_TRUE(rrt.velocity.empty()) << tag;
        }
        for (const char* store : {"hashed", "linear", "cam"}) {
          const PlanResult m = plan(sc, "rrt-morton", seed, c, params(refine, store));
          ++runs;
          if (m.status != PlanStatus::Solved) continue;
          ++solved;
          expect_valid_trajectory(sc, c, m, std::string("rrt-morton ") + store + " " + tag);
        }
      }
    }
  }
  std::printf("[ point mass ] %d runs, %d solved, %d refined shorter; rrt's trajectories: %zu states in all\n", runs,
              solved, refined_shorter, states);
  EXPECT_GE(solved, runs * 3 / 4);
}

// The bidirectional planners with the point-mass model (planner/detail/pm_search.hpp): st-connect
// without a store and with the hashed and CAM stores, and st-rrt-star to its first solution and as an
// anytime search, seeds 1-5, with and without refinement. Every solved trajectory is valid; an anytime
// run's progress falls strictly, ends at the returned path's (x, y, w*t) length (the cost it reports,
// before refinement), and is never costlier than the same seed's first solution.
TEST(PointMassPlanning, BidirectionalPlannersGiveValidTrajectories) {
  int runs = 0, solved = 0, improved = 0;
  for (const Scenario& sc : scenarios()) {
    const Constraints c = point_mass(sc);
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      for (const bool refine : {false, true}) {
        const std::string tag = sc.info.benchmark_id + " seed " + std::to_string(seed) + (refine ? " refined" : "");
        for (const char* store : {"none", "hashed", "cam"}) {
          const PlanResult r = plan(sc, "st-connect", seed, c, params(refine, store));
          ++runs;
          if (r.status != PlanStatus::Solved) continue;
          ++solved;
          expect_valid_trajectory(sc, c, r, std::string("st-connect ") + store + " " + tag);
        }
        test::ParamOverrides first = params(refine), anytime = params(refine);
        anytime.emplace_back("anytime", "8e7");  // the iteration limit ends it
        const PlanResult r1 = plan(sc, "st-rrt-star", seed, c, first);
        const PlanResult ra = plan(sc, "st-rrt-star", seed, c, anytime);
        runs += 2;
        ASSERT_EQ(r1.status, ra.status) << tag;
        if (r1.status != PlanStatus::Solved) continue;
        solved += 2;
        expect_valid_trajectory(sc, c, r1, "st-rrt-star " + tag);
        expect_valid_trajectory(sc, c, ra, "st-rrt-star anytime " + tag);
        ASSERT_FALSE(ra.progress.empty()) << tag;
        for (std::size_t k = 1; k < ra.progress.size(); ++k)
          EXPECT_LT(ra.progress[k].cost, ra.progress[k - 1].cost) << tag << " improvement " << k;
        EXPECT_LE(ra.progress.back().cost, ra.progress.front().cost) << tag;
        if (ra.progress.size() > 1) ++improved;
        if (!refine) {
          const double w = SearchParams{}.time_weight;
          EXPECT_NEAR(ra.progress.back().cost, length_xyt(ra.path, w), 1e-9 * (1 + ra.progress.back().cost)) << tag;
          EXPECT_NEAR(r1.progress.front().cost, ra.progress.front().cost, 1e-9 * (1 + r1.progress.front().cost))
              << tag << ": the anytime run's first solution is the first run's";
        }
      }
    }
  }
  std::printf("[ point mass ] bidirectional: %d runs, %d solved, %d anytime runs improved\n", runs, solved, improved);
  EXPECT_GE(solved, runs * 3 / 4);
  EXPECT_GT(improved, 0);
}

// The paper's suite with the point mass (off road: its start is the map's corner), every planner
// with the model and every store, seeds 1-5: a solved result has passed validate_trajectory (a
// planner whose path fails it reports "internal error"), and none does. Caught a join built on a
// node that an earlier repair in the same iteration had removed.
TEST(PointMassPlanning, PaperSuiteNeverGivesAnInvalidTrajectory) {
  int runs = 0, solved = 0;
  for (const SyntheticConfig& cfg : paper_suite_configs()) {
    const Scenario sc = generate_synthetic(cfg);
    Constraints c = with_vehicle_type({}, *vehicle_type(1), sc.dt);
    c.road_keeping = false;
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const std::string tag = sc.info.benchmark_id + " seed " + std::to_string(seed);
      for (const char* store : {"none", "hashed", "cam"}) {
        for (const char* name : {"st-connect", "rrt-morton"}) {
          const PlanResult r = plan(sc, name, seed, c, params(false, store));
          ++runs;
          EXPECT_THAT(r.message, testing::Not(testing::HasSubstr("internal error")))
              << name << " " << store << " " << tag;
          if (r.status == PlanStatus::Solved) ++solved;
        }
      }
      const PlanResult r = plan(sc, "st-rrt-star", seed, c, params(false));
      ++runs;
      EXPECT_THAT(r.message, testing::Not(testing::HasSubstr("internal error"))) << "st-rrt-star " << tag;
      if (r.status == PlanStatus::Solved) ++solved;
    }
  }
  std::printf("[ point mass ] paper suite: %d runs, %d solved\n", runs, solved);
  EXPECT_GE(solved, runs / 2);
}

// The planners without the model refuse it before planning.
TEST(PointMassPlanning, PlannersWithoutTheModelRefuseIt) {
  const Scenario sc = scenarios()[0];
  const Constraints c = point_mass(sc);
  for (const char* name : {"rrt-star"}) {
    EXPECT_FALSE(find_planner(name).capabilities.point_mass) << name;
    EXPECT_THROWS_MESSAGE(plan(sc, name, 1, c), InputError,
                          testing::StartsWith("--vehicle: planner '" + std::string(name) + "'"));
  }
  for (const char* name : {"rrt", "rrt-linear", "rrt-morton", "st-connect", "st-rrt-star"})
    EXPECT_TRUE(find_planner(name).capabilities.point_mass) << name;
}

// A start already in the goal: the trajectory of one state, at the initial velocity.
TEST(PointMassPlanning, StartInTheGoal) {
  Scenario sc = scenarios()[0];
  sc.problems[0].goals[0].position = {Circle{2.0, {0, 0}}};
  sc.problems[0].initial_velocity = 4.0;  // [m/s] along the initial orientation 0
  const Constraints c = point_mass(sc);
  for (const char* name : {"rrt", "rrt-morton", "st-connect", "st-rrt-star"}) {
    const PlanResult r = plan(sc, name, 1, c, params(false));
    ASSERT_EQ(r.status, PlanStatus::Solved) << name << ": " << r.message;
    ASSERT_EQ(r.path.size(), 1u) << name;
    ASSERT_EQ(r.velocity.size(), 1u) << name;
    EXPECT_DOUBLE_EQ(r.velocity[0].x, 1.0) << name;  // 4 m/s * 0.25 s per step
    EXPECT_EQ(r.velocity[0].y, 0.0) << name;
  }
}

// The CLI's vehicle options (--vehicle, --vehicle-type, --max-accel) through apply_constraint_options.
TEST(PointMassOptions, VehicleTypeAndMaxAccel) {
  Scenario sc = scenarios()[0];
  sc.dt = 0.1;
  const Constraints base = default_constraints(sc);
  ASSERT_FALSE(base.point_mass);
  ConstraintOptions o;
  o.vehicle = "pm";
  const Constraints pm = apply_constraint_options(base, sc, o);
  EXPECT_TRUE(pm.point_mass);
  EXPECT_EQ(pm.vehicle_type, 1);
  EXPECT_EQ(pm, with_vehicle_type(base, *vehicle_type(1), 0.1));
  EXPECT_NEAR(pm.max_accel, 0.115, 1e-15);
  EXPECT_NEAR(pm.max_speed, 4.58, 1e-15);
  EXPECT_EQ(pm.road_keeping, base.road_keeping);

  o.vehicle_type = 3;
  EXPECT_EQ(apply_constraint_options(base, sc, o), with_vehicle_type(base, *vehicle_type(3), 0.1));
  o.max_accel_mps2 = 8.0;
  Constraints slower = apply_constraint_options(base, sc, o);
  EXPECT_EQ(slower.vehicle_type, 3);
  EXPECT_NEAR(slower.max_accel, 0.08, 1e-15);
  // --radius and --max-speed replace what the vehicle gave.
  o.radius = 3.0;
  o.max_speed_mps = 20.0;
  slower = apply_constraint_options(base, sc, o);
  EXPECT_EQ(slower.radius, 3.0);
  EXPECT_NEAR(slower.max_speed, 2.0, 1e-15);

  // --vehicle-type alone on a scenario already under the model keeps it and changes the type.
  ConstraintOptions t2;
  t2.vehicle_type = 2;
  EXPECT_EQ(apply_constraint_options(pm, sc, t2), with_vehicle_type(pm, *vehicle_type(2), 0.1));
  // --vehicle none clears the model.
  ConstraintOptions none;
  none.vehicle = "none";
  const Constraints cleared = apply_constraint_options(pm, sc, none);
  EXPECT_FALSE(cleared.point_mass);
  EXPECT_EQ(cleared.vehicle_type, 0);
  EXPECT_EQ(cleared.max_accel, 0.0);
  EXPECT_EQ(cleared.radius, 0.0);
  EXPECT_EQ(cleared.max_speed, 0.0);
}

TEST(PointMassOptions, Errors) {
  const Scenario sc = scenarios()[0];
  const Constraints base = default_constraints(sc);
  for (const double bad : {4.0, 1.5, 0.0, -1.0}) {
    ConstraintOptions o;
    o.vehicle = "pm";
    o.vehicle_type = bad;
    EXPECT_THROWS_MESSAGE(apply_constraint_options(base, sc, o), InputError,
                          testing::StartsWith("--vehicle-type: expected 1, 2 or 3"));
  }
  ConstraintOptions type_only;
  type_only.vehicle_type = 2;
  EXPECT_THROWS_MESSAGE(apply_constraint_options(base, sc, type_only), InputError,
                        testing::StrEq("--vehicle-type: only with the point-mass model (--vehicle pm)"));
  ConstraintOptions none_and_type;
  none_and_type.vehicle = "none";
  none_and_type.vehicle_type = 2;
  EXPECT_THROWS_MESSAGE(apply_constraint_options(base, sc, none_and_type), InputError,
                        testing::StrEq("--vehicle-type: only with the point-mass model (--vehicle pm)"));
  ConstraintOptions accel_only;
  accel_only.max_accel_mps2 = 5.0;
  EXPECT_THROWS_MESSAGE(apply_constraint_options(base, sc, accel_only), InputError,
                        testing::StrEq("--max-accel: only with the point-mass model (--vehicle pm)"));
  for (const double bad : {0.0, -2.0, std::nan("")}) {
    ConstraintOptions o;
    o.vehicle = "pm";
    o.max_accel_mps2 = bad;
    EXPECT_THROWS_MESSAGE(apply_constraint_options(base, sc, o), InputError, testing::StartsWith("--max-accel: "));
  }

  ConstraintOptions o;
  EXPECT_THROWS_MESSAGE(set_constraint_option(o, "vehicle", "x"), InputError,
                        testing::StrEq("--vehicle: expected one of pm|none, got 'x'"));
  set_constraint_option(o, "vehicle", "pm");
  EXPECT_EQ(o.vehicle, "pm");
  set_constraint_option(o, "vehicle-type", "2");
  EXPECT_EQ(o.vehicle_type, 2.0);
  set_constraint_option(o, "max-accel", "9.5");
  EXPECT_EQ(o.max_accel_mps2, 9.5);
  EXPECT_EQ(apply_constraint_options(base, sc, o).vehicle_type, 2);
  // The text form of an out-of-range type is refused when it is read (the table's range [1, 3]).
  EXPECT_THROWS_MESSAGE(set_constraint_option(o, "vehicle-type", "4"), InputError,
                        testing::StrEq("--vehicle-type: 4 is out of range [1, 3]"));
  EXPECT_THROWS_MESSAGE(set_constraint_option(o, "vehicle-type", "0"), InputError,
                        testing::StrEq("--vehicle-type: 0 is out of range [1, 3]"));
  // The options as arguments, in the table's order.
  ConstraintOptions args;
  args.vehicle = "pm";
  args.vehicle_type = 3;
  args.max_accel_mps2 = 7.25;
  EXPECT_EQ(constraint_option_args(args),
            (std::vector<std::string>{"--vehicle", "pm", "--vehicle-type", "3", "--max-accel", "7.25"}));
}

}  // namespace
}  // namespace mortonplan
