// Fuzz target: the CommonRoad reader on XML text in memory (read_commonroad_string).
// The input is the file's bytes. Findings besides crashes and sanitizer reports:
//  - an exception other than InputError, or an InputError whose message is not one line;
//  - a scenario the reader accepts that the writer turns into text the reader rejects, or a round
//    trip that is not exact from the writer's first output on (see one_input); the writer may
//    refuse a scenario with an InputError (values it cannot write).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "fuzz_support.hpp"
#include "mortonplan/io/commonroad_reader.hpp"
#include "mortonplan/io/commonroad_writer.hpp"

namespace mortonplan::fuzz {
namespace {

/// The first line (1-based) where two texts differ, with both lines.
std::string first_line_difference(std::string_view a, std::string_view b) {
  int line = 1;
  std::size_t i = 0;
  while (i < a.size() && i < b.size() && a[i] == b[i]) line += a[i++] == '\n';
  const auto line_of = [i](std::string_view t) {
    const std::size_t from = t.rfind('\n', i == 0 ? 0 : i - 1);
    const std::size_t begin = from == std::string_view::npos ? 0 : from + 1;
    return std::string(t.substr(begin, t.find('\n', begin) - begin));
  };
  return std::to_string(line) + ": '" + line_of(a) + "' vs '" + line_of(b) + "'";
}

void one_input(std::string_view xml) {
  std::optional<Scenario> scenario;
  if (!clean([&] { scenario = read_commonroad_string(xml, "fuzz.xml"); })) return;
  // The queries every consumer makes; none may throw on a scenario the reader accepted.
  (void)scenario->lanelet_bounds();
  (void)scenario->last_obstacle_step();
  for (const PlanningProblem& p : scenario->problems) {
    clean([&] { (void)scenario->problem_index(p.id); });
    (void)p.latest_goal_time();
  }

  // The writer's documented round trip is exact only for 2020a input without the listed exceptions
  // (docs/commonroad.md: 2018b, non-schema tags and types, mixed-kind goals, ...), each of which the
  // first write normalises. So: the first write's output must read back, and from there on the round
  // trip is exact: writing what was read back gives the same text (so it reads as the same scenario).
  std::string written;
  if (!clean([&] { written = write_commonroad_string(*scenario); })) return;
  std::optional<Scenario> back;
  try {
    back = read_commonroad_string(written, "written.xml");
  } catch (const InputError& e) {
    finding(std::string("the writer's output of an accepted scenario does not read back: ") + e.what());
  }
  if (back->info.version != "2020a") finding("the writer's output reads back as version " + back->info.version);
  std::string again;
  try {
    again = write_commonroad_string(*back);
  } catch (const InputError& e) {
    finding(std::string("a scenario read from the writer's output cannot be written: ") + e.what());
  }
  if (again != written)
    finding("writing the read-back scenario changes the text at line " + first_line_difference(written, again));
}

}  // namespace
}  // namespace mortonplan::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mortonplan::fuzz::clean(
      [&] { mortonplan::fuzz::one_input(std::string_view(reinterpret_cast<const char*>(data), size)); });
  return 0;
}
