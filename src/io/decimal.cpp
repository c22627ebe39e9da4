#include "mortonplan/io/detail/decimal.hpp"

#include <array>
#include <cassert>
#include <charconv>
#include <cmath>
#include <system_error>

#include "mortonplan/core/text.hpp"

namespace mortonplan::detail {

void append_decimal(std::string& out, double v) {
  assert(std::isfinite(v));
  // Fixed notation of a double needs at most ~330 characters (1e308 or 5e-324).
  std::array<char, 400> buf;
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v, std::chars_format::fixed);
  assert(res.ec == std::errc());
  out.append(buf.data(), res.ptr);
}

std::string format_decimal(double v) {
  std::string s;
  append_decimal(s, v);
  return s;
}

std::string shown_decimal(double v) { return std::isfinite(v) ? format_decimal(v) : std::string("a non-finite value"); }

ParsedNumber<double> parse_decimal(std::string_view text) {
  text = trim(text, kXmlWhitespace);
  if (text.empty()) return {0.0, NumberFault::Syntax};
  // from_chars accepts "inf"/"nan"; anything that does not start like a decimal is not one.
  const char c0 = (text.front() == '-' || text.front() == '+') && text.size() > 1 ? text[1] : text.front();
  if (!((c0 >= '0' && c0 <= '9') || c0 == '.')) return {0.0, NumberFault::Syntax};
  return parse_double(text);
}

ParsedNumber<long long> parse_integer_text(std::string_view text) { return parse_int64(trim(text, kXmlWhitespace)); }

}  // namespace mortonplan::detail
