// The Python module `mortonplan` (pybind11; docs/python.md): scenarios, planners, planning,
// validation and the synthetic generator, with the CLI's names, defaults and one-line error
// messages. Planning releases the GIL, so threads plan in parallel; a Scenario is immutable
// from Python and may be planned on from several threads at once.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "api.hpp"
#include "arguments.hpp"
#include "mortonplan/collision/collision_backend.hpp"
#include "mortonplan/collision/motion_validator.hpp"
#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/core/choice.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/core/params.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/io/commonroad_reader.hpp"
#include "mortonplan/io/commonroad_solution.hpp"
#include "mortonplan/io/commonroad_writer.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/search_params.hpp"
#include "mortonplan/service/planning_service.hpp"
#include "mortonplan/service/result_json.hpp"
#include "mortonplan/service/run_config.hpp"
#include "mortonplan/version.hpp"
#ifdef MORTONPLAN_HAVE_OMPL
#include "mortonplan/peers/ompl_rrt.hpp"
#endif

namespace mortonplan::python {
/// load_scenario(path_or_xml): a str whose first non-blank character is '<' is XML, anything else a file.
Scenario load_scenario(const py::handle& source, const py::handle& max_input_bytes) {
  const std::uint64_t limit = input_limit_arg(max_input_bytes, "load_scenario");
  if (py::isinstance<py::str>(source)) {
    // Decided in Python: a str that is not UTF-8-encodable still has a first character.
    if (source.attr("lstrip")(" \t\r\n").attr("startswith")("<").cast<bool>()) {
      // The blanks before the XML go (its declaration must begin the document).
      std::string xml = utf8(source.attr("lstrip")(" \t\r\n"), "load_scenario");
      if (xml.size() > limit)
        throw InputError("<xml string>: " + std::to_string(xml.size()) + " bytes, over the input limit of " +
                         std::to_string(limit) + " bytes (max_input_bytes)");
      py::gil_scoped_release release;
      return read_commonroad_string(xml, "<xml string>");
    }
  }
  const std::optional<std::string> file = as_path(source, "load_scenario");
  if (!file) throw InputError("load_scenario: expected a file name, a path or an XML string, got " + type_name(source));
  py::gil_scoped_release release;
  return load_scenario_file(*file, limit);
}

Prepared prepare(const py::object& scenario_obj, const py::kwargs& kwargs) {
  const Scenario& scenario = scenario_arg(scenario_obj, "prepare");
  ConstraintOptions copt;
  ParamOverrides others;
  split_options(kwargs, copt, &others);
  CollisionBackend backend = CommonParams{}.collision;
  for (const auto& [name, text] : others) {
    if (name != "collision")
      throw InputError("--" + name + ": not an option of prepare (the constraint options --" +
                       join(constraint_option_names(), ", --") + ", and --collision)");
    backend = parse_choice<CollisionBackend>(kCollisionBackendChoices, text, "--collision");
  }
  const Constraints c = apply_constraint_options(default_constraints(scenario), scenario, copt);
  Prepared p;
  p.scenario_ref = scenario_obj;
  p.scenario = &scenario;
  {
    py::gil_scoped_release release;
    p.validator = std::make_unique<const MotionValidator>(scenario, c, backend);
  }
  return p;
}

/// plan() on a scenario, or on a Prepared one (`prepared` not null: its scenario, its constraints,
/// which the keyword arguments may not change, and its validator).
Result plan_run(const Scenario& scenario, const Prepared* prepared, const std::string& planner,
                const py::object& seed_arg, const std::optional<std::int64_t>& planning_problem,
                const py::object& solution, const py::kwargs& kwargs) {
  PlanOptions options;
  options.seed = static_cast<std::uint64_t>(
      parse_integer_in(option_text(seed_arg, "--seed"), "--seed", 0, std::numeric_limits<long long>::max()));
  options.planner = planner;
  options.planning_problem = planning_problem;
  find_planner(planner, "--planner");  // the name first, as the CLI checks it
  ParamOverrides& overrides = options.params;
  const std::vector<std::string> constraint_options = split_options(kwargs, options.constraints, &overrides);
  if (prepared) {
    if (!constraint_options.empty())
      throw InputError("--" + constraint_options.front() +
                       ": a Prepared scenario plans under the constraints given to prepare()");
    const bool collision_given =
        std::any_of(overrides.begin(), overrides.end(), [](const auto& o) { return o.first == "collision"; });
    if (!collision_given)
      overrides.emplace_back("collision", std::string(choice_name<CollisionBackend>(kCollisionBackendChoices,
                                                                                    prepared->validator->backend())));
  }
  ResolvedPlanner resolved = resolve_planner(options);
  std::optional<std::string> solution_file;
  if (!solution.is_none()) {
    solution_file = as_path(solution, "--solution");
    if (!solution_file) throw InputError("--solution: expected a file name or a path, got " + type_name(solution));
    // Before planning, as the CLI does: a bad destination is refused whether or not a path is found.
    std::vector<UsedFile> used;
    if (!scenario.source_file.empty()) used.push_back({scenario.source_file, "the scenario"});
    check_output_path(*solution_file, "--solution", used);
  }
  PlanningRequest req = planning_request(scenario, options, std::move(resolved));
  if (prepared) {
    req.request.constraints = prepared->validator->constraints();
    req.request.validator = prepared->validator.get();
  }
  Result out;
  {
    py::gil_scoped_release release;
    out.run = mortonplan::plan(req);
    if (solution_file && out.solved())
      write_run_solution(scenario, out.run.problem_index, out.run.result, out.run.record.constraints, *solution_file);
  }
  return out;
}

/// The `scenario` argument of plan() and validate(): a Scenario, or a Prepared one (then `prepared` is set).
struct Target {
  const Scenario& scenario;
  const Prepared* prepared;
};

Target target_arg(const py::handle& h, const std::string& function) {
  if (py::isinstance<Prepared>(h)) {
    const Prepared& prepared = h.cast<const Prepared&>();
    return {*prepared.scenario, &prepared};
  }
  if (!py::isinstance<Scenario>(h))
    wrong_type(function, "scenario", "a mortonplan.Scenario or a mortonplan.Prepared", h);
  return {h.cast<const Scenario&>(), nullptr};
}

/// plan(scenario or prepared, ...): the arguments' types checked here, for one-line TypeErrors.
Result plan(const py::object& scenario, const py::object& planner, const py::object& seed_arg,
            const py::object& planning_problem, const py::object& solution, const py::kwargs& kwargs) {
  const std::string name = string_arg(planner, "plan", "planner");
  const std::optional<std::int64_t> problem = problem_arg(planning_problem, "plan");
  const Target target = target_arg(scenario, "plan");
  return plan_run(target.scenario, target.prepared, name, seed_arg, problem, solution, kwargs);
}

/// What validate() checks: the path and what it recorded (constraints, problem, scenario), and whether
/// it must name its scenario (a result file must).
struct Checked {
  RecordedPath recorded;
  bool require_benchmark_id = false;
};

/// `dt` [s per time step]: the scenario's, which converts a solution file's velocities.
Checked checked_input(const py::handle& what, const std::optional<std::int64_t>& problem, std::uint64_t limit,
                      double dt) {
  Checked c;
  RecordedPath& r = c.recorded;
  if (py::isinstance<Result>(what)) {
    const Result& res = what.cast<const Result&>();
    if (!res.solved()) throw InputError("result: the run found no path (status failed)");
    r.path = res.path();
    r.velocity = res.run.result.velocity;
    r.constraints = res.run.record.constraints;
    r.planning_problem = res.run.record.planning_problem;
    r.benchmark_id = res.run.record.benchmark_id;
    r.name = "result";
    return c;
  }
  if (const std::optional<std::string> file = as_path(what, "validate")) {
    r.name = shown_path(*file);
    std::error_code ec;
    if (file->find('\0') != std::string::npos) throw InputError(r.name + ": the file name holds a NUL byte");
    if (std::filesystem::is_directory(*file, ec))
      throw InputError(r.name + ": is a directory, expected a result JSON file or a CommonRoad solution file");
    if (!std::filesystem::exists(*file, ec)) throw InputError(r.name + ": no such file");
    if (file_looks_like_xml(*file)) {
      const SolutionFile sf = read_solution(*file, limit);
      const SolutionTrajectory* tr = problem ? sf.find(*problem) : &sf.trajectories.front();
      if (!tr) throw InputError(*file + ": no trajectory for planning problem " + std::to_string(*problem));
      r = recorded_solution(sf, *tr, dt, r.name);
    } else {
      const ResultFile rf = read_result_file(*file, limit);
      r.path = rf.path;
      r.velocity = rf.velocity;
      r.constraints = rf.constraints;
      r.planning_problem = rf.planning_problem;
      if (!rf.benchmark_id.empty()) r.benchmark_id = rf.benchmark_id;
      c.require_benchmark_id = true;
    }
    return c;
  }
  r.path = path_from_array(what);
  r.name = "path";
  return c;
}

/// validate() on a scenario, or on a Prepared one (`prepared` not null: its constraints, which the keyword
/// arguments may not change and a recorded result must equal, and its validator).
Validation validate_run(const Scenario& scenario, const Prepared* prepared, const py::handle& what,
                        const std::optional<std::int64_t>& problem, bool trust, std::uint64_t limit,
                        const py::kwargs& kwargs) {
  ValidationOptions how;
  const std::vector<std::string> given = split_options(kwargs, how.constraints, nullptr);
  if (prepared && !given.empty())
    throw InputError("--" + given.front() + ": a Prepared scenario validates under the constraints given to prepare()");
  how.trust_recorded = trust;
  how.planning_problem = problem;
  how.prepared = prepared ? prepared->validator.get() : nullptr;
  const Checked in = checked_input(what, problem, limit, scenario.dt);
  const std::string name = scenario.source_file.empty() ? "this scenario" : scenario.source_file;
  ValidationRun run;
  {
    py::gil_scoped_release release;
    run = validate_recorded(scenario, name, in.recorded, how, in.require_benchmark_id);
  }
  Validation v;
  v.valid = run.report.valid;
  v.reason = run.report.reason;
  v.goal_index = run.report.goal_index;
  v.planning_problem = scenario.problems[run.problem_index].id;
  v.dt = scenario.dt;
  v.constraints = run.judged.constraints;
  v.judged_under = run.judged.source + ": " + constraints_text(run.judged.constraints);
  return v;
}

Validation validate(const py::object& scenario, const py::handle& what, const py::object& planning_problem,
                    const py::object& trust, const py::object& max_input_bytes, const py::kwargs& kwargs) {
  const std::optional<std::int64_t> problem = problem_arg(planning_problem, "validate");
  if (!py::isinstance<py::bool_>(trust)) wrong_type("validate", "trust_result_constraints", "a bool", trust);
  const std::uint64_t limit = input_limit_arg(max_input_bytes, "validate");
  const Target target = target_arg(scenario, "validate");
  return validate_run(target.scenario, target.prepared, what, problem, trust.cast<bool>(), limit, kwargs);
}

py::list planners() {
  py::list out;
  for (const PlannerInfo& info : planner_table()) {
    py::list params;
    const ParamSet defaults = default_params(info);
    for (const ParamSpec& s : defaults.specs()) {
      py::dict d;
      d["name"] = s.name;
      d["description"] = s.description;
      static constexpr const char* kKinds[] = {"real", "integer", "bool", "choice"};
      d["kind"] = kKinds[static_cast<int>(s.kind)];
      d["default"] = s.default_value;
      if (s.kind == ParamKind::Real || s.kind == ParamKind::Integer) {
        d["min"] = s.min;
        d["max"] = s.max;
      }
      if (s.kind == ParamKind::Choice) d["choices"] = s.choices;
      params.append(std::move(d));
    }
    py::dict p;
    p["name"] = info.name;
    p["description"] = info.description;
    p["params"] = std::move(params);
    out.append(std::move(p));
  }
  return out;
}

Scenario generate(const py::args& args, const py::kwargs& kwargs) {
  if (!args.empty())
    throw py::type_error(
        "generate(): takes keyword arguments only (map_size=, time_steps=, obstacles=, seed=, "
        "style=, gap=, window=, exact_time_goal=), got " +
        std::to_string(args.size()) + " positional argument" + (args.size() == 1 ? "" : "s"));
  ParamOverrides options;
  for (const auto& [key, value] : kwargs) {
    const std::string name = flag_name(utf8(key, "generate"));
    options.emplace_back(name, option_text(value, "--" + name));
  }
  SyntheticConfig c;
  apply_synthetic_options(c, options);
  py::gil_scoped_release release;
  return generate_synthetic(c);
}

std::string scenario_repr(const Scenario& s) {
  std::ostringstream o;
  o << "<mortonplan.Scenario '" << s.info.benchmark_id << "': " << s.obstacles.size() << " obstacles, "
    << s.lanelets.size() << " lanelets, " << s.problems.size() << " planning problem"
    << (s.problems.size() == 1 ? "" : "s") << ", dt " << format_shortest(s.dt) << " s>";
  return o.str();
}

}  // namespace mortonplan::python

PYBIND11_MODULE(mortonplan, m) {
  using namespace mortonplan;
  using namespace mortonplan::python;
  m.doc() = "Space-time path planning among moving obstacles on CommonRoad scenarios (docs/python.md).";
  m.attr("__version__") = std::string(kVersion);
#ifdef MORTONPLAN_HAVE_OMPL
  register_ompl_planners();
#endif

  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  input_error.doc() =
      "Bad input: a file, an argument or a value that is wrong. The message is the CLI's one-line message.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      input_error(std::string(trim_right(one_line(e.what()), " ")).c_str());
    }
  });

  bind_scenario(m);
  bind_result(m);
  bind_prepared_and_validation(m);
  bind_functions(m);
}
