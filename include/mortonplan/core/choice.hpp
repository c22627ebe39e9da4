#pragma once
// Name tables of enumerations that users choose by name (a planner's `store`, `verify`, a store's
// replacement policy, ...): the text is parsed into the enum once, where a configuration is read,
// and the enum is what the code compares. The table is declared next to its enum:
//
//   enum class Verify { Goal, Extend };
//   inline constexpr std::array<Choice<Verify>, 2> kVerifyChoices{{{"goal", Verify::Goal}, {"extend",
//   Verify::Extend}}};
//
// Pure functions, thread-safe.

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mortonplan/core/error.hpp"

namespace mortonplan {

template <class E>
struct Choice {
  std::string_view name;  ///< what the user types
  E value;
};

/// "a|b|c": the names in table order.
template <class E>
std::string choice_list(std::span<const Choice<E>> table, std::string_view separator = "|") {
  std::string out;
  for (const Choice<E>& c : table) out += (out.empty() ? "" : std::string(separator)) + std::string(c.name);
  return out;
}

/// The names in table order.
template <class E>
std::vector<std::string> choice_names(std::span<const Choice<E>> table) {
  std::vector<std::string> out;
  for (const Choice<E>& c : table) out.emplace_back(c.name);
  return out;
}

/// The value named `text`, or nullopt (for a reader that words its own error).
template <class E>
std::optional<E> find_choice(std::span<const Choice<E>> table, std::string_view text) {
  for (const Choice<E>& c : table)
    if (c.name == text) return c.value;
  return std::nullopt;
}

/// The value named `text`. Throws InputError "<what>: expected one of a|b|c, got 'x'" otherwise.
template <class E>
E parse_choice(std::span<const Choice<E>> table, std::string_view text, std::string_view what) {
  if (const std::optional<E> v = find_choice(table, text)) return *v;
  throw InputError(std::string(what) + ": expected one of " + choice_list(table) + ", got '" + std::string(text) + "'");
}

/// The name of `value`; "unknown" for a value outside the table (only a cast can make one).
template <class E>
std::string_view choice_name(std::span<const Choice<E>> table, E value) {
  for (const Choice<E>& c : table)
    if (c.value == value) return c.name;
  return "unknown";
}

// The same for a table constant (std::array), which does not deduce as a span.
template <class E, std::size_t N>
std::string choice_list(const std::array<Choice<E>, N>& table, std::string_view separator = "|") {
  return choice_list(std::span<const Choice<E>>(table), separator);
}
template <class E, std::size_t N>
std::optional<E> find_choice(const std::array<Choice<E>, N>& table, std::string_view text) {
  return find_choice(std::span<const Choice<E>>(table), text);
}
template <class E, std::size_t N>
E parse_choice(const std::array<Choice<E>, N>& table, std::string_view text, std::string_view what) {
  return parse_choice(std::span<const Choice<E>>(table), text, what);
}
template <class E, std::size_t N>
std::string_view choice_name(const std::array<Choice<E>, N>& table, E value) {
  return choice_name(std::span<const Choice<E>>(table), value);
}

}  // namespace mortonplan
