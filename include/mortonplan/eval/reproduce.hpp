#pragma once
// The paper's whole evaluation in one call (`mortonplan reproduce`, docs/reproduce.md): every figure
// and number of Luo & Suh's evaluation, each under two baselines (the paper's kind: a classic
// kd-tree and FCL; ours: nanoflann and our BVH) and two rule sets for the memo (the paper's:
// newest node, shared cells, final check only; ours: the defaults).
//
// Two phases, so that a run can be split over machines and redrawn without running anything:
//   1. run_reproduce() plans (natively through run_bench, cycle-level through run_profile) and writes
//      the raw records to DIR/runs.jsonl and what was run to DIR/meta.json;
//   2. build_report() reads those files back and computes every figure (DIR/summary.json,
//      DIR/figures.json, DIR/report.md); the CLI then draws the PNGs from figures.json.
// merge_shards() joins the directories of `--shard I/N` runs into one, as if one machine had run all.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mortonplan/service/run_config.hpp"

namespace mortonplan {

/// A baseline (nearest-neighbour index and collision backend) or a memo rule set: a key used in the
/// files ("paper", "ours"), a title for the report, and the planner parameters it sets.
struct ReproduceSetting {
  std::string key;
  std::string title;
  ParamOverrides params;
};

/// The paper-style baseline first, then ours.
const std::vector<ReproduceSetting>& reproduce_baselines();
/// The paper's memo rules first, then ours.
const std::vector<ReproduceSetting>& reproduce_rules();

/// `--shard I/N`: this run does the scenarios whose position in the run's list is I-1 modulo N.
struct Shard {
  unsigned index = 1;  ///< 1..count
  unsigned count = 1;
  bool operator==(const Shard&) const = default;
};
/// "I/N" with 1 <= I <= N <= 10000. Throws InputError "--shard: ..." otherwise.
Shard parse_shard(std::string_view text);

/// Which runs make up an evaluation. full(): the paper's protocol; quick_set(): every figure on a
/// reduced set. The configuration lists are in natural order; cycle_configs is a subset of configs
/// and paper_rules_cycle_configs of cycle_configs.
struct ReproduceProtocol {
  bool quick = false;
  bool native = true;                      ///< run the native part
  bool cycles = true;                      ///< run the cycle-level part
  std::vector<std::string> configs;        ///< synthetic configurations ("l100_T10_N5", ...), native part
  unsigned native_scenarios = 10;          ///< scenarios s1..sK per configuration, native part
  unsigned native_seeds = 10;              ///< seeds 1..R per scenario, native part
  std::vector<std::string> cycle_configs;  ///< configurations of the cycle-level part (our rules, perfect)
  unsigned cycle_scenarios = 2;            ///< scenarios s1..sK per configuration, cycle-level part
  unsigned cycle_seeds = 2;                ///< seeds 1..R, cycle-level part
  /// Configurations of the cycle-level part under the paper's rules (their runs execute 10-100x the
  /// baseline's instructions).
  std::vector<std::string> paper_rules_cycle_configs;
  /// Stores run under the paper's rules, in both parts ("sw-linear", "sw-hashed", "hw-cam").
  std::vector<std::string> paper_rules_variants{"sw-linear", "sw-hashed", "hw-cam"};
  unsigned us101_native_seeds = 10;
  unsigned us101_cycle_seeds = 3;
  bool us101_paper_rules_cycles = true;  ///< US101 cycle-level under the paper's rules too
  /// US101's speed limit [m/s] (the set-up of docs/performance.md and docs/hardware.md: a car's,
  /// where an unlimited planner may jump lanes at any speed).
  double us101_max_speed_mps = 40.0;

  static ReproduceProtocol full();
  static ReproduceProtocol quick_set();
  /// Keeps only the configurations in `subset` (throws InputError "--configs: ..." for an unknown
  /// one). When the cycle-level set loses every configuration it falls back to the subset's first,
  /// so that every figure keeps a point; the paper's rules' cycle-level set may become empty.
  void restrict_to(const std::vector<std::string>& subset);
  nlohmann::json to_json() const;
  static ReproduceProtocol from_json(const nlohmann::json& j);
  bool operator==(const ReproduceProtocol&) const = default;
};

/// Progress of a run: parts are done in order; `fraction` weighs each job by its expected cost.
struct ReproduceProgress {
  std::string part;  ///< e.g. "native paper baseline", "cycles ours baseline"
  std::size_t part_done = 0, part_total = 0;
  double fraction = 0.0;   ///< of the whole run, 0..1 (an estimate)
  double elapsed_s = 0.0;  ///< since the run started
  double eta_s = -1.0;     ///< estimated seconds left; < 0 while unknown
};

struct ReproduceRequest {
  ReproduceProtocol protocol = ReproduceProtocol::full();
  std::filesystem::path out;                   ///< created; holds scenarios/, runs.jsonl, meta.json
  std::optional<std::filesystem::path> us101;  ///< USA_US101-20_1_T-1.xml; nullopt = not run
  Shard shard;
  unsigned jobs = 1;                 ///< bench threads and concurrent valgrind processes
  std::filesystem::path mortonplan;  ///< the CLI binary that profile runs under valgrind
  std::string valgrind = "valgrind";
  std::string machine;  ///< a one-line description of this machine, for the report
  /// Continue an interrupted run in `out` (same protocol but for its parts, shard, US101 file and
  /// binary; InputError otherwise): its finished records are kept, only the missing jobs run, and
  /// the parts are those of both runs. Without an earlier run in `out` it is a fresh run.
  bool resume = false;
  std::function<void(const ReproduceProgress&)> progress;
};

/// Runs this shard's part of the evaluation and writes DIR/scenarios/*.xml, DIR/runs.jsonl and
/// DIR/meta.json. A cycle-level record is written as soon as its job ends, a native part's when the
/// part ends, so that a killed run can be resumed. Throws InputError before running anything when DIR cannot be
/// written, the US101 file cannot be read or a configuration is unknown.
void run_reproduce(const ReproduceRequest& request);

/// Everything computed from a run directory: the summary (docs/reproduce.md lists its keys), the
/// figures' data (what tools/reproduce_plots.py draws) and the report's Markdown.
struct ReproduceReport {
  nlohmann::json summary;
  nlohmann::json figures;
  std::string markdown;
};

/// Reads DIR/meta.json and DIR/runs.jsonl (throws InputError naming the file and line on bad
/// content, or when the directory holds only some shards of a run) and computes the report.
ReproduceReport build_report(const std::filesystem::path& dir);
/// Writes summary.json, figures.json and report.md of `report` into dir.
void write_report(const ReproduceReport& report, const std::filesystem::path& dir);

/// Joins shard directories (all shards 1..N of one run, same protocol) into `out`: runs.jsonl
/// concatenated in shard order, meta.json listing every shard's machine. Throws InputError when a
/// shard is missing or duplicated, the protocols differ, or out is one of the inputs.
void merge_shards(std::span<const std::filesystem::path> dirs, const std::filesystem::path& out);

/// The summary keys of each baseline block, in order.
const std::vector<std::string>& reproduce_summary_keys();

}  // namespace mortonplan
