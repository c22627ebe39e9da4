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

std::optional<double> parse_decimal(std::string_view text) {
  text = strip_leading_plus(trim(text, kXmlWhitespace));
  if (text.empty()) return std::nullopt;
  // from_chars accepts "inf"/"nan"; reject anything that is not a digit, sign or point first.
  const char c0 = text.front() == '-' && text.size() > 1 ? text[1] : text.front();
  if (!((c0 >= '0' && c0 <= '9') || c0 == '.')) return std::nullopt;
  double v = 0.0;
  const auto res = std::from_chars(text.data(), text.data() + text.size(), v, std::chars_format::general);
  if (res.ec != std::errc() || res.ptr != text.data() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<long long> parse_integer_text(std::string_view text) {
  text = strip_leading_plus(trim(text, kXmlWhitespace));
  if (text.empty()) return std::nullopt;
  long long v = 0;
  const auto res = std::from_chars(text.data(), text.data() + text.size(), v, 10);
  if (res.ec != std::errc() || res.ptr != text.data() + text.size()) return std::nullopt;
  return v;
}

}  // namespace mortonplan::detail
