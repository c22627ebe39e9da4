#include "mortonplan/core/params.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"

namespace mortonplan {

double parse_finite_double(std::string_view text, std::string_view what) {
  double v = 0.0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (!text.empty() && *first == '+') ++first;
  auto [ptr, ec] = std::from_chars(first, last, v);
  if (text.empty() || ec != std::errc() || ptr != last)
    throw InputError(std::string(what) + ": expected a number, got '" + std::string(text) + "'");
  if (!std::isfinite(v))
    throw InputError(std::string(what) + ": expected a finite number, got '" + std::string(text) + "'");
  return v;
}

long long parse_integer(std::string_view text, std::string_view what) {
  long long v = 0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (!text.empty() && *first == '+') ++first;
  auto [ptr, ec] = std::from_chars(first, last, v);
  if (text.empty() || ec != std::errc() || ptr != last)
    throw InputError(std::string(what) + ": expected an integer, got '" + std::string(text) + "'");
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
    case ParamKind::Real: {
      const double v = parse_finite_double(value, flag);
      if (v < s.min || v > s.max)
        throw InputError(flag + ": " + text + " is out of range [" + format_general(s.min) + ", " +
                         format_general(s.max) + "]");
      break;
    }
    case ParamKind::Integer: {
      const long long v = parse_integer(value, flag);
      if (double(v) < s.min || double(v) > s.max)
        throw InputError(flag + ": " + text + " is out of range [" + format_general(s.min) + ", " +
                         format_general(s.max) + "]");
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
