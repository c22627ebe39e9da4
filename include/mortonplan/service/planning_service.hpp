#pragma once
// The planning service: what every face of the library (the CLI's `plan` and `validate`, Python's
// plan() and validate(), bench) asks of it, as typed requests and typed records. A face turns its
// flags or keyword arguments into PlanOptions (names and texts, as the user gives them), the service
// resolves them against a scenario (the planner, its parameters, the planning problem, the
// constraints) into a PlanningRequest, plans it and gives a PlanningRun: the result and what it was
// run with. JSON is written and read only at the faces (service/result_json.hpp). Validation of a
// recorded path goes through validate_recorded, with the one rule of which constraints a result is
// judged under (judged_constraints). Thread safety: the functions are reentrant; a request's
// scenario and lent validator may be shared by concurrent runs.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mortonplan/collision/motion_validator.hpp"
#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/core/scenario.hpp"
#include "mortonplan/io/commonroad_solution.hpp"
#include "mortonplan/memo/store_trace.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/service/constraint_options.hpp"
#include "mortonplan/service/result_json.hpp"
#include "mortonplan/service/run_config.hpp"

namespace mortonplan {

/// What a user asks for, by name and text (the CLI's flags, Python's keyword arguments).
struct PlanOptions {
  std::string planner = "rrt";
  ParamOverrides params;                         ///< planner parameters by flag name, as text
  ConstraintOptions constraints;                 ///< applied to the scenario's default constraints
  std::optional<std::int64_t> planning_problem;  ///< its id; nullopt: the first
  std::uint64_t seed = 1;
};

/// A resolved run: everything run_planner needs, and how records name the scenario.
struct PlanningRequest {
  const PlannerInfo* planner = nullptr;
  PlanRequest request;        ///< scenario, problem index, constraints, seed, parameters, lent validator, trace
  std::string scenario_name;  ///< the scenario as records name it: its file, or its benchmark id
};

/// What a run gives: the result and the record of what it was run with.
struct PlanningRun {
  PlanResult result;
  RunRecord record;  ///< scenario, benchmark id, planner, seed, planning problem, dt, constraints, parameters
  std::size_t problem_index = 0;
  /// With PlanningRequest's judge (bench): validate_path's verdict on a solved path; nullopt otherwise.
  std::optional<ValidationReport> validation;
  bool solved() const { return result.status == PlanStatus::Solved; }
};

/// The index of the planning problem `id` (nullopt: the first). Throws InputError "NAME: scenario has
/// no planning problem" or the scenario's "no planning problem with id ..." message.
std::size_t choose_problem(const Scenario& scenario, std::optional<std::int64_t> id, const std::string& name);

/// The planner of `options` and its parameters, checked before any scenario is read: InputError
/// "--planner: unknown planner ..." or planner_params' messages ("--step: ...").
struct ResolvedPlanner {
  const PlannerInfo* info = nullptr;
  ParamSet params;
};
ResolvedPlanner resolve_planner(const PlanOptions& options);

/// `options` resolved against `scenario` (which must outlive the request), with the planner already
/// resolved: the problem (choose_problem) and the constraints (the scenario's defaults with the
/// options applied; apply_constraint_options' messages). `scenario_name` names the scenario in
/// records and messages; "" names it by its file, else its benchmark id.
PlanningRequest planning_request(const Scenario& scenario, const PlanOptions& options, ResolvedPlanner planner,
                                 std::string scenario_name = "");

/// Plans the request (run_planner). With `judge`, a solved path is validated with it (validate_path)
/// into PlanningRun::validation. Lets run_planner's exceptions through.
PlanningRun plan(const PlanningRequest& request, const MotionValidator* judge = nullptr);

/// A recorded path to judge (a result file, a solution file, a Python Result or array).
struct RecordedPath {
  Path path;
  std::optional<Constraints> constraints;        ///< what it was planned under, when recorded
  std::optional<std::int64_t> planning_problem;  ///< its problem, when recorded
  std::optional<std::string> benchmark_id;       ///< the scenario it names; nullopt: it names none
  std::string name;                              ///< in messages: its file, or "result" / "path"
  std::string noun = "result";                   ///< what it is, in messages: "result" or "solution"
  /// A point-mass trajectory's velocities [map units per time step], one per state; empty otherwise.
  std::vector<Vec2> velocity;
  /// The vehicle type a solution file names (its "PM1".."PM3" vehicle), judged with unless an option
  /// names a type or the vehicle model is off; nullopt otherwise.
  std::optional<int> vehicle_type;
};

/// How to judge it: the options that relax or tighten the scenario's defaults, whether to trust
/// weaker recorded constraints, a problem id that overrides the recorded one, a validator built once
/// (a Prepared scenario: its constraints are used, and a recorded set that differs is refused).
struct ValidationOptions {
  ConstraintOptions constraints;
  bool trust_recorded = false;
  std::optional<std::int64_t> planning_problem;
  const MotionValidator* prepared = nullptr;
};

/// The verdict and what it was judged under.
struct ValidationRun {
  ValidationReport report;
  JudgedConstraints judged;
  std::size_t problem_index = 0;
};

/// Trajectory `t` of solution file `file` as a RecordedPath named `name` in messages: its states, its
/// velocities converted from [m/s] to [map units per time step] with `dt` [s per time step], its
/// planning problem, the scenario it names and the vehicle type it names (PM1..PM3).
RecordedPath recorded_solution(const SolutionFile& file, const SolutionTrajectory& t, double dt, std::string name);

/// Writes a solved run's CommonRoad solution file (write_solution): with the point mass its states
/// with their velocities and the vehicle type it was planned for, else the path's (named PM1).
void write_run_solution(const Scenario& scenario, std::size_t problem_index, const PlanResult& result,
                        const Constraints& constraints, const std::filesystem::path& file);

/// Judges a recorded path on `scenario` (docs/semantics.md, "Which constraints a result is judged
/// under"). Throws InputError when the path names another scenario ("NAME: a result for scenario
/// 'A', not for SCENARIO (benchmark id 'B')"), when `require_benchmark_id` and it names none, for a
/// bad problem, for recorded constraints weaker than the scenario's (unless trusted) or, on a
/// Prepared scenario, other than its own. `scenario_name` names the scenario in messages.
ValidationRun validate_recorded(const Scenario& scenario, const std::string& scenario_name, const RecordedPath& path,
                                const ValidationOptions& options, bool require_benchmark_id);

}  // namespace mortonplan
