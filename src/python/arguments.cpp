// The Python module's argument handling (arguments.hpp).
#include "arguments.hpp"

#include <cmath>
#include <limits>

#include "mortonplan/core/error.hpp"
#include "mortonplan/core/params.hpp"
#include "mortonplan/core/text.hpp"

namespace mortonplan::python {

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
std::optional<std::string> as_path(const py::handle& h, const std::string& what) {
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

}  // namespace mortonplan::python
