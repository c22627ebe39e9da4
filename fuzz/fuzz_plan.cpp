// Fuzz target: planning a small fuzzed scenario with every planner, 200 iterations at most.
// Input: a 16-byte header, then CommonRoad XML (fuzz_planning.hpp).
// Findings besides crashes, hangs (libFuzzer -timeout) and sanitizer reports:
//  - an exception other than InputError/ConfigError, or an InputError that is not one line;
//  - a Solved result whose path does not pass validate_path (with the default collision backend,
//    as `validate` checks it), or does not start at the problem's initial state;
//  - a Failed result without a message.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_planning.hpp"
#include "mortonplan/collision/motion_validator.hpp"
#include "mortonplan/collision/path_validator.hpp"

namespace mortonplan::fuzz {
namespace {

void one_input(const std::uint8_t* data, std::size_t size) {
  const std::optional<FuzzedRun> run = fuzzed_run(data, size);
  if (!run) return;
  const PlannerInfo* info = run->info;
  const PlanResult& result = run->result;
  const Scenario* scenario = run->scenario.get();
  const PlanRequest& request = run->request;
  const PlanningProblem& problem = scenario->problems[request.problem_index];
  if (result.status == PlanStatus::Failed) {
    if (result.message.empty()) finding("planner '" + info->name + "': a Failed result without a message");
    return;
  }
  if (result.path.empty()) finding("planner '" + info->name + "': Solved with an empty path");
  if (result.path.front() != problem.initial)
    finding("planner '" + info->name + "': the solved path does not start at the initial state");
  const MotionValidator validator(*scenario, request.constraints);
  // The point-mass model's trajectories are judged as trajectories (their states and velocities).
  const bool pm = request.constraints.point_mass;
  const ValidationReport report = pm ? validate_trajectory(validator, problem, result.path, result.velocity)
                                     : validate_path(validator, problem, result.path);
  if (!report.valid)
    finding("planner '" + info->name + "': Solved path fails " + (pm ? "validate_trajectory: " : "validate_path: ") +
            report.reason);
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
