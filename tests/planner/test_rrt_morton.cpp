#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <utility>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/io/commonroad_reader.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/rrt_morton.hpp"
#include "support/expect_throw.hpp"
#include "support/oracle.hpp"
#include "support/path_oracle.hpp"
#include "support/plan.hpp"

namespace mortonplan {
namespace {

using test::plan;

// Safety by construction: with every store and with cells from tiny to huge (huge cells make the
// collision memo skip most exact checks, so the final check and subtree repair run often), every
// solved path is valid, judged by the dense-sampling oracle (independent of the validator the
// planner runs before returning).
TEST(RrtMorton, EverySolvedPathIsExactlyValid) {
  int solved = 0, runs = 0, repaired = 0, memo_nn_hits = 0, skipped = 0;
  int solved_small = 0, runs_small = 0;  // with the paper's small cells and the defaults
  for (std::uint64_t s = 1; s <= 60; ++s) {
    const SyntheticConfig cfg{s % 2 ? 30.0 : 50.0, s % 3 ? 20 : 40, int(3 + s % 10), s};
    const Scenario scenario = generate_synthetic(cfg);
    Constraints c;
    c.road_keeping = true;
    for (const char* store : {"linear", "hashed", "cam"}) {
      // (resolution, col-mask-bits): the paper's small shared cells, the defaults (32-unit node
      // cells, 2-unit collision cells), and huge shared cells.
      for (const auto& [resolution, col_bits] : {std::pair{"0.03125", "-1"}, {"0.5", "6"}, {"1", "-1"}}) {
        // The paper's final-check-only verification with one store, verify-on-extend with the others.
        const char* verify = std::string(store) == "linear" ? "goal" : "extend";
        ++runs;
        const bool small = std::string(resolution) != "1";
        runs_small += small;
        const PlanResult r = plan(scenario, "rrt-morton", s, c,
                                  {{"store", store},
                                   {"resolution", resolution},
                                   {"col-mask-bits", col_bits},
                                   {"verify", verify},
                                   {"max-iterations", "20000"}});
        ASSERT_TRUE(r.stats.memo.has_value());
        repaired += r.stats.memo->final_check_failures > 0;
        memo_nn_hits += int(r.stats.memo->memo_nn_hits);
        skipped += int(r.stats.memo->collision_memo_hits);
        if (r.status != PlanStatus::Solved) continue;
        ++solved;
        solved_small += small;
        const auto bad = test::oracle_path_violation(scenario, scenario.problems[0], c, r.path);
        EXPECT_FALSE(bad) << synthetic_name(cfg) << " " << store << " res " << resolution << ": " << *bad;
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

// nn=classic replaces the kd-tree query of a memo miss by another exact one: with every store the
// same paths, iterations and memo statistics as nn=kd.
TEST(RrtMorton, ClassicIndexGivesTheSamePathsAsKd) {
  int solved = 0, runs = 0;
  for (std::uint64_t s = 1; s <= 20; ++s) {
    const SyntheticConfig cfg{s % 2 ? 30.0 : 50.0, s % 3 ? 20 : 40, int(3 + s % 8), s + 200};
    const Scenario scenario = generate_synthetic(cfg);
    Constraints c;
    c.road_keeping = true;
    for (const char* store : {"linear", "hashed", "cam"}) {
      for (std::uint64_t seed : {1ull, 2ull}) {
        ++runs;
        const test::ParamOverrides p = {{"store", store}, {"max-iterations", "20000"}};
        test::ParamOverrides q = p;
        q.push_back({"nn", "classic"});
        const PlanResult a = plan(scenario, "rrt-morton", seed, c, p);
        const PlanResult b = plan(scenario, "rrt-morton", seed, c, q);
        const std::string what = synthetic_name(cfg) + " " + store + " seed " + std::to_string(seed);
        ASSERT_EQ(a.status, b.status) << what;
        EXPECT_EQ(a.iterations, b.iterations) << what;
        EXPECT_EQ(a.tree_nodes, b.tree_nodes) << what;
        EXPECT_EQ(a.path, b.path) << what;
        ASSERT_TRUE(a.stats.memo && b.stats.memo);
        EXPECT_EQ(a.stats.memo->memo_nn_hits, b.stats.memo->memo_nn_hits) << what;
        EXPECT_EQ(a.stats.memo->collision_memo_hits, b.stats.memo->collision_memo_hits) << what;
        EXPECT_EQ(a.stats.memo->removed_nodes, b.stats.memo->removed_nodes) << what;
        solved += a.status == PlanStatus::Solved;
      }
    }
  }
  EXPECT_GE(solved, runs * 9 / 10);
}

// The oracle itself: it must reject what the planner must never return.
TEST(RrtMorton, PathOracleRejectsBrokenPaths) {
  const Scenario s = generate_synthetic({50.0, 20, 8, 3});
  Constraints c;
  c.road_keeping = true;
  const PlanResult r = plan(s, "rrt", 1, c);
  ASSERT_EQ(r.status, PlanStatus::Solved);
  const PlanningProblem& pb = s.problems[0];
  ASSERT_FALSE(test::oracle_path_violation(s, pb, c, r.path));
  std::vector<StateXYT> p = r.path;
  p.front().x += 1e-6;
  EXPECT_TRUE(test::oracle_path_violation(s, pb, c, p));
  p = r.path;
  p.pop_back();
  if (p.size() >= 2) {
    EXPECT_TRUE(test::oracle_path_violation(s, pb, c, p));  // short of the goal
  }
  p = r.path;
  p.push_back({p.back().x, p.back().y, p.back().t});  // no time passes
  EXPECT_TRUE(test::oracle_path_violation(s, pb, c, p));
  p = r.path;
  p.back() = {-5.0, -5.0, p.back().t};  // off the map (its square lanelet)
  EXPECT_TRUE(test::oracle_path_violation(s, pb, c, p));
  // Straight through every obstacle's position at some step: a collision.
  const Obstacle& o = s.obstacles.front();
  const Vec2 at = o.footprint_at(o.first_step).empty() ? Vec2{} : center_of(o.footprint_at(o.first_step).front());
  const std::vector<StateXYT> through{pb.initial, {at.x, at.y, double(o.first_step)}};
  if (o.first_step > pb.initial.t) {
    EXPECT_TRUE(test::oracle_path_violation(s, pb, c, through));
  }
}

TEST(RrtMorton, DeterministicForASeedAndEncoderIndependent) {
  const Scenario s = generate_synthetic({100.0, 100, 10, 4});
  Constraints c;
  c.road_keeping = true;
  const PlanResult a = plan(s, "rrt-morton", 5, c, {{"morton", "portable"}});
  const PlanResult b = plan(s, "rrt-morton", 5, c, {{"morton", "portable"}});
  ASSERT_EQ(a.status, PlanStatus::Solved);
  EXPECT_EQ(a.path, b.path);
  if (resolve_morton_impl(MortonImpl::Auto) == MortonImpl::Bmi2) {
    const PlanResult d = plan(s, "rrt-morton", 5, c, {{"morton", "bmi2"}});
    EXPECT_EQ(a.path, d.path);  // both encoders give identical codes
  }
}

// The hardware store model and the paper's software store are both fully associative with the same
// rules: they build the same tree; only the CAM reports instruction counts and cycles.
TEST(RrtMorton, CamStoreBuildsTheLinearStoresTree) {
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
        const std::string where = "seed " + std::to_string(seed) + " " + nn + " col " + col;
        EXPECT_EQ(a.status, b.status) << where;
        EXPECT_EQ(a.path, b.path) << where;
        EXPECT_EQ(a.iterations, b.iterations) << where;
        ASSERT_TRUE(a.stats.memo && b.stats.memo);
        const MemoSearchStats &ma = *a.stats.memo, &mb = *b.stats.memo;
        EXPECT_EQ(ma.memo_nn_hits, mb.memo_nn_hits) << where;
        EXPECT_EQ(ma.collision_memo_hits, mb.collision_memo_hits) << where;
        EXPECT_EQ(ma.store.evictions, mb.store.evictions) << where;
        EXPECT_EQ(ma.store.updates, mb.store.updates) << where;
        EXPECT_EQ(ma.final_check_failures, mb.final_check_failures) << where;
        EXPECT_FALSE(a.stats.cam) << where;
        ASSERT_TRUE(b.stats.cam) << where;
        const CamStats& cam_stats = *b.stats.cam;
        ASSERT_GT(cam_stats.counts.total(), 0u);
        EXPECT_EQ(cam_stats.latency, 5u);
        EXPECT_EQ(cam_stats.cycles, 5 * cam_stats.counts.total());
        // One instruction per store operation: an update per write, a lookup per read.
        EXPECT_EQ(cam_stats.counts.update, mb.store.updates);
        EXPECT_EQ(std::string(nn) == "best" ? cam_stats.counts.line : cam_stats.counts.nn, mb.store.nn_lookups);
        EXPECT_EQ(cam_stats.counts.col, mb.store.col_lookups);
      }
    }
  }
}

TEST(RrtMorton, RejectsBadStoreParameters) {
  const Scenario s = generate_synthetic({100.0, 10, 5, 1});
  EXPECT_THROWS_MESSAGE(plan(s, "rrt-morton", 1, {}, {{"store", "cam2"}}), InputError,
                        testing::StrEq("--store: expected one of none|linear|hashed|cam, got 'cam2'"));
  EXPECT_THROWS_MESSAGE(plan(s, "rrt-morton", 1, {}, {{"mask-bits", "64"}}), InputError,
                        testing::StartsWith("--mask-bits: 64 is out of range [0, 63]"));
  EXPECT_THROWS_MESSAGE(plan(s, "rrt-morton", 1, {}, {{"resolution", "0"}}), InputError,
                        testing::StartsWith("--resolution: 0 is out of range"));
  EXPECT_THROWS_MESSAGE(plan(s, "rrt-morton", 1, {}, {{"replacement", "mru"}}), InputError,
                        testing::StartsWith("--replacement: expected one of lru|fifo|random"));
  EXPECT_THROWS_MESSAGE(plan(s, "rrt-morton", 1, {}, {{"cam-latency", "-1"}}), InputError,
                        testing::StartsWith("--cam-latency: -1 is out of range"));
  // The store's own checks, named by the parameter that sets the field (every store kind).
  for (const char* store : {"linear", "hashed", "cam"}) {
    EXPECT_THROWS_MESSAGE(
        plan(s, "rrt-morton", 1, {}, {{"store", store}, {"store-capacity", "64"}, {"store-entries", "16"}}), InputError,
        testing::MatchesRegex("--store-capacity: (memo|cam) config.*capacity_bytes 64 gives 0 lines.*"))
        << store;
  }
  EXPECT_THROWS_MESSAGE(
      plan(s, "rrt-morton", 1, {}, {{"store-capacity", "128"}, {"store-ways", "64"}}), InputError,
      testing::StrEq("--store-ways: memo config (hashed): ways 64 exceeds the 2 lines (expected 1..lines)"));
  EXPECT_NO_THROW(plan(s, "rrt-morton", 1, {},
                       {{"store", "linear"},
                        {"store-capacity", "128"},
                        {"store-ways", "64"},
                        {"max-iterations", "10"}}));  // ways: hashed only
}

// Each parameter is declared once: the spec defaults are the struct's initialisers, and reading a
// set of defaults gives back MortonParams{}; every choice parses into its enum.
TEST(MortonParams, DefaultsComeFromTheStruct) {
  ParamSet defaults(MortonParams::table().specs());
  const MortonParams read = MortonParams::from(defaults);
  const MortonParams proto{};
  EXPECT_EQ(read.store, proto.store);
  EXPECT_EQ(read.mask_bits, proto.mask_bits);
  EXPECT_EQ(read.col_mask_bits, proto.col_mask_bits);
  EXPECT_EQ(read.capacity, proto.capacity);
  EXPECT_EQ(read.entries, proto.entries);
  EXPECT_EQ(read.ways, proto.ways);
  EXPECT_EQ(read.cam_latency, proto.cam_latency);
  EXPECT_EQ(read.replacement, proto.replacement);
  EXPECT_EQ(read.resolution, proto.resolution);
  EXPECT_EQ(read.memo_nn, proto.memo_nn);
  EXPECT_EQ(read.memo_key, proto.memo_key);
  EXPECT_EQ(read.verify, proto.verify);
  EXPECT_EQ(read.morton, proto.morton);
  EXPECT_EQ(defaults.text("store"), "hashed");
  EXPECT_EQ(defaults.text("resolution"), "0.5");
  EXPECT_EQ(defaults.text("store-capacity"), "32768");
  EXPECT_EQ(defaults.text("col-mask-bits"), "6");

  ParamSet set(MortonParams::table().specs());
  set.set("store", "cam");
  set.set("memo-nn", "newest");
  set.set("memo-key", "sample");
  set.set("verify", "goal");
  set.set("morton", "portable");
  set.set("replacement", "fifo");
  set.set("store-entries", "4");
  const MortonParams m = MortonParams::from(set);
  EXPECT_EQ(m.store, StoreKind::Cam);
  EXPECT_EQ(m.memo_nn, MemoNn::Newest);
  EXPECT_EQ(m.memo_key, MemoKey::Sample);
  EXPECT_EQ(m.verify, Verify::Goal);
  EXPECT_EQ(m.morton, MortonImpl::Portable);
  EXPECT_EQ(m.replacement, Replacement::Fifo);
  EXPECT_EQ(m.entries, 4u);

  EXPECT_EQ(m.cam_config(7).line_bytes(), 32u);
  EXPECT_EQ(m.cam_config(7).memo.seed, 7u);
}

// `morton=auto` never fails: the build's default applies where the CPU supports it; only an explicit
// bmi2 on a CPU without BMI2 is an error.
TEST(MortonParams, ResolvesTheEncoder) {
  using M = MortonImpl;
  for (const M build : {M::Auto, M::Bmi2, M::Portable}) {
    EXPECT_EQ(resolve_morton_impl(M::Auto, build, true), build == M::Portable ? M::Portable : M::Bmi2);
    EXPECT_EQ(resolve_morton_impl(M::Auto, build, false), M::Portable);
    EXPECT_EQ(resolve_morton_impl(M::Portable, build, true), M::Portable);
    EXPECT_EQ(resolve_morton_impl(M::Portable, build, false), M::Portable);
    EXPECT_EQ(resolve_morton_impl(M::Bmi2, build, true), M::Bmi2);
    EXPECT_THROWS_MESSAGE(resolve_morton_impl(M::Bmi2, build, false), InputError,
                          testing::StrEq("--morton: bmi2 requested but this CPU has no BMI2"));
  }
  EXPECT_NE(resolve_morton_impl(M::Auto), M::Auto);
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
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const PlanResult r = plan(s, "rrt-morton", seed, c, {{"time-limit", "5"}});
      if (r.status != PlanStatus::Solved) continue;
      ++checked;
      const auto bad = test::oracle_path_violation(s, s.problems[0], c, r.path);
      EXPECT_FALSE(bad) << e.path() << " seed " << seed << ": " << *bad;
    }
  }
  EXPECT_GT(checked, 0);
}

}  // namespace
}  // namespace mortonplan
