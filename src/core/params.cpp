#include "mortonplan/core/params.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"

namespace mortonplan {

double parse_finite_double(std::string_view text, std::string_view what) {
  const ParsedNumber<double> v = parse_double(text);
  switch (v.fault) {
    case NumberFault::None:
      return v.value;
    case NumberFault::NotFinite:
      throw InputError(std::string(what) + ": expected a finite number, got '" + std::string(text) + "'");
    case NumberFault::Syntax:
      throw InputError(std::string(what) + ": expected a number, got '" + std::string(text) + "'");
    default:
      throw InputError(std::string(what) + ": " + number_range_reason(v.fault, "'" + std::string(text) + "'", false));
  }
}

long long parse_integer(std::string_view text, std::string_view what) {
  const ParsedNumber<long long> v = parse_int64(text);
  if (v) return v.value;
  if (v.fault == NumberFault::OutOfRange)
    throw InputError(std::string(what) + ": " + number_range_reason(v.fault, "'" + std::string(text) + "'", true));
  throw InputError(std::string(what) + ": expected an integer, got '" + std::string(text) + "'");
}

namespace {
[[noreturn]] void throw_out_of_range(std::string_view text, std::string_view what, const std::string& min,
                                     const std::string& max) {
  throw InputError(std::string(what) + ": " + std::string(text) + " is out of range [" + min + ", " + max + "]");
}
}  // namespace

double parse_real_in(std::string_view text, std::string_view what, double min, double max) {
  const NumberFault fault = parse_double(text).fault;
  if (fault == NumberFault::OutOfRange) throw_out_of_range(text, what, format_general(min), format_general(max));
  const double v = parse_finite_double(text, what);
  if (v < min || v > max) throw_out_of_range(text, what, format_general(min), format_general(max));
  return v;
}

long long parse_integer_in(std::string_view text, std::string_view what, long long min, long long max) {
  const NumberFault fault = parse_int64(text).fault;
  if (fault == NumberFault::OutOfRange) throw_out_of_range(text, what, std::to_string(min), std::to_string(max));
  const long long v = parse_integer(text, what);
  if (v < min || v > max) throw_out_of_range(text, what, std::to_string(min), std::to_string(max));
  return v;
}

ParamSet::ParamSet(std::vector<ParamSpec> specs) { merge(specs); }

void ParamSet::merge(const std::vector<ParamSpec>& more) {
  for (const ParamSpec& s : more) {
    if (has(s.name)) continue;
    specs_.push_back(s);
    values_[s.name] = s.default_value;
  }
}

bool ParamSet::has(std::string_view name) const { return values_.find(name) != values_.end(); }

const ParamSpec& ParamSet::spec(std::string_view name) const {
  auto it = std::find_if(specs_.begin(), specs_.end(), [&](const ParamSpec& s) { return s.name == name; });
  if (it == specs_.end()) {
    const std::string known = join(specs_, ", ", &ParamSpec::name);
    throw InputError("--" + std::string(name) + ": unknown parameter (known: " + known + ")");
  }
  return *it;
}

void ParamSet::set(std::string_view name, std::string_view value) {
  const ParamSpec& s = spec(name);
  const std::string flag = "--" + s.name;
  std::string text(value);
  switch (s.kind) {
    case ParamKind::Real:
      parse_real_in(value, flag, s.min, s.max);
      break;
    case ParamKind::Integer: {
      const NumberFault fault = parse_int64(value).fault;
      const long long v = fault == NumberFault::OutOfRange ? 0 : parse_integer(value, flag);
      if (fault == NumberFault::OutOfRange || double(v) < s.min || double(v) > s.max)
        throw_out_of_range(text, flag, format_general(s.min), format_general(s.max));
      break;
    }
    case ParamKind::Bool:
      if (text == "1" || text == "true" || text == "on")
        text = "true";
      else if (text == "0" || text == "false" || text == "off")
        text = "false";
      else
        throw InputError(flag + ": expected true or false, got '" + text + "'");
      break;
    case ParamKind::Choice:
      if (std::find(s.choices.begin(), s.choices.end(), text) == s.choices.end()) {
        const std::string known = join(s.choices, "|");
        throw InputError(flag + ": expected one of " + known + ", got '" + text + "'");
      }
      break;
  }
  values_.find(name)->second = text;
}

double ParamSet::real(std::string_view name) const {
  const ParamSpec& s = spec(name);
  return parse_finite_double(values_.find(name)->second, "--" + s.name);
}

long long ParamSet::integer(std::string_view name) const {
  const ParamSpec& s = spec(name);
  return parse_integer(values_.find(name)->second, "--" + s.name);
}

bool ParamSet::boolean(std::string_view name) const {
  spec(name);
  return values_.find(name)->second == "true";
}

const std::string& ParamSet::text(std::string_view name) const {
  spec(name);
  return values_.find(name)->second;
}

}  // namespace mortonplan
