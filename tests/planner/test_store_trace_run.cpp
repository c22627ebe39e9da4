// Store traces of real planning runs (PlanRequest::store_trace): rrt-morton --store cam records every
// instruction its CAM executed, the trace replays into a fresh CamStore with every answer, recording
// does not change the plan, and any other planner or store with a trace is an input error.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "mortonplan/core/error.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "mortonplan/memo/cam_store.hpp"
#include "mortonplan/memo/store_trace.hpp"
#include "mortonplan/planner/planner.hpp"
#include "support/expect_throw.hpp"
#include "support/plan.hpp"

namespace mortonplan {
namespace {

namespace fs = std::filesystem;

PlanResult plan_traced(const Scenario& s, const std::string& planner, std::uint64_t seed, StoreTrace* trace,
                       const test::ParamOverrides& params) {
  const PlannerInfo& info = find_planner(planner);
  PlanRequest req;
  req.scenario = &s;
  req.seed = seed;
  req.params = default_params(info);
  for (const auto& [k, v] : params) req.params.set(k, v);
  req.store_trace = trace;
  return run_planner(info, req);
}

bool counts_eq(const CamCounts& a, const CamCounts& b) {
  return a.update == b.update && a.col == b.col && a.nn == b.nn && a.line == b.line && a.inval == b.inval;
}

TEST(StoreTraceRun, RrtMortonCamRecordsEveryInstructionAndReplays) {
  const fs::path file = fs::temp_directory_path() / ("mortonplan-store-trace-run-" + std::to_string(::getpid()));
  int solved = 0;
  std::uint64_t lines = 0, invals = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Scenario s = generate_synthetic(SyntheticConfig{50.0, 20, 8, seed});
    // The paper's setting (morton_nn, shared cells), best-of-line (morton_line) with verify-on-extend
    // (repairs: morton_inval), and a small store that evicts (both with separate collision cells).
    const std::vector<test::ParamOverrides> variants = {
        {{"store", "cam"}, {"col-mask-bits", "-1"}},
        {{"store", "cam"}, {"memo-nn", "best"}, {"col-mask-bits", "6"}, {"verify", "extend"}, {"resolution", "1"}},
        {{"store", "cam"}, {"store-capacity", "256"}, {"store-entries", "4"}, {"replacement", "random"}},
    };
    for (std::size_t v = 0; v < variants.size(); ++v) {
      SCOPED_TRACE("seed " + std::to_string(seed) + " variant " + std::to_string(v));
      test::ParamOverrides params = variants[v];
      params.emplace_back("max-iterations", "3000");
      params.emplace_back("time-limit", "86400");
      StoreTrace trace;
      const PlanResult r = plan_traced(s, "rrt-morton", seed, &trace, params);
      solved += r.status == PlanStatus::Solved;
      ASSERT_TRUE(r.stats.cam.has_value());
      const CamCounts& counts = r.stats.cam->counts;
      ASSERT_GT(counts.total(), 0u);
      EXPECT_EQ(trace.size(), counts.total());
      EXPECT_TRUE(counts_eq(trace.counts(), counts));
      lines += trace.counts().line;
      invals += trace.counts().inval;

      // The trace's config is the run's CAM.
      const std::size_t capacity = v == 2 ? 256 : 32768, entries = v == 2 ? 4 : 8;
      EXPECT_EQ(trace.config().lines(), capacity / (8 * entries));
      EXPECT_EQ(trace.config().entries_per_line(), entries);
      EXPECT_EQ(trace.config().col_mask_bits, v == 0 ? -1 : 6);  // the default: 6
      EXPECT_EQ(trace.config().memo.seed, seed);

      // Replay, as recorded and through the file.
      CamStore fresh(trace.config());
      EXPECT_EQ(replay(trace, fresh), std::nullopt);
      EXPECT_EQ(fresh.stats().evictions, r.stats.memo->store.evictions);
      trace.write(file);
      const StoreTrace back = StoreTrace::read(file);
      EXPECT_TRUE(back == trace);
      CamStore fresh2(back.config());
      EXPECT_EQ(replay(back, fresh2), std::nullopt);

      // Recording observes: the same run without a trace plans the same path with the same counts.
      const PlanResult plain = plan_traced(s, "rrt-morton", seed, nullptr, params);
      EXPECT_EQ(plain.status, r.status);
      EXPECT_EQ(plain.path, r.path);
      ASSERT_TRUE(plain.stats.cam.has_value());
      EXPECT_TRUE(counts_eq(plain.stats.cam->counts, counts));
    }
  }
  fs::remove(file);
  EXPECT_GT(solved, 0);
  EXPECT_GT(lines, 0u);
  EXPECT_GT(invals, 0u);
}

TEST(StoreTraceRun, OnlyRrtMortonWithTheCamRecords) {
  const Scenario s = generate_synthetic(SyntheticConfig{});
  const std::string message = "--trace-store: only --planner rrt-morton with --store cam records a store trace";
  StoreTrace trace;
  EXPECT_THROWS_MESSAGE(plan_traced(s, "rrt", 1, &trace, {}), InputError, testing::StrEq(message));
  EXPECT_THROWS_MESSAGE(plan_traced(s, "rrt-morton", 1, &trace, {}), InputError, testing::StrEq(message));
  EXPECT_THROWS_MESSAGE(plan_traced(s, "rrt-morton", 1, &trace, {{"store", "hashed"}}), InputError,
                        testing::StrEq(message));
  EXPECT_THROWS_MESSAGE(plan_traced(s, "st-connect", 1, &trace, {{"store", "cam"}}), InputError,
                        testing::StrEq(message));
  EXPECT_THROWS_MESSAGE(plan_traced(s, "rrt-star", 1, &trace, {{"store", "cam"}}), InputError, testing::StrEq(message));
  EXPECT_TRUE(trace.empty());
}

}  // namespace
}  // namespace mortonplan
