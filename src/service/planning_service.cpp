#include "mortonplan/service/planning_service.hpp"

#include <utility>

#include "mortonplan/collision/solution_check.hpp"
#include "mortonplan/core/error.hpp"

namespace mortonplan {
namespace {

std::string name_of(const Scenario& scenario, const std::string& given) {
  if (!given.empty()) return given;
  return scenario.source_file.empty() ? scenario.info.benchmark_id : scenario.source_file;
}

}  // namespace

std::size_t choose_problem(const Scenario& scenario, std::optional<std::int64_t> id, const std::string& name) {
  if (scenario.problems.empty()) throw InputError(name + ": scenario has no planning problem");
  if (!id) return 0;
  return scenario.problem_index(*id);
}

ResolvedPlanner resolve_planner(const PlanOptions& options) {
  ResolvedPlanner r;
  r.info = &find_planner(options.planner, "--planner");
  r.params = planner_params(*r.info, options.params);
  return r;
}

PlanningRequest planning_request(const Scenario& scenario, const PlanOptions& options, ResolvedPlanner planner,
                                 std::string scenario_name) {
  PlanningRequest r;
  r.scenario_name = name_of(scenario, scenario_name);
  r.planner = planner.info;
  const std::size_t pi = choose_problem(scenario, options.planning_problem, r.scenario_name);
  r.request = plan_request(scenario, pi, options.constraints, options.seed, std::move(planner.params));
  return r;
}

PlanningRun plan(const PlanningRequest& request, const MotionValidator* judge) {
  PlanningRun run;
  run.problem_index = request.request.problem_index;
  run.record = run_record(request.request, request.planner->name, request.scenario_name);
  run.result = run_planner(*request.planner, request.request);
  if (judge && run.solved()) {
    const PlanningProblem& problem = request.request.scenario->problems[run.problem_index];
    run.validation = judge->constraints().point_mass
                         ? validate_trajectory(*judge, problem, run.result.path, run.result.velocity)
                         : validate_path(*judge, problem, run.result.path);
  }
  return run;
}

namespace {

/// The verdict on a recorded path under the validator's constraints: without the point-mass model,
/// validate_path; with it, a solution file's states by CommonRoad's criteria (check_solution_criteria)
/// and a result's trajectory by validate_trajectory. A path without velocities cannot be judged as
/// a point-mass trajectory: it was planned without the model.
ValidationReport judge(const MotionValidator& validator, const PlanningProblem& problem, const RecordedPath& path) {
  if (!validator.constraints().point_mass) return validate_path(validator, problem, path.path);
  if (path.velocity.empty()) {
    ValidationReport r;
    r.reason = "the " + path.noun +
               " has no velocities: it was planned without the point-mass vehicle model (give --vehicle none to "
               "judge its path as a disc's)";
    r.violation = Violation{ViolationKind::NotAStep, std::nullopt, std::nullopt, r.reason};
    return r;
  }
  if (path.noun != "solution") return validate_trajectory(validator, problem, path.path, path.velocity);
  std::vector<Vec2> mps(path.velocity.size());
  for (std::size_t i = 0; i < mps.size(); ++i) mps[i] = path.velocity[i] / validator.scenario().dt;
  const SolutionVerdict s = check_solution_criteria(validator, problem, path.path, mps);
  ValidationReport r;
  r.valid = s.accepted;
  r.waypoint = s.state;
  r.goal_index = s.goal;
  r.reason = s.accepted ? "valid (" + s.reason + ")" : "CommonRoad's criteria: " + s.reason;
  if (!s.accepted) r.violation = Violation{ViolationKind::NotAStep, std::nullopt, std::nullopt, s.reason};
  return r;
}

}  // namespace

RecordedPath recorded_solution(const SolutionFile& file, const SolutionTrajectory& t, double dt, std::string name) {
  RecordedPath r;
  r.path = t.path;
  for (const Vec2& v : t.velocity) r.velocity.push_back(v * dt);
  r.planning_problem = t.planning_problem;
  r.benchmark_id = file.benchmark_id;
  r.name = std::move(name);
  r.noun = "solution";
  r.vehicle_type = file.pm_vehicle_type();
  return r;
}

void write_run_solution(const Scenario& scenario, std::size_t problem_index, const PlanResult& result,
                        const Constraints& constraints, const std::filesystem::path& file) {
  write_solution(scenario, problem_index, result.path, file, result.velocity,
                 constraints.point_mass ? constraints.vehicle_type : 1);
}

ValidationRun validate_recorded(const Scenario& scenario, const std::string& scenario_name, const RecordedPath& path,
                                const ValidationOptions& options, bool require_benchmark_id) {
  const std::string& id = scenario.info.benchmark_id;
  if (path.benchmark_id && *path.benchmark_id != id)
    throw InputError(path.name + ": a " + path.noun + " for scenario '" + *path.benchmark_id + "', not for " +
                     scenario_name + " (benchmark id '" + id + "')");
  // A result names the scenario it was planned on (plan --json writes it): without the name, a path
  // would be judged on any scenario it is given with.
  if (!path.benchmark_id && require_benchmark_id)
    throw InputError(path.name + ": no \"benchmark_id\": a result names the scenario it was planned on (plan --json " +
                     "writes it; for " + scenario_name + " it is \"" + id + "\")");
  ValidationRun v;
  v.problem_index = choose_problem(
      scenario, options.planning_problem ? options.planning_problem : path.planning_problem, scenario_name);
  const PlanningProblem& problem = scenario.problems[v.problem_index];
  if (options.prepared) {
    // A validator built once judges under its own constraints: a result planned under others is
    // refused rather than judged under constraints it was not planned for.
    const Constraints& own = options.prepared->constraints();
    if (path.constraints && !(*path.constraints == own))
      throw InputError(path.name + ": planned under other constraints (" +
                       json_text(constraints_to_json(*path.constraints, scenario.dt)) + ") than the Prepared's (" +
                       json_text(constraints_to_json(own, scenario.dt)) + "); validate it on the scenario instead");
    v.judged = {own, "the Prepared scenario's"};
    v.report = judge(*options.prepared, problem, path);
    return v;
  }
  ConstraintOptions asked = options.constraints;
  if (path.vehicle_type && !asked.vehicle_type &&
      apply_constraint_options(default_constraints(scenario), scenario, asked).point_mass)
    asked.vehicle_type = *path.vehicle_type;
  v.judged = judged_constraints(scenario, path.constraints, asked, options.trust_recorded, path.name);
  const MotionValidator validator(scenario, v.judged.constraints);
  v.report = judge(validator, problem, path);
  return v;
}

}  // namespace mortonplan
