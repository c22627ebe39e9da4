#pragma once
// String helpers shared by every area (standard library only): trimming, splitting, joining,
// one-line messages and number text. Pure functions, thread-safe. Character sets are passed
// explicitly because the call sites differ on what counts as white space; the common sets are
// named below.

#include <cstdint>
#include <functional>
#include <optional>
#include <ranges>
#include <string>
#include <string_view>
#include <vector>

namespace mortonplan {

/// Space and tab (POSIX [:blank:]): what flag values and spec parts are trimmed of.
inline constexpr std::string_view kBlank = " \t";
/// XML white space (space, tab, line feed, carriage return): what number text in XML is trimmed of.
inline constexpr std::string_view kXmlWhitespace = " \t\n\r";

/// `text` without the leading and trailing characters that are in `chars`.
std::string_view trim(std::string_view text, std::string_view chars);
/// `text` without the trailing characters that are in `chars`.
std::string_view trim_right(std::string_view text, std::string_view chars);
/// True when every character of `text` is in `chars` (also for "").
bool is_blank(std::string_view text, std::string_view chars);

/// The parts of `text` between the separators, empty parts kept: "a,,b" -> {"a", "", "b"},
/// "" -> {""}. The views point into `text`.
std::vector<std::string_view> split(std::string_view text, char separator);
/// The non-empty runs of characters not in `separators`: " a, b,," with " ," -> {"a", "b"}.
std::vector<std::string_view> split_tokens(std::string_view text, std::string_view separators);

/// The items (each projected to something a std::string can be appended with: a string, a view,
/// a character pointer) joined by `separator`: join(names, ", ") -> "a, b, c"; "" when empty.
template <std::ranges::input_range R, class Proj = std::identity>
std::string join(R&& items, std::string_view separator, Proj proj = {}) {
  std::string out;
  bool first = true;
  for (auto&& item : items) {
    if (!first) out += separator;
    first = false;
    out += std::invoke(proj, item);
  }
  return out;
}

/// `text` with every line feed and carriage return replaced by a space (errors are one line).
std::string one_line(std::string text);

/// `text` without one leading '+' when a character other than a sign follows it ("+1" -> "1";
/// "+", "+-1" and "++1" stay as they are, for the number parser to reject).
std::string_view strip_leading_plus(std::string_view text);
/// A whole string of decimal digits (no sign, no white space) as an unsigned 64-bit integer;
/// nullopt when empty, on any other character, or when the value exceeds 2^64 - 1.
std::optional<std::uint64_t> parse_unsigned(std::string_view text);

/// Why number text was refused (None: it was not).
enum class NumberFault {
  None,
  Syntax,      ///< not a number at all (empty, junk, a trailing character)
  NotFinite,   ///< "inf", "nan" and their variants
  OutOfRange,  ///< an integer beyond long long, or a decimal whose magnitude exceeds the largest double
  Underflow,   ///< a nonzero decimal whose magnitude is below the smallest subnormal double (it would round to 0)
};
template <class T>
struct ParsedNumber {
  T value{};  ///< meaningful only when fault == None
  NumberFault fault = NumberFault::None;
  explicit operator bool() const { return fault == NumberFault::None; }
};
/// The whole text as a finite double (std::from_chars, general format; one leading '+' allowed, no
/// white space). Subnormal results are accepted; 0e-999 is 0, 1e-400 is an Underflow.
ParsedNumber<double> parse_double(std::string_view text);
/// The whole text as a base-10 long long (one leading '+' allowed, no white space).
ParsedNumber<long long> parse_int64(std::string_view text);
/// For OutOfRange and Underflow: why the number was refused, `shown` being the text as the caller
/// quotes it, e.g. "'1e400' is out of range (a double's magnitude is at most 1.79769e+308)". Syntax
/// and NotFinite are worded by the caller, which knows what it expected; for them this returns "".
std::string number_range_reason(NumberFault fault, std::string_view shown, bool integer);

/// printf's "%.<significant>g": the default of std::ostream (6 significant digits) and of the
/// error messages; 17 digits read back as the same double.
std::string format_general(double v, int significant = 6);
/// printf's "%.<decimals>f" (no special text for NaN or infinity: callers choose their own).
std::string format_fixed(double v, int decimals);
/// The shortest text that reads back as exactly v (std::to_chars): "1", "0.05", "1e-06".
std::string format_shortest(double v);

}  // namespace mortonplan
