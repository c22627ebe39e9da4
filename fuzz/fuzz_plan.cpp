// Fuzz target: planning a small fuzzed scenario with every planner, 200 iterations at most.
// Input: a 16-byte header, then CommonRoad XML (read with read_commonroad_string):
//   [0]      planner: index into planner_table() (modulo its size; the OMPL peers when built)
//   [1..2]   seed (little endian)
//   [3]      flags: 1 refine, 2 off-road, 4 radius given, 8 max-speed given
//   [4]      radius = byte / 16 [map units];  [5] max-speed = byte / 4 [map units per second]
//   [6]      planning problem: index (modulo the number of problems)
//   [7..15]  one byte per Choice parameter of the planner, in declaration order: the choice index
//            (modulo the number of choices); collision, nn, store, replacement, memo policy, ...
// Findings besides crashes, hangs (libFuzzer -timeout) and sanitizer reports:
//  - an exception other than InputError/ConfigError, or an InputError that is not one line;
//  - a Solved result whose path does not pass validate_path (with the default collision backend,
//    as `validate` checks it), or does not start at the problem's initial state;
//  - a Failed result without a message.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "fuzz_support.hpp"
#include "mortonplan/collision/motion_validator.hpp"
#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/eval/run_config.hpp"
#include "mortonplan/io/commonroad_reader.hpp"
#include "mortonplan/planner/planner.hpp"

namespace mortonplan::fuzz {
namespace {

constexpr std::size_t kHeader = 16;
constexpr std::size_t kChoiceBytes = kHeader - 7;
/// The iteration limit of every run. The time limit is far above what 200 iterations take, so a
/// run that reaches it shows as a slow input (libFuzzer -timeout is above it, and reports a hang).
constexpr const char* kMaxIterations = "200";
constexpr const char* kTimeLimit = "5";

void one_input(const std::uint8_t* data, std::size_t size) {
  if (size < kHeader) return;
  const std::string_view xml(reinterpret_cast<const char*>(data) + kHeader, size - kHeader);
  std::optional<Scenario> scenario;
  if (!clean([&] { scenario = read_commonroad_string(xml, "fuzz.xml"); })) return;
  if (scenario->problems.empty()) return;

  const std::vector<PlannerInfo>& planners = planner_table();
  const PlannerInfo& info = planners[data[0] % planners.size()];
  PlanRequest request;
  request.scenario = &*scenario;
  request.problem_index = data[6] % scenario->problems.size();
  request.seed = std::uint64_t(data[1]) | std::uint64_t(data[2]) << 8;
  ConstraintOptions options;
  if (data[3] & 4) options.radius = data[4] / 16.0;
  if (data[3] & 8) options.max_speed_mps = data[5] / 4.0;
  options.off_road = (data[3] & 2) != 0;
  if (!clean(
          [&] { request.constraints = apply_constraint_options(default_constraints(*scenario), *scenario, options); }))
    return;

  request.params = default_params(info);
  request.params.set("max-iterations", kMaxIterations);
  request.params.set("time-limit", kTimeLimit);
  request.params.set("refine", (data[3] & 1) ? "true" : "false");
  std::size_t choice = 0;
  for (const ParamSpec& spec : request.params.specs()) {
    if (spec.kind != ParamKind::Choice || spec.choices.empty() || choice == kChoiceBytes) continue;
    request.params.set(spec.name, spec.choices[data[7 + choice++] % spec.choices.size()]);
  }

  PlanResult result;
  if (!clean([&] { result = run_planner(info, request); })) return;
  const PlanningProblem& problem = scenario->problems[request.problem_index];
  if (result.status == PlanStatus::Failed) {
    if (result.message.empty()) finding("planner '" + info.name + "': a Failed result without a message");
    return;
  }
  if (result.path.empty()) finding("planner '" + info.name + "': Solved with an empty path");
  if (result.path.front() != problem.initial)
    finding("planner '" + info.name + "': the solved path does not start at the initial state");
  const MotionValidator validator(*scenario, request.constraints);
  const ValidationReport report = validate_path(validator, problem, result.path);
  if (!report.valid) finding("planner '" + info.name + "': Solved path fails validate_path: " + report.reason);
}

}  // namespace
}  // namespace mortonplan::fuzz

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  mortonplan::fuzz::register_peer_planners();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mortonplan::fuzz::clean([&] { mortonplan::fuzz::one_input(data, size); });
  return 0;
}
