// The common `collision` parameter (bvh | fcl | brute): every backend gives the same collision
// answers, so every planner gives the same path and the same statistics with each, for a seed.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mortonplan/core/error.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/planning_space.hpp"
#include "support/expect_throw.hpp"
#include "support/plan.hpp"

namespace mortonplan {
namespace {

PlanResult run(const Scenario& s, const std::string& planner, std::uint64_t seed, const Constraints& c,
               const test::ParamOverrides& overrides) {
  const PlannerInfo& info = find_planner(planner);
  PlanRequest req;
  req.scenario = &s;
  req.constraints = c;
  req.seed = seed;
  req.params = default_params(info);
  req.params.set("time-limit", "600");  // the iteration cap ends every run, never the clock
  for (const auto& [k, v] : overrides) req.params.set(k, v);
  return run_planner(info, req);
}

/// The statistics without the wall-clock fields.
nlohmann::json untimed(const PlanResult& r) {
  nlohmann::json j = r.stats.to_json();
  j.erase("refine_ms");
  return j;
}

TEST(CollisionParam, EveryPlannerTakesItWithDefaultBvh) {
  for (const PlannerInfo& info : planner_table()) {
    const ParamSet p = default_params(info);
    ASSERT_TRUE(p.has("collision")) << info.name;
    EXPECT_EQ(p.text("collision"), "bvh") << info.name;
  }
  EXPECT_EQ(CommonParams{}.collision, CollisionBackend::Bvh);
  EXPECT_EQ(CommonParams::collision_of(ParamSet{}), CollisionBackend::Bvh);
}

TEST(CollisionParam, UnknownBackendIsAnErrorNamingTheParameter) {
  ParamSet p = default_params(find_planner("rrt"));
  EXPECT_THROWS_MESSAGE(p.set("collision", "foo"), InputError, ::testing::StartsWith("--collision: "));
  p.set("collision", "fcl");
  EXPECT_EQ(CommonParams::from(p).collision, CollisionBackend::Fcl);
  EXPECT_EQ(CommonParams::collision_of(p), CollisionBackend::Fcl);
}

TEST(CollisionParam, PlanningSpaceHandsItToItsValidator) {
  const Scenario s = generate_synthetic({100.0, 10, 5, 1});
  for (const char* name : {"bvh", "fcl", "brute"}) {
    PlanRequest req;
    req.scenario = &s;
    req.params = default_params(find_planner("rrt"));
    req.params.set("collision", name);
    const PlanningSpace space(req);
    EXPECT_EQ(choice_name(kCollisionBackendChoices, space.validator().collision().backend()), name);
  }
}

// Same path, iterations, tree and statistics with every backend: rrt and rrt-morton (the memo
// skips checks, so its statistics depend on every answer), with and without refine.
TEST(CollisionParam, PlannersGiveTheSamePathsWithEveryBackend) {
  int solved = 0, runs = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const SyntheticConfig cfg{seed % 2 ? 100.0 : 50.0, seed <= 2 ? 10 : 100, int(5 * seed), seed};
    const Scenario s = generate_synthetic(cfg);
    Constraints c;
    c.road_keeping = true;
    for (const char* planner : {"rrt", "rrt-morton"}) {
      for (const char* refine : {"false", "true"}) {
        const test::ParamOverrides base = {{"max-iterations", "20000"}, {"refine", refine}};
        test::ParamOverrides with = base;
        with.push_back({"collision", "bvh"});
        const PlanResult ref = run(s, planner, seed, c, with);
        ++runs;
        solved += ref.status == PlanStatus::Solved;
        for (const char* backend : {"fcl", "brute"}) {
          with.back().second = backend;
          const PlanResult r = run(s, planner, seed, c, with);
          const std::string what = synthetic_name(cfg) + " " + planner + " refine=" + refine + " " + backend;
          EXPECT_EQ(r.status, ref.status) << what;
          EXPECT_EQ(r.path, ref.path) << what;
          EXPECT_EQ(r.iterations, ref.iterations) << what;
          EXPECT_EQ(r.tree_nodes, ref.tree_nodes) << what;
          EXPECT_EQ(untimed(r), untimed(ref)) << what;
        }
      }
    }
  }
  EXPECT_GE(solved, runs / 2);
}

}  // namespace
}  // namespace mortonplan
