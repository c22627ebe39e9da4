// detail::XmlInput: the XML input shared by the scenario and solution readers (io/detail/xml_input.hpp).

#include "mortonplan/io/detail/xml_input.hpp"

#include <cstring>
#include <pugixml.hpp>
#include <string>

#include "mortonplan/core/error.hpp"
#include "mortonplan/core/files.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/io/detail/decimal.hpp"
#include "mortonplan/io/detail/xml_text.hpp"

namespace mortonplan {

namespace detail {

std::string read_text_file(const std::filesystem::path& file, std::string_view expected, std::uint64_t max_bytes) {
  return read_input_file(file, expected, shown_path(file) + ":0: file: ", max_bytes);
}

pugi::xml_node XmlInput::load(const char* root_name) {
  // What XML forbids and pugixml reads anyway (invalid UTF-8, entities, a late declaration).
  if (const auto fault = xml_text_fault(xml_))
    fail_at(static_cast<std::ptrdiff_t>(fault->offset), "document", "malformed XML: " + fault->what);
  const unsigned options = pugi::parse_default & ~pugi::parse_eol;  // keep offsets exact
  const pugi::xml_parse_result res = doc_.load_buffer(xml_.data(), xml_.size(), options, pugi::encoding_utf8);
  if (!res) fail_at(res.offset, "document", std::string("malformed XML: ") + res.description());
  // pugixml is lenient about content outside the root element; XML is not.
  int elements = 0;
  for (const pugi::xml_node n : doc_.children()) {
    if (n.type() == pugi::node_element && ++elements > 1)
      fail_at(n.offset_debug(), "document", "malformed XML: more than one root element");
    if (n.type() == pugi::node_pcdata || n.type() == pugi::node_cdata)
      fail_at(n.offset_debug(), "document", "malformed XML: text outside the root element");
  }
  const pugi::xml_node root = doc_.document_element();
  if (root) check_prolog_and_tail(root.offset_debug());
  if (!root || std::strcmp(root.name(), root_name) != 0)
    fail_at(root ? root.offset_debug() : 0, root ? root.name() : "document",
            "expected the root element <" + std::string(root_name) + ">");
  root_ = root;
  return root;
}

// pugixml silently drops text outside the root element; XML forbids it.
void XmlInput::check_prolog_and_tail(std::ptrdiff_t root_offset) const {
  const std::string_view x = xml_;
  std::size_t i = x.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
  const std::size_t root_lt = root_offset > 0 ? static_cast<std::size_t>(root_offset - 1) : 0;
  auto skip_to = [&](std::string_view end) {
    const std::size_t e = x.find(end, i);
    i = e == std::string_view::npos ? root_lt : e + end.size();
  };
  while (i < root_lt) {
    const char c = x[i];
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      ++i;
    } else if (x.substr(i, 2) == "<?") {
      skip_to("?>");
    } else if (x.substr(i, 4) == "<!--") {
      skip_to("-->");
    } else if (x.substr(i, 9) == "<!DOCTYPE") {
      const std::size_t gt = x.find('>', i), lb = x.find('[', i);
      skip_to(lb != std::string_view::npos && lb < gt ? "]>" : ">");
    } else {
      fail_at(static_cast<std::ptrdiff_t>(i), "document", "malformed XML: text outside the root element");
    }
  }
  const std::size_t end = trim_right(x, kXmlWhitespace).size();
  if (end == 0 || x[end - 1] != '>')
    fail_at(static_cast<std::ptrdiff_t>(end), "document", "malformed XML: text outside the root element");
}

int XmlInput::line_at(std::ptrdiff_t offset) const {
  if (offset < 0) return 0;
  const auto end = xml_.begin() + std::min<std::ptrdiff_t>(offset, static_cast<std::ptrdiff_t>(xml_.size()));
  return 1 + static_cast<int>(std::count(xml_.begin(), end, '\n'));
}

std::string XmlInput::path_of(pugi::xml_node n) const {
  std::vector<std::string> parts;
  for (; n && n != root_ && n.type() == pugi::node_element; n = n.parent()) {
    std::string p = n.name();
    if (const pugi::xml_attribute id = n.attribute("id")) {
      p += "[id=" + std::string(id.value()) + "]";
    } else {
      int index = 1, count = 0;
      for (pugi::xml_node s = n.previous_sibling(n.name()); s; s = s.previous_sibling(n.name())) ++index;
      for (pugi::xml_node s = n.parent().child(n.name()); s; s = s.next_sibling(n.name())) ++count;
      if (count > 1) p.append("[").append(std::to_string(index)).append("]");
    }
    parts.push_back(std::move(p));
  }
  if (parts.empty()) return root_ ? root_.name() : "document";
  // Reversed in place, not through std::views::reverse: clang before 16 cannot instantiate
  // libstdc++ 12's views over a container (ref_view), and the asan preset builds with clang-15.
  std::reverse(parts.begin(), parts.end());
  return join(parts, "/");
}

void XmlInput::fail_at(std::ptrdiff_t offset, std::string_view path, std::string_view what) const {
  std::string msg =
      std::string(name_) + ":" + std::to_string(line_at(offset)) + ": " + std::string(path) + ": " + std::string(what);
  std::replace(msg.begin(), msg.end(), '\n', ' ');
  throw InputError(msg);
}

void XmlInput::fail(pugi::xml_node n, std::string_view what) const { fail_at(n.offset_debug(), path_of(n), what); }

void XmlInput::fail_missing(pugi::xml_node n, std::string_view child, std::string_view expected) const {
  const std::string path = n == root_ ? std::string(child) : path_of(n) + "/" + std::string(child);
  fail_at(n.offset_debug(), path, "missing; expected " + std::string(expected));
}

std::string XmlInput::quoted(std::string_view s) {
  constexpr std::size_t max_len = 40;
  std::string q(1, '"');
  q.append(s.substr(0, max_len));
  q.append(s.size() > max_len ? "...\"" : "\"");
  std::replace(q.begin(), q.end(), '\n', ' ');
  return q;
}

pugi::xml_node XmlInput::required_child(pugi::xml_node n, const char* name, std::string_view expected) const {
  const pugi::xml_node c = n.child(name);
  if (!c) fail_missing(n, name, expected.empty() ? std::string("<").append(name).append(">") : std::string(expected));
  return c;
}

std::string XmlInput::required_attribute(pugi::xml_node n, const char* name) const {
  const pugi::xml_attribute a = n.attribute(name);
  if (!a) fail(n, "missing attribute " + std::string(name));
  return a.value();
}

pugi::xml_node XmlInput::at_most_one(pugi::xml_node n, const char* name) const {
  const pugi::xml_node c = n.child(name);
  if (c && c.next_sibling(name))
    fail(c.next_sibling(name), std::string("a second <") + name + ">: at most one is allowed");
  return c;
}

void XmlInput::range_fault(pugi::xml_node n, const std::string& prefix, NumberFault fault, std::string_view text,
                           bool integer) const {
  if (fault != NumberFault::OutOfRange && fault != NumberFault::Underflow) return;
  fail(n, prefix + number_range_reason(fault, quoted(trim(text, kXmlWhitespace)), integer));
}

double XmlInput::number(pugi::xml_node n) const {
  const char* text = n.text().get();
  const auto v = parse_decimal(text);
  range_fault(n, "", v.fault, text, false);
  if (!v) fail(n, "expected a finite number, found " + quoted(text));
  return v.value;
}

long long XmlInput::integer(pugi::xml_node n) const {
  const char* text = n.text().get();
  const auto v = parse_integer_text(text);
  range_fault(n, "", v.fault, text, true);
  if (!v) fail(n, "expected an integer, found " + quoted(text));
  return v.value;
}

}  // namespace detail
}  // namespace mortonplan
