#include "mortonplan/core/text.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <system_error>

namespace mortonplan {

std::string_view trim(std::string_view text, std::string_view chars) {
  const std::size_t b = text.find_first_not_of(chars);
  if (b == std::string_view::npos) return text.substr(text.size());
  const std::size_t e = text.find_last_not_of(chars);
  return text.substr(b, e - b + 1);
}

std::string_view trim_right(std::string_view text, std::string_view chars) {
  const std::size_t e = text.find_last_not_of(chars);
  return text.substr(0, e == std::string_view::npos ? 0 : e + 1);
}

bool is_blank(std::string_view text, std::string_view chars) {
  return text.find_first_not_of(chars) == std::string_view::npos;
}

std::vector<std::string_view> split(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t at = text.find(separator, start);
    parts.push_back(text.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start));
    if (at == std::string_view::npos) return parts;
    start = at + 1;
  }
}

std::vector<std::string_view> split_tokens(std::string_view text, std::string_view separators) {
  std::vector<std::string_view> tokens;
  while (true) {
    const std::size_t b = text.find_first_not_of(separators);
    if (b == std::string_view::npos) return tokens;
    text.remove_prefix(b);
    const std::size_t e = std::min(text.find_first_of(separators), text.size());
    tokens.push_back(text.substr(0, e));
    text.remove_prefix(e);
  }
}

std::string one_line(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return text;
}

std::string_view strip_leading_plus(std::string_view text) {
  if (text.size() > 1 && text.front() == '+' && text[1] != '-' && text[1] != '+') text.remove_prefix(1);
  return text;
}

std::optional<std::uint64_t> parse_unsigned(std::string_view text) {
  if (text.empty() || text.front() < '0' || text.front() > '9') return std::nullopt;  // from_chars takes no sign
  std::uint64_t v = 0;
  const auto res = std::from_chars(text.data(), text.data() + text.size(), v, 10);
  if (res.ec != std::errc() || res.ptr != text.data() + text.size()) return std::nullopt;
  return v;
}

ParsedNumber<double> parse_double(std::string_view text) {
  text = strip_leading_plus(text);
  double v = 0.0;
  const auto res = std::from_chars(text.data(), text.data() + text.size(), v, std::chars_format::general);
  if (text.empty() || res.ptr != text.data() + text.size()) return {0.0, NumberFault::Syntax};
  if (res.ec == std::errc::result_out_of_range) {
    // from_chars leaves v untouched and does not say which way the range was left; strtod (in the C
    // locale this program never changes) rounds to 0 on underflow and to HUGE_VAL on overflow.
    const std::string copy(text);
    const double r = std::strtod(copy.c_str(), nullptr);
    return {0.0, std::abs(r) < 1.0 ? NumberFault::Underflow : NumberFault::OutOfRange};
  }
  if (res.ec != std::errc()) return {0.0, NumberFault::Syntax};
  if (!std::isfinite(v)) return {0.0, NumberFault::NotFinite};
  return {v, NumberFault::None};
}

ParsedNumber<long long> parse_int64(std::string_view text) {
  text = strip_leading_plus(text);
  long long v = 0;
  const auto res = std::from_chars(text.data(), text.data() + text.size(), v, 10);
  if (text.empty() || res.ptr != text.data() + text.size()) return {0, NumberFault::Syntax};
  if (res.ec == std::errc::result_out_of_range) return {0, NumberFault::OutOfRange};
  if (res.ec != std::errc()) return {0, NumberFault::Syntax};
  return {v, NumberFault::None};
}

std::string number_range_reason(NumberFault fault, std::string_view shown, bool integer) {
  const std::string quoted(shown);
  switch (fault) {
    case NumberFault::OutOfRange:
      if (integer)
        return quoted + " is out of range (an integer here lies in [" +
               std::to_string(std::numeric_limits<long long>::min()) + ", " +
               std::to_string(std::numeric_limits<long long>::max()) + "])";
      return quoted + " is out of range (a double's magnitude is at most " +
             format_general(std::numeric_limits<double>::max()) + ")";
    case NumberFault::Underflow:
      return quoted + " underflows (a nonzero double's magnitude is at least " +
             format_general(std::numeric_limits<double>::denorm_min(), 2) + "; write 0 if 0 is meant)";
    default:
      return "";
  }
}

std::string format_general(double v, int significant) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", significant, v);
  return buf;
}

std::string format_fixed(double v, int decimals) {
  // Fixed notation of a double needs at most ~330 characters (1e308) plus the decimals.
  std::string buf(400 + static_cast<std::size_t>(decimals > 0 ? decimals : 0), '\0');
  const int n = std::snprintf(buf.data(), buf.size(), "%.*f", decimals, v);
  buf.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
  return buf;
}

std::string format_shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace mortonplan
