#include <gtest/gtest.h>

#include <filesystem>
#include <utility>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/io/commonroad_reader.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/rrt_morton.hpp"
#include "support/plan.hpp"

namespace mortonplan {
namespace {

using test::plan;

// Safety by construction: with every store and with cells from tiny to huge (huge cells make the
// collision memo skip most exact checks, so the final check and subtree repair run often), every
// solved path is exactly valid.
TEST(RrtMorton, EverySolvedPathIsExactlyValid) {
  int solved = 0, runs = 0, repaired = 0, memo_nn_hits = 0, skipped = 0;
  int solved_small = 0, runs_small = 0;  // with the paper's small cells and the defaults
  for (std::uint64_t s = 1; s <= 60; ++s) {
    const SyntheticConfig cfg{s % 2 ? 30.0 : 50.0, s % 3 ? 20 : 40, int(3 + s % 10), s};
    const Scenario scenario = generate_synthetic(cfg);
    Constraints c;
    c.road_keeping = true;
    const MotionValidator validator(scenario, c);
    for (const char* store : {"linear", "hashed"}) {
      // (resolution, col-mask-bits): the paper's small shared cells, the defaults (32-unit node
      // cells, 2-unit collision cells), and huge shared cells.
      for (const auto& [resolution, col_bits] : {std::pair{"0.03125", "-1"}, {"0.5", "6"}, {"1", "-1"}}) {
        // The paper's final-check-only verification with one store, verify-on-extend with the other.
        const char* verify = std::string(store) == "linear" ? "goal" : "extend";
        ++runs;
        const bool small = std::string(resolution) != "1";
        runs_small += small;
        const PlanResult r = plan(scenario, "rrt-morton", s, c,
                                  {{"store", store}, {"resolution", resolution}, {"col-mask-bits", col_bits}, {"verify", verify},
                                   {"max-iterations", "20000"}});
        repaired += r.stats.at("final_check_failures") > 0;
        memo_nn_hits += int(r.stats.at("memo_nn_hits"));
        skipped += int(r.stats.at("collision_memo_hits"));
        if (r.status != PlanStatus::Solved) continue;
        ++solved;
        solved_small += small;
        const ValidationReport v = validate_path(validator, scenario.problems[0], r.path);
        EXPECT_TRUE(v.valid) << synthetic_name(cfg) << " " << store << " res " << resolution << ": " << v.reason;
      }
    }
  }
  // Huge cells degrade the tree (more iterations than the 20000 cap); the others must not.
  EXPECT_GE(solved_small, runs_small * 9 / 10);
  EXPECT_GE(solved, runs / 2);
  EXPECT_GT(repaired, 0) << "the final-check repair path was never exercised";
  EXPECT_GT(memo_nn_hits, 0);
  EXPECT_GT(skipped, 0);
}

TEST(RrtMorton, DeterministicForASeedAndEncoderIndependent) {
  const Scenario s = generate_synthetic({100.0, 100, 10, 4});
  Constraints c;
  c.road_keeping = true;
  const PlanResult a = plan(s, "rrt-morton", 5, c, {{"morton", "portable"}});
  const PlanResult b = plan(s, "rrt-morton", 5, c, {{"morton", "portable"}});
  ASSERT_EQ(a.status, PlanStatus::Solved);
  EXPECT_EQ(a.path, b.path);
  if (resolve_morton_impl("auto") == "bmi2") {
    const PlanResult d = plan(s, "rrt-morton", 5, c, {{"morton", "bmi2"}});
    EXPECT_EQ(a.path, d.path);  // both encoders give identical codes
  }
}

// The hardware store model and the paper's software store are both fully associative with the same
// rules: they build the same tree; only the CAM reports instruction counts and cycles.
TEST(RrtMorton, CamStoreBuildsTheLinearStoresTree) {
  int runs = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const Scenario s = generate_synthetic({seed % 2 ? 30.0 : 100.0, 20, 3 + int(seed), seed});
    Constraints c;
    c.road_keeping = true;
    for (const char* nn : {"best", "newest"}) {
      for (const char* col : {"-1", "6"}) {
        const test::ParamOverrides common{{"memo-nn", nn}, {"col-mask-bits", col}, {"max-iterations", "20000"}};
        test::ParamOverrides lin = common, cam = common;
        lin.emplace_back("store", "linear");
        cam.emplace_back("store", "cam");
        cam.emplace_back("cam-latency", "5");
        const PlanResult a = plan(s, "rrt-morton", seed, c, lin);
        const PlanResult b = plan(s, "rrt-morton", seed, c, cam);
        ++runs;
        EXPECT_EQ(a.status, b.status);
        EXPECT_EQ(a.path, b.path) << "seed " << seed << " " << nn << " col " << col;
        EXPECT_EQ(a.iterations, b.iterations);
        for (const char* k : {"memo_nn_hits", "collision_memo_hits", "store_evictions", "store_updates",
                              "final_check_failures"})
          EXPECT_EQ(a.stats.at(k), b.stats.at(k)) << k;
        EXPECT_EQ(a.stats.count("cam_cycles"), 0u);
        ASSERT_GT(b.stats.at("cam_instructions"), 0.0);
        EXPECT_EQ(b.stats.at("cam_cycles"), 5 * b.stats.at("cam_instructions"));
        // One instruction per store operation: an update per write, a lookup per read.
        EXPECT_EQ(b.stats.at("cam_update"), b.stats.at("store_updates"));
        EXPECT_EQ(b.stats.at(std::string(nn) == "best" ? "cam_line" : "cam_nn"), b.stats.at("memo_nn_lookups"));
        EXPECT_EQ(b.stats.at("cam_col"), b.stats.at("memo_col_lookups"));
      }
    }
  }
  EXPECT_EQ(runs, 24);
}

TEST(RrtMorton, RejectsBadStoreParameters) {
  const Scenario s = generate_synthetic({100.0, 10, 5, 1});
  EXPECT_THROW(plan(s, "rrt-morton", 1, {}, {{"store", "cam2"}}), InputError);
  EXPECT_THROW(plan(s, "rrt-morton", 1, {}, {{"mask-bits", "64"}}), InputError);
  EXPECT_THROW(plan(s, "rrt-morton", 1, {}, {{"resolution", "0"}}), InputError);
  EXPECT_THROW(plan(s, "rrt-morton", 1, {}, {{"replacement", "mru"}}), InputError);
  EXPECT_THROW(plan(s, "rrt-morton", 1, {}, {{"cam-latency", "-1"}}), InputError);
  try {
    plan(s, "rrt-morton", 1, {}, {{"store-capacity", "64"}, {"store-entries", "16"}});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--store-capacity"), std::string::npos) << e.what();
  }
  try {
    plan(s, "rrt-morton", 1, {}, {{"store-capacity", "128"}, {"store-ways", "64"}});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--store-ways"), std::string::npos) << e.what();
  }
}

// Every shared CommonRoad scenario the baseline solves: rrt-morton's solved paths are valid.
TEST(RrtMorton, SharedScenariosGiveValidPaths) {
  const std::filesystem::path dir = std::filesystem::path(MORTONPLAN_SHARED_DATA) / "commonroad/scenarios";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "shared data absent";
  int checked = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (e.path().extension() != ".xml") continue;
    const Scenario s = read_commonroad(e.path());
    Constraints c;
    c.road_keeping = !s.lanelets.empty();
    if (plan(s, "rrt", 1, c, {{"time-limit", "5"}}).status != PlanStatus::Solved) continue;
    const MotionValidator validator(s, c);
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const PlanResult r = plan(s, "rrt-morton", seed, c, {{"time-limit", "5"}});
      if (r.status != PlanStatus::Solved) continue;
      ++checked;
      EXPECT_TRUE(validate_path(validator, s.problems[0], r.path).valid) << e.path();
    }
  }
  EXPECT_GT(checked, 0);
}

}  // namespace
}  // namespace mortonplan
