#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "mortonplan/core/text.hpp"

namespace mortonplan {
namespace {

using Views = std::vector<std::string_view>;

TEST(Text, TrimTakesTheCharacterSet) {
  EXPECT_EQ(trim("  a b\t ", kBlank), "a b");
  EXPECT_EQ(trim("\r\n a \n", kBlank), "\r\n a \n");  // kBlank is space and tab only
  EXPECT_EQ(trim("\r\n a \n", kXmlWhitespace), "a");
  EXPECT_EQ(trim(" \t ", kBlank), "");
  EXPECT_EQ(trim("", kBlank), "");
  EXPECT_EQ(trim_right("  a  ", " "), "  a");
  EXPECT_EQ(trim_right("   ", " "), "");
  EXPECT_TRUE(is_blank(" \t", kBlank));
  EXPECT_TRUE(is_blank("", kBlank));
  EXPECT_FALSE(is_blank(" \r", kBlank));
  EXPECT_TRUE(is_blank(" \r", " \t\r"));
}

TEST(Text, SplitKeepsEmptyParts) {
  EXPECT_EQ(split("a,,b", ','), (Views{"a", "", "b"}));
  EXPECT_EQ(split("", ','), (Views{""}));
  EXPECT_EQ(split(",", ','), (Views{"", ""}));
  EXPECT_EQ(split("abc", ','), (Views{"abc"}));
  EXPECT_EQ(split_tokens(" a, b,,\tc ", " ,\t"), (Views{"a", "b", "c"}));
  EXPECT_TRUE(split_tokens(" ,, ", " ,").empty());
  EXPECT_TRUE(split_tokens("", " ,").empty());
}

struct Item {
  std::string name;
  int id;
};

TEST(Text, JoinWithProjection) {
  const std::vector<std::string> names{"a", "b", "c"};
  EXPECT_EQ(join(names, ", "), "a, b, c");
  EXPECT_EQ(join(std::vector<std::string>{}, ", "), "");
  EXPECT_EQ(join(std::vector<std::string>{"x"}, "|"), "x");
  const std::vector<Item> items{{"p", 1}, {"q", 22}};
  EXPECT_EQ(join(items, ", ", &Item::name), "p, q");
  EXPECT_EQ(join(items, "/", [](const Item& i) { return std::to_string(i.id); }), "1/22");
}

TEST(Text, OneLine) {
  EXPECT_EQ(one_line("a\nb\r\nc"), "a b  c");
  EXPECT_EQ(one_line("plain"), "plain");
}

TEST(Text, LeadingPlus) {
  EXPECT_EQ(strip_leading_plus("+1.5"), "1.5");
  EXPECT_EQ(strip_leading_plus("+"), "+");
  EXPECT_EQ(strip_leading_plus("+-1"), "+-1");
  EXPECT_EQ(strip_leading_plus("++1"), "++1");
  EXPECT_EQ(strip_leading_plus("-1"), "-1");
}

TEST(Text, ParseUnsignedIsDigitsOnly) {
  EXPECT_EQ(parse_unsigned("0"), 0u);
  EXPECT_EQ(parse_unsigned("262144"), 262144u);
  EXPECT_EQ(parse_unsigned("18446744073709551615"), std::numeric_limits<std::uint64_t>::max());
  for (const char* bad : {"", "18446744073709551616", "-1", "+1", " 1", "1 ", "1x", "0x10", "1.0"})
    EXPECT_FALSE(parse_unsigned(bad).has_value()) << bad;
}

TEST(Text, ParseDoubleNamesWhyItRefuses) {
  EXPECT_EQ(parse_double("1.5").value, 1.5);
  EXPECT_EQ(parse_double("+2e3").value, 2000.0);
  EXPECT_EQ(parse_double("0e-99999").value, 0.0);
  EXPECT_EQ(parse_double("4.9e-324").value, std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(parse_double("-1e-310").value, -1e-310);
  for (const char* bad : {"", "x", "1x", " 1", "1 ", "+-1", "--1", "."})
    EXPECT_EQ(parse_double(bad).fault, NumberFault::Syntax) << bad;
  for (const char* inf : {"inf", "-inf", "nan", "infinity"})
    EXPECT_EQ(parse_double(inf).fault, NumberFault::NotFinite) << inf;
  for (const char* big : {"1e309", "-1e400", "1e99999999999999999999", "2e308"})
    EXPECT_EQ(parse_double(big).fault, NumberFault::OutOfRange) << big;
  for (const char* tiny : {"1e-400", "-2e-324", "1e-99999999999999999999"})
    EXPECT_EQ(parse_double(tiny).fault, NumberFault::Underflow) << tiny;
  EXPECT_EQ(number_range_reason(NumberFault::Underflow, "'1e-400'", false),
            "'1e-400' underflows (a nonzero double's magnitude is at least 4.9e-324; write 0 if 0 is meant)");
  EXPECT_EQ(number_range_reason(NumberFault::OutOfRange, "'1e400'", false),
            "'1e400' is out of range (a double's magnitude is at most 1.79769e+308)");
  EXPECT_EQ(number_range_reason(NumberFault::Syntax, "'x'", false), "");
}

TEST(Text, ParseInt64NamesWhyItRefuses) {
  EXPECT_EQ(parse_int64("-9223372036854775808").value, std::numeric_limits<long long>::min());
  EXPECT_EQ(parse_int64("+9223372036854775807").value, std::numeric_limits<long long>::max());
  for (const char* big : {"9223372036854775808", "-9223372036854775809", "99999999999999999999"})
    EXPECT_EQ(parse_int64(big).fault, NumberFault::OutOfRange) << big;
  for (const char* bad : {"", "1.0", "1e3", " 1", "0x1", "+-1"})
    EXPECT_EQ(parse_int64(bad).fault, NumberFault::Syntax) << bad;
  EXPECT_EQ(number_range_reason(NumberFault::OutOfRange, "'99999999999999999999'", true),
            "'99999999999999999999' is out of range (an integer here lies in [-9223372036854775808, "
            "9223372036854775807])");
}

TEST(Text, NumbersAsPrintfAndOstreamWriteThem) {
  for (const double v : {0.0, -0.0, 1.0, 1e300, 1e-300, 0.1, 123456.0, 1234567.0, 86400.0, -2.5, 1.0 / 3.0,
                         std::numeric_limits<double>::infinity(), std::nan("")}) {
    std::ostringstream os;
    os << v;
    EXPECT_EQ(format_general(v), os.str()) << v;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    EXPECT_EQ(format_general(v, 17), buf);
    std::snprintf(buf, sizeof buf, "%.3f", v);
    if (std::abs(v) < 1e40) {
      EXPECT_EQ(format_fixed(v, 3), buf);
    }
  }
  EXPECT_EQ(format_general(0.1, 17), "0.10000000000000001");
  EXPECT_EQ(format_fixed(2.345, 1), "2.3");
  EXPECT_EQ(format_fixed(1e300, 0).size(), 301u);  // no truncation
}

TEST(Text, FormatShortestReadsBack) {
  EXPECT_EQ(format_shortest(1.0), "1");
  EXPECT_EQ(format_shortest(0.05), "0.05");
  EXPECT_EQ(format_shortest(1e-6), "1e-06");
  EXPECT_EQ(format_shortest(-32768.0), "-32768");
  for (const double v : {0.1, 1.0 / 3.0, 6.02214076e23, 5e-324, 1.7976931348623157e308}) {
    const std::string text = format_shortest(v);
    double back = 0.0;
    std::from_chars(text.data(), text.data() + text.size(), back);
    EXPECT_EQ(back, v) << text;
  }
}

}  // namespace
}  // namespace mortonplan
