#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <type_traits>

#include "mortonplan/core/error.hpp"
#include "mortonplan/eval/profile.hpp"
#include "mortonplan/io/commonroad_writer.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "mortonplan/planner/rrt_morton.hpp"
#include "support/expect_throw.hpp"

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
    EXPECT_THROWS_MESSAGE(parse_cache_geometry(bad, "--l2"), InputError, testing::StartsWith("--l2: ")) << bad;
  }
}

TEST(ProfileConfig, Variants) {
  const ProfileVariant a = parse_variant("rrt");
  EXPECT_EQ(a.label, "rrt");
  EXPECT_EQ(a.planner, "rrt");
  EXPECT_TRUE(a.params.empty());
  const ProfileVariant b = parse_variant("hw=rrt-morton:store=cam,store-capacity=8192");
  EXPECT_EQ(b.label, "hw");
  EXPECT_EQ(b.planner, "rrt-morton");
  ASSERT_EQ(b.params.size(), 2u);
  EXPECT_EQ(b.params[1], (std::pair<std::string, std::string>{"store-capacity", "8192"}));
  const ProfileVariant c = parse_variant("rrt-morton:store=linear");
  EXPECT_EQ(c.label, "rrt-morton:store=linear");
  for (const char* bad : {"", "=rrt", "x=", "nosuch", "rrt-morton:store", "rrt-morton:=cam", "rrt-morton:"}) {
    EXPECT_THROWS_MESSAGE(parse_variant(bad), InputError, testing::StartsWith("--variant: ")) << bad;
  }
  const auto d = default_variants();
  ASSERT_EQ(d.size(), 4u);
  EXPECT_EQ(d[0].planner, "rrt");
  EXPECT_EQ(d[3].params, (ParamOverrides{{"store", "cam"}}));
}

// Which pass's counts go into which term: instructions and L1 / L2 misses from the pass whose last
// level is the L2, L3 misses from the one whose last level is the L3, the CAM from the run's stats.
// Every count and latency differs, so a count taken from the wrong pass or multiplied by the wrong
// latency changes a term.
TEST(ProfileModel, EachTermComesFromItsPass) {
  MachineModel m;
  m.clock_ghz = 4.0;
  m.l2_latency = 3;
  m.l3_latency = 5;
  m.memory_latency = 7;
  CallgrindCounts l2;
  l2.ir = 100000;
  l2.dr = 11;
  l2.dw = 13;
  l2.i1mr = 1, l2.d1mr = 2, l2.d1mw = 4;        // L1: 7
  l2.llimr = 10, l2.lldmr = 20, l2.lldmw = 40;  // L2: 70
  l2.scope_ir = 500;
  CallgrindCounts l3 = l2;
  l3.i1mr = 1000, l3.d1mr = 2000, l3.d1mw = 4000;  // a different L1 count: must not be used
  l3.llimr = 100, l3.lldmr = 200, l3.lldmw = 400;  // L3: 700
  l3.scope_ir = 9;
  ProfileRecord r;
  r.stats = {{"cam_instructions", 16.0}, {"cam_cycles", 48.0}};
  record_passes(r, l2, l3, m);
  EXPECT_EQ(r.l2_pass.ir, 100000u);
  EXPECT_EQ(r.l2_pass.scope_ir, 500u);
  EXPECT_EQ(r.l2_pass.dr, 11u);
  EXPECT_EQ(r.l3_misses, 700u);
  EXPECT_EQ(r.cam_instructions, 16u);
  EXPECT_EQ(r.cycles.instructions, 100000u);
  EXPECT_EQ(r.cycles.l2_access, 7u * 3);
  EXPECT_EQ(r.cycles.l3_access, 70u * 5);
  EXPECT_EQ(r.cycles.memory, 700u * 7);
  EXPECT_EQ(r.cycles.cam, 48u);
  EXPECT_DOUBLE_EQ(r.modelled_ms, (100000.0 + 21 + 350 + 4900 + 48) / 4e6);
  const nlohmann::json j = profile_record_to_json(r);
  EXPECT_EQ(j["l1i_misses"], 1);
  EXPECT_EQ(j["l1d_misses"], 6);
  EXPECT_EQ(j["l2_misses"], 70);
  EXPECT_EQ(j["l3_misses"], 700);
  EXPECT_EQ(j["cycles"]["total"], 100000 + 21 + 350 + 4900 + 48);

  // A software run has no CAM stats: nothing is charged for it.
  ProfileRecord sw;
  sw.stats = nlohmann::json::object();
  record_passes(sw, l2, l3, m);
  EXPECT_EQ(sw.cam_instructions, 0u);
  EXPECT_EQ(sw.cycles.cam, 0u);
}

// Passes that executed different instruction counts are a property of the binary, not bad input:
// the run becomes an error row (run_job catches it), never an InputError, and the record is kept.
TEST(ProfileModel, DifferentInstructionCountsAreNotDeterministic) {
  static_assert(!std::is_base_of_v<InputError, NondeterministicRun>);
  static_assert(std::is_base_of_v<std::runtime_error, NondeterministicRun>);
  CallgrindCounts l2, l3;
  l2.ir = 1000;
  l3.ir = 1001;
  ProfileRecord r;
  r.scenario = "a.xml";
  r.seed = 3;
  r.variant = "hw";
  EXPECT_THROWS_MESSAGE(record_passes(r, l2, l3, MachineModel{}), NondeterministicRun,
                        testing::StrEq("a.xml seed 3 hw: the two cache passes executed different instruction counts "
                                       "(1000 vs 1001): the run is not deterministic"));
  EXPECT_EQ(r.cycles.total(), 0u);
  EXPECT_EQ(r.l3_misses, 0u);
}

// A hand-written callgrind file: main calls two policy functions; one of them calls the other and
// a helper outside the scope. Instructions inside the scope: self costs of both policy functions
// plus the helper's call cost, each counted once. A policy's function template (its demangled name
// begins with the return type) is in the scope too; a function outside it that merely takes a
// policy type as a template argument is not.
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
                      "fn=std::optional<unsigned int> mortonplan::memo_policy::A::pick<main::{lambda(int)#1}>(int)\n"
                      "3 40\n"
                      "fn=void mortonplan::loop<int, mortonplan::memo_policy::A>(mortonplan::memo_policy::A&)\n4 1000\n"
                      "totals: 1210 27 17 3 4 5 1 2 3\n";
  const CallgrindCounts c = parse_callgrind(f, "mortonplan::memo_policy::");
  EXPECT_EQ(c.ir, 1210u);
  EXPECT_EQ(c.dr, 27u);
  EXPECT_EQ(c.dw, 17u);
  EXPECT_EQ(c.l1_misses(), 12u);
  EXPECT_EQ(c.ll_misses(), 6u);
  EXPECT_EQ(c.scope_ir, 30u + 15u + 25u + 40u);
  EXPECT_EQ(parse_callgrind(f).scope_ir, 0u);

  std::ofstream(f) << "events: Ir\nfn=x\n1 zz\ntotals: 1\n";
  EXPECT_THROWS_MESSAGE(parse_callgrind(f, "x"), InputError, testing::StrEq(f.string() + ":3: malformed cost 'zz'"));
  std::ofstream(f) << "not a callgrind file\n";
  EXPECT_THROWS_MESSAGE(parse_callgrind(f), InputError, "not a callgrind output file");
  EXPECT_THROWS_MESSAGE(parse_callgrind(scratch("missing.out")), InputError, "missing.out: cannot read");
}

TEST(ProfileCallgrind, ScopeOfDemangledNames) {
  const std::string_view scope = "mortonplan::memo_policy::";
  EXPECT_TRUE(in_callgrind_scope("mortonplan::memo_policy::CamMemo::collision(mortonplan::StateXYT const&)", scope));
  EXPECT_TRUE(in_callgrind_scope(
      "std::optional<unsigned int> mortonplan::memo_policy::MortonMemo<mortonplan::LinearStore, "
      "mortonplan::MortonBmi2>::nearest<mortonplan::(anonymous namespace)::f()::{lambda(unsigned int)#1}>(int)",
      scope));
  EXPECT_TRUE(in_callgrind_scope("unsigned long mortonplan::memo_policy::f<int>()", scope));
  EXPECT_FALSE(in_callgrind_scope("mortonplan::run<int, mortonplan::memo_policy::A>(int)", scope));
  EXPECT_FALSE(
      in_callgrind_scope("void mortonplan::run(mortonplan::memo_policy::A&, mortonplan::memo_policy::B&)", scope));
  EXPECT_FALSE(in_callgrind_scope("mortonplan::KdTreeIndex::nearest_before(mortonplan::StateXYT const&) const", scope));
  EXPECT_FALSE(in_callgrind_scope("mortonplan::memo_policy::A::f()", ""));
}

TEST(ProfileCallgrind, ArgvCountsInsideTheToggledFunctions) {
  CallgrindPass p;
  p.valgrind = "/opt/valgrind";
  p.l1i = {32768, 4, 64};
  p.l1d = {32768, 8, 64};
  p.last_level = {262144, 8, 64};
  p.toggles = {"a::f*", "b::g*"};
  p.out_file = "/tmp/x/cg.out";
  EXPECT_EQ(callgrind_argv(p),
            (std::vector<std::string>{"/opt/valgrind", "--tool=callgrind", "--cache-sim=yes", "--I1=32768,4,64",
                                      "--D1=32768,8,64", "--LL=262144,8,64", "--collect-atstart=no",
                                      "--toggle-collect=a::f*", "--toggle-collect=b::g*", "--compress-strings=no",
                                      "--compress-pos=no", "--callgrind-out-file=/tmp/x/cg.out"}));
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

  // The hardware store reached through the common flags is profiled the same way (its emulation
  // is not counted either).
  ProfileRequest common_cam = rq;
  common_cam.variants = {parse_variant("hw2=rrt-morton:cam-latency=3")};
  common_cam.params = {{"time-limit", "86400"}, {"store", "cam"}};
  const ProfileOutcome c = run_profile(common_cam);
  ASSERT_EQ(c.records.size(), 1u);
  ASSERT_FALSE(c.records[0].error) << c.records[0].message;
  EXPECT_EQ(c.records[0].l2_pass.ir, hw.l2_pass.ir);
  EXPECT_EQ(c.records[0].cycles.cam, hw.cycles.cam);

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

// A run that fails before writing its JSON (here: a planning problem the scenario lacks) is an
// error row of its scenario's group, counted in the summary, with the planner's own message.
TEST(ProfileRun, FailedRunsUnderValgrindCountAsErrors) {
  if (!have_valgrind()) GTEST_SKIP() << "valgrind absent";
  const auto file = scratch("ZAM_Synthetic-l30_T20_N3_s2.xml");
  write_commonroad(generate_synthetic({30.0, 20, 3, 2}), file);
  ProfileRequest rq;
  rq.scenarios = {file};
  rq.variants = {parse_variant("rrt")};
  rq.mortonplan = MORTONPLAN_CLI;
  rq.extra_args = {"--planning-problem", "999"};
  rq.work_dir = scratch("work-failed");
  const ProfileOutcome out = run_profile(rq);
  ASSERT_EQ(out.records.size(), 1u);
  const ProfileRecord& r = out.records[0];
  EXPECT_TRUE(r.error);
  EXPECT_EQ(r.config, "l30_T20_N3");
  EXPECT_THAT(r.message, testing::StartsWith("plan exited with 2: mortonplan: "));
  EXPECT_THAT(r.message, testing::HasSubstr("999"));
  EXPECT_EQ(out.summary.errors, 1u);
  ASSERT_EQ(out.summary.cells.size(), 1u);
  EXPECT_EQ(out.summary.cells[0].errors, 1u);
  EXPECT_THAT(format_profile_summary(out.summary, rq.machine), testing::HasSubstr("1 runs failed with an error"));
}

// A binary rebuilt while a profile runs is named as such, not reported as a nondeterministic run.
// A fake valgrind writes each pass's callgrind file and the plan's JSON; in its fourth call (the
// second job's second pass) it first changes the bytes of the binary it was given to run.
TEST(ProfileRun, BinaryChangedWhileTheProfileRunsIsAnError) {
  const auto dir = scratch("rebuilt");
  const auto fake = dir / "valgrind";
  const auto binary = dir / "mortonplan";
  std::filesystem::create_directories(dir);
  std::ofstream(binary) << "build 1\n";
  std::ofstream(fake)
      << "#!/bin/sh\n"
         "[ \"$1\" = --version ] && { echo valgrind-fake; exit 0; }\n"
         "n=$(($(cat \"$0.calls\" 2>/dev/null || echo 0) + 1)); echo $n > \"$0.calls\"\n"
         "out=; json=; bin=; prev=\n"
         "for a in \"$@\"; do\n"
         "  case \"$a\" in --callgrind-out-file=*) out=${a#*=};; --*) ;; *) [ -z \"$bin\" ] && bin=$a;; esac\n"
         "  [ \"$prev\" = --json ] && json=$a; prev=$a\n"
         "done\n"
         "[ $n = 4 ] && echo 'build 2' > \"$bin\"\n"
         "printf 'events: Ir Dr Dw I1mr D1mr D1mw ILmr DLmr DLmw\\nfn=main\\n1 1000 9 9 1 1 1 1 1 1\\n"
         "totals: 1000 9 9 1 1 1 1 1 1\\n' > \"$out\"\n"
         "printf '{\"status\":\"solved\",\"iterations\":10,\"length_xy\":5.0,\"stats\":{}}' > \"$json\"\n";
  std::filesystem::permissions(fake, std::filesystem::perms::owner_all);
  ProfileRequest rq;
  rq.scenarios = {dir / "ZAM_Synthetic-l30_T20_N3_s1.xml"};
  rq.variants = {parse_variant("rrt")};
  rq.seeds = 2;
  rq.jobs = 1;
  rq.valgrind = fake.string();
  rq.mortonplan = binary;
  rq.work_dir = dir / "work";
  const ProfileOutcome out = run_profile(rq);
  ASSERT_EQ(out.records.size(), 2u);
  EXPECT_FALSE(out.records[0].error) << out.records[0].message;
  EXPECT_EQ(out.records[0].l2_pass.ir, 1000u);
  EXPECT_TRUE(out.records[1].error);
  EXPECT_EQ(out.records[1].message, "the binary " + binary.string() +
                                        " changed while the profile ran (rebuilt?): its runs are not all of one build");
  EXPECT_EQ(out.summary.errors, 1u);
}

TEST(ProfileRun, BadRequestsFailBeforeRunning) {
  ProfileRequest rq;
  rq.scenarios = {scratch("none.xml")};
  rq.mortonplan = MORTONPLAN_CLI;
  rq.work_dir = scratch("work2");
  rq.variants = {parse_variant("rrt"), parse_variant("rrt")};
  EXPECT_THROWS_MESSAGE(run_profile(rq), InputError, testing::StrEq("--variant: duplicate label 'rrt'"));
  rq.variants = {parse_variant("rrt"), parse_variant("m=rrt-morton:store=floppy")};
  EXPECT_THROWS_MESSAGE(run_profile(rq), InputError, testing::StartsWith("--variant m: --store: "));
  rq.variants = {parse_variant("rrt")};
  rq.params = {{"store", "cam"}};
  EXPECT_THROWS_MESSAGE(run_profile(rq), InputError,
                        testing::StrEq("--store: not a parameter of any profiled planner"));
  rq.params = {};
  rq.valgrind = "/nonexistent/valgrind";
  EXPECT_THROWS_MESSAGE(run_profile(rq), InputError, testing::StartsWith("--valgrind: "));
}

}  // namespace
}  // namespace mortonplan
