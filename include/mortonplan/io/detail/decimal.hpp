#pragma once
// Number text for CommonRoad files (internal to the io area). xs:decimal forbids exponent
// notation, so the writer prints the shortest fixed-notation text that reads back as the same
// double; the reader is lenient and also accepts exponents. Thread-safe (pure functions).

#include <string>
#include <string_view>

#include "mortonplan/core/text.hpp"

namespace mortonplan::detail {

/// Shortest fixed-notation decimal (no exponent) that parses back to exactly `v`; "-0" for -0.0.
/// Precondition: v is finite (asserted).
std::string format_decimal(double v);
/// Appends format_decimal(v) to out.
void append_decimal(std::string& out, double v);
/// For error messages: format_decimal(v), or "a non-finite value" for an infinity or a NaN.
std::string shown_decimal(double v);

/// Parses a whole string (surrounding XML whitespace and one leading '+' allowed) as a finite
/// double (core's parse_double); "inf", "nan" and anything not starting like a decimal are Syntax.
ParsedNumber<double> parse_decimal(std::string_view text);
/// Parses a whole string as a base-10 integer (surrounding XML whitespace and '+' allowed).
ParsedNumber<long long> parse_integer_text(std::string_view text);

}  // namespace mortonplan::detail
