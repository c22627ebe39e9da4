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

namespace py = pybind11;

namespace mortonplan::python {
namespace {

/// nlohmann JSON -> Python (dict, list, int, float, str, bool, None).
py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = to_python(v);
      return d;
    }
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& v : j) l.append(to_python(v));
      return l;
    }
    case nlohmann::json::value_t::string:
      return py::str(j.get<std::string>());
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.get<double>());
    default:
      return py::none();
  }
}

/// The Python type name of an argument, for messages.
std::string type_name(const py::handle& h) { return py::str(py::type::of(h).attr("__name__")).cast<std::string>(); }

/// A Python str as UTF-8. A str that is not Unicode text (it holds a lone surrogate, which UTF-8
/// cannot encode) is an InputError naming `what`, where pybind11's cast says only "Unable to cast".
std::string utf8(const py::handle& s, const std::string& what) {
  Py_ssize_t n = 0;
  const char* p = PyUnicode_AsUTF8AndSize(s.ptr(), &n);
  if (p == nullptr) {
    PyErr_Clear();
    throw InputError(what + ": the text holds a lone surrogate: not Unicode text");
  }
  return std::string(p, static_cast<std::size_t>(n));
}

/// A keyword argument's value as the text a CLI flag would carry: bool -> "true"/"false", int ->
/// decimal, float -> Python's repr (shortest round trip), str as is. `flag` is "--name" for messages.
std::string option_text(const py::handle& value, const std::string& flag) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(value)) return py::str(value).cast<std::string>();
  if (py::isinstance<py::float_>(value)) return py::repr(value).cast<std::string>();
  if (py::isinstance<py::str>(value)) return utf8(value, flag);
  throw InputError(flag + ": expected a number, a bool or a string, got " + type_name(value));
}

/// A keyword name as a flag name: max_iterations -> max-iterations.
std::string flag_name(std::string name) {
  for (char& c : name)
    if (c == '_') c = '-';
  return name;
}

/// A path argument: str, bytes or os.PathLike, as the file system's bytes (os.fsencode: a str's
/// undecodable bytes, held as surrogates, are those bytes again). nullopt for another type; a str that
/// no file name can be (a lone surrogate fsencode cannot map) is an InputError naming `what`.
std::optional<std::string> as_path(const py::handle& h, const std::string& what = "path") {
  if (!py::isinstance<py::str>(h) && !py::isinstance<py::bytes>(h) && !py::hasattr(h, "__fspath__"))
    return std::nullopt;
  try {
    return py::module_::import("os").attr("fsencode")(h).cast<std::string>();
  } catch (const py::error_already_set&) {
    throw InputError(what + ": not a file name (it holds a character the file system cannot encode)");
  }
}

/// Arguments of the wrong Python type raise a one-line TypeError naming the function and the argument
/// (pybind11's own overload error lists every signature over several lines).
[[noreturn]] void wrong_type(const std::string& function, const std::string& argument, const std::string& expected,
                             const py::handle& got) {
  throw py::type_error(function + "(): " + argument + ": expected " + expected + ", got " + type_name(got));
}

const Scenario& scenario_arg(const py::handle& h, const std::string& function) {
  if (!py::isinstance<Scenario>(h)) wrong_type(function, "scenario", "a mortonplan.Scenario", h);
  return h.cast<const Scenario&>();
}

std::string string_arg(const py::handle& h, const std::string& function, const std::string& argument) {
  if (!py::isinstance<py::str>(h)) wrong_type(function, argument, "a str", h);
  return utf8(h, function + "(): " + argument);
}

/// max_input_bytes: None (the default limit) or an int in [1, 2^40], as --max-input-bytes.
std::uint64_t input_limit_arg(const py::handle& h, const std::string& function) {
  if (h.is_none()) return kDefaultMaxInputBytes;
  if (!py::isinstance<py::int_>(h) || py::isinstance<py::bool_>(h))
    wrong_type(function, "max_input_bytes", "None or an int", h);
  return static_cast<std::uint64_t>(parse_integer_in(py::str(h).cast<std::string>(), "--max-input-bytes", 1,
                                                     static_cast<long long>(kMaxInputBytesLimit)));
}

/// planning_problem: None or an int (a planning problem's id).
std::optional<std::int64_t> problem_arg(const py::handle& h, const std::string& function) {
  if (h.is_none()) return std::nullopt;
  if (!py::isinstance<py::int_>(h) || py::isinstance<py::bool_>(h))
    wrong_type(function, "planning_problem", "None or an int (a planning problem's id)", h);
  try {
    return h.cast<std::int64_t>();
  } catch (const py::cast_error&) {
    throw InputError("planning_problem: " + py::str(h).cast<std::string>() + " is not a planning problem id");
  }
}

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

/// The result of plan(): the service's typed run (result and record); JSON only for to_dict() and
/// to_json(), as `plan --json` writes it.
struct Result {
  PlanningRun run;

  bool solved() const { return run.solved(); }
  const Path& path() const { return run.result.path; }
  nlohmann::json doc() const { return run_to_json(run.result, run.record); }
};

py::array_t<double> path_array(const Path& path) {
  py::array_t<double> a({static_cast<py::ssize_t>(path.size()), static_cast<py::ssize_t>(3)});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < path.size(); ++i) {
    m(i, 0) = path[i].x;
    m(i, 1) = path[i].y;
    m(i, 2) = path[i].t;
  }
  return a;
}

/// An N x 3 array-like of finite numbers -> Path. Throws InputError "path: ...".
Path path_from_array(const py::handle& h) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(h);
  } catch (const py::error_already_set&) {
    throw InputError("path: expected an N x 3 array of (x, y, t)");
  }
  if (!a || a.ndim() != 2 || a.shape(1) != 3) throw InputError("path: expected an N x 3 array of (x, y, t)");
  Path p;
  auto r = a.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    const StateXYT s{r(i, 0), r(i, 1), r(i, 2)};
    if (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.t))
      throw InputError("path: waypoint " + std::to_string(i) + " is not three finite numbers");
    p.push_back(s);
  }
  if (p.empty()) throw InputError("path: expected at least one waypoint");
  return p;
}

/// Splits keyword arguments into constraint options and planner parameter overrides (by flag name).
/// Returns the flag names of the constraint options given.
std::vector<std::string> split_options(const py::kwargs& kwargs, ConstraintOptions& constraints,
                                       ParamOverrides* params) {
  std::vector<std::string> given;
  for (const auto& [key, value] : kwargs) {
    const std::string name = flag_name(utf8(key, "keyword argument"));
    const std::string text = option_text(value, "--" + name);
    if (is_constraint_option(name)) {
      set_constraint_option(constraints, name, text);
      given.push_back(name);
    } else if (params) {
      params->emplace_back(name, text);
    } else {
      throw InputError("--" + name + ": not a constraint option (the options: --" +
                       join(constraint_option_names(), ", --") + ")");
    }
  }
  return given;
}

/// What prepare() returns: a scenario's validator (its collision world, drivable area, lane rules
/// and stop lines) built once under its constraints, for many plan() calls (PlanRequest::validator).
struct Prepared {
  py::object scenario_ref;  ///< the Python Scenario, kept alive while the validator refers to it
  const Scenario* scenario = nullptr;
  std::unique_ptr<const MotionValidator> validator;
};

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
    if (solution_file && out.solved()) write_solution(scenario, out.run.problem_index, out.path(), *solution_file);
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

struct Validation {
  bool valid = false;
  std::string reason;
  std::optional<std::size_t> goal_index;
  std::int64_t planning_problem = 0;
  Constraints constraints;   ///< what the path was judged under
  double dt = 0.0;           ///< the scenario's, for constraints' units
  std::string judged_under;  ///< "the result's: radius 0, ..." (validate's output line)
};

/// What validate() checks: the path and what it recorded (constraints, problem, scenario), and whether
/// it must name its scenario (a result file must).
struct Checked {
  RecordedPath recorded;
  bool require_benchmark_id = false;
};

Checked checked_input(const py::handle& what, const std::optional<std::int64_t>& problem, std::uint64_t limit) {
  Checked c;
  RecordedPath& r = c.recorded;
  if (py::isinstance<Result>(what)) {
    const Result& res = what.cast<const Result&>();
    if (!res.solved()) throw InputError("result: the run found no path (status failed)");
    r.path = res.path();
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
      r.path = tr->path;
      r.planning_problem = tr->planning_problem;
      r.benchmark_id = sf.benchmark_id;
      r.noun = "solution";
    } else {
      const ResultFile rf = read_result_file(*file, limit);
      r.path = rf.path;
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
  const Checked in = checked_input(what, problem, limit);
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

}  // namespace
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

  py::class_<Scenario>(m, "Scenario", "A CommonRoad scenario (immutable from Python).")
      .def_property_readonly("benchmark_id", [](const Scenario& s) { return s.info.benchmark_id; })
      .def_property_readonly("version", [](const Scenario& s) { return s.info.version; })
      .def_property_readonly(
          "dt", [](const Scenario& s) { return s.dt; }, "time step [s]")
      .def_property_readonly("source", [](const Scenario& s) { return s.source_file; })
      .def_property_readonly("obstacles", [](const Scenario& s) { return s.obstacles.size(); })
      .def_property_readonly("lanelets", [](const Scenario& s) { return s.lanelets.size(); })
      .def_property_readonly("planning_problems",
                             [](const Scenario& s) {
                               std::vector<std::int64_t> ids;
                               for (const PlanningProblem& p : s.problems) ids.push_back(p.id);
                               return ids;
                             })
      .def_property_readonly("synthetic", [](const Scenario& s) { return is_synthetic(s); })
      .def(
          "to_xml", [](const Scenario& s) { return write_commonroad_string(s); },
          "the scenario as CommonRoad 2020a XML")
      .def(
          "write",
          [](const Scenario& s, const py::object& file) {
            const std::optional<std::string> f = as_path(file);
            if (!f) throw InputError("write: expected a file name or a path");
            write_commonroad(s, *f);
          },
          py::arg("file"), "writes the scenario as a CommonRoad 2020a file")
      .def("__repr__", &scenario_repr);

  py::class_<Result>(m, "Result", "What plan() returns: the run as `mortonplan plan --json` records it.")
      .def_property_readonly("status", [](const Result& r) { return std::string(r.solved() ? "solved" : "failed"); })
      .def_property_readonly("solved", &Result::solved)
      .def_property_readonly(
          "path", [](const Result& r) { return path_array(r.path()); }, "N x 3 array of waypoints (x, y, t)")
      .def_property_readonly(
          "length", [](const Result& r) { return length_xy(r.path()); }, "planar length [map units]")
      .def_property_readonly("length_xyt",
                             [](const Result& r) { return length_xyt(r.path(), time_weight_of(r.run.record.params)); })
      .def_property_readonly(
          "time_ms", [](const Result& r) { return r.run.result.time_ms; },
          "in-process planning time, as `plan --json` reports it [ms]")
      .def_property_readonly("iterations", [](const Result& r) { return r.run.result.iterations; })
      .def_property_readonly("tree_nodes", [](const Result& r) { return r.run.result.tree_nodes; })
      .def_property_readonly("stats", [](const Result& r) { return to_python(r.run.result.stats.to_json()); })
      .def_property_readonly("message", [](const Result& r) { return r.run.result.message; })
      .def_property_readonly("planner", [](const Result& r) { return r.run.record.planner; })
      .def_property_readonly("seed", [](const Result& r) { return r.run.record.seed; })
      .def_property_readonly("planning_problem", [](const Result& r) { return r.run.record.planning_problem; })
      .def_property_readonly(
          "constraints",
          [](const Result& r) { return to_python(constraints_to_json(r.run.record.constraints, r.run.record.dt)); })
      .def_property_readonly("params", [](const Result& r) { return to_python(params_to_json(r.run.record.params)); })
      .def(
          "to_dict", [](const Result& r) { return to_python(r.doc()); }, "the whole record as a dict")
      .def(
          "to_json", [](const Result& r) { return json_text(r.doc()); }, "the record as `plan --json` writes it")
      .def(
          "write_solution",
          [](const Result& r, const py::object& scenario, const py::object& file) {
            const Scenario& s = scenario_arg(scenario, "write_solution");
            const std::optional<std::string> f = as_path(file);
            if (!f) throw InputError("--solution: expected a file name or a path");
            if (!r.solved()) throw InputError("--solution: the run found no path, there is no solution to write");
            write_solution(s, r.run.problem_index, r.path(), *f);
          },
          py::arg("scenario"), py::arg("file"), "writes the path as a CommonRoad solution file (docs/commonroad.md)")
      .def("__repr__", [](const Result& r) {
        std::ostringstream o;
        o << "<mortonplan.Result " << r.run.record.planner << " seed " << r.run.record.seed << ": "
          << (r.solved() ? "solved" : "failed");
        if (r.solved()) o << ", " << r.path().size() << " waypoints, length " << format_shortest(length_xy(r.path()));
        o << ", " << format_shortest(r.run.result.time_ms) << " ms>";
        return o.str();
      });

  py::class_<Prepared>(m, "Prepared",
                       "What prepare() returns: a scenario with its collision world, drivable area and lane rules "
                       "built once under its constraints; plan(prepared, ...) reuses them.")
      .def_property_readonly("scenario", [](const Prepared& p) { return p.scenario_ref; })
      .def_property_readonly(
          "constraints",
          [](const Prepared& p) { return to_python(constraints_to_json(p.validator->constraints(), p.scenario->dt)); })
      .def_property_readonly(
          "collision",
          [](const Prepared& p) {
            return std::string(choice_name<CollisionBackend>(kCollisionBackendChoices, p.validator->backend()));
          })
      .def("__repr__", [](const Prepared& p) {
        const std::string rules = traffic_rules_text(p.validator->constraints());
        return "<mortonplan.Prepared " + p.scenario->info.benchmark_id + ", collision " +
               std::string(choice_name<CollisionBackend>(kCollisionBackendChoices, p.validator->backend())) +
               ", traffic rules: " + (rules.empty() ? std::string("none") : rules) + ">";
      });

  py::class_<Validation>(m, "Validation", "What validate() returns; true when the path is valid.")
      .def_readonly("valid", &Validation::valid)
      .def_readonly("reason", &Validation::reason, "why the path is invalid; empty when valid")
      .def_readonly("goal_index", &Validation::goal_index, "the goal state reached, when valid")
      .def_readonly("planning_problem", &Validation::planning_problem)
      .def_property_readonly(
          "constraints", [](const Validation& v) { return to_python(constraints_to_json(v.constraints, v.dt)); },
          "the constraints the path was judged under, as a result records them")
      .def_readonly("judged_under", &Validation::judged_under,
                    "what the path was judged under and why, as `mortonplan validate` prints it")
      .def("__bool__", [](const Validation& v) { return v.valid; })
      .def("__repr__", [](const Validation& v) {
        return v.valid ? std::string("<mortonplan.Validation valid>")
                       : "<mortonplan.Validation invalid: " + v.reason + ">";
      });

  m.def("load_scenario", &load_scenario, py::arg("source"), py::arg("max_input_bytes") = py::none(),
        "Reads a CommonRoad scenario (2020a or 2018b) from a file name, a path, or an XML string (text "
        "starting with '<'). A file or string over max_input_bytes (default 256 MiB) is refused at once.");
  m.def("planners", &planners, "The planners, each {name, description, params: [{name, kind, default, ...}]}.");
  m.def("plan", &mortonplan::python::plan, py::arg("scenario"), py::arg("planner") = "rrt", py::arg("seed") = 1,
        py::arg("planning_problem") = py::none(), py::arg("solution") = py::none(),
        "Plans a path on a Scenario, or on a Prepared one (prepare()). Keyword arguments are the CLI's planner "
        "parameters and constraint options with '_' for '-' (max_iterations=1000, time_limit=2.5, "
        "ignore_traffic_rules=True, radius=0.5); on a Prepared scenario, planner parameters only (its constraints "
        "and validator are used; `collision`, when given, must be the Prepared's). `solution` writes a CommonRoad "
        "solution file when solved. Releases the GIL while planning.");
  m.def("prepare", &prepare, py::arg("scenario"),
        "Builds a scenario's collision world, drivable area and lane rules once, for many plan() calls (a "
        "driving stack's replanning). Keyword arguments: the constraint options of plan() and `collision` "
        "(bvh, fcl or brute). Releases the GIL while building.");
  m.def("validate", &validate, py::arg("scenario"), py::arg("path"), py::arg("planning_problem") = py::none(),
        py::arg("trust_result_constraints") = false, py::arg("max_input_bytes") = py::none(),
        "Checks a path (a Result, an N x 3 array, or a file: `plan --json` output or a CommonRoad solution) "
        "against a Scenario (docs/semantics.md), with constraint options as in plan(); or on a Prepared scenario "
        "(prepare()), under its constraints and with its validator, where a result that records other "
        "constraints is an InputError and constraint options are not taken. A result is judged under the "
        "constraints it records where they ask at least as much as the scenario's defaults; a result whose "
        "constraints are weaker is an InputError unless trust_result_constraints=True.");
  m.def("generate", &generate,
        "A synthetic scenario of the paper's benchmark; keyword arguments as `mortonplan generate`'s options "
        "(map_size, time_steps, obstacles, seed, style, gap, window, exact_time_goal).");
  m.def(
      "paper_suite_configs",
      []() {
        py::list out;
        for (const SyntheticConfig& c : paper_suite_configs()) {
          py::dict d;
          d["map_size"] = c.map_size;
          d["time_steps"] = c.time_steps;
          d["obstacles"] = c.obstacles;
          out.append(std::move(d));
        }
        return out;
      },
      "The paper's 12 configurations as keyword dicts for generate().");
}
