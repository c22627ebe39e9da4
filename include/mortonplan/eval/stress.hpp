#pragma once
// `mortonplan stress`: many plans over generated scenarios, every solved path judged twice: by
// validate_path (the collision area) and by an independent dense-sampling check
// (eval/detail/dense_check.hpp). Run i draws everything (scenario config, constraints, planner,
// parameters, seeds) from splitmix64 of (stress seed, i) alone, so one run reproduces on its own
// (StressOptions::first = i, runs = 1) with the same option lists. docs/cli.md ("stress") and
// docs/reliability.md ("Stress") describe it and the full run's figures.
// Thread safety: run_stress may be called concurrently; it plans on its own worker threads.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "mortonplan/core/constraints.hpp"
#include "mortonplan/core/params.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "mortonplan/planner/planner.hpp"

namespace mortonplan {

struct StressOptions {
  std::uint64_t runs = 100000;
  std::uint64_t first = 0;  ///< index of the first run (runs first .. first + runs - 1)
  std::uint64_t seed = 1;
  unsigned threads = 1;
  /// Planner names (empty: every registered planner, in planner_table() order).
  std::vector<std::string> planners;
  /// Store names drawn for the planners that take a `store` (empty: every store, kStoreChoices).
  std::vector<std::string> stores;
  double time_limit_s = 0.05;        ///< the usual `time-limit` of a run [s]
  double tiny_time_limit_s = 0.002;  ///< the `time-limit` of the tiny-limit runs [s]
  double tiny_fraction = 0.1;        ///< share of runs with the tiny limit, in [0, 1]
  long long max_iterations = 5000;   ///< `max-iterations` of every run
  /// Called after each finished run (serialized), as detail::JobProgress.
  std::function<void(std::size_t done, std::size_t total)> progress;
};

/// What run i plans: drawn by draw_stress_case.
struct StressCase {
  std::uint64_t index = 0;
  SyntheticConfig scenario;
  Constraints constraints;
  std::string planner;
  std::uint64_t plan_seed = 1;
  /// Every parameter of the planner (defaults and the drawn values), as `plan` would take them.
  ParamSet params;
  double time_limit_s = 0.0;  ///< [s]
  bool tiny_limit = false;    ///< drawn among the tiny-limit runs
};

/// The outcome of one run.
struct StressRun {
  StressCase c;
  bool error = false;  ///< an exception escaped planning or judging; `message` says which
  PlanStatus status = PlanStatus::Failed;
  std::string message;   ///< the planner's failure message, or the exception's what()
  double time_ms = 0.0;  ///< the planner's own figure (wall time, set-up included) [ms]
  /// CPU time the planning thread spent in run_planner (CLOCK_THREAD_CPUTIME_ID) [ms]: time_ms minus
  /// this is time it did not run (preempted, or its virtual CPU descheduled by the host).
  double cpu_ms = 0.0;
  std::size_t iterations = 0;
  std::size_t waypoints = 0;
  bool validator_ok = false;  ///< validate_path accepted the path (solved runs)
  std::string validator_reason;
  bool dense_ok = false;  ///< the dense check accepted it (solved runs)
  std::string dense_reason;
  std::size_t dense_samples = 0;

  bool solved() const { return !error && status == PlanStatus::Solved; }
  /// Accepted by the validator, rejected by the dense check: a bad path got through.
  bool invalid() const { return solved() && validator_ok && !dense_ok; }
  /// Rejected by the validator (solved paths are re-validated by the planners themselves, so this
  /// is a planner contract breach too), whatever the dense check says.
  bool rejected() const { return solved() && !validator_ok; }
  /// The validator rejects what the dense check accepts.
  bool disagreement() const { return solved() && !validator_ok && dense_ok; }
  /// It ran to the time limit: time_ms >= the limit (the planner's message aside).
  bool at_limit() const { return !error && time_ms >= c.time_limit_s * 1000.0; }
};

/// Per planner (and the total): the table's columns.
struct StressTally {
  std::uint64_t runs = 0, solved = 0, failed = 0, invalid = 0, rejected = 0, disagreements = 0, errors = 0;
  double worst_time_ms = 0.0;
  std::uint64_t at_limit = 0;                             ///< runs with time_ms >= their time limit
  double worst_overrun_ms = 0.0;                          ///< max of time_ms - limit over those [ms] (0 when none)
  std::uint64_t worst_overrun_run = 0;                    ///< the run index of that maximum
  double worst_cpu_overrun_ms = 0.0;                      ///< max of cpu_ms - limit over those [ms] (may be < 0)
  std::uint64_t worst_cpu_overrun_run = 0;                ///< the run index of that maximum
  std::uint64_t tiny_runs = 0;                            ///< runs with the tiny limit
  std::uint64_t dense_samples = 0;                        ///< instants the dense check examined
  std::map<std::string, std::uint64_t> failed_by_reason;  ///< message, digits replaced by '#'

  void add(const StressRun& r);
};

struct StressReport {
  StressOptions options;
  std::vector<std::string> planners;  ///< in table order
  std::map<std::string, StressTally> by_planner;
  std::map<std::string, StressTally> by_style;  ///< by scenario style name (io/synthetic.hpp)
  StressTally total;
  /// Every run that was invalid, rejected or an error, in index order (the JSON lines).
  std::vector<StressRun> notable;
  double wall_s = 0.0;
  long peak_rss_kib = 0;  ///< getrusage(RUSAGE_SELF).ru_maxrss at the end [KiB]
};

/// The planner names and store names a run draws from (options' lists, or every one); throws
/// InputError "--planners: ..." / "--store: ..." naming an unknown or repeated entry.
std::vector<std::string> stress_planners(const StressOptions& options);
std::vector<std::string> stress_stores(const StressOptions& options);
/// Checks the options (InputError naming the flag: --runs, --threads, --time-limit, ...).
void check_stress_options(const StressOptions& options);

/// Run `index`'s draw (deterministic for (options.seed, index) and the two lists).
StressCase draw_stress_case(const StressOptions& options, const std::vector<std::string>& planners,
                            const std::vector<std::string>& stores, std::uint64_t index);
/// Generates, plans and judges one case; exceptions are caught into `error`.
StressRun run_stress_case(const StressCase& c);
/// Every run, on options.threads workers.
StressReport run_stress(const StressOptions& options);

/// The table (runs, solved, failed, invalid, rejected, disagreements, errors, worst time, at the
/// limit, worst overrun) per planner and in total, the same per scenario style, the failures by
/// reason, wall time and peak RSS.
std::string format_stress_report(const StressReport& report);
/// The report's figures as JSON (--summary FILE): "total", "planners", "styles", "options",
/// "wall_s", "peak_rss_kib".
nlohmann::json stress_report_to_json(const StressReport& report);
/// One run with everything needed to reproduce it (--json lines).
nlohmann::json stress_run_to_json(const StressRun& run, const StressOptions& options);

}  // namespace mortonplan
