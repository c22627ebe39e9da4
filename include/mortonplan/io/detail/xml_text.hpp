#pragma once
// What XML 1.0 asks of a document's text that pugixml does not check (it reads invalid UTF-8,
// undefined entities and bad character references as literal text, and skips an XML declaration
// anywhere): the io area's readers refuse such a document, and its writers refuse to write one.
// Internal to the io area. Pure functions, thread-safe.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace mortonplan::detail {

/// Where and why a text is not well-formed XML.
struct XmlTextFault {
  std::size_t offset = 0;  ///< byte offset of the fault
  std::string what;        ///< e.g. "invalid UTF-8 (byte 0xff)"
};

/// The first fault of `xml` as an XML 1.0 document's text, or nullopt:
/// - every byte sequence is UTF-8 (no overlong form, no surrogate, at most U+10FFFF), and every
///   character is an XML Char (no control character but tab, line feed and carriage return; not
///   U+FFFE or U+FFFF);
/// - outside comments, CDATA sections, processing instructions and the DOCTYPE declaration, every
///   '&' begins one of the five predefined entity references (&lt; &gt; &amp; &apos; &quot;) or a
///   character reference (&#N; or &#xH;) to an XML Char. Entities a DOCTYPE declares (internal or
///   external) are refused too: the readers never expand an entity;
/// - no '<' in a quoted attribute value;
/// - an XML declaration (<?xml ...?>) appears only at the very start (after a byte-order mark).
std::optional<XmlTextFault> xml_text_fault(std::string_view xml);

/// The first character of `text` that XML 1.0 cannot hold (not UTF-8, or not an XML Char), as
/// "invalid UTF-8 (byte 0xff) at byte K" / "control character U+0001 at byte K"; nullopt when
/// there is none. For text a writer puts into a document (names, ids, attributes).
std::optional<std::string> xml_string_fault(std::string_view text);

}  // namespace mortonplan::detail
