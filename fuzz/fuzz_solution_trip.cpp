// Fuzz target: the solution writer's round trip, as `plan --solution` then `validate` make it:
// plan a fuzzed scenario (fuzz_planning.hpp: a 16-byte header, then CommonRoad XML), write the
// solved path as a CommonRoad solution file (write_solution_string), read it back
// (read_solution_string) and judge it as `validate SCENARIO SOLUTION.xml` does (the scenario's
// default constraints with the run's options, judged_constraints; validate_path).
// Findings besides crashes, hangs and sanitizer reports:
//  - an exception other than InputError/ConfigError, or an InputError that is not one line;
//  - the writer's text that is not well-formed XML, or that the reader refuses;
//  - a read-back file that is not the written one: another benchmark id, not one trajectory for the
//    run's planning problem, or states other than solution_states of the path (positions, steps
//    and velocities, exactly: the writer prints the shortest text that reads back as the same
//    double);
//  - a trajectory that does not start at the problem's initial state and step.
// The verdict of validate on the states is not a finding: the states are the path at the integer
// steps, linear between them, which a path with waypoints between steps does not always keep
// valid (docs/commonroad.md, "Solution files").
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "fuzz_planning.hpp"
#include "mortonplan/collision/motion_validator.hpp"
#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/io/commonroad_solution.hpp"
#include "mortonplan/io/detail/xml_text.hpp"

namespace mortonplan::fuzz {
namespace {

void one_input(const std::uint8_t* data, std::size_t size) {
  const std::optional<FuzzedRun> run = fuzzed_run(data, size);
  if (!run || run->result.status != PlanStatus::Solved) return;
  const Scenario& scenario = *run->scenario;
  const std::size_t pi = run->request.problem_index;
  const PlanningProblem& problem = scenario.problems[pi];
  const Path& path = run->result.path;

  std::string text;
  if (!clean([&] { text = write_solution_string(scenario, pi, path); })) return;  // a value it cannot write
  if (const auto fault = detail::xml_text_fault(text))
    finding("the solution writer wrote text that is not XML: " + fault->what);
  std::optional<SolutionFile> back;
  try {
    back = read_solution_string(text, "solution.xml");
  } catch (const InputError& e) {
    finding(std::string("the solution writer's file does not read back: ") + e.what());
  }
  if (back->benchmark_id != scenario.info.benchmark_id) finding("the solution file names another scenario");
  if (back->trajectories.size() != 1 || back->trajectories[0].planning_problem != problem.id)
    finding("the solution file has not one trajectory for the run's planning problem");
  const SolutionTrajectory& tr = back->trajectories[0];
  const std::vector<SolutionState> states = solution_states(path, scenario.dt);
  if (tr.path.size() != states.size() || tr.velocity.size() != states.size())
    finding("the solution file's states are not the writer's");
  for (std::size_t i = 0; i < states.size(); ++i) {
    const SolutionState& s = states[i];
    if (tr.path[i] != StateXYT{s.x, s.y, static_cast<double>(s.step)} || tr.velocity[i] != Vec2{s.vx, s.vy})
      finding("the solution file's state " + std::to_string(i) + " reads back as another value");
  }
  if (tr.path.front().x != problem.initial.x || tr.path.front().y != problem.initial.y ||
      tr.path.front().t != problem.initial.t)
    finding("the solution file does not start at the initial state");

  JudgedConstraints judged;
  if (!clean([&] { judged = judged_constraints(scenario, std::nullopt, ConstraintOptions{}, false, "solution.xml"); }))
    return;
  const MotionValidator validator(scenario, judged.constraints);
  (void)validate_path(validator, problem, tr.path);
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
