// The XML text checks of the readers and writers (io/detail/xml_text.hpp) against an oracle: a
// byte string is UTF-8 of XML characters exactly when it splits into the encodings of XML Chars,
// which a reference encoder lists for every code point.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "mortonplan/io/detail/xml_text.hpp"

namespace mortonplan::detail {
namespace {

/// The UTF-8 encoding of a code point, written from the definition (RFC 3629, section 3).
std::string encode(std::uint32_t c) {
  std::string s;
  if (c < 0x80) {
    s += static_cast<char>(c);
  } else if (c < 0x800) {
    s += static_cast<char>(0xC0 | (c >> 6));
    s += static_cast<char>(0x80 | (c & 0x3F));
  } else if (c < 0x10000) {
    s += static_cast<char>(0xE0 | (c >> 12));
    s += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    s += static_cast<char>(0x80 | (c & 0x3F));
  } else {
    s += static_cast<char>(0xF0 | (c >> 18));
    s += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
    s += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    s += static_cast<char>(0x80 | (c & 0x3F));
  }
  return s;
}

/// XML 1.0's Char, from the production as the standard writes it.
bool is_char(std::uint32_t c) {
  return c == 0x9 || c == 0xA || c == 0xD || (0x20 <= c && c <= 0xD7FF) || (0xE000 <= c && c <= 0xFFFD) ||
         (0x10000 <= c && c <= 0x10FFFF);
}

const std::set<std::string>& char_encodings() {
  static const std::set<std::string> all = [] {
    std::set<std::string> s;
    for (std::uint32_t c = 0; c <= 0x10FFFF; ++c)
      if (is_char(c)) s.insert(encode(c));
    return s;
  }();
  return all;
}

/// Whether `text` splits into encodings of XML Chars (dynamic programming over prefixes).
bool oracle_ok(const std::string& text) {
  std::vector<bool> ok(text.size() + 1, false);
  ok[0] = true;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (!ok[i]) continue;
    for (std::size_t n = 1; n <= 4 && i + n <= text.size(); ++n)
      if (char_encodings().count(text.substr(i, n))) ok[i + n] = true;
  }
  return ok[text.size()];
}

TEST(XmlText, EveryCodePointIsJudgedAsTheCharProductionSays) {
  for (std::uint32_t c = 0; c <= 0x10FFFF; ++c) {
    if (c >= 0xD800 && c <= 0xDFFF) continue;  // surrogates have no UTF-8 encoding
    const std::string e = encode(c);
    ASSERT_EQ(!xml_string_fault(e).has_value(), is_char(c)) << std::hex << c;
  }
}

TEST(XmlText, RandomByteStringsAgreeWithTheOracle) {
  std::mt19937_64 rng(7);
  // Bytes drawn to hit the interesting ranges: ASCII, continuation bytes, every lead byte.
  const std::vector<unsigned char> pool = {0x00, 0x01, 0x09, 0x0A, 0x0D, 0x1F, 0x20, 0x41, 0x7F, 0x80, 0x8F,
                                           0x90, 0x9F, 0xA0, 0xBF, 0xC0, 0xC1, 0xC2, 0xDF, 0xE0, 0xED, 0xEF,
                                           0xF0, 0xF4, 0xF5, 0xF8, 0xFF, 0xB7, 0xBE, 0xBD, 0x84, 0x8E};
  std::uniform_int_distribution<std::size_t> pick(0, pool.size() - 1), len(1, 8);
  int valid = 0;
  for (int k = 0; k < 200000; ++k) {
    std::string s(len(rng), '\0');
    for (char& c : s) c = static_cast<char>(pool[pick(rng)]);
    const bool ok = oracle_ok(s);
    valid += ok;
    ASSERT_EQ(!xml_string_fault(s).has_value(), ok) << testing::PrintToString(s);
    // The document check agrees on text without markup.
    if (s.find_first_of("<&") == std::string::npos) {
      ASSERT_EQ(!xml_text_fault(s).has_value(), ok);
    }
  }
  EXPECT_GT(valid, 1000);  // the pool makes valid strings too, not only faults
}

TEST(XmlText, ReferencesAndTheDeclaration) {
  EXPECT_FALSE(xml_text_fault("<?xml version=\"1.0\"?><a b=\"&lt;&gt;&amp;&apos;&quot;\">&#65;&#x10FFFF;&#9;</a>"));
  EXPECT_FALSE(xml_text_fault("\xEF\xBB\xBF<?xml version=\"1.0\"?><a/>"));
  EXPECT_FALSE(xml_text_fault("<a><!-- & --><![CDATA[ & ]]><?pi & ?></a>"));
  EXPECT_FALSE(xml_text_fault("<a b=\"x>y\" c='\"' d=\"'\">t</a>"));  // '>' and the other quote are fine in values
  EXPECT_FALSE(xml_text_fault("<?xml-stylesheet href=\"s\"?><a/>"));
  EXPECT_FALSE(xml_text_fault("<!DOCTYPE a [<!ENTITY e \"x & y\">]><a/>"));
  struct Bad {
    const char* text;
    std::size_t offset;
    const char* what;
  };
  const Bad bad[] = {
      {"<a>&foo;</a>", 3, "entity &foo;"},
      {"<!DOCTYPE a [<!ENTITY e SYSTEM \"file:///etc/passwd\">]><a>&e;</a>", 57, "entity &e;"},
      {"<a b=\"&e;\"/>", 6, "entity &e;"},
      {"<a>&#xZZ;</a>", 3, "character reference &#xZZ; to no XML character"},
      {"<a>&#0;</a>", 3, "&#0; to no XML character"},
      {"<a>&#xD800;</a>", 3, "to no XML character"},
      {"<a>&#x110000;</a>", 3, "to no XML character"},
      {"<a>&#;</a>", 3, "to no XML character"},
      {"<a>A & B</a>", 5, "'&' that begins no reference"},
      {"<a b=\"x<y\"/>", 7, "'<' in an attribute value (write &lt;)"},
      {"<a b='x<y'/>", 7, "'<' in an attribute value"},
      {"<a b='x\"<'/>", 8, "'<' in an attribute value"},
      {"<a>A &amp B</a>", 5, "'&' that begins no reference"},
      {"<a>\x01</a>", 3, "character U+0001, which XML 1.0 does not allow"},
      {"<a>\xEF\xBF\xBE</a>", 3, "character U+FFFE"},
      {"<a>\xC0\xAF</a>", 3, "invalid UTF-8 (byte 0xc0)"},
      {"<a>\xED\xA0\x80</a>", 3, "invalid UTF-8 (byte 0xed)"},
      {"<a>\xFF</a>", 3, "invalid UTF-8 (byte 0xff)"},
      {"<a>\xE2\x82</a>", 3, "invalid UTF-8"},
      {" <?xml version=\"1.0\"?><a/>", 1, "an XML declaration (<?xml ...?>) that is not at the very start"},
      {"<a><?xml version=\"1.0\"?></a>", 3, "XML declaration"},
      {"<!-- c --><?XML version=\"1.0\"?><a/>", 10, "XML declaration"},
  };
  for (const Bad& b : bad) {
    const auto f = xml_text_fault(b.text);
    ASSERT_TRUE(f.has_value()) << b.text;
    EXPECT_EQ(f->offset, b.offset) << b.text;
    EXPECT_NE(f->what.find(b.what), std::string::npos) << b.text << " -> " << f->what;
  }
}

}  // namespace
}  // namespace mortonplan::detail
