#pragma once
// Bench results as OMPL benchmark logs: the text format that OMPL's ompl::tools::Benchmark writes and
// OMPL's ompl_benchmark_statistics.py turns into the SQLite database Planner Arena reads. One log holds
// one experiment, i.e. one planning problem: here one scenario with all of its planners and seeds.
// docs/cli.md ("bench", --ompl-log) lists which OMPL property each of our fields becomes.

#include <filesystem>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include "mortonplan/eval/bench_runner.hpp"

namespace mortonplan {

/// What the experiment header says beyond the rows.
struct OmplLogHeader {
  std::string hostname;  ///< "" is written as UNKNOWN (as OMPL does)
  std::string date;      ///< the bench's start, local time "YYYY-MM-DD HH:MM:SS" (OMPL's form)
};

/// This machine's host name and the current local time.
OmplLogHeader current_ompl_log_header();

/// The log file of one scenario: FILE with the scenario's stem (blanks replaced by '_') inserted before
/// its extension, ".log" when FILE has none: ("out/runs.log", "a/l100_T10_N5_s1.xml") ->
/// "out/runs.l100_T10_N5_s1.log".
std::filesystem::path ompl_log_file(const std::filesystem::path& file, const std::string& scenario);

/// ompl_log_file for every scenario label, in the given order. Throws InputError "--ompl-log: ..." when
/// two different labels give the same file.
std::vector<std::filesystem::path> ompl_log_files(const std::filesystem::path& file,
                                                  std::span<const std::string> scenarios);

/// Writes one experiment: `rows` are the rows of ONE scenario as run_bench returns them (planners in
/// request order, each with seeds 1..R). Precondition: rows is not empty and all rows share
/// record.scenario. Throws std::logic_error when a stats counter's name is not a plain lower-case
/// identifier or clashes with one of the fixed properties (the script makes SQL columns of them).
void write_ompl_log(std::ostream& out, std::span<const BenchRow> rows, const OmplLogHeader& header);

/// write_ompl_log into a string.
std::string ompl_log_text(std::span<const BenchRow> rows, const OmplLogHeader& header);

/// The rows split into runs of equal record.scenario (run_bench's rows are sorted by it).
std::vector<std::span<const BenchRow>> rows_by_scenario(std::span<const BenchRow> rows);

}  // namespace mortonplan
