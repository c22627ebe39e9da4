#pragma once
// What the io area's XML readers (CommonRoad scenarios, CommonRoad solution files) share: reading a
// file whole, loading a document strictly, and one-line errors
//   "FILE:LINE: <element path>: <what was expected>"
// (docs/commonroad.md, "Errors"). Internal to the io area; the definitions are in
// src/io/commonroad_reader.cpp. Not thread-safe per object; distinct objects are independent.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <pugixml.hpp>
#include <string>
#include <string_view>

#include "mortonplan/core/text.hpp"

namespace mortonplan::detail {

/// The whole file as bytes (read_input_file, core/files.hpp), its errors as "FILE:0: file: <reason>".
/// `expected` names the kind of file ("a CommonRoad XML file").
std::string read_text_file(const std::filesystem::path& file, std::string_view expected, std::uint64_t max_bytes);

/// A document being read from `xml` (which must outlive the object), named `name` in messages.
class XmlInput {
 public:
  XmlInput(std::string_view xml, std::string_view name) : xml_(xml), name_(name) {}

  /// Parses the whole buffer (line ends kept, so offsets are exact byte offsets) and checks what
  /// pugixml tolerates and XML forbids: the text's characters, references and declaration
  /// (xml_text_fault, detail/xml_text.hpp), more than one root element, text outside the root element.
  /// Then the root's name must be `root_name` ("expected the root element <root_name>"). Returns the
  /// root, which the element paths of messages leave out.
  pugi::xml_node load(const char* root_name);

  /// 1-based line of a byte offset (0 for a negative offset).
  int line_at(std::ptrdiff_t offset) const;
  /// "dynamicObstacle[id=438]/trajectory/state[3]/time": each element below the root with `[id=N]`
  /// when it has an id, else `[k]` (1-based) when it has same-named siblings; the root's own name
  /// for the root.
  std::string path_of(pugi::xml_node n) const;

  [[noreturn]] void fail_at(std::ptrdiff_t offset, std::string_view path, std::string_view what) const;
  [[noreturn]] void fail(pugi::xml_node n, std::string_view what) const;
  /// Error about a missing child `child` of `n`, reported at n's line: "missing; expected <expected>".
  [[noreturn]] void fail_missing(pugi::xml_node n, std::string_view child, std::string_view expected) const;

  static std::string text_of(pugi::xml_node n) { return n.text().get(); }
  /// s in double quotes, cut after 40 characters ("..." marks the cut), line feeds as blanks.
  static std::string quoted(std::string_view s);

  /// The first child `name` of n; missing: fails with `expected` (default "<name>").
  pugi::xml_node required_child(pugi::xml_node n, const char* name, std::string_view expected = {}) const;
  /// The attribute's value; missing: "missing attribute NAME".
  std::string required_attribute(pugi::xml_node n, const char* name) const;
  /// The single child `name` of n, or an empty node; a second one is an error.
  pugi::xml_node at_most_one(pugi::xml_node n, const char* name) const;

  /// A number beyond its type, or a decimal underflowing to 0: fails with that reason (the text
  /// quoted, surrounding white space dropped), `prefix` naming the attribute ("id=") or "" for text.
  void range_fault(pugi::xml_node n, const std::string& prefix, NumberFault fault, std::string_view text,
                   bool integer) const;
  /// The element's text as a finite double (exponents, a leading '+' and surrounding blanks allowed).
  double number(pugi::xml_node n) const;
  /// The element's text as a 64-bit integer.
  long long integer(pugi::xml_node n) const;

 protected:
  /// Checks that only the XML declaration, comments, processing instructions and a DOCTYPE precede
  /// the root element (whose name starts at root_offset) and that the document ends with '>'.
  void check_prolog_and_tail(std::ptrdiff_t root_offset) const;

  std::string_view xml_;
  std::string_view name_;
  pugi::xml_document doc_;
  pugi::xml_node root_;
};

}  // namespace mortonplan::detail
