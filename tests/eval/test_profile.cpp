#include "mortonplan/eval/profile.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "mortonplan/core/error.hpp"
#include "mortonplan/io/commonroad_writer.hpp"
#include "mortonplan/io/synthetic.hpp"

namespace mortonplan {
namespace {

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("mortonplan_profile_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

TEST(ProfileConfig, CacheGeometry) {
  const CacheGeometry g = parse_cache_geometry("262144,8,64", "--l2");
  EXPECT_EQ(g.bytes, 262144u);
  EXPECT_EQ(g.ways, 8u);
  EXPECT_EQ(g.line, 64u);
  EXPECT_EQ(g.valgrind_arg(), "262144,8,64");
  for (const char* bad : {"", "262144,8", "262144,8,64,1", "262144,0,64", "262144,8,48", "300000,8,64", "x,8,64",
                          "262144,-8,64", "0,8,64", "262144,8,8"}) {
    try {
      parse_cache_geometry(bad, "--l2");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("--l2: ", 0), 0u) << e.what();
    }
  }
}

TEST(ProfileConfig, Variants) {
  const ProfileVariant a = parse_variant("rrt");
  EXPECT_EQ(a.label, "rrt");
  EXPECT_EQ(a.planner, "rrt");
  EXPECT_TRUE(a.params.empty());
  EXPECT_FALSE(a.uses_cam());
  const ProfileVariant b = parse_variant("hw=rrt-morton:store=cam,store-capacity=8192");
  EXPECT_EQ(b.label, "hw");
  EXPECT_EQ(b.planner, "rrt-morton");
  ASSERT_EQ(b.params.size(), 2u);
  EXPECT_EQ(b.params[1], (std::pair<std::string, std::string>{"store-capacity", "8192"}));
  EXPECT_TRUE(b.uses_cam());
  const ProfileVariant c = parse_variant("rrt-morton:store=linear");
  EXPECT_EQ(c.label, "rrt-morton:store=linear");
  EXPECT_FALSE(c.uses_cam());
  for (const char* bad : {"", "=rrt", "x=", "nosuch", "rrt-morton:store", "rrt-morton:=cam", "rrt-morton:"}) {
    try {
      parse_variant(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("--variant: ", 0), 0u) << e.what();
    }
  }
  const auto d = default_variants();
  ASSERT_EQ(d.size(), 4u);
  EXPECT_EQ(d[0].planner, "rrt");
  EXPECT_TRUE(d[3].uses_cam());
}

TEST(ProfileModel, CyclesAddMissLatencies) {
  MachineModel m;
  m.l2_latency = 20;
  m.l3_latency = 30;
  m.memory_latency = 100;
  const CycleBreakdown c = model_cycles(m, 1000, 10, 4, 2, 16);
  EXPECT_EQ(c.instructions, 1000u);
  EXPECT_EQ(c.l2_access, 200u);
  EXPECT_EQ(c.l3_access, 120u);
  EXPECT_EQ(c.memory, 200u);
  EXPECT_EQ(c.cam, 16u);
  EXPECT_EQ(c.total(), 1536u);
}

// A hand-written callgrind file: main calls two policy functions; one of them calls the other and
// a helper outside the scope. Instructions inside the scope: self costs of both policy functions
// plus the helper's call cost, each counted once.
TEST(ProfileCallgrind, ParsesTotalsAndScopedInstructions) {
  const auto f = scratch("cg.out");
  std::ofstream(f) << "version: 1\ncreator: callgrind-3.19.0\npositions: line\n"
                      "events: Ir Dr Dw I1mr D1mr D1mw ILmr DLmr DLmw\nsummary: 1 1 1 1 1 1 1 1 1\n\n"
                      "fl=a.cpp\nfn=main\n10 100 20 10 3 4 5 1 2 3\n"
                      "cfn=mortonplan::memo_policy::A::nearest(int)\ncalls=2 5\n11 70 7 7\n"
                      "fn=mortonplan::memo_policy::A::nearest(int)\n5 30 3 3\n"
                      "cfn=mortonplan::memo_policy::A::helper(int)\ncalls=1 7\n6 15 1\n"
                      "cfn=mortonplan::HashedStore::nodes(unsigned long)\ncalls=4 9\n6 25 3 4\n"
                      "fn=mortonplan::memo_policy::A::helper(int)\n7 15 1\n"
                      "fn=mortonplan::HashedStore::nodes(unsigned long)\n9 25 3 4\n"
                      "totals: 170 27 17 3 4 5 1 2 3\n";
  const CallgrindCounts c = parse_callgrind(f, "mortonplan::memo_policy::");
  EXPECT_EQ(c.ir, 170u);
  EXPECT_EQ(c.dr, 27u);
  EXPECT_EQ(c.dw, 17u);
  EXPECT_EQ(c.l1_misses(), 12u);
  EXPECT_EQ(c.ll_misses(), 6u);
  EXPECT_EQ(c.scope_ir, 30u + 15u + 25u);
  EXPECT_EQ(parse_callgrind(f).scope_ir, 0u);

  std::ofstream(f) << "events: Ir\nfn=x\n1 zz\ntotals: 1\n";
  EXPECT_THROW(parse_callgrind(f, "x"), InputError);
  std::ofstream(f) << "not a callgrind file\n";
  EXPECT_THROW(parse_callgrind(f), InputError);
  EXPECT_THROW(parse_callgrind(scratch("missing.out")), InputError);
}

bool have_valgrind() { return std::system("valgrind --version > /dev/null 2>&1") == 0; }

// The whole evaluation on a small scenario: software and hardware stores build the same tree, the
// CAM's emulation is excluded and charged its latency, and the counts are deterministic.
TEST(ProfileRun, SmallScenarioUnderValgrind) {
  if (!have_valgrind()) GTEST_SKIP() << "valgrind absent";
  const auto file = scratch("ZAM_Synthetic-l30_T20_N3_s1.xml");
  write_commonroad(generate_synthetic({30.0, 20, 3, 1}), file);
  ProfileRequest rq;
  rq.scenarios = {file};
  rq.variants = {parse_variant("rrt"), parse_variant("sw=rrt-morton:store=linear"),
                 parse_variant("hw=rrt-morton:store=cam,cam-latency=3"), parse_variant("free-nn=rrt")};
  rq.variants[3].free_functions = {"mortonplan::KdTreeIndex::nearest_before*"};
  rq.jobs = 2;
  rq.mortonplan = MORTONPLAN_CLI;
  // A common parameter the variants set themselves is replaced by theirs.
  rq.params = {{"time-limit", "86400"}, {"store", "hashed"}};
  rq.work_dir = scratch("work");
  const ProfileOutcome a = run_profile(rq);
  ASSERT_EQ(a.records.size(), 4u);
  for (const ProfileRecord& r : a.records) {
    ASSERT_FALSE(r.error) << r.variant << ": " << r.message;
    EXPECT_TRUE(r.solved) << r.variant;
    EXPECT_GT(r.l2_pass.ir, 0u);
    EXPECT_GE(r.l2_pass.l1_misses(), r.l2_pass.ll_misses());
    EXPECT_EQ(r.config, "l30_T20_N3");
    EXPECT_EQ(r.cycles.total(),
              r.cycles.instructions + r.cycles.l2_access + r.cycles.l3_access + r.cycles.memory + r.cycles.cam);
  }
  const ProfileRecord &base = a.records[0], &sw = a.records[1], &hw = a.records[2];
  auto count_store = [](const ProfileRecord& r, const std::string& value) {
    int n = 0, match = 0;
    for (const auto& [k, v] : r.params)
      if (k == "store") ++n, match += v == value;
    return std::pair{n, match};
  };
  EXPECT_EQ(count_store(sw, "linear"), (std::pair{1, 1}));
  EXPECT_EQ(count_store(hw, "cam"), (std::pair{1, 1}));
  EXPECT_EQ(count_store(base, "hashed"), (std::pair{0, 0}));
  EXPECT_EQ(base.l2_pass.scope_ir, 0u);
  EXPECT_DOUBLE_EQ(base.speedup, 1.0);
  EXPECT_GT(sw.l2_pass.scope_ir, 0u);
  EXPECT_LT(sw.l2_pass.scope_ir, sw.l2_pass.ir);
  // Same tree (both fully associative, same rules), different cost.
  EXPECT_EQ(sw.iterations, hw.iterations);
  EXPECT_DOUBLE_EQ(sw.length_xy, hw.length_xy);
  EXPECT_LT(hw.l2_pass.ir, sw.l2_pass.ir);
  EXPECT_LT(hw.l2_pass.scope_ir, sw.l2_pass.scope_ir);
  EXPECT_GT(hw.cam_instructions, 0u);
  EXPECT_EQ(hw.cycles.cam, 3 * hw.cam_instructions);
  EXPECT_EQ(sw.cycles.cam, 0u);
  EXPECT_GT(hw.speedup, 0.0);
  EXPECT_DOUBLE_EQ(hw.speedup, double(base.cycles.total()) / double(hw.cycles.total()));
  // What-if: the baseline with its nearest-neighbour queries free runs the same iterations, fewer
  // counted instructions.
  const ProfileRecord& free_nn = a.records[3];
  EXPECT_EQ(free_nn.iterations, base.iterations);
  EXPECT_LT(free_nn.l2_pass.ir, base.l2_pass.ir * 9 / 10);
  EXPECT_GT(free_nn.speedup, 1.1);

  const ProfileOutcome b = run_profile(rq);
  for (std::size_t i = 0; i < a.records.size(); ++i) {
    EXPECT_EQ(a.records[i].l2_pass.ir, b.records[i].l2_pass.ir) << a.records[i].variant;
    EXPECT_EQ(a.records[i].cycles.total(), b.records[i].cycles.total()) << a.records[i].variant;
  }
  const ProfileSummary& s = a.summary;
  ASSERT_EQ(s.configs, std::vector<std::string>{"l30_T20_N3"});
  EXPECT_NEAR(s.speedup[2], hw.speedup, 1e-9);
  EXPECT_NE(format_profile_summary(s, rq.machine).find("l30_T20_N3"), std::string::npos);
  EXPECT_EQ(profile_record_to_json(hw)["cycles"]["cam"], hw.cycles.cam);
  std::filesystem::remove_all(scratch("").parent_path());
}

TEST(ProfileRun, BadRequestsFailBeforeRunning) {
  ProfileRequest rq;
  rq.scenarios = {scratch("none.xml")};
  rq.mortonplan = MORTONPLAN_CLI;
  rq.work_dir = scratch("work2");
  rq.variants = {parse_variant("rrt"), parse_variant("rrt")};
  EXPECT_THROW(run_profile(rq), InputError);  // duplicate label
  rq.variants = {parse_variant("rrt"), parse_variant("m=rrt-morton:store=floppy")};
  EXPECT_THROW(run_profile(rq), InputError);  // bad parameter value
  rq.variants = {parse_variant("rrt")};
  rq.params = {{"store", "cam"}};
  EXPECT_THROW(run_profile(rq), InputError);  // no profiled planner takes it
  rq.params = {};
  rq.valgrind = "/nonexistent/valgrind";
  try {
    run_profile(rq);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--valgrind: ", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace mortonplan
