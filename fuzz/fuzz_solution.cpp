// Fuzz target: the CommonRoad solution reader on XML text in memory (read_solution_string).
// The input is the file's bytes. Findings besides crashes and sanitizer reports:
//  - an exception other than InputError, or an InputError whose message is not one line;
//  - an accepted file that breaks the reader's contract: no trajectory, a trajectory without
//    states, two for one planning problem, a non-finite value, steps that do not increase by one,
//    a pmTrajectory without one velocity per state;
//  - a round trip that changes a trajectory: each accepted trajectory written again
//    (write_solution_string, for a scenario with that benchmark id and problem; the writer may
//    refuse a value with an InputError) must read back with the identical positions and steps.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <string_view>

#include "fuzz_support.hpp"
#include "mortonplan/io/commonroad_solution.hpp"

namespace mortonplan::fuzz {
namespace {

void check_trajectory(const SolutionTrajectory& tr) {
  if (tr.path.empty()) finding("an accepted trajectory without states");
  for (std::size_t i = 0; i < tr.path.size(); ++i) {
    const StateXYT& s = tr.path[i];
    if (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.t)) finding("an accepted non-finite state");
    if (s.t != std::floor(s.t) || s.t < 0) finding("an accepted state at a time that is not a step");
    if (i > 0 && s.t != tr.path[i - 1].t + 1) finding("accepted steps that do not increase by one");
  }
  if (tr.kind == "pmTrajectory" && tr.velocity.size() != tr.path.size())
    finding("a pmTrajectory without one velocity per state");
  for (const Vec2& v : tr.velocity)
    if (!std::isfinite(v.x) || !std::isfinite(v.y)) finding("an accepted non-finite velocity");
}

void round_trip(const SolutionFile& file, const SolutionTrajectory& tr) {
  Scenario scenario;
  scenario.info.benchmark_id = file.benchmark_id;
  scenario.info.version = "2020a";
  scenario.dt = 0.1;
  PlanningProblem problem;
  problem.id = tr.planning_problem;
  scenario.problems.push_back(problem);
  std::string written;
  if (!clean([&] { written = write_solution_string(scenario, 0, tr.path); })) return;
  std::optional<SolutionFile> back;
  try {
    back = read_solution_string(written, "written.xml");
  } catch (const InputError& e) {
    finding(std::string("the writer's output of an accepted trajectory does not read back: ") + e.what());
  }
  if (back->benchmark_id != file.benchmark_id) finding("the round trip changes the benchmark id");
  if (back->trajectories.size() != 1 || back->trajectories[0].planning_problem != tr.planning_problem)
    finding("the round trip changes the trajectories' planning problems");
  if (back->trajectories[0].path != tr.path) finding("the round trip changes a trajectory's states");
}

void one_input(std::string_view xml) {
  std::optional<SolutionFile> file;
  if (!clean([&] { file = read_solution_string(xml, "fuzz.xml"); })) return;
  if (file->benchmark_id.empty()) finding("an accepted file without a benchmark id");
  if (file->trajectories.empty()) finding("an accepted file without trajectories");
  std::set<std::int64_t> problems;
  for (const SolutionTrajectory& tr : file->trajectories) {
    if (!problems.insert(tr.planning_problem).second) finding("two accepted trajectories for one planning problem");
    if (file->find(tr.planning_problem) != &tr) finding("find() does not return the problem's trajectory");
    check_trajectory(tr);
    round_trip(*file, tr);
  }
}

}  // namespace
}  // namespace mortonplan::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mortonplan::fuzz::clean(
      [&] { mortonplan::fuzz::one_input(std::string_view(reinterpret_cast<const char*>(data), size)); });
  return 0;
}
