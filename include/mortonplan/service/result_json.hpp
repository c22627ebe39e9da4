#pragma once
// Planner results as JSON (the schema of `mortonplan plan --json`, docs/cli.md).

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "mortonplan/core/constraints.hpp"
#include "mortonplan/core/files.hpp"
#include "mortonplan/core/params.hpp"
#include "mortonplan/core/state.hpp"

namespace mortonplan {

struct PlanResult;
struct PlanRequest;

/// `doc` as compact JSON text, for every JSON output. A string that is not UTF-8 (a file name as
/// the command line gave it) has each invalid byte replaced by U+FFFD, where nlohmann's dump() would
/// throw after all the work.
std::string json_text(const nlohmann::json& doc);

/// The core fields: scenario, planner, seed, status ("solved" | "failed"), path [[x, y, t], ...],
/// length_xy, length_xyt (metric weight time_weight), time_ms, iterations, tree_nodes, stats, message.
nlohmann::json result_to_json(const PlanResult& result, const std::string& scenario, const std::string& planner,
                              std::uint64_t seed, double time_weight);
/// Reads the "path" of a result file. Throws InputError naming the file on malformed JSON, a missing
/// or non-array "path", a waypoint that is not three finite numbers.
Path read_result_path(const std::filesystem::path& file, std::uint64_t max_bytes = kDefaultMaxInputBytes);

/// {"radius", "max_speed" [map units per time step], "max_speed_mps" (= max_speed / dt),
///  "road_keeping", "keep_in_bounds"}.
nlohmann::json constraints_to_json(const Constraints& constraints, double dt);
/// Parameter values typed by their spec: Real/Integer as numbers, Bool as booleans, Choice as strings.
nlohmann::json params_to_json(const ParamSet& params);

/// What one run was: everything besides the PlanResult that `plan --json` and bench JSONL record.
struct RunRecord {
  std::string scenario;  ///< the scenario file as given (or its benchmark id when read from memory)
  std::string benchmark_id;
  std::string planner;
  std::uint64_t seed = 1;
  std::int64_t planning_problem = 0;
  double dt = 0.1;  ///< [s per time step], to report max_speed_mps
  Constraints constraints;
  ParamSet params;
};

/// The record of a run of `planner` for `request` (its scenario, problem, seed, constraints and
/// params); `scenario_name` is the file as given (or the benchmark id for a scenario from memory).
RunRecord run_record(const PlanRequest& request, std::string_view planner, std::string scenario_name);

/// result_to_json plus "benchmark_id", "planning_problem", "constraints", "params".
nlohmann::json run_to_json(const PlanResult& result, const RunRecord& record);

/// A result file as `validate` and `plot` read it: the path, plus what the run recorded when present.
struct ResultFile {
  Path path;
  /// The point-mass model's "velocity" ([vx, vy] per state [map units per time step]); empty when absent.
  std::vector<Vec2> velocity;
  std::optional<Constraints> constraints;
  std::optional<std::int64_t> planning_problem;
  std::string status;        ///< "" when absent
  std::string benchmark_id;  ///< the scenario's benchmark id as written by `plan --json`; "" when absent
};
/// Throws InputError "FILE: ..." (one line) on unreadable or malformed JSON, a top level that is not an
/// object, a bad "path" (see read_result_path), or a "constraints"/"planning_problem" of the wrong type.
ResultFile read_result_file(const std::filesystem::path& file, std::uint64_t max_bytes = kDefaultMaxInputBytes);
/// The same for a document in memory (e.g. run_to_json's); `name` stands for the file in messages.
ResultFile read_result_json(const nlohmann::json& doc, const std::filesystem::path& name);

}  // namespace mortonplan
