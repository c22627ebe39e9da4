#pragma once
// Parameters registered by name with a type and a range, so that the CLI, `bench` and the
// planner factories set them the same way:
//  - ParamSpec describes one parameter (name, kind, range or choices, default, help);
//  - ParamSet holds the values of a list of specs as validated text (what the CLI and the result
//    JSON see);
//  - ParamTable<T> binds each parameter to a member of a configuration struct T, declared once:
//    name, range, help, and the default taken from the member's initialiser in T{}. It gives the
//    specs and reads a ParamSet into a T, choices parsed into their enums there (core/choice.hpp).
// Not thread-safe for writes; const reads are.

#include <array>
#include <concepts>
#include <cstddef>
#include <functional>
#include <limits>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "mortonplan/core/choice.hpp"
#include "mortonplan/core/text.hpp"

namespace mortonplan {

enum class ParamKind { Real, Integer, Bool, Choice };

struct ParamSpec {
  std::string name;         ///< e.g. "step"; the CLI flag is "--" + name
  std::string description;  ///< one line, with the unit
  ParamKind kind = ParamKind::Real;
  std::string default_value;
  double min = 0.0;                  ///< inclusive (Real, Integer)
  double max = 0.0;                  ///< inclusive (Real, Integer)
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

/// Strict number parsing for config boundaries: whole string, finite. Throws InputError with `what`,
/// worded by NumberFault (core/text.hpp): not a number, not finite, beyond the type, underflowing.
double parse_finite_double(std::string_view text, std::string_view what);
long long parse_integer(std::string_view text, std::string_view what);
/// The same, and inside [min, max]: "WHAT: TEXT is out of range [min, max]", also when the text is a
/// number beyond what the type holds (a value past the range is past it however large it is).
double parse_real_in(std::string_view text, std::string_view what, double min, double max);
long long parse_integer_in(std::string_view text, std::string_view what, long long min, long long max);

template <class T>
class ParamTable {
 public:
  /// A real parameter in [min, max] bound to `member`.
  ParamTable& real(std::string name, double T::*member, double min, double max, std::string help) {
    add(
        {std::move(name), std::move(help), ParamKind::Real, "", min, max, {}},
        [member](const ParamSet& p, const std::string& n, T& out) { out.*member = p.real(n); },
        [member](const T& t) { return format_shortest(t.*member); });
    return *this;
  }

  /// An integer parameter in [min, max] bound to `member` of any integral type that holds the range.
  template <std::integral I>
  ParamTable& integer(std::string name, I T::*member, long long min, long long max, std::string help) {
    check_integer_range<I>(name, min, max);
    add(
        {std::move(name), std::move(help), ParamKind::Integer, "", double(min), double(max), {}},
        [member](const ParamSet& p, const std::string& n, T& out) { out.*member = static_cast<I>(p.integer(n)); },
        [member](const T& t) { return std::to_string(t.*member); });
    return *this;
  }

  ParamTable& boolean(std::string name, bool T::*member, std::string help) {
    add(
        {std::move(name), std::move(help), ParamKind::Bool, "", 0, 0, {}},
        [member](const ParamSet& p, const std::string& n, T& out) { out.*member = p.boolean(n); },
        [member](const T& t) { return std::string(t.*member ? "true" : "false"); });
    return *this;
  }

  /// A choice among the names of `table` (a constant next to the enum, so it outlives every
  /// ParamTable), parsed into the enum when read.
  template <class E, std::size_t N>
  ParamTable& choice(std::string name, E T::*member, const std::array<Choice<E>, N>& table, std::string help) {
    const std::span<const Choice<E>> names(table);
    add(
        {std::move(name), std::move(help), ParamKind::Choice, "", 0, 0, choice_names(names)},
        [member, names](const ParamSet& p, const std::string& n, T& out) {
          out.*member = parse_choice(names, p.text(n), "--" + n);
        },
        [member, names](const T& t) { return std::string(choice_name(names, t.*member)); });
    return *this;
  }

  /// Every parameter of `table`, bound to the struct `member` of T; the defaults are those of T{}'s
  /// member (T's initialiser of the member wins over S{}).
  template <class S>
  ParamTable& nested(S T::*member, const ParamTable<S>& table) {
    for (std::size_t i = 0; i < table.bindings_.size(); ++i) {
      const typename ParamTable<S>::Binding& b = table.bindings_[i];
      add(
          b.spec, [member, read = b.read](const ParamSet& p, const std::string& n, T& out) { read(p, n, out.*member); },
          [member, text = b.default_text](const T& t) { return text(t.*member); });
    }
    return *this;
  }

  /// The specs in declaration order, each default the member's value in T{}.
  std::vector<ParamSpec> specs() const {
    std::vector<ParamSpec> out;
    for (const Binding& b : bindings_) out.push_back(b.spec);
    return out;
  }

  /// T{} with every bound member read from `params`, which must hold each name (a ParamSet made from
  /// specs(), or more). Throws InputError (from ParamSet) for a missing name.
  T read(const ParamSet& params) const {
    T out{};
    for (const Binding& b : bindings_) b.read(params, b.spec.name, out);
    return out;
  }

 private:
  template <class>
  friend class ParamTable;

  struct Binding {
    ParamSpec spec;
    std::function<void(const ParamSet&, const std::string&, T&)> read;
    std::function<std::string(const T&)> default_text;
  };

  void add(ParamSpec spec, decltype(Binding::read) read, decltype(Binding::default_text) default_text) {
    for (const Binding& b : bindings_)
      if (b.spec.name == spec.name) throw std::logic_error("parameter '" + spec.name + "' declared twice");
    spec.default_value = default_text(T{});
    bindings_.push_back({std::move(spec), std::move(read), std::move(default_text)});
  }

  template <class I>
  static void check_integer_range(const std::string& name, long long min, long long max) {
    using L = std::numeric_limits<I>;
    const bool low_ok = L::is_signed ? min >= static_cast<long long>(L::min()) : min >= 0;
    const bool high_ok = static_cast<unsigned long long>(max) <= static_cast<unsigned long long>(L::max());
    if (!(min <= max && low_ok && (max < 0 || high_ok)))
      throw std::logic_error("parameter '" + name + "': range does not fit the member's type");
  }

  std::vector<Binding> bindings_;
};

}  // namespace mortonplan
