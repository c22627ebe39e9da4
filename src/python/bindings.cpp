// The Python module's bindings (pybind11): the classes and functions of api.hpp, with their
// signatures and docstrings (docs/python.md).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <sstream>
#include <string>

#include "api.hpp"
#include "arguments.hpp"
#include "mortonplan/collision/collision_backend.hpp"
#include "mortonplan/core/choice.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/io/commonroad_solution.hpp"
#include "mortonplan/io/commonroad_writer.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "mortonplan/planner/search_params.hpp"
#include "mortonplan/service/planning_service.hpp"
#include "mortonplan/service/result_json.hpp"

namespace mortonplan::python {

/// The Scenario class.
void bind_scenario(py::module_& m) {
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
}

/// The Result class: the typed run, JSON only in to_dict() and to_json().
void bind_result(py::module_& m) {
  py::class_<Result>(m, "Result", "What plan() returns: the run as `mortonplan plan --json` records it.")
      .def_property_readonly("status", [](const Result& r) { return std::string(r.solved() ? "solved" : "failed"); })
      .def_property_readonly("solved", &Result::solved)
      .def_property_readonly(
          "path", [](const Result& r) { return path_array(r.path()); }, "N x 3 array of waypoints (x, y, t)")
      .def_property_readonly(
          "velocity",
          [](const Result& r) {
            std::vector<std::array<double, 2>> v;
            for (const Vec2& q : r.run.result.velocity) v.push_back({q.x, q.y});
            return v;
          },
          "with the point-mass vehicle: the velocity at each path state, [vx, vy] [map units per time step]; "
          "empty otherwise")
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
            write_run_solution(s, r.run.problem_index, r.run.result, r.run.record.constraints, *f);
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
}

/// The Prepared and Validation classes.
void bind_prepared_and_validation(py::module_& m) {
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
}

/// The module's functions.
void bind_functions(py::module_& m) {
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

}  // namespace mortonplan::python
