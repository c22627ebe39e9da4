#pragma once
// The report of `mortonplan reproduce` in three named steps (internal to the eval area):
//   1. read_run_records: a run directory's meta.json and runs.jsonl, as typed records;
//   2. compute_figures: every figure and number the report shows, as typed fields;
//   3. render_report (reproduce_report.cpp): summary.json, figures.json and report.md from them.
// No figure is keyed by a string until it is written at the edge (the JSON files, the report's
// text); the claims of the paper name their figure by an accessor.

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "mortonplan/eval/detail/reproduce_files.hpp"

namespace mortonplan::detail {

inline const double kReproduceNaN = std::numeric_limits<double>::quiet_NaN();

/// One record of runs.jsonl: the fields the report needs.
struct RunRecordLine {
  std::string part, baseline, rules, variant, config, id;
  std::uint64_t seed = 0;
  bool error = false, solved = false, valid = false;
  double time_ms = 0, length = 0, cycles = 0, instructions = 0, store = 0, iterations = 0;
  /// The run's scenario and seed: "ID#SEED".
  std::string run_key() const { return id + "#" + std::to_string(seed); }
  /// The variant within its baseline: "rrt", "perfect", "paper:sw-linear" (ReproduceVariant::key).
  std::string variant_key() const { return rules == "-" ? variant : rules + ":" + variant; }
};

/// The records of a run, indexed for the aggregates.
class RunRecords {
 public:
  explicit RunRecords(std::vector<RunRecordLine> records);
  const std::vector<RunRecordLine>& all() const { return records_; }
  /// Records of (part, baseline, variant key) in a configuration.
  std::vector<const RunRecordLine*> select(const std::string& part, const std::string& baseline,
                                           const std::string& variant_key, const std::string& config) const;
  /// The baseline's run of r's scenario and seed when both ran without error and solved; else null.
  const RunRecordLine* solved_pair(const RunRecordLine& r) const;
  /// Modelled speedup of a variant in a configuration: geometric mean over its runs of the
  /// baseline's cycles over the variant's (both solved).
  double speedup(const std::string& baseline, const std::string& variant_key, const std::string& config) const;
  /// Solution length over the baseline's (native runs, both solved), geometric mean.
  double length_ratio(const std::string& baseline, const std::string& variant_key, const std::string& config) const;
  /// Native: median(baseline time) / median(variant time) over every run that did not throw.
  double native_speedup(const std::string& baseline, const std::string& variant_key, const std::string& config) const;
  double median_time(const std::string& baseline, const std::string& variant_key, const std::string& config) const;
  /// Fig. 2: share of the run's instructions inside the store (geometric mean over runs).
  double store_share(const std::string& baseline, const std::string& variant_key, const std::string& config) const;
  /// Cycle-level runs of a rule set's stores: the median over runs of a field of the run over the
  /// baseline's on the same scenario and seed (both solved; the suite and US101 alike).
  double paired_median(const std::string& baseline, const std::string& rules, double RunRecordLine::*field) const;
  /// The baseline's instructions per iteration (geometric mean over runs).
  double instructions_per_iteration(const std::string& baseline, const std::string& config) const;

 private:
  std::vector<double> ratios(const std::string& part, const std::string& baseline, const std::string& variant_key,
                             const std::string& config, bool speed) const;
  const RunRecordLine* baseline_of(const RunRecordLine& r) const;

  std::vector<RunRecordLine> records_;
  std::map<std::tuple<std::string, std::string, std::string, std::string>, std::size_t> by_run_;
};

/// Step 1: meta.json (it must be complete and not a shard) and runs.jsonl. Throws InputError naming
/// the file and line.
struct ReproduceRecords {
  ReproduceMeta meta;
  RunRecords records;
};
ReproduceRecords read_run_records(const std::filesystem::path& dir);

/// A figure over the configurations: its geometric mean, and the best (and where).
struct OverConfigs {
  double mean = kReproduceNaN, best = kReproduceNaN;
  std::string best_config;
};

/// One store's figures under one baseline and rule set.
struct StoreFigures {
  std::string store;  ///< sw-linear, sw-hashed, hw-cam
  std::map<std::string, double> modelled_speedup, length_ratio, store_share, native_time_ms,
      native_speedup;  ///< per configuration
  double us101 = kReproduceNaN, us101_native = kReproduceNaN;
};

/// One setting: a baseline under a rule set.
struct SettingFigures {
  std::string baseline, rules;
  OverConfigs sw_linear, sw_hashed, hw;  ///< modelled speedups
  double fig2_share = kReproduceNaN;     ///< the linear store's share of the instructions
  double length_ratio_sw = kReproduceNaN, length_ratio_hw = kReproduceNaN;
  double us101_sw_speedup = kReproduceNaN, us101_hw_speedup = kReproduceNaN;
  double perfect_memo_bound = kReproduceNaN;  ///< the baseline's (the same under both rule sets)
  double native_sw_speedup = kReproduceNaN, native_sw_hashed_speedup = kReproduceNaN;
  std::size_t runs = 0, solved = 0, invalid_paths = 0;
  std::vector<StoreFigures> stores;
};

/// One baseline's own figures.
struct BaselineFigures {
  std::string key;
  std::map<std::string, double> perfect, instructions_per_iteration, native_time_rrt;  ///< per configuration
  double instructions_per_iteration_mean = kReproduceNaN;
  /// Under the paper's rules, median over runs of the stores' iterations and instructions over the
  /// baseline's.
  double paper_rules_iterations = kReproduceNaN, paper_rules_instructions = kReproduceNaN;
};

/// A point of the sensitivity figure.
struct SensitivityPoint {
  std::string baseline, rules, store, config;
  double x = 0.0, y = 0.0;  ///< the baseline's instructions per iteration; the store's modelled speedup
};

/// Step 2: every figure of the report.
struct ReproduceFigures {
  ReproduceMeta meta;
  std::vector<BaselineFigures> baselines;  ///< reproduce_baselines() order
  std::vector<SettingFigures> settings;    ///< baseline-major, rules in reproduce_rules() order
  std::vector<SensitivityPoint> sensitivity;
  const SettingFigures& setting(const std::string& baseline, const std::string& rules) const;
  const BaselineFigures& baseline(const std::string& key) const;
};
ReproduceFigures compute_figures(const ReproduceRecords& records);

}  // namespace mortonplan::detail
