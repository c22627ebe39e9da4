#include "mortonplan/io/detail/xml_text.hpp"

#include <array>
#include <cstdint>
#include <cstdio>

namespace mortonplan::detail {
namespace {

/// The bytes that are a whole XML character by themselves and need no further look: tab, line feed,
/// carriage return and 0x20-0x7F (kPlainByte); of those, the ones that are text outside markup
/// (kTextByte: not '<' or '&'). The scan goes byte by byte through these tables, so that the check
/// costs a few instructions per byte (the reader's parse costs about 12).
constexpr std::array<bool, 256> kPlainByte = [] {
  std::array<bool, 256> t{};
  for (int c = 0x20; c < 0x80; ++c) t[static_cast<std::size_t>(c)] = true;
  t['\t'] = t['\n'] = t['\r'] = true;
  return t;
}();
constexpr std::array<bool, 256> kTextByte = [] {
  std::array<bool, 256> t = kPlainByte;
  t['<'] = t['&'] = false;
  return t;
}();

/// XML 1.0's Char production: #x9 | #xA | #xD | [#x20-#xD7FF] | [#xE000-#xFFFD] | [#x10000-#x10FFFF].
bool is_xml_char(std::uint32_t c) {
  return c == 0x9 || c == 0xA || c == 0xD || (c >= 0x20 && c <= 0xD7FF) || (c >= 0xE000 && c <= 0xFFFD) ||
         (c >= 0x10000 && c <= 0x10FFFF);
}

std::string hex(std::uint32_t v, const char* format) {
  char b[24];
  std::snprintf(b, sizeof b, format, static_cast<unsigned>(v));
  return b;
}

/// Decodes the UTF-8 character at text[i]: its code point and length, or a length of 0 when the
/// bytes there are not UTF-8 (a stray continuation byte, a truncated sequence, an overlong form, a
/// surrogate, a value past U+10FFFF).
struct Decoded {
  std::uint32_t code = 0;
  std::size_t length = 0;
};
Decoded decode(std::string_view text, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) return {c, 1};
  std::size_t n;
  std::uint32_t code, min;
  if ((c & 0xE0) == 0xC0) {
    n = 2, code = c & 0x1F, min = 0x80;
  } else if ((c & 0xF0) == 0xE0) {
    n = 3, code = c & 0x0F, min = 0x800;
  } else if ((c & 0xF8) == 0xF0) {
    n = 4, code = c & 0x07, min = 0x10000;
  } else {
    return {};
  }
  if (i + n > text.size()) return {};
  for (std::size_t k = 1; k < n; ++k) {
    if ((b(i + k) & 0xC0) != 0x80) return {};
    code = (code << 6) | (b(i + k) & 0x3F);
  }
  if (code < min || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return {};
  return {code, n};
}

/// The fault of the character at text[i] (nullopt: none), and its length in `length`.
std::optional<std::string> char_fault(std::string_view text, std::size_t i, std::size_t& length) {
  const Decoded d = decode(text, i);
  if (d.length == 0) {
    length = 1;
    return "invalid UTF-8 (byte " + hex(static_cast<unsigned char>(text[i]), "0x%02x") + ")";
  }
  length = d.length;
  if (!is_xml_char(d.code)) return "character " + hex(d.code, "U+%04X") + ", which XML 1.0 does not allow";
  return std::nullopt;
}

/// The reference at xml[i] == '&': its length, or a fault.
std::optional<std::string> reference_fault(std::string_view xml, std::size_t i, std::size_t& length) {
  const std::size_t semi = xml.find(';', i);
  const std::size_t stop = xml.find_first_of("&<>\"' \t\r\n", i + 1);
  if (semi == std::string_view::npos || (stop != std::string_view::npos && stop < semi))
    return std::string("'&' that begins no reference (write &amp; for an ampersand)");
  length = semi + 1 - i;
  const std::string_view name = xml.substr(i + 1, semi - i - 1);
  if (name == "lt" || name == "gt" || name == "amp" || name == "apos" || name == "quot") return std::nullopt;
  if (name.empty() || name[0] != '#')
    return "entity &" + std::string(name) +
           "; (only &lt; &gt; &amp; &apos; &quot; and character references are read; entities are never expanded)";
  const bool is_hex = name.size() > 1 && name[1] == 'x';
  const std::string_view digits = name.substr(is_hex ? 2 : 1);
  std::uint64_t v = 0;
  bool ok = !digits.empty() && digits.size() <= 8;
  for (const char c : digits) {
    if (!ok) break;
    const int d = c >= '0' && c <= '9'             ? c - '0'
                  : is_hex && c >= 'a' && c <= 'f' ? c - 'a' + 10
                  : is_hex && c >= 'A' && c <= 'F' ? c - 'A' + 10
                                                   : -1;
    ok = d >= 0;
    v = v * (is_hex ? 16 : 10) + static_cast<std::uint64_t>(d < 0 ? 0 : d);
  }
  if (!ok || v > 0x10FFFF || !is_xml_char(static_cast<std::uint32_t>(v)))
    return "character reference &" + std::string(name) + "; to no XML character";
  return std::nullopt;
}

}  // namespace

/// The tag that begins at xml[i] == '<', up to its '>' (i is left after it, or at the end): the
/// characters of its name and attributes, and in a quoted attribute value no '<' (XML's AttValue,
/// which pugixml reads anyway) and every '&' a reference.
std::optional<XmlTextFault> tag_fault(std::string_view xml, std::size_t& i) {
  char quote = '\0';
  for (++i; i < xml.size();) {
    const unsigned char c = static_cast<unsigned char>(xml[i]);
    if (quote != '\0' && c == static_cast<unsigned char>(quote)) {
      quote = '\0';
    } else if (quote == '\0' && (c == '"' || c == '\'')) {
      quote = static_cast<char>(c);
    } else if (quote == '\0' && c == '>') {
      ++i;
      return std::nullopt;
    } else if (quote != '\0' && c == '<') {
      return XmlTextFault{i, "'<' in an attribute value (write &lt;)"};
    } else if (c == '&') {
      std::size_t n = 1;
      if (auto f = reference_fault(xml, i, n)) return XmlTextFault{i, *f};
      i += n;
      continue;
    } else if (!kPlainByte[c]) {
      std::size_t n = 1;
      if (auto f = char_fault(xml, i, n)) return XmlTextFault{i, *f};
      i += n;
      continue;
    }
    ++i;
  }
  return std::nullopt;
}

/// The first character of xml[from, to) that is not an XML Char (markup, where '&' is literal).
std::optional<XmlTextFault> chars_fault(std::string_view xml, std::size_t from, std::size_t to) {
  for (std::size_t i = from, n = 0; i < to; i += n) {
    if (kPlainByte[static_cast<unsigned char>(xml[i])]) {
      n = 1;
      continue;
    }
    if (auto f = char_fault(xml, i, n)) return XmlTextFault{i, *f};
  }
  return std::nullopt;
}

std::optional<XmlTextFault> xml_text_fault(std::string_view xml) {
  const std::size_t start = xml.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
  const auto end_of = [&](std::size_t from, std::string_view end) {
    const std::size_t e = xml.find(end, from);
    return e == std::string_view::npos ? xml.size() : e + end.size();
  };
  // One pass: text and tags byte by byte; a reference where '&' begins one; comments, CDATA
  // sections, processing instructions and the DOCTYPE (where '&' is literal) for their characters
  // only.
  for (std::size_t i = start; i < xml.size();) {
    const unsigned char c = static_cast<unsigned char>(xml[i]);
    if (kTextByte[c]) {
      ++i;
      continue;
    }
    if (c == '&') {
      std::size_t n = 1;
      if (auto f = reference_fault(xml, i, n)) return XmlTextFault{i, *f};
      i += n;
      continue;
    }
    if (c == '<') {
      const char d = i + 1 < xml.size() ? xml[i + 1] : '\0';
      if (d != '!' && d != '?') {  // a tag, to its '>': its attribute values hold no '<'
        if (auto f = tag_fault(xml, i)) return f;
        continue;
      }
      const std::string_view rest = xml.substr(i);
      std::size_t end = i + 1;  // "<!" of no known kind: as a tag
      if (rest.starts_with("<!--")) {
        end = end_of(i + 4, "-->");
      } else if (rest.starts_with("<![CDATA[")) {
        end = end_of(i + 9, "]]>");
      } else if (rest.starts_with("<?")) {
        // The target "xml" (any case is reserved) followed by white space or "?>": a declaration.
        const std::string_view t = rest.substr(2, 4);
        const bool xml_target =
            t.size() >= 3 && (t[0] | 0x20) == 'x' && (t[1] | 0x20) == 'm' && (t[2] | 0x20) == 'l' &&
            (t.size() == 3 || t[3] == ' ' || t[3] == '\t' || t[3] == '\r' || t[3] == '\n' || t[3] == '?');
        if (xml_target && i != start)
          return XmlTextFault{i, "an XML declaration (<?xml ...?>) that is not at the very start of the document"};
        end = end_of(i + 2, "?>");
      } else if (rest.starts_with("<!DOCTYPE")) {
        const std::size_t gt = xml.find('>', i), lb = xml.find('[', i);
        end = end_of(i, lb != std::string_view::npos && lb < gt ? "]>" : ">");
      }
      if (auto f = chars_fault(xml, i + 1, end)) return f;
      i = end;
      continue;
    }
    std::size_t n = 1;
    if (auto f = char_fault(xml, i, n)) return XmlTextFault{i, *f};
    i += n;
  }
  return std::nullopt;
}

std::optional<std::string> xml_string_fault(std::string_view text) {
  for (std::size_t i = 0, n = 0; i < text.size(); i += n)
    if (auto f = char_fault(text, i, n)) return *f + " at byte " + std::to_string(i);
  return std::nullopt;
}

}  // namespace mortonplan::detail
