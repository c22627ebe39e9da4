#pragma once
// The Python module's argument handling (src/python, not installed): Python values turned into what
// the library takes, with the CLI's one-line messages, and back (to_python, path_array).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mortonplan/core/scenario.hpp"
#include "mortonplan/core/state.hpp"
#include "mortonplan/service/constraint_options.hpp"
#include "mortonplan/service/run_config.hpp"

namespace mortonplan::python {

namespace py = pybind11;

/// nlohmann JSON -> Python (dict, list, int, float, str, bool, None).
py::object to_python(const nlohmann::json& j);

/// The Python type name of an argument, for messages.
std::string type_name(const py::handle& h);

/// A Python str as UTF-8. A str that is not Unicode text (it holds a lone surrogate, which UTF-8
/// cannot encode) is an InputError naming `what`, where pybind11's cast says only "Unable to cast".
std::string utf8(const py::handle& s, const std::string& what);

/// A keyword argument's value as the text a CLI flag would carry: bool -> "true"/"false", int ->
/// decimal, float -> Python's repr (shortest round trip), str as is. `flag` is "--name" for messages.
std::string option_text(const py::handle& value, const std::string& flag);

/// A keyword name as a flag name: max_iterations -> max-iterations.
std::string flag_name(std::string name);

/// A path argument: str, bytes or os.PathLike, as the file system's bytes (os.fsencode: a str's
/// undecodable bytes, held as surrogates, are those bytes again). nullopt for another type; a str that
/// no file name can be (a lone surrogate fsencode cannot map) is an InputError naming `what`.
std::optional<std::string> as_path(const py::handle& h, const std::string& what = "path");

/// Arguments of the wrong Python type raise a one-line TypeError naming the function and the argument
/// (pybind11's own overload error lists every signature over several lines).
[[noreturn]] void wrong_type(const std::string& function, const std::string& argument, const std::string& expected,
                             const py::handle& got);

const Scenario& scenario_arg(const py::handle& h, const std::string& function);

std::string string_arg(const py::handle& h, const std::string& function, const std::string& argument);

/// max_input_bytes: None (the default limit) or an int in [1, 2^40], as --max-input-bytes.
std::uint64_t input_limit_arg(const py::handle& h, const std::string& function);

/// planning_problem: None or an int (a planning problem's id).
std::optional<std::int64_t> problem_arg(const py::handle& h, const std::string& function);

py::array_t<double> path_array(const Path& path);

/// An N x 3 array-like of finite numbers -> Path. Throws InputError "path: ...".
Path path_from_array(const py::handle& h);

/// Splits keyword arguments into constraint options and planner parameter overrides (by flag name).
/// Returns the flag names of the constraint options given.
std::vector<std::string> split_options(const py::kwargs& kwargs, ConstraintOptions& constraints,
                                       ParamOverrides* params);

}  // namespace mortonplan::python
