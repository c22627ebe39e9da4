#pragma once
// The benchmark runner behind `mortonplan bench`: scenarios x planners x seeds 1..R as independent jobs
// on a thread pool, every solved path re-validated, and a summary per configuration x planner.
//
// Determinism: a job's result depends only on (scenario, planner, params, constraints, seed), never on
// the thread count or completion order, except where a planner stops at its wall-clock "time-limit"
// (and time_ms itself). Rows come back sorted by scenario label, then planner in request order, then seed.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mortonplan/planner/planner.hpp"
#include "mortonplan/service/result_json.hpp"
#include "mortonplan/service/run_config.hpp"

namespace mortonplan {

struct BenchRequest {
  /// Scenarios to run; each is labelled by its source_file (or benchmark id when that is empty).
  std::span<const Scenario> scenarios;
  /// Planner names from planner_table(), no duplicates; the first is the baseline of the ratios.
  std::vector<std::string> planners{"rrt"};
  std::uint64_t seeds = 1;  ///< seeds 1..seeds, >= 1
  unsigned threads = 0;     ///< worker threads; 0 = std::thread::hardware_concurrency()
  /// Planner parameters; each must belong to at least one of the planners, and is set on those that have it.
  ParamOverrides params;
  ConstraintOptions constraints;
  /// Planning problem id used in every scenario; nullopt = each scenario's first problem.
  std::optional<std::int64_t> planning_problem;
  /// Build each scenario's validator once (one per collision backend the planners ask for) and lend
  /// it to every run (PlanRequest::validator): time_ms then leaves out the set-up of the collision
  /// world, drivable area, lane rules and stop lines, as a driving stack that replans on one map
  /// pays it once. false: every run builds its own (the default; what `plan` measures).
  bool reuse_setup = false;
  /// Called after each finished job with (done, total); calls are serialized, from worker threads.
  std::function<void(std::size_t, std::size_t)> progress;
};

struct BenchRow {
  RunRecord record;
  std::string config;  ///< summary group, config_key()
  PlanResult result;
  bool error = false;  ///< the planner threw; result.message holds what()
  /// For solved results: validate_path() accepted the path. False for failed/error rows.
  bool valid = false;
  std::string validation;     ///< ValidationReport::reason for solved rows, "" otherwise
  bool setup_reused = false;  ///< the run planned with a lent validator (BenchRequest::reuse_setup)
};

/// One configuration x planner cell of the summary.
struct BenchCell {
  std::string config;
  std::string planner;
  std::size_t runs = 0;
  std::size_t solved = 0;
  std::size_t errors = 0;
  std::size_t invalid = 0;    ///< solved rows whose path validate_path() rejected (must be 0)
  double success_rate = 0.0;  ///< solved / runs
  /// Over all non-error runs (solved or failed) [ms]; NaN when none.
  double median_time_ms = 0.0;
  /// Geometric mean of max(time_ms, 1e-3) over all non-error runs [ms]; NaN when none.
  double geomean_time_ms = 0.0;
  double median_length_xy = 0.0;  ///< over solved runs [map units]; NaN when none
};

struct BenchSummary {
  std::vector<std::string> planners;
  std::vector<std::string> configs;  ///< natural order (digit runs as numbers): l100_T10_N5, l100_T10_N10, ...
  std::vector<BenchCell> cells;      ///< configs x planners, config-major
  /// ratio[c][p] = median_time(planner p) / median_time(planner 0) in config c (1 for p = 0); NaN
  /// when undefined. > 1 means the first planner is faster.
  std::vector<std::vector<double>> median_time_ratio;
  /// Per planner: geometric mean over configs of median_time_ratio (the first planner's overall
  /// speedup over it); NaN when no config has a defined ratio.
  std::vector<double> overall_speedup;
  std::size_t invalid = 0;
  std::size_t errors = 0;
};

struct BenchOutcome {
  std::vector<BenchRow> rows;
  BenchSummary summary;
};

/// Runs everything. Throws InputError before any job runs on an unknown planner, a duplicate planner, an
/// override no planner takes or with a bad value, seeds == 0, bad constraint options, or a scenario
/// lacking the planning problem (or having none). Planner exceptions during a job become error rows.
BenchOutcome run_bench(const BenchRequest& request);

/// The summary of rows (exposed for tests); rows as run_bench returns them.
BenchSummary summarize(std::span<const BenchRow> rows, const std::vector<std::string>& planners);

/// A row as one JSONL object: run_to_json plus "config", "valid", "validation", "error".
nlohmann::json bench_row_to_json(const BenchRow& row);

/// Human table (several lines, ends with a newline).
std::string format_summary(const BenchSummary& summary);

/// DIR -> all regular *.xml files inside (not recursive), sorted; files are kept as given. Throws
/// InputError on a path that does not exist or a directory without *.xml files.
std::vector<std::filesystem::path> collect_scenario_files(std::span<const std::string> inputs);

/// The label a scenario's rows carry in record.scenario: its source_file, or its benchmark id when that is empty.
std::string bench_label(const Scenario& scenario);

/// Natural order: digit runs compare as numbers ("l100_T10_N5" < "l100_T100_N5" < "l200_T10_N5").
bool natural_less(const std::string& a, const std::string& b);

/// Median of values (mean of the middle two for an even count); NaN when empty.
double median(std::vector<double> values);
/// exp(mean(log(v))) over positive values; NaN when empty.
double geometric_mean(std::span<const double> values);

}  // namespace mortonplan
