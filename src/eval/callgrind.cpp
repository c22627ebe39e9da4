#include "mortonplan/eval/callgrind.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <optional>
#include <sstream>

#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"

namespace mortonplan {

std::vector<std::string> callgrind_argv(const CallgrindPass& pass) {
  std::vector<std::string> a{pass.valgrind,
                             "--tool=callgrind",
                             "--cache-sim=yes",
                             "--I1=" + pass.l1i.valgrind_arg(),
                             "--D1=" + pass.l1d.valgrind_arg(),
                             "--LL=" + pass.last_level.valgrind_arg(),
                             "--collect-atstart=no"};
  for (const std::string& t : pass.toggles) a.push_back("--toggle-collect=" + t);
  a.emplace_back("--compress-strings=no");
  a.emplace_back("--compress-pos=no");
  a.push_back("--callgrind-out-file=" + pass.out_file.string());
  return a;
}

bool in_callgrind_scope(std::string_view name, std::string_view scope) {
  if (scope.empty()) return false;
  if (name.starts_with(scope)) return true;
  int depth = 0;  // brackets of template arguments, parameter lists, "(anonymous namespace)", lambdas
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    if (c == '<' || c == '(' || c == '[' || c == '{') {
      ++depth;
    } else if (c == '>' || c == ')' || c == ']' || c == '}') {
      depth = depth > 0 ? depth - 1 : 0;
    } else if (c == ' ' && depth == 0 && name.substr(i + 1).starts_with(scope)) {
      return true;
    }
  }
  return false;
}

CallgrindCounts parse_callgrind(const std::filesystem::path& file, std::string_view scope) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot read the callgrind output");
  std::vector<std::string> events;
  std::vector<std::uint64_t> totals;
  bool have_totals = false, in_scope = false, callee_in_scope = false, call_cost_next = false;
  std::size_t ir_col = 0;
  CallgrindCounts c;
  auto numbers = [&](const std::string& s, std::size_t from, std::size_t lineno) {
    std::vector<std::uint64_t> v;
    std::istringstream is(s.substr(from));
    std::string tok;
    while (is >> tok) {
      const std::optional<std::uint64_t> x = parse_unsigned(tok);
      if (!x) throw InputError(file.string() + ":" + std::to_string(lineno) + ": malformed cost '" + tok + "'");
      v.push_back(*x);
    }
    return v;
  };
  std::string line;
  std::size_t lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    if (line.starts_with("events:")) {
      std::istringstream is(line.substr(7));
      std::string e;
      while (is >> e) events.push_back(e);
      const auto it = std::find(events.begin(), events.end(), "Ir");
      if (it == events.end()) throw InputError(file.string() + ":" + std::to_string(lineno) + ": no Ir event");
      ir_col = std::size_t(it - events.begin());
    } else if (line.starts_with("totals:") || (line.starts_with("summary:") && !have_totals)) {
      totals = numbers(line, line.find(':') + 1, lineno);
      have_totals = line.starts_with("totals:") || have_totals;
    } else if (line.starts_with("fn=")) {
      in_scope = in_callgrind_scope(std::string_view(line).substr(3), scope);
      call_cost_next = false;
    } else if (line.starts_with("cfn=")) {
      callee_in_scope = in_callgrind_scope(std::string_view(line).substr(4), scope);
    } else if (line.starts_with("calls=")) {
      call_cost_next = true;
    } else if (std::isdigit(static_cast<unsigned char>(line[0])) || line[0] == '+' || line[0] == '-' ||
               line[0] == '*') {
      // "<position> <costs...>": with --compress-pos=no the position is one absolute number.
      const std::size_t sp = line.find(' ');
      const bool is_call = call_cost_next;
      call_cost_next = false;
      if (!in_scope || sp == std::string::npos) continue;
      if (is_call && callee_in_scope) continue;  // counted in the callee's own block
      const std::vector<std::uint64_t> v = numbers(line, sp + 1, lineno);
      if (ir_col < v.size()) c.scope_ir += v[ir_col];
    }
  }
  if (events.empty() || totals.empty())
    throw InputError(file.string() + ": not a callgrind output file (no events or totals)");
  auto ev = [&](std::string_view name) -> std::uint64_t {
    for (std::size_t i = 0; i < events.size() && i < totals.size(); ++i)
      if (events[i] == name) return totals[i];
    return 0;
  };
  c.ir = ev("Ir");
  c.dr = ev("Dr");
  c.dw = ev("Dw");
  c.i1mr = ev("I1mr");
  c.d1mr = ev("D1mr");
  c.d1mw = ev("D1mw");
  c.llimr = ev("ILmr");
  c.lldmr = ev("DLmr");
  c.lldmw = ev("DLmw");
  return c;
}

}  // namespace mortonplan
