// `mortonplan plan` and `mortonplan validate`.
#include <iostream>

#include "cli_common.hpp"
#include "mortonplan/collision/motion_validator.hpp"
#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/eval/result_json.hpp"
#include "mortonplan/planner/planner.hpp"

namespace mortonplan::cli {
namespace {

class PlanCommand : public Command {
 public:
  void add_to(CLI::App& app) override {
    sub = app.add_subcommand("plan", "plan a path for one planning problem of a CommonRoad scenario");
    sub->add_option("scenario", scenario_, "CommonRoad XML file")->required();
    const std::string names = join(planner_table(), ", ", &PlannerInfo::name);
    sub->add_option("--planner", planner_, "planner name: " + names + " (default rrt)");
    seed_opt_ = sub->add_option("--seed", seed_, "random seed, integer >= 0 (default 1)");
    sub->add_option("--json", json_, "write the result as one JSON object to FILE ('-' = stdout, no summary)");
    problem_.add_to(*sub);
    constraints_.add_to(*sub);
    params_.add_to(*sub);
  }

  int run() override {
    const std::uint64_t seed = seed_opt_->count() ? parse_seed(seed_, "--seed") : 1;
    const PlannerInfo& info = find_planner(planner_, "--planner");
    ParamSet params = planner_params(info, params_.given());
    const ConstraintOptions copt = constraints_.options();
    const Scenario scenario = load_scenario(scenario_);
    const std::size_t pi = choose_problem(scenario, problem_.id(), scenario_);
    PlanRequest req;
    req.scenario = &scenario;
    req.problem_index = pi;
    req.constraints = apply_constraint_options(default_constraints(scenario), scenario, copt);
    req.seed = seed;
    req.params = params;
    const PlanResult result = run_planner(info, req);

    RunRecord rec;
    rec.scenario = scenario_;
    rec.benchmark_id = scenario.info.benchmark_id;
    rec.planner = info.name;
    rec.seed = seed;
    rec.planning_problem = scenario.problems[pi].id;
    rec.dt = scenario.dt;
    rec.constraints = req.constraints;
    rec.params = params;
    const nlohmann::json doc = run_to_json(result, rec);
    if (json_ != "-") std::cout << summary_text(doc) << std::flush;
    if (!json_.empty()) write_json(doc, json_, "--json");
    return result.status == PlanStatus::Solved ? 0 : 1;
  }

 private:
  std::string scenario_, planner_ = "rrt", seed_, json_;
  CLI::Option* seed_opt_ = nullptr;
  ProblemFlag problem_;
  ConstraintFlags constraints_;
  ParamFlags params_;
};

class ValidateCommand : public Command {
 public:
  void add_to(CLI::App& app) override {
    sub = app.add_subcommand("validate", "check a result's path against a scenario (docs/semantics.md)");
    sub->add_option("scenario", scenario_, "CommonRoad XML file")->required();
    sub->add_option("result", result_, "result JSON (as written by `plan --json`)")->required();
    problem_.add_to(*sub);
    constraints_.add_to(*sub);
  }

  int run() override {
    const ConstraintOptions copt = constraints_.options();
    const std::optional<std::int64_t> flag_problem = problem_.id();
    const Scenario scenario = load_scenario(scenario_);
    const ResultFile rf = read_result_file(result_);
    if (!rf.benchmark_id.empty() && rf.benchmark_id != scenario.info.benchmark_id)
      throw InputError(result_ + ": a result for scenario '" + rf.benchmark_id + "', not for " + scenario_ +
                       " (benchmark id '" + scenario.info.benchmark_id + "')");
    const std::size_t pi = choose_problem(scenario, flag_problem ? flag_problem : rf.planning_problem, scenario_);
    const Constraints c =
        apply_constraint_options(rf.constraints ? *rf.constraints : default_constraints(scenario), scenario, copt);
    const MotionValidator validator(scenario, c);
    const ValidationReport rep = validate_path(validator, scenario.problems[pi], rf.path);
    if (rep.valid) {
      std::cout << "valid: " << rf.path.size() << " waypoints, planning problem " << scenario.problems[pi].id;
      if (rep.goal_index) std::cout << ", goal " << *rep.goal_index << " reached";
      std::cout << " at t=" << rf.path.back().t << " [steps]\n";
      return 0;
    }
    std::cout << "invalid: " << rep.reason << "\n";
    return 1;
  }

 private:
  std::string scenario_, result_;
  ProblemFlag problem_;
  ConstraintFlags constraints_;
};

}  // namespace

std::unique_ptr<Command> make_plan_command() { return std::make_unique<PlanCommand>(); }
std::unique_ptr<Command> make_validate_command() { return std::make_unique<ValidateCommand>(); }

}  // namespace mortonplan::cli
