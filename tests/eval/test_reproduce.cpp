// `mortonplan reproduce`: the shard rule, the protocol's file form, the variants, the report's
// aggregates on records whose figures are known, shard merging, and (under valgrind) a small run
// end to end: one run and two merged shards give the same report, and --from redraws it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "mortonplan/core/error.hpp"
#include "mortonplan/eval/detail/reproduce_files.hpp"
#include "mortonplan/eval/process.hpp"
#include "mortonplan/eval/reproduce.hpp"
#include "support/expect_throw.hpp"

namespace mortonplan {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("mortonplan_reproduce_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(Reproduce, ShardParsing) {
  EXPECT_EQ(parse_shard("1/1"), (Shard{1, 1}));
  EXPECT_EQ(parse_shard("3/7"), (Shard{3, 7}));
  for (const char* bad : {"", "1", "0/2", "3/2", "1/0", "a/2", "1/b", "1/2/3", "-1/2", "1/20000", " 1/2", "1/"}) {
    EXPECT_THROWS_MESSAGE(parse_shard(bad), InputError, testing::StartsWith("--shard: ")) << bad;
  }
}

TEST(Reproduce, ProtocolRoundTripsThroughJson) {
  for (const ReproduceProtocol& p : {ReproduceProtocol::full(), ReproduceProtocol::quick_set()}) {
    EXPECT_EQ(ReproduceProtocol::from_json(json::parse(p.to_json().dump())), p);
  }
  const ReproduceProtocol full = ReproduceProtocol::full();
  EXPECT_EQ(full.configs.size(), 12u);  // the paper's protocol: 12 configurations x 10 scenarios x 10 repeats
  EXPECT_EQ(full.native_scenarios, 10u);
  EXPECT_EQ(full.native_seeds, 10u);
  EXPECT_GE(full.cycle_scenarios * full.cycle_seeds, 4u);
  EXPECT_EQ(full.cycle_configs, full.configs);
  EXPECT_EQ(full.paper_rules_cycle_configs, full.configs);
  // --configs keeps the subset; the cycle-level set falls back to its first configuration.
  ReproduceProtocol q = ReproduceProtocol::quick_set();
  q.restrict_to({"l200_T100_N20", "l100_T10_N5"});
  EXPECT_EQ(q.configs, (std::vector<std::string>{"l100_T10_N5", "l200_T100_N20"}));
  EXPECT_EQ(q.cycle_configs, q.configs);
  q.cycle_configs = {"l200_T100_N20"};
  q.restrict_to({"l100_T10_N5"});
  EXPECT_EQ(q.cycle_configs, (std::vector<std::string>{"l100_T10_N5"}));
  EXPECT_TRUE(q.paper_rules_cycle_configs.empty());
  EXPECT_THROWS_MESSAGE(q.restrict_to({"l100_T10_N7"}), InputError, testing::StartsWith("--configs: "));
}

TEST(Reproduce, VariantsOfABaseline) {
  for (const ReproduceSetting& b : reproduce_baselines()) {
    const auto vs = detail::reproduce_variants(b.key);
    std::set<std::string> keys;
    for (const auto& v : vs) {
      EXPECT_TRUE(keys.insert(v.key()).second) << v.key();
      // Every variant runs on the baseline's components.
      for (const auto& kv : b.params) EXPECT_NE(std::find(v.params.begin(), v.params.end(), kv), v.params.end());
    }
    EXPECT_EQ(vs.front().key(), "rrt");
    EXPECT_EQ(vs.back().key(), "perfect");
    EXPECT_TRUE(vs.back().cycles_only);
    EXPECT_EQ(vs.back().free_functions, detail::perfect_memo_functions(b.key));
    EXPECT_EQ(vs.size(), 2 + 3 * reproduce_rules().size());
  }
  EXPECT_EQ(reproduce_baselines()[0].params, (ParamOverrides{{"nn", "classic"}, {"collision", "fcl"}}));
  EXPECT_TRUE(reproduce_baselines()[1].params.empty());
  EXPECT_EQ(reproduce_rules()[0].params,
            (ParamOverrides{{"memo-nn", "newest"}, {"col-mask-bits", "-1"}, {"verify", "goal"}}));
  EXPECT_THROWS_MESSAGE(detail::reproduce_variants("nope"), InputError, testing::HasSubstr("nope"));
}

/// A run directory written by hand: records whose aggregates are known.
class Fixture {
 public:
  explicit Fixture(fs::path dir) : dir_(std::move(dir)) {}
  void native(const std::string& b, const std::string& rules, const std::string& variant, const std::string& config,
              int scenario, int seed, double ms, double length, bool solved = true, bool valid = true) {
    rows_.push_back({{"part", "native"},
                     {"baseline", b},
                     {"rules", rules},
                     {"variant", variant},
                     {"config", config},
                     {"benchmark_id", id(config, scenario)},
                     {"seed", seed},
                     {"error", false},
                     {"status", solved ? "solved" : "failed"},
                     {"valid", solved && valid},
                     {"time_ms", ms},
                     {"iterations", 100},
                     {"length_xy", length}});
  }
  void cycles(const std::string& b, const std::string& rules, const std::string& variant, const std::string& config,
              int scenario, int seed, double total, double instructions, double store, double iterations,
              bool solved = true) {
    rows_.push_back({{"part", "cycles"},
                     {"baseline", b},
                     {"rules", rules},
                     {"variant", variant},
                     {"config", config},
                     {"benchmark_id", id(config, scenario)},
                     {"seed", seed},
                     {"error", false},
                     {"solved", solved},
                     {"iterations", iterations},
                     {"length_xy", 100.0},
                     {"cycles", {{"total", total}}},
                     {"instructions", instructions},
                     {"store_instructions", store}});
  }
  void write(const ReproduceProtocol& p, Shard shard = {}, bool complete = true) const {
    detail::ReproduceMeta m;
    m.version = "test";
    m.machines = {"machine " + std::to_string(shard.index)};
    m.protocol = p;
    m.shard = shard;
    m.complete = complete;
    detail::write_meta(m, dir_);
    std::ofstream f(dir_ / detail::kRunsFile);
    for (const json& r : rows_) f << r.dump() << "\n";
  }
  const fs::path& dir() const { return dir_; }

 private:
  static std::string id(const std::string& config, int s) {
    return config.rfind("USA", 0) == 0 ? config : "ZAM_Synthetic-" + config + "_s" + std::to_string(s);
  }
  fs::path dir_;
  std::vector<json> rows_;
};

ReproduceProtocol two_configs() {
  ReproduceProtocol p = ReproduceProtocol::full();
  p.configs = {"l100_T10_N5", "l200_T100_N20"};
  return p;
}

TEST(ReproduceReport, AggregatesAreGeometricMeansOverConfigurations) {
  Fixture f(scratch("aggregates"));
  // Config A: the baseline 1000 cycles on both runs; the CAM 500 and 250 (speedups 2 and 4: geomean
  // 2.83); config B: 1000 vs 125 (8). Over configurations: sqrt(2.83 * 8) = 4.76; best 8.
  for (int seed : {1, 2}) f.cycles("ours", "-", "rrt", "l100_T10_N5", 1, seed, 1000, 800, 0, 100);
  f.cycles("ours", "ours", "hw-cam", "l100_T10_N5", 1, 1, 500, 400, 40, 100);
  f.cycles("ours", "ours", "hw-cam", "l100_T10_N5", 1, 2, 250, 200, 20, 100);
  f.cycles("ours", "-", "rrt", "l200_T100_N20", 1, 1, 1000, 2000, 0, 100);
  f.cycles("ours", "ours", "hw-cam", "l200_T100_N20", 1, 1, 125, 100, 10, 100);
  // Linear store: shares 0.25 (A) and 0.64 (B) -> 0.4; speedups 0.5 and 2 -> 1.
  f.cycles("ours", "ours", "sw-linear", "l100_T10_N5", 1, 1, 2000, 1000, 250, 100);
  f.cycles("ours", "ours", "sw-linear", "l200_T100_N20", 1, 1, 500, 1000, 640, 100);
  // An unsolved run is left out of the speedups.
  f.cycles("ours", "ours", "sw-linear", "l100_T10_N5", 1, 2, 10, 1000, 250, 100, false);
  // The perfect memo: 9 in both.
  f.cycles("ours", "-", "perfect", "l100_T10_N5", 1, 1, 1000.0 / 9, 1, 0, 100);
  f.cycles("ours", "-", "perfect", "l200_T100_N20", 1, 1, 1000.0 / 9, 1, 0, 100);
  // Native: medians 10 ms (baseline) and 5 ms (linear) in A -> 2; 30 / 10 in B -> 3: sqrt(6).
  for (int seed : {1, 2, 3}) f.native("ours", "-", "rrt", "l100_T10_N5", 1, seed, 8 + seed, 100);
  for (int seed : {1, 2, 3}) f.native("ours", "ours", "sw-linear", "l100_T10_N5", 1, seed, 3 + seed, 110);
  f.native("ours", "-", "rrt", "l200_T100_N20", 1, 1, 30, 200);
  f.native("ours", "ours", "sw-linear", "l200_T100_N20", 1, 1, 10, 250);
  // One invalid path under the paper's rules.
  f.native("ours", "paper", "sw-linear", "l200_T100_N20", 1, 1, 10, 250, true, false);
  // The paper's rules cycle-level: 3x the baseline's iterations, 3x its instructions, 4x its cycles.
  f.cycles("ours", "paper", "hw-cam", "l100_T10_N5", 1, 1, 4000, 2400, 100, 300);
  // US101: 3x and 6x on two seeds -> sqrt(18).
  for (int seed : {1, 2}) f.cycles("ours", "-", "rrt", "USA_US101-20_1_T-1", 0, seed, 600, 600, 0, 100);
  f.cycles("ours", "ours", "sw-linear", "USA_US101-20_1_T-1", 0, 1, 200, 200, 20, 100);
  f.cycles("ours", "ours", "sw-linear", "USA_US101-20_1_T-1", 0, 2, 100, 100, 10, 100);
  f.write(two_configs());

  const ReproduceReport r = build_report(f.dir());
  const json& b = r.summary["baselines"]["ours"];
  std::vector<std::string> keys;
  for (const auto& [k, v] : b.items()) keys.push_back(k);
  std::vector<std::string> expected = reproduce_summary_keys();
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(keys, expected);  // exactly the documented keys
  EXPECT_NEAR(b["hw_speedup"].get<double>(), std::sqrt(std::sqrt(8.0) * 8.0), 1e-12);
  EXPECT_NEAR(b["hw_speedup_best"].get<double>(), 8.0, 1e-12);
  EXPECT_NEAR(b["sw_linear_speedup"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(b["fig2_share"].get<double>(), 0.4, 1e-12);
  EXPECT_NEAR(b["perfect_memo_bound"].get<double>(), 9.0, 1e-9);
  EXPECT_NEAR(b["native_sw_speedup"].get<double>(), std::sqrt(6.0), 1e-12);
  EXPECT_NEAR(b["length_ratio_sw"].get<double>(), std::sqrt(1.1 * 1.25), 1e-12);
  EXPECT_NEAR(b["us101_sw_speedup"].get<double>(), std::sqrt(18.0), 1e-12);
  EXPECT_TRUE(b["sw_hashed_speedup"].is_null());  // not run: null, not 0
  EXPECT_TRUE(b["us101_hw_speedup"].is_null());
  EXPECT_TRUE(b["length_ratio_hw"].is_null());
  EXPECT_EQ(b["invalid_paths"].get<int>(), 0);
  EXPECT_EQ(r.summary["paper_rules"]["ours"]["invalid_paths"].get<int>(), 1);
  // The baseline's own runs count under both rule sets.
  EXPECT_EQ(b["runs"].get<int>(), 23);
  EXPECT_EQ(r.summary["paper_rules"]["ours"]["runs"].get<int>(), 13);
  EXPECT_NEAR(r.summary["paper_rules"]["ours"]["hw_speedup"].get<double>(), 0.25, 1e-12);
  EXPECT_TRUE(r.summary["baselines"]["paper"]["hw_speedup"].is_null());
  EXPECT_EQ(r.summary["quick"], false);
  EXPECT_EQ(r.summary["machine"], "machine 1");
  // The report names the claims with the paper's values beside ours.
  EXPECT_NE(r.markdown.find("| hardware store, simulated speedup (average) | 8× |"), std::string::npos);
  EXPECT_NE(r.markdown.find("4.76×"), std::string::npos);
  EXPECT_NE(r.markdown.find("![Fig. 2"), std::string::npos);
  // What the differences say: the bound is said once, the paper's rules' cost from the paired runs,
  // and a best configuration by name.
  const auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (auto at = r.markdown.find(what); at != std::string::npos; at = r.markdown.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("**The perfect-memo bound**"), 1u);
  EXPECT_EQ(count("— on the paper-style baseline, 9.00× on ours"), 1u);
  EXPECT_NE(r.markdown.find("a median — (paper-style baseline) and 3.00× (ours) the baseline's iterations"),
            std::string::npos);
  EXPECT_NE(r.markdown.find("— and 3.00× its instructions"), std::string::npos);
  EXPECT_NE(r.markdown.find("speedup is — and 0.25×."), std::string::npos);
  EXPECT_NE(r.markdown.find("(highest: our baseline, our rules, on l200_T100_N20)"), std::string::npos);
  // The figures' data: the sensitivity points carry the baseline's instructions per iteration.
  bool found = false;
  for (const json& pt : r.figures["sensitivity"])
    if (pt["config"] == "l200_T100_N20" && pt["store"] == "hw-cam") {
      EXPECT_DOUBLE_EQ(pt["x"].get<double>(), 20.0);
      EXPECT_DOUBLE_EQ(pt["y"].get<double>(), 8.0);
      found = true;
    }
  EXPECT_TRUE(found);
}

TEST(ReproduceReport, RefusesIncompleteRunsShardsAndBadRecords) {
  Fixture a(scratch("incomplete"));
  a.write(two_configs(), {}, false);
  EXPECT_THROWS_MESSAGE(build_report(a.dir()), InputError, testing::HasSubstr("did not finish"));
  Fixture s(scratch("shard"));
  s.write(two_configs(), {1, 2});
  EXPECT_THROWS_MESSAGE(build_report(s.dir()), InputError, testing::HasSubstr("merge the shards"));
  EXPECT_THROWS_MESSAGE(build_report(scratch("empty")), InputError, testing::HasSubstr("meta.json"));
  Fixture bad(scratch("badline"));
  bad.native("ours", "-", "rrt", "l100_T10_N5", 1, 1, 1, 1);
  bad.write(two_configs());
  std::ofstream(bad.dir() / detail::kRunsFile, std::ios::app) << "{\"part\": \"native\"}\n";
  EXPECT_THROWS_MESSAGE(build_report(bad.dir()), InputError, testing::HasSubstr("runs.jsonl:2: "));
}

TEST(ReproduceReport, MergedShardsGiveTheReportOfOneRun) {
  // The same records, once in one directory and once split over three shards.
  Fixture one(scratch("one"));
  std::vector<Fixture> shards;
  for (int i = 0; i < 3; ++i) shards.emplace_back(scratch("shard" + std::to_string(i + 1)));
  int k = 0;
  for (const std::string& c : two_configs().configs)
    for (int s = 1; s <= 3; ++s, ++k) {
      for (Fixture* f : {&one, &shards[k % 3]}) {
        f->cycles("paper", "-", "rrt", c, s, 1, 1000 + s, 900, 0, 90);
        f->cycles("paper", "ours", "hw-cam", c, s, 1, 500 + 7 * s, 400, 30, 90);
        f->native("paper", "-", "rrt", c, s, 1, 10 + s, 100);
        f->native("paper", "ours", "sw-linear", c, s, 1, 7 + s, 101);
      }
    }
  one.write(two_configs());
  for (unsigned i = 0; i < 3; ++i) shards[i].write(two_configs(), {i + 1, 3});
  const std::vector<fs::path> dirs = {shards[2].dir(), shards[0].dir(), shards[1].dir()};  // any order
  const fs::path merged = scratch("merged");
  merge_shards(dirs, merged);
  const ReproduceReport a = build_report(one.dir()), b = build_report(merged);
  EXPECT_EQ(a.summary["baselines"], b.summary["baselines"]);
  EXPECT_EQ(a.summary["paper_rules"], b.summary["paper_rules"]);
  EXPECT_EQ(a.figures["modelled_speedup"], b.figures["modelled_speedup"]);
  EXPECT_EQ(b.summary["machine"], "machine 1; machine 2; machine 3");
  EXPECT_NE(b.markdown.find("merged from 3 shards"), std::string::npos);

  // Missing, duplicated or foreign shards are refused.
  const std::vector<fs::path> missing = {shards[0].dir(), shards[1].dir()};
  EXPECT_THROWS_MESSAGE(merge_shards(missing, scratch("m1")), InputError, testing::HasSubstr("shard 3/3 is missing"));
  const std::vector<fs::path> twice = {shards[0].dir(), shards[0].dir(), shards[1].dir()};
  EXPECT_THROWS_MESSAGE(merge_shards(twice, scratch("m2")), InputError, testing::HasSubstr("given twice"));
  Fixture other(scratch("other"));
  ReproduceProtocol q = two_configs();
  q.native_seeds = 3;
  other.write(q, {3, 3});
  const std::vector<fs::path> foreign = {shards[0].dir(), shards[1].dir(), other.dir()};
  EXPECT_THROWS_MESSAGE(merge_shards(foreign, scratch("m3")), InputError, testing::HasSubstr("another run"));
  EXPECT_THROWS_MESSAGE(merge_shards(dirs, shards[0].dir()), InputError, testing::HasSubstr("is one of the shards"));
}

// ---- end to end, under valgrind (the cycle-level part) --------------------------------------------

struct Cli {
  ProcessStatus status;
  std::string err;
};
Cli reproduce(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> argv{MORTONPLAN_CLI, "reproduce"};
  argv.insert(argv.end(), args.begin(), args.end());
  Cli c;
  c.status = run_process(argv, log.string() + ".out", log.string() + ".err");
  c.err = last_nonblank_line(log.string() + ".err", " \t");
  return c;
}

json read_json(const fs::path& f) {
  std::ifstream in(f);
  return json::parse(in);
}

TEST(ReproduceRun, OneConfigurationQuickUnderValgrind) {
  const fs::path root = scratch("e2e");
  const std::vector<std::string> common = {"--quick", "--configs", "l100_T10_N5", "--us101", "none", "--jobs", "2"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = common;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  const Cli single = reproduce(with({"--out", (root / "single").string()}), root / "single");
  ASSERT_TRUE(single.status.exited_with(0)) << single.status.describe() << ": " << single.err;
  const json s = read_json(root / "single" / "summary.json");
  EXPECT_EQ(s["quick"], true);
  for (const char* block : {"baselines", "paper_rules"})
    for (const char* b : {"paper", "ours"}) {
      ASSERT_TRUE(s[block].contains(b)) << block << " " << b;
      EXPECT_EQ(s[block][b]["invalid_paths"], 0);
      EXPECT_GT(s[block][b]["runs"].get<int>(), 0);
      // The paper's rules run cycle-level on l100_T10_N10 only: not in this subset, so null there.
      EXPECT_EQ(s[block][b]["sw_linear_speedup"].is_number(), std::string(block) == "baselines") << block << " " << b;
      EXPECT_TRUE(s[block][b]["length_ratio_sw"].is_number()) << block << " " << b;
      EXPECT_TRUE(s[block][b]["us101_sw_speedup"].is_null());  // --us101 none
    }
  EXPECT_TRUE(s["baselines"]["paper"]["perfect_memo_bound"].get<double>() > 1.0);
  for (const char* png :
       {"fig2_share.png", "native_time.png", "modelled_speedup.png", "lengths.png", "us101.png", "sensitivity.png"})
    EXPECT_GT(fs::file_size(root / "single" / png), 1000u) << png;

  // --from redraws the same report without running anything.
  const std::string before = read_json(root / "single" / "summary.json").dump();
  fs::remove(root / "single" / "report.md");
  const Cli from = reproduce({"--from", (root / "single").string()}, root / "from");
  ASSERT_TRUE(from.status.exited_with(0)) << from.err;
  EXPECT_EQ(read_json(root / "single" / "summary.json").dump(), before);
  EXPECT_TRUE(fs::exists(root / "single" / "report.md"));

  // --resume after a kill: the records of finished jobs are kept, the missing ones (two cut out, an
  // error record, a line cut short) run again, and the report is the uninterrupted run's (the
  // cycle-level counts are deterministic).
  {
    std::vector<std::string> lines;
    std::ifstream in(root / "single" / detail::kRunsFile);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    std::vector<std::string> cut;
    int removed = 0;
    for (const std::string& l : lines) {
      const json row = json::parse(l);
      if (row["part"] == "cycles" && removed < 3 && row["baseline"] == "ours") {
        ++removed;
        if (removed == 2) {  // an error record stands for a job killed with the process
          json e = row;
          e["error"] = true;
          cut.push_back(e.dump());
        }
        continue;
      }
      cut.push_back(l);
    }
    ASSERT_EQ(removed, 3);
    std::ofstream out(root / "single" / detail::kRunsFile, std::ios::trunc);
    for (const std::string& l : cut) out << l << "\n";
    out << lines.back().substr(0, lines.back().size() / 2);  // cut short by the kill
    out.close();
    json meta = read_json(root / "single" / detail::kMetaFile);
    meta["complete"] = false;
    std::ofstream(root / "single" / detail::kMetaFile, std::ios::trunc) << meta.dump(2);
    // A different protocol is refused with one line and exit 2.
    const Cli other = reproduce(
        {"--quick", "--configs", "l100_T10_N10", "--us101", "none", "--out", (root / "single").string(), "--resume"},
        root / "other");
    EXPECT_TRUE(other.status.exited_with(2)) << other.status.describe();
    EXPECT_NE(other.err.find("--resume: "), std::string::npos) << other.err;
    EXPECT_NE(other.err.find("different protocol"), std::string::npos) << other.err;
    const Cli resumed = reproduce(with({"--out", (root / "single").string(), "--resume"}), root / "resumed");
    ASSERT_TRUE(resumed.status.exited_with(0)) << resumed.status.describe() << ": " << resumed.err;
    std::ifstream again(root / "single" / detail::kRunsFile);
    std::set<std::string> now;
    for (std::string l; std::getline(again, l);)
      if (!l.empty()) now.insert(l);
    EXPECT_EQ(now.size(), lines.size());
    for (const std::string& l : cut)  // kept, not run again (a native time would differ)
      if (json::parse(l)["error"] == false) {
        EXPECT_TRUE(now.count(l)) << l.substr(0, 200);
      }
    const json r = read_json(root / "single" / "summary.json");
    for (const char* block : {"baselines", "paper_rules"})
      for (const char* b : {"paper", "ours"})
        for (const char* key : {"sw_linear_speedup", "sw_hashed_speedup", "hw_speedup", "fig2_share",
                                "perfect_memo_bound", "runs", "invalid_paths"})
          EXPECT_EQ(r[block][b][key], s[block][b][key]) << block << " " << b << " " << key;
  }

  // Two shards, merged, give the native figures of one run (each shard runs every variant of its
  // scenarios; without the cycle-level part, which the unit tests above cover for merging).
  const std::vector<std::string> native = {
      "--quick", "--configs", "l100_T10_N5,l100_T10_N10", "--us101", "none", "--jobs", "2", "--parts", "native"};
  auto native_with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = native;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  ASSERT_TRUE(reproduce(native_with({"--out", (root / "native").string()}), root / "native").status.exited_with(0));
  for (const char* shard : {"1/2", "2/2"}) {
    const std::string name = std::string("shard") + shard[0];
    const Cli c = reproduce(native_with({"--out", (root / name).string(), "--shard", shard}), root / name);
    ASSERT_TRUE(c.status.exited_with(0)) << c.err;
  }
  std::vector<std::string> argv{MORTONPLAN_CLI,
                                "reproduce",
                                "merge",
                                (root / "shard1").string(),
                                (root / "shard2").string(),
                                "--out",
                                (root / "merged").string()};
  ASSERT_TRUE(run_process(argv, root / "merge.out", root / "merge.err").exited_with(0))
      << last_nonblank_line(root / "merge.err", " \t");
  const json one = read_json(root / "native" / "summary.json"), merged = read_json(root / "merged" / "summary.json");
  for (const char* block : {"baselines", "paper_rules"})
    for (const char* b : {"paper", "ours"})
      for (const char* key : {"length_ratio_sw", "length_ratio_hw", "runs", "invalid_paths"})
        EXPECT_EQ(merged[block][b][key], one[block][b][key]) << block << " " << b << " " << key;
  EXPECT_TRUE(one["baselines"]["ours"]["length_ratio_sw"].is_number());
  EXPECT_TRUE(one["baselines"]["ours"]["hw_speedup"].is_null());  // no cycle-level part
}

TEST(ReproduceRun, BadInputsGiveExitTwoAndOneLine) {
  const fs::path root = scratch("bad");
  struct Case {
    std::vector<std::string> args;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {{"--shard", "3/2"}, "--shard"},
      {{"--configs", "l100_T10_N5,nope"}, "nope"},
      {{"--parts", "native,gpu"}, "--parts"},
      {{"--jobs", "0"}, "--jobs"},
      {{"--from", (root / "nothing").string()}, "meta.json"},
      {{"--from", root.string(), "--quick"}, "--quick"},
      {{"--us101", (root / "missing.xml").string()}, "missing.xml"},
      {{"merge", (root / "nothing").string(), "--out", (root / "m").string()}, "meta.json"},
  };
  for (const Case& c : cases) {
    const Cli r = reproduce(c.args, root / "run");
    EXPECT_TRUE(r.status.exited_with(2)) << c.args[0] << ": " << r.status.describe();
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    std::ifstream err(root.string() + "/run.err");
    std::string all((std::istreambuf_iterator<char>(err)), {});
    EXPECT_EQ(std::count(all.begin(), all.end(), '\n'), 1) << all;
  }
}

// A run killed part-way (a session of a multi-session run ending) keeps, in meta.json, the time it
// ran up to its last record, and the resumed run adds its own: meta.json is brought up to date as
// records are written, by a rename, so the kill leaves a whole file.
TEST(ReproduceRun, AKilledAttemptKeepsItsTime) {
  const fs::path root = scratch("killed"), dir = root / "run";
  const fs::path meta = dir / detail::kMetaFile, part = dir / detail::kMetaPartFile;
  std::vector<std::string> argv{MORTONPLAN_CLI, "reproduce", "--quick",   "--configs", "l100_T10_N5,l100_T10_N10",
                                "--us101",      "none",      "--jobs",    "1",         "--parts",
                                "native",       "--out",     dir.string()};
  // Killed once the first native part's records are in runs.jsonl (the other parts take seconds);
  // the shell gives up after 30 s without them. A run that ended before the kill fails the
  // `complete` expectation below.
  std::string command;
  for (const std::string& a : argv) command += "'" + a + "' ";
  const std::vector<std::string> sh{
      "sh", "-c",
      command + "& p=$!; i=0; until grep -q '\"native\"' '" + (dir / detail::kRunsFile).string() +
          "' 2>/dev/null; do i=$((i+1)); [ $i -lt 1500 ] || exit 3; sleep 0.02; done; kill -KILL $p"};
  ASSERT_TRUE(run_process(sh, root / "kill.out", root / "kill.err").exited_with(0))
      << "no native record within 30 s: " << last_nonblank_line(root / "kill.err", " \t");
  const json killed = read_json(meta);
  EXPECT_EQ(killed["complete"], false);
  EXPECT_GT(killed["elapsed_s"].get<double>(), 0.0);
  EXPECT_FALSE(fs::exists(part));

  argv.push_back("--resume");
  ASSERT_TRUE(run_process(argv, root / "resume.out", root / "resume.err").exited_with(0))
      << last_nonblank_line(root / "resume.err", " \t");
  const json done = read_json(meta);
  EXPECT_EQ(done["complete"], true);
  EXPECT_GT(done["elapsed_s"].get<double>(), killed["elapsed_s"].get<double>());
  EXPECT_FALSE(fs::exists(part));
}

}  // namespace
}  // namespace mortonplan
