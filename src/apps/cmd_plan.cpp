// `mortonplan plan` and `mortonplan validate`.
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <utility>

#include "cli_common.hpp"
#include "mortonplan/collision/motion_validator.hpp"
#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/collision/solution_check.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/io/commonroad_solution.hpp"
#include "mortonplan/memo/store_trace.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/service/result_json.hpp"

namespace mortonplan::cli {
namespace {

/// "N states at steps a..b" of a solution trajectory.
std::string states_text(const Path& path) {
  std::ostringstream os;
  os << path.size() << " state" << (path.size() == 1 ? "" : "s") << " at steps " << std::llround(path.front().t) << ".."
     << std::llround(path.back().t);
  return os.str();
}

class PlanCommand : public Command {
 public:
  void add_to(CLI::App& app) override {
    sub = app.add_subcommand("plan", "plan a path for one planning problem of a CommonRoad scenario");
    sub->add_option("scenario", scenario_, "CommonRoad XML file")->required();
    const std::string names = join(planner_table(), ", ", &PlannerInfo::name);
    sub->add_option("--planner", planner_, "planner name: " + names + " (default rrt)");
    seed_opt_ = sub->add_option("--seed", seed_, "random seed, integer >= 0 (default 1)");
    json_opt_ =
        sub->add_option("--json", json_, "write the result as one JSON object to FILE ('-' = stdout, no summary)");
    solution_opt_ = sub->add_option("--solution", solution_,
                                    "when solved, write the path as a CommonRoad solution file (pmTrajectory at the "
                                    "integer time steps, docs/commonroad.md) and check that trajectory");
    trace_opt_ = sub->add_option("--trace-store", trace_,
                                 "write the Morton instructions the CAM executed, with their answers, to FILE (a store "
                                 "trace, docs/hardware.md; --planner rrt-morton --store cam only), solved or not");
    problem_.add_to(*sub);
    constraints_.add_to(*sub);
    limit_.add_to(*sub);
    params_.add_to(*sub);
  }

  int run() override {
    PlanOptions options;
    options.seed = seed_opt_->count() ? parse_seed(seed_, "--seed") : 1;
    options.planner = planner_;
    options.params = params_.given();
    ResolvedPlanner planner = resolve_planner(options);  // before any file is read
    options.constraints = constraints_.options();
    options.planning_problem = problem_.id();
    // Every destination before any work (nothing is planned after a usage error), none of them the
    // scenario, and no two of them one file.
    std::vector<UsedFile> taken{{scenario_, "the scenario"}};
    const auto check = [&](const CLI::Option* opt, const std::string& file, const std::string& flag, bool stdout_ok) {
      if (!opt->count()) return;
      check_output_path(file, flag, taken, stdout_ok);
      if (file != "-") taken.push_back({file, "the " + flag + " output"});
    };
    check(json_opt_, json_, "--json", true);
    check(solution_opt_, solution_, "--solution", false);
    check(trace_opt_, trace_, "--trace-store", false);
    const bool tracing = trace_opt_->count() > 0;
    const Scenario scenario = load_scenario(scenario_, limit_.bytes());
    PlanningRequest req = planning_request(scenario, options, std::move(planner), scenario_);
    StoreTrace trace;
    if (tracing) req.request.store_trace = &trace;
    const PlanningRun run = plan(req);
    const PlanResult& result = run.result;

    if (json_ != "-") std::cout << summary_text(run) << std::flush;
    if (json_opt_->count()) write_json(run_to_json(result, run.record), json_, "--json");
    if (tracing) {
      try {
        trace.write(trace_);
      } catch (const InputError& e) {
        throw InputError("--trace-store: " + std::string(e.what()));
      }
    }
    const bool solved = run.solved();
    if (solution_opt_->count()) {
      if (solved) {
        write_and_check_solution(scenario, run.problem_index, run.record.constraints, result);
      } else {
        std::cerr << "mortonplan: --solution: " << solution_ << " not written (no path was found)\n";
      }
    }
    return solved ? 0 : 1;
  }

 private:
  /// Writes the solution file, reads it back and validates its integer-step trajectory (linear
  /// between states) under the plan's constraints: one line "solution: FILE (...)" on stdout (on
  /// stderr with --json -, which keeps stdout one JSON object).
  /// With the point-mass model the trajectory's own states are written (PM<type>) and judged, as read
  /// back, by CommonRoad's criteria (check_solution_criteria).
  void write_and_check_solution(const Scenario& scenario, std::size_t pi, const Constraints& constraints,
                                const PlanResult& result) const {
    try {
      write_run_solution(scenario, pi, result, constraints, solution_);
    } catch (const InputError& e) {
      throw InputError("--solution: " + std::string(e.what()));
    }
    const SolutionFile back = read_solution(solution_);
    const SolutionTrajectory& traj = back.trajectories.front();
    const Path& states = traj.path;
    const MotionValidator validator(scenario, constraints);
    std::string verdict;
    if (constraints.point_mass) {
      const SolutionVerdict v = check_solution_criteria(validator, scenario.problems[pi], states, traj.velocity);
      verdict = v.accepted ? "meets CommonRoad's solution criteria" : "fails CommonRoad's criteria: " + v.reason;
    } else {
      const ValidationReport rep = validate_path(validator, scenario.problems[pi], states);
      verdict = rep.valid ? std::string("valid as written")
                          : "the integer-step trajectory breaks the semantics: " + rep.reason;
    }
    std::ostream& os = json_opt_->count() && json_ == "-" ? std::cerr : std::cout;
    os << "solution: " << solution_ << " (" << states_text(states) << "; " << verdict << ")\n" << std::flush;
  }

  std::string scenario_, planner_ = "rrt", seed_, json_, solution_, trace_;
  CLI::Option* seed_opt_ = nullptr;
  CLI::Option* json_opt_ = nullptr;
  CLI::Option* solution_opt_ = nullptr;
  CLI::Option* trace_opt_ = nullptr;
  ProblemFlag problem_;
  ConstraintFlags constraints_;
  InputLimitFlag limit_;
  ParamFlags params_;
};

class ValidateCommand : public Command {
 public:
  void add_to(CLI::App& app) override {
    sub = app.add_subcommand("validate", "check a result's path against a scenario (docs/semantics.md)");
    sub->add_option("scenario", scenario_, "CommonRoad XML file")->required();
    sub->add_option("result", result_,
                    "result JSON (as written by `plan --json`) or CommonRoad solution file (`plan --solution`)")
        ->required();
    problem_.add_to(*sub);
    constraints_.add_to(*sub);
    limit_.add_to(*sub);
    sub->add_flag("--trust-result-constraints", trust_,
                  "judge a result under the constraints it records even where they ask less than the scenario's "
                  "defaults (default: such a result is refused)")
        ->group("Constraints");
  }

  int run() override {
    const ConstraintOptions copt = constraints_.options();
    const std::optional<std::int64_t> flag_problem = problem_.id();
    const Scenario scenario = load_scenario(scenario_, limit_.bytes());
    if (file_looks_like_xml(result_)) {
      // A CommonRoad solution file: its trajectory for the flag's problem (else its first), judged
      // under the scenario's default constraints and the flags.
      const SolutionFile sol = read_solution(result_, limit_.bytes());
      if (sol.benchmark_id != scenario.info.benchmark_id)
        throw InputError(result_ + ": a solution for scenario '" + sol.benchmark_id + "', not for " + scenario_ +
                         " (benchmark id '" + scenario.info.benchmark_id + "')");
      const SolutionTrajectory* t = flag_problem ? sol.find(*flag_problem) : nullptr;
      if (!t) t = &sol.trajectories.front();
      // Judged as the vehicle it names (PM1, PM2, PM3), unless a flag names one.
      const RecordedPath recorded = recorded_solution(sol, *t, scenario.dt, result_);
      return report(scenario, recorded, validate_recorded(scenario, scenario_, recorded, how(copt), false), "states");
    }
    const ResultFile rf = read_result_file(result_, limit_.bytes());
    const RecordedPath recorded{rf.path,
                                rf.constraints,
                                rf.planning_problem,
                                rf.benchmark_id.empty() ? std::nullopt : std::optional(rf.benchmark_id),
                                result_,
                                "result",
                                rf.velocity,
                                std::nullopt};
    return report(scenario, recorded, validate_recorded(scenario, scenario_, recorded, how(copt), true), "waypoints");
  }

 private:
  ValidationOptions how(const ConstraintOptions& copt) const {
    ValidationOptions v;
    v.constraints = copt;
    v.trust_recorded = trust_;
    v.planning_problem = problem_.id();
    return v;
  }

  /// "valid: ..." or "invalid: ...", then the line of what it was judged under.
  static int report(const Scenario& scenario, const RecordedPath& recorded, const ValidationRun& v, const char* what) {
    const ValidationReport& rep = v.report;
    const Path& path = recorded.path;
    if (rep.valid) {
      std::cout << "valid: " << path.size() << " " << what << ", planning problem "
                << scenario.problems[v.problem_index].id;
      if (rep.goal_index) std::cout << ", goal " << *rep.goal_index << " reached";
      std::cout << " at t=" << path.back().t << " [steps]\n";
    } else {
      std::cout << "invalid: " << rep.reason << "\n";
    }
    std::cout << "judged under " << v.judged.source << ": " << constraints_text(v.judged.constraints) << "\n";
    return rep.valid ? 0 : 1;
  }

  bool trust_ = false;
  std::string scenario_, result_;
  ProblemFlag problem_;
  ConstraintFlags constraints_;
  InputLimitFlag limit_;
};

}  // namespace

std::unique_ptr<Command> make_plan_command() { return std::make_unique<PlanCommand>(); }
std::unique_ptr<Command> make_validate_command() { return std::make_unique<ValidateCommand>(); }

}  // namespace mortonplan::cli
