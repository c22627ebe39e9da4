// Every memo planner (every store) solves at least as many problems as the same planner without a
// store, within the same iteration limits: on generated narrow-time-window gates and on the shared
// CommonRoad cases where the memo once made the search fail (docs/memo.md, "Robustness"). Limits
// are iterations, never wall clock, so the counts are deterministic.

#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mortonplan/io/commonroad_reader.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "mortonplan/planner/planner.hpp"
#include "support/plan.hpp"

namespace mortonplan::test {
namespace {

struct Variant {
  std::string planner;
  std::string store;  ///< "none" = the baseline
};

/// Solved runs of `v` over scenarios x seeds with `limit` iterations (and an hour of wall clock,
/// which no run comes near: the iteration limit decides).
int solved(const std::vector<Scenario>& scenarios, const Constraints& c, const Variant& v,
           const std::vector<std::uint64_t>& seeds, long long limit, const ParamOverrides& extra) {
  int n = 0;
  for (const Scenario& s : scenarios)
    for (const std::uint64_t seed : seeds) {
      ParamOverrides p{{"max-iterations", std::to_string(limit)}, {"time-limit", "3600"}};
      if (v.planner != "rrt") p.push_back({"store", v.store});
      if (v.store != "none") p.insert(p.end(), extra.begin(), extra.end());
      const PlanResult r = plan(s, v.planner, seed, c, p);
      n += r.status == PlanStatus::Solved;
    }
  return n;
}

/// For each planner over a store, its baseline ("rrt" for rrt-morton, store none for the others)
/// and each store.
void expect_memo_not_worse(const std::vector<Scenario>& scenarios, const Constraints& c,
                           const std::vector<std::string>& planners, const std::vector<std::string>& stores,
                           const std::vector<std::uint64_t>& seeds, long long limit, const std::string& set,
                           const ParamOverrides& memo_params = {}) {
  for (const std::string& planner : planners) {
    const Variant base{planner == "rrt-morton" ? "rrt" : planner, "none"};
    const int b = solved(scenarios, c, base, seeds, limit, {});
    EXPECT_GT(b, 0) << set << ": the baseline " << base.planner << " solves nothing (the set tests nothing)";
    for (const std::string& store : stores) {
      const int m = solved(scenarios, c, {planner, store}, seeds, limit, memo_params);
      EXPECT_GE(m, b) << set << ": " << planner << " --store " << store << " solved " << m << ", its baseline "
                      << base.planner << " " << b;
    }
  }
}

// Narrow time windows (docs/memo.md, "Robustness"). Measured cause: rrt-morton's unguarded node
// answers (nn-guard 0, the paper's rule and the default) lose RRT's Voronoi bias and it solves fewer
// of these gates than rrt; without node answers (the collision memo alone) it solves as many as rrt.
// With nn-guard 3 every store solves at least as many; st-connect and st-rrt-star do at the default.
const ParamOverrides kGuard{{"nn-guard", "3"}};

TEST(MemoRobustness, NarrowTimeWindowGates) {
  // The generator's gate style: l = 100, T = 50, no moving boxes, windows of 1-4 steps.
  std::vector<Scenario> gates;
  for (std::uint64_t seed = 1; seed <= 4; ++seed)
    gates.push_back(generate_synthetic({100.0, 50, 0, seed, SyntheticStyle::Gate, 0.0, static_cast<int>(seed)}));
  Constraints c;
  c.road_keeping = true;
  expect_memo_not_worse(gates, c, {"rrt-morton"}, {"linear", "hashed", "cam"}, {1, 2, 3, 4, 5, 6}, 30000, "gates",
                        kGuard);
  expect_memo_not_worse(gates, c, {"st-connect"}, {"linear", "hashed", "cam"}, {1, 2}, 30000, "gates");
  expect_memo_not_worse(gates, c, {"st-rrt-star"}, {"hashed"}, {1, 2, 3, 4, 5, 6}, 30000, "gates");
}

/// The shared scenario, or nullopt (the test then skips).
std::optional<Scenario> shared(const std::string& rel) {
  const std::filesystem::path file = std::filesystem::path(MORTONPLAN_SHARED_DATA) / "commonroad/scenarios" / rel;
  if (!std::filesystem::exists(file)) return std::nullopt;
  return read_commonroad(file);
}

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

// DEU_Flensburg-16_1_T-1 (goal time [99, 100] of 100 steps): the cases where the store's nearest
// node leads the unguarded search into the iteration limit (200 000, the default); with
// nn-guard 3 every one is solved.

TEST(MemoRobustness, FlensburgCases) {
  const auto s = shared("2020a/DEU_Flensburg-16_1_T-1.xml");
  if (!s) GTEST_SKIP() << "shared CommonRoad data absent";
  if (kSanitized) GTEST_SKIP() << "200 000-iteration runs: too slow under a sanitizer";
  const std::vector<Scenario> one{*s};
  Constraints c;
  c.road_keeping = true;
  expect_memo_not_worse(one, c, {"rrt-morton"}, {"hashed"}, {3}, 200000, "Flensburg seed 3", kGuard);
  Constraints fast = c;
  fast.max_speed = 40.0 * s->dt;
  expect_memo_not_worse(one, fast, {"rrt-morton"}, {"cam"}, {1, 2, 3}, 200000, "Flensburg max-speed 40", kGuard);
  expect_memo_not_worse(one, fast, {"rrt-morton"}, {"linear"}, {1}, 200000, "Flensburg max-speed 40", kGuard);
  Constraints disc = c;
  disc.radius = 1.0;
  expect_memo_not_worse(one, disc, {"rrt-morton"}, {"hashed"}, {1}, 200000, "Flensburg radius 1", kGuard);
}

}  // namespace
}  // namespace mortonplan::test
