// A validator lent by the request (PlanRequest::validator): built once for a scenario, reused by
// many runs. Every planner gives the same result with it as with its own, refinement included; a
// validator for another scenario, other constraints or another backend is refused; threads may
// share one.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "mortonplan/collision/motion_validator.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/planning_space.hpp"
#include "support/expect_throw.hpp"
#include "support/plan.hpp"

namespace mortonplan {
namespace {

/// A synthetic scenario planned with a disc, a speed limit and road keeping (its lanelet).
Constraints road_constraints() {
  Constraints c;
  c.radius = 0.5;
  c.max_speed = 4.0;
  c.road_keeping = true;
  return c;
}

PlanRequest request(const Scenario& s, const Constraints& c, const std::string& planner, std::uint64_t seed,
                    const test::ParamOverrides& overrides) {
  PlanRequest req;
  req.scenario = &s;
  req.constraints = c;
  req.seed = seed;
  req.params = default_params(find_planner(planner));
  for (const auto& [k, v] : overrides) req.params.set(k, v);
  return req;
}

/// The result without its wall-clock figures.
nlohmann::json untimed(const PlanResult& r) {
  nlohmann::json j = r.stats.to_json();
  j.erase("refine_ms");
  j.erase("first_solution_ms");
  j["status"] = r.status == PlanStatus::Solved;
  j["iterations"] = r.iterations;
  j["tree_nodes"] = r.tree_nodes;
  j["message"] = r.message;
  return j;
}

TEST(LentValidator, EveryPlannerGivesTheResultOfItsOwn) {
  const Scenario s = generate_synthetic({100.0, 100, 5, 1});
  const Constraints c = road_constraints();
  const MotionValidator lent(s, c);
  int solved = 0;
  for (const PlannerInfo& info : planner_table()) {
    for (std::uint64_t seed = 1; seed <= 2; ++seed) {
      SCOPED_TRACE(info.name + " seed " + std::to_string(seed));
      // Seed 2 refines: the refinement uses the lent validator too.
      PlanRequest req = request(s, c, info.name, seed, test::iterations_only(20000, seed == 2));
      const PlanResult own = run_planner(info, req);
      req.validator = &lent;
      const PlanResult with = run_planner(info, req);
      EXPECT_EQ(with.path, own.path);
      EXPECT_EQ(untimed(with), untimed(own));
      solved += own.status == PlanStatus::Solved;
    }
  }
  EXPECT_GE(solved, 2 * int(planner_table().size()) - 2);
}

TEST(LentValidator, AValidatorForAnotherRequestIsRefused) {
  const Scenario s = generate_synthetic({100.0, 100, 5, 1});
  const Scenario copy = s;  // equal, but another object
  const Constraints c = road_constraints();
  const MotionValidator lent(s, c);
  const PlannerInfo& rrt = find_planner("rrt");
  PlanRequest req = request(s, c, "rrt", 1, {});
  req.validator = &lent;
  EXPECT_EQ(&PlanningSpace(req).validator(), &lent);

  PlanRequest other_scenario = req;
  other_scenario.scenario = &copy;
  EXPECT_THROWS_MESSAGE(run_planner(rrt, other_scenario), InputError,
                        ::testing::StrEq("plan request: the validator it lends was built for another scenario object"));

  PlanRequest other_constraints = req;
  other_constraints.constraints.radius = 0.25;
  EXPECT_THROWS_MESSAGE(run_planner(rrt, other_constraints), InputError,
                        ::testing::StrEq("plan request: the validator it lends was built for other constraints than "
                                         "the request's (traffic rules: none, the request's: none; radius 0.5, "
                                         "the request's 0.25)"));
  other_constraints.constraints = c;
  other_constraints.constraints.speed_limits = true;
  EXPECT_THROWS_MESSAGE(run_planner(rrt, other_constraints), InputError,
                        ::testing::HasSubstr("traffic rules: none, the request's: speed limits;"));

  PlanRequest other_backend = req;
  other_backend.params.set("collision", "fcl");
  EXPECT_THROWS_MESSAGE(run_planner(rrt, other_backend), InputError,
                        ::testing::StrEq("plan request: the validator it lends was built for collision backend bvh, "
                                         "the request's collision parameter is fcl"));
  const MotionValidator fcl(s, c, CollisionBackend::Fcl);
  other_backend.validator = &fcl;
  EXPECT_EQ(run_planner(rrt, other_backend).path, run_planner(rrt, request(s, c, "rrt", 1, {})).path);
}

// Runs in threads that share one validator give the paths of runs each with its own.
TEST(LentValidator, ThreadsMayShareOne) {
  const Scenario s = generate_synthetic({100.0, 100, 10, 2});
  const Constraints c = road_constraints();
  const MotionValidator lent(s, c);
  const std::vector<std::string> planners = {"rrt", "rrt-morton", "st-connect", "rrt-star"};
  std::vector<PlanResult> alone(planners.size() * 2), shared(planners.size() * 2);
  for (std::size_t i = 0; i < alone.size(); ++i)
    alone[i] = run_planner(find_planner(planners[i / 2]),
                           request(s, c, planners[i / 2], 1 + i % 2, test::iterations_only(5000, false)));
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < shared.size(); ++i)
    threads.emplace_back([&, i] {
      PlanRequest req = request(s, c, planners[i / 2], 1 + i % 2, test::iterations_only(5000, false));
      req.validator = &lent;
      shared[i] = run_planner(find_planner(planners[i / 2]), req);
    });
  for (std::thread& t : threads) t.join();
  for (std::size_t i = 0; i < alone.size(); ++i) {
    SCOPED_TRACE(planners[i / 2] + " seed " + std::to_string(1 + i % 2));
    EXPECT_EQ(shared[i].path, alone[i].path);
    EXPECT_EQ(shared[i].iterations, alone[i].iterations);
  }
}

}  // namespace
}  // namespace mortonplan
