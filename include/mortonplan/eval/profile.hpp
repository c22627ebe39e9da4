#pragma once
// The cycle-level evaluation behind `mortonplan profile` (docs/hardware.md): each (scenario, seed,
// variant) job runs `mortonplan plan` under valgrind's callgrind with a cache model like the paper's
// gem5 set-up, and the counts become cycles with a documented model:
//
//   cycles = Ir                                   one cycle per instruction (2 GHz in-order CPU)
//          + (I1 + D1 misses)  * l2_latency       an L1 miss is answered by L2
//          + L2 misses         * l3_latency       an L2 miss goes on to L3
//          + L3 misses         * memory_latency   an L3 miss goes to DDR3-1600 memory
//          + CAM instructions  * cam latency      (the hardware store only; from the run's stats)
//
// valgrind simulates two cache levels (I1/D1 and one last level), so each job runs twice: the last
// level configured as the L2 (misses = L2 misses) and as the L3 (misses = L3 misses); both passes
// see the same L1 miss stream. Only instructions inside mortonplan::run_planner are counted (not
// reading the scenario or writing JSON). For the hardware store, the functions that emulate the CAM
// (mortonplan::CamStore::morton_*) are switched off (callgrind --toggle-collect) and each of its
// instructions is charged the CAM latency instead. Instructions inside the memo policy
// (functions whose names start with "mortonplan::memo_policy::", which includes the software
// store, the Morton encodings and the scoring of a line's candidates) are reported as
// store_instructions. Deterministic: the same binary and inputs give the same counts.
// Thread safety: run_profile runs jobs on its own worker threads; the functions are reentrant.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mortonplan/eval/run_config.hpp"

namespace mortonplan {

struct CacheGeometry {
  std::uint64_t bytes = 0;
  unsigned ways = 0;
  unsigned line = 64;  ///< [bytes]
  /// valgrind's "--X1=bytes,ways,line" value.
  std::string valgrind_arg() const;
};

/// The modelled machine (defaults: the paper's gem5 configuration, issue 4).
struct MachineModel {
  double clock_ghz = 2.0;
  CacheGeometry l1i{32 * 1024, 4, 64};
  CacheGeometry l1d{32 * 1024, 8, 64};
  CacheGeometry l2{256 * 1024, 8, 64};
  CacheGeometry l3{8 * 1024 * 1024, 16, 64};
  unsigned l2_latency = 20;       ///< [cycles] added per L1 miss
  unsigned l3_latency = 20;       ///< [cycles] added per L2 miss
  unsigned memory_latency = 100;  ///< [cycles] added per L3 miss: DDR3-1600, ~50 ns at 2 GHz
};

/// Parses "BYTES,WAYS,LINE" (valgrind's cache syntax); throws InputError naming `flag`.
CacheGeometry parse_cache_geometry(std::string_view text, std::string_view flag);

/// One column of the evaluation: a planner and its parameters under a label.
struct ProfileVariant {
  std::string label;
  std::string planner;
  ParamOverrides params;  ///< on top of the request's common parameters
  /// What-if analysis: functions (callgrind patterns on demangled names, e.g.
  /// "mortonplan::KdTreeIndex::nearest_before*") whose instructions are not counted, as if they
  /// were free. They must not call one another (each entry toggles counting).
  std::vector<std::string> free_functions;
  /// True when the run uses the hardware store (store=cam).
  bool uses_cam() const;
};

/// "[LABEL=]PLANNER[:KEY=VALUE[,KEY=VALUE...]]"; LABEL defaults to the text. Throws InputError
/// "--variant: ..." on an empty part or an unknown planner.
ProfileVariant parse_variant(std::string_view spec);

/// rrt (the baseline), sw-linear (the paper's software store), sw-hashed, hw-cam.
std::vector<ProfileVariant> default_variants();

/// Event totals of one callgrind output file.
struct CallgrindCounts {
  std::uint64_t ir = 0, dr = 0, dw = 0;           ///< instructions, data reads, data writes
  std::uint64_t i1mr = 0, d1mr = 0, d1mw = 0;     ///< L1 misses
  std::uint64_t llimr = 0, lldmr = 0, lldmw = 0;  ///< last-level misses
  std::uint64_t scope_ir = 0;                     ///< instructions inside functions named scope*
  std::uint64_t l1_misses() const { return i1mr + d1mr + d1mw; }
  std::uint64_t ll_misses() const { return llimr + lldmr + lldmw; }
};

/// Reads a callgrind output file written with --compress-strings=no --compress-pos=no. scope_ir
/// counts the instructions executed inside any function whose name starts with `scope` (its own
/// and those of everything it calls, counted once). Throws InputError naming the file when it is
/// missing or malformed.
CallgrindCounts parse_callgrind(const std::filesystem::path& file, std::string_view scope = "");

struct CycleBreakdown {
  std::uint64_t instructions = 0, l2_access = 0, l3_access = 0, memory = 0, cam = 0;
  std::uint64_t total() const { return instructions + l2_access + l3_access + memory + cam; }
};

/// The cycle model above. cam_cycles: the CAM's charged cycles (0 for software runs).
CycleBreakdown model_cycles(const MachineModel& m, std::uint64_t ir, std::uint64_t l1_misses, std::uint64_t l2_misses,
                            std::uint64_t l3_misses, std::uint64_t cam_cycles);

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

struct ProfileRequest {
  std::vector<std::filesystem::path> scenarios;
  std::vector<ProfileVariant> variants;  ///< the first is the baseline
  std::uint64_t seeds = 1;               ///< seeds 1..seeds
  unsigned jobs = 1;                     ///< concurrent valgrind processes
  std::string valgrind = "valgrind";
  std::filesystem::path mortonplan;     ///< the binary to run (normally this one)
  ParamOverrides params;                ///< common parameters, set on every variant whose planner has them
  std::vector<std::string> extra_args;  ///< passed to every `plan` (constraint flags, --planning-problem)
  MachineModel machine;
  /// Scratch: one job-N directory per run, removed when the run succeeded unless keep_files (a
  /// failed run's files stay for inspection).
  std::filesystem::path work_dir;
  bool keep_files = false;
  std::function<void(std::size_t, std::size_t)> progress;  ///< (done, total), serialized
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
  std::vector<ProfileRecord> records;  ///< scenario order, then seed, then variant
  ProfileSummary summary;
};

/// Checks the request (planners, parameters, valgrind present) and throws InputError before any job
/// runs; then runs every job and fills speedups and the summary.
ProfileOutcome run_profile(const ProfileRequest& request);

ProfileSummary summarize_profile(std::span<const ProfileRecord> records, const std::vector<std::string>& variants);
nlohmann::json profile_record_to_json(const ProfileRecord& r);
std::string format_profile_summary(const ProfileSummary& s, const MachineModel& m);

}  // namespace mortonplan
