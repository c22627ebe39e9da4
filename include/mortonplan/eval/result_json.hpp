#pragma once
// Planner results as JSON (the schema of `mortonplan plan --json`, docs/cli.md).

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "mortonplan/core/state.hpp"

namespace mortonplan {

struct PlanResult;

nlohmann::json result_to_json(const PlanResult& result, const std::string& scenario, const std::string& planner,
                              std::uint64_t seed, double time_weight);
/// Reads the "path" of a result file. Throws InputError naming the file on malformed JSON, a missing
/// or non-array "path", a waypoint that is not three finite numbers.
Path read_result_path(const std::filesystem::path& file);

}  // namespace mortonplan
