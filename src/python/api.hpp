#pragma once
// The Python module's API (src/python, not installed): the types Python sees and the functions its
// bindings (bindings.cpp) expose, implemented in module.cpp over the planning service.

#include <pybind11/pybind11.h>

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "mortonplan/collision/motion_validator.hpp"
#include "mortonplan/core/scenario.hpp"
#include "mortonplan/service/planning_service.hpp"

namespace mortonplan::python {

namespace py = pybind11;

/// The result of plan(): the service's typed run (result and record); JSON only for to_dict() and
/// to_json(), as `plan --json` writes it.
struct Result {
  PlanningRun run;

  bool solved() const { return run.solved(); }
  const Path& path() const { return run.result.path; }
  nlohmann::json doc() const { return run_to_json(run.result, run.record); }
};

/// What prepare() returns: a scenario's validator (its collision world, drivable area, lane rules
/// and stop lines) built once under its constraints, for many plan() calls (PlanRequest::validator).
struct Prepared {
  py::object scenario_ref;  ///< the Python Scenario, kept alive while the validator refers to it
  const Scenario* scenario = nullptr;
  std::unique_ptr<const MotionValidator> validator;
};

/// What validate() returns.
struct Validation {
  bool valid = false;
  std::string reason;
  std::optional<std::size_t> goal_index;
  std::int64_t planning_problem = 0;
  Constraints constraints;   ///< what the path was judged under
  double dt = 0.0;           ///< the scenario's, for constraints' units
  std::string judged_under;  ///< "the result's: radius 0, ..." (validate's output line)
};

/// load_scenario(path_or_xml, max_input_bytes=None).
Scenario load_scenario(const py::handle& source, const py::handle& max_input_bytes);
Prepared prepare(const py::object& scenario_obj, const py::kwargs& kwargs);
Result plan(const py::object& scenario, const py::object& planner, const py::object& seed_arg,
            const py::object& planning_problem, const py::object& solution, const py::kwargs& kwargs);
Validation validate(const py::object& scenario, const py::handle& what, const py::object& planning_problem,
                    const py::object& trust, const py::object& max_input_bytes, const py::kwargs& kwargs);
py::list planners();
Scenario generate(const py::args& args, const py::kwargs& kwargs);
std::string scenario_repr(const Scenario& s);

/// The classes and functions, bound into the module `m` (bindings.cpp).
void bind_scenario(py::module_& m);
void bind_result(py::module_& m);
void bind_prepared_and_validation(py::module_& m);
void bind_functions(py::module_& m);

}  // namespace mortonplan::python
