#pragma once
// What the planning fuzz targets (fuzz_plan, fuzz_solution_trip) share: a planning run read from
// the input. Input: a 16-byte header, then CommonRoad XML (read with read_commonroad_string):
//   [0]      planner: index into planner_table() (modulo its size; the OMPL peers when built)
//   [1..2]   seed (little endian)
//   [3]      flags: 1 refine, 2 off-road, 4 radius given, 8 max-speed given
//   [4]      radius = byte / 16 [map units];  [5] max-speed = byte / 4 [map units per second]
//   [6]      planning problem: index (modulo the number of problems)
//   [7..15]  one byte per Choice parameter of the planner, in declaration order: the choice index
//            (modulo the number of choices); collision, nn, store, replacement, memo policy, ...
// Every run is bounded by 200 iterations; its time limit is far above what they take, so a run that
// reaches it shows as a slow input (libFuzzer -timeout is above it, and reports a hang).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>

#include "fuzz_support.hpp"
#include "mortonplan/io/commonroad_reader.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/service/run_config.hpp"

namespace mortonplan::fuzz {

/// One run of the input: the scenario (its own allocation, so that the request's pointer to it
/// stays valid when the run is moved), the request, the planner and its result.
struct FuzzedRun {
  std::unique_ptr<Scenario> scenario;
  PlanRequest request;
  const PlannerInfo* info = nullptr;
  PlanResult result;
};

/// The run the input describes; nullopt when the input is too short or the reader, the constraints
/// or the planner refuse it with an InputError (an expected rejection).
inline std::optional<FuzzedRun> fuzzed_run(const std::uint8_t* data, std::size_t size) {
  constexpr std::size_t kHeader = 16;
  constexpr std::size_t kChoiceBytes = kHeader - 7;
  if (size < kHeader) return std::nullopt;
  const std::string_view xml(reinterpret_cast<const char*>(data) + kHeader, size - kHeader);
  FuzzedRun run;
  if (!clean([&] { run.scenario = std::make_unique<Scenario>(read_commonroad_string(xml, "fuzz.xml")); }))
    return std::nullopt;
  const Scenario& scenario = *run.scenario;
  if (scenario.problems.empty()) return std::nullopt;
  const std::vector<PlannerInfo>& planners = planner_table();
  run.info = &planners[data[0] % planners.size()];
  PlanRequest& request = run.request;
  request.scenario = &scenario;
  request.problem_index = data[6] % scenario.problems.size();
  request.seed = std::uint64_t(data[1]) | std::uint64_t(data[2]) << 8;
  ConstraintOptions options;
  if (data[3] & 4) options.radius = data[4] / 16.0;
  if (data[3] & 8) options.max_speed_mps = data[5] / 4.0;
  options.off_road = (data[3] & 2) != 0;
  if (!clean([&] { request.constraints = apply_constraint_options(default_constraints(scenario), scenario, options); }))
    return std::nullopt;
  request.params = default_params(*run.info);
  request.params.set("max-iterations", "200");
  request.params.set("time-limit", "5");
  request.params.set("refine", (data[3] & 1) ? "true" : "false");
  std::size_t choice = 0;
  for (const ParamSpec& spec : request.params.specs()) {
    if (spec.kind != ParamKind::Choice || spec.choices.empty() || choice == kChoiceBytes) continue;
    request.params.set(spec.name, spec.choices[data[7 + choice++] % spec.choices.size()]);
  }
  if (!clean([&] { run.result = run_planner(*run.info, request); })) return std::nullopt;
  return run;
}

}  // namespace mortonplan::fuzz
