#pragma once
// Parameters registered by name with a type and a range, so that the CLI, `bench` and the
// planner factories set them the same way. Not thread-safe for writes; const reads are.

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace mortonplan {

enum class ParamKind { Real, Integer, Bool, Choice };

struct ParamSpec {
  std::string name;         ///< e.g. "step"; the CLI flag is "--" + name
  std::string description;  ///< one line, with the unit
  ParamKind kind = ParamKind::Real;
  std::string default_value;
  double min = 0.0;  ///< inclusive (Real, Integer)
  double max = 0.0;  ///< inclusive (Real, Integer)
  std::vector<std::string> choices;  ///< Choice only
};

/// Values for a list of specs. Every value is validated on set(); unknown names are rejected.
class ParamSet {
 public:
  ParamSet() = default;
  explicit ParamSet(std::vector<ParamSpec> specs);

  /// Sets a value from text. Throws InputError "--name: <why>" on an unknown name, a value that
  /// does not parse completely, NaN/inf, or a value out of range / not among the choices.
  void set(std::string_view name, std::string_view value);
  bool has(std::string_view name) const;
  double real(std::string_view name) const;
  long long integer(std::string_view name) const;
  bool boolean(std::string_view name) const;
  const std::string& text(std::string_view name) const;

  const std::vector<ParamSpec>& specs() const { return specs_; }
  /// Adds specs not yet present (same-name specs keep the first definition).
  void merge(const std::vector<ParamSpec>& more);
  /// name -> current value text, for results and logs.
  const std::map<std::string, std::string, std::less<>>& values() const { return values_; }

 private:
  const ParamSpec& spec(std::string_view name) const;
  std::vector<ParamSpec> specs_;
  std::map<std::string, std::string, std::less<>> values_;
};

/// Strict number parsing for config boundaries: whole string, finite. Throws InputError with `what`.
double parse_finite_double(std::string_view text, std::string_view what);
long long parse_integer(std::string_view text, std::string_view what);

}  // namespace mortonplan
