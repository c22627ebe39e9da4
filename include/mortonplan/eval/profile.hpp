#pragma once
// The cycle-level evaluation behind `mortonplan profile` (docs/hardware.md): each (scenario, seed,
// variant) job runs `mortonplan plan` under valgrind's callgrind with a cache model like the paper's
// gem5 set-up (eval/callgrind.hpp), and the counts become cycles with a documented model
// (eval/cycle_model.hpp).
//
// valgrind simulates two cache levels (I1/D1 and one last level), so each job runs twice: the last
// level configured as the L2 (misses = L2 misses) and as the L3 (misses = L3 misses); both passes
// see the same L1 miss stream. Only instructions inside run_planner (kRunPlannerSymbol) are counted
// (not reading the scenario or writing JSON). For the hardware store, the functions that emulate the
// CAM (kCamInstructionSymbols) are switched off (callgrind --toggle-collect) and each of its
// instructions is charged the CAM latency instead. Instructions inside the memo policy (functions
// whose names start with kMemoPolicyScope, which includes the software store, the Morton encodings
// and the scoring of a line's candidates) are reported as store_instructions. Deterministic: the
// same binary and inputs give the same counts.
// Thread safety: run_profile runs jobs on its own worker threads; the functions are reentrant.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "mortonplan/eval/callgrind.hpp"
#include "mortonplan/eval/cycle_model.hpp"
#include "mortonplan/eval/profile_variant.hpp"
#include "mortonplan/service/run_config.hpp"

namespace mortonplan {

// The callgrind patterns the profiler depends on, named here, in the profiler, and checked against
// the built binary's function names by tests/eval/test_profile_symbols.cpp (renaming a function, a
// class or a namespace without its pattern fails it).
/// run_planner's demangled name (planner/planner.hpp): only the instructions inside it are counted.
inline constexpr std::string_view kRunPlannerSymbol = "mortonplan::run_planner*";
/// The CAM's instructions (memo/cam_store.hpp, CamStore::morton_*): their emulation is left
/// uncounted and each is charged the CAM's latency instead.
inline constexpr std::string_view kCamInstructionSymbols = "mortonplan::CamStore::morton_*";
/// The prefix of the memo policies' names (planner/memo_policy.hpp, namespace memo_policy): the
/// instructions inside them (the store, the Morton encoding, the scoring of a line's candidates)
/// are reported as the store's share. The policies' operations are never inlined for this.
inline constexpr std::string_view kMemoPolicyScope = "mortonplan::memo_policy::";

struct ProfileRecord {
  std::string scenario;      ///< the file as given
  std::string benchmark_id;  ///< from the run's JSON
  std::string config;        ///< config_key(benchmark_id)
  std::uint64_t seed = 1;
  std::string variant;
  std::string planner;
  ParamOverrides params;  ///< all parameters given to the run
  bool error = false;
  std::string message;  ///< the error, or the planner's message
  bool solved = false;
  long long iterations = 0;
  double length_xy = 0.0;   ///< [map units], solved runs
  double native_ms = 0.0;   ///< the planner's own wall time under valgrind (not a figure to use)
  nlohmann::json stats;     ///< the planner's statistics
  CallgrindCounts l2_pass;  ///< last level = L2
  std::uint64_t l3_misses = 0;
  std::uint64_t cam_instructions = 0;
  CycleBreakdown cycles;
  double modelled_ms = 0.0;   ///< cycles / clock
  double speedup = 0.0;       ///< baseline cycles / cycles for the same scenario and seed; 0 when undefined
  double length_ratio = 0.0;  ///< length / baseline length; 0 when undefined
};

/// A run whose two cache passes executed different instruction counts: not bad input, the binary
/// or the planner is not deterministic. run_profile reports it as the run's error.
class NondeterministicRun : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Fills a record's counts and cycles from its two passes: instructions, data accesses, L1 misses
/// and L2 misses (the last level's) from `l2_pass`; L3 misses (the last level's) from `l3_pass`;
/// the CAM's instructions and charged cycles from r.stats ("cam_instructions", "cam_cycles"; 0
/// when absent); modelled_ms = total cycles / clock. Throws NondeterministicRun (naming r.scenario,
/// r.seed and r.variant) when the passes' instruction counts differ, leaving r unchanged.
void record_passes(ProfileRecord& r, const CallgrindCounts& l2_pass, const CallgrindCounts& l3_pass,
                   const MachineModel& m);

/// One run of a profile: scenarios[scenario] with `seed` under variants[variant].
struct ProfileJob {
  std::size_t scenario = 0;
  std::uint64_t seed = 1;
  std::size_t variant = 0;
};

struct ProfileRequest {
  std::vector<std::filesystem::path> scenarios;
  std::vector<ProfileVariant> variants;  ///< the first is the baseline
  std::uint64_t seeds = 1;               ///< seeds 1..seeds
  unsigned jobs = 1;                     ///< concurrent valgrind processes
  std::string valgrind = "valgrind";
  /// The binary to run (normally this one). A run that ends after its bytes changed (rebuilt while
  /// the profile runs) is an error row: its passes, and the runs before it, may be of other builds.
  std::filesystem::path mortonplan;
  ParamOverrides params;                ///< common parameters, set on every variant whose planner has them
  std::vector<std::string> extra_args;  ///< passed to every `plan` (constraint flags, --planning-problem)
  MachineModel machine;
  /// Scratch: one job-N directory per run, removed when the run succeeded unless keep_files (a
  /// failed run's files stay for inspection).
  std::filesystem::path work_dir;
  bool keep_files = false;
  std::function<void(std::size_t, std::size_t)> progress;  ///< (done, total), serialized
  /// When set, only the jobs it accepts run (of scenarios x seeds x variants); the rest have no
  /// record. A record's speedup needs its baseline's job (variant 0) to run in the same call.
  std::function<bool(const ProfileJob&)> select;
  /// When set, called with each finished job's record as soon as it finishes (serialized, in
  /// completion order, before speedups are known), e.g. to keep it if the process is killed later.
  std::function<void(const ProfileRecord&)> on_record;
};

struct ProfileCell {
  std::string config;
  std::string variant;
  std::size_t runs = 0, solved = 0, errors = 0;
  double speedup = 0.0;       ///< geometric mean over runs where both solved; NaN when none
  double store_share = 0.0;   ///< geometric mean of store_instructions / instructions; NaN for the baseline
  double length_ratio = 0.0;  ///< geometric mean over runs where both solved
  double cycles = 0.0;        ///< geometric mean of total cycles
};

struct ProfileSummary {
  std::vector<std::string> variants;
  std::vector<std::string> configs;
  std::vector<ProfileCell> cells;    ///< configs x variants, config-major
  std::vector<double> speedup;       ///< per variant: geometric mean over configs; NaN when none
  std::vector<double> best_speedup;  ///< per variant: the largest config speedup
  std::vector<double> store_share;   ///< per variant: geometric mean over configs
  std::vector<double> worst_store_share;
  std::vector<double> length_ratio;
  std::size_t errors = 0;
};

struct ProfileOutcome {
  std::vector<ProfileRecord> records;  ///< the jobs run: scenario order, then seed, then variant
  ProfileSummary summary;
};

/// Checks the request (planners, parameters, valgrind present) and throws InputError before any job
/// runs; then runs every job and fills speedups and the summary.
ProfileOutcome run_profile(const ProfileRequest& request);

ProfileSummary summarize_profile(std::span<const ProfileRecord> records, const std::vector<std::string>& variants);
nlohmann::json profile_record_to_json(const ProfileRecord& r);
std::string format_profile_summary(const ProfileSummary& s, const MachineModel& m);

}  // namespace mortonplan
