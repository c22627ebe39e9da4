// Fuzz target: planner parameter parsing. The input is text, one "name=value" per line (a leading
// "--" is allowed, as on the command line); it is applied to every registered planner's parameters
// (default_params, then ParamSet::set per line, as `plan` does), then read through the planner's
// ParamTables (CommonParams, RrtParams, RrtStarParams, MortonParams with the store checks) and
// planner_params. Findings besides crashes and sanitizer reports:
//  - an exception other than InputError/ConfigError, or an InputError that is not one line;
//  - a value set() accepted that does not read back: not parsing with its kind's getter, outside
//    the spec's range or choices, or changing when set again from its stored text;
//  - planner_params disagreeing with the lines applied one by one (it must accept exactly the
//    sets whose every line is accepted, with the same values).
// With MORTONPLAN_FUZZ_WRITE_SEEDS=DIR in the environment, the target instead writes a seed corpus
// into DIR (each parameter of each planner at its default, its bounds and every choice) and exits.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "fuzz_support.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/planner/morton_params.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/rrt.hpp"
#include "mortonplan/planner/rrt_star.hpp"
#include "mortonplan/service/result_json.hpp"
#include "mortonplan/service/run_config.hpp"

namespace mortonplan::fuzz {
namespace {

ParamOverrides parse_lines(std::string_view text) {
  ParamOverrides out;
  while (!text.empty()) {
    const std::size_t nl = text.find('\n');
    std::string_view line = text.substr(0, nl);
    text = nl == std::string_view::npos ? std::string_view() : text.substr(nl + 1);
    if (line.starts_with("--")) line.remove_prefix(2);
    const std::size_t eq = line.find('=');
    if (eq == std::string_view::npos) continue;
    out.emplace_back(std::string(line.substr(0, eq)), std::string(line.substr(eq + 1)));
  }
  return out;
}

bool has_all(const ParamSet& set, const std::vector<ParamSpec>& specs) {
  for (const ParamSpec& s : specs)
    if (!set.has(s.name)) return false;
  return true;
}

/// The value of `spec` in `set` reads back as its kind and lies in its range or choices.
void check_value(const ParamSet& set, const ParamSpec& spec) {
  const std::string& text = set.text(spec.name);
  switch (spec.kind) {
    case ParamKind::Real: {
      double v = 0.0;
      if (!clean([&] { v = set.real(spec.name); })) finding("--" + spec.name + "=" + text + ": stored but unreadable");
      if (!std::isfinite(v) || v < spec.min || v > spec.max)
        finding("--" + spec.name + "=" + text + ": stored but outside [" + format_general(spec.min) + ", " +
                format_general(spec.max) + "]");
      break;
    }
    case ParamKind::Integer: {
      long long v = 0;
      if (!clean([&] { v = set.integer(spec.name); }))
        finding("--" + spec.name + "=" + text + ": stored but unreadable");
      if (double(v) < spec.min || double(v) > spec.max) finding("--" + spec.name + "=" + text + ": out of range");
      break;
    }
    case ParamKind::Bool:
      if (text != "true" && text != "false") finding("--" + spec.name + ": stored boolean '" + text + "'");
      break;
    case ParamKind::Choice: {
      bool known = false;
      for (const std::string& c : spec.choices) known = known || c == text;
      if (!known) finding("--" + spec.name + ": stored choice '" + text + "' is not among the choices");
      break;
    }
  }
}

/// Every stored text, set again into `again` (a copy of `set`: one copy, not one per parameter,
/// which would dominate the run time), is accepted and stays as it is.
void check_set_again(const ParamSet& set, ParamSet again) {
  for (const ParamSpec& spec : set.specs()) {
    const std::string& text = set.text(spec.name);
    if (!clean([&] { again.set(spec.name, text); }))
      finding("--" + spec.name + "=" + text + ": the stored text is rejected when set again");
    if (again.text(spec.name) != text) finding("--" + spec.name + "=" + text + ": setting the stored text changes it");
  }
}

void one_planner(const PlannerInfo& info, const ParamOverrides& overrides) {
  ParamSet set = default_params(info);
  bool all_accepted = true;
  for (const auto& line : overrides) {  // not a structured binding: clang-15 cannot capture one
    if (!set.has(line.first)) {
      all_accepted = false;
      continue;
    }
    if (!clean([&] { set.set(line.first, line.second); })) all_accepted = false;
  }
  for (const ParamSpec& spec : set.specs()) check_value(set, spec);
  check_set_again(set, set);

  // planner_params: the same values when every line was accepted, an InputError otherwise.
  ParamSet strict;
  const bool strict_ok = clean([&] { strict = planner_params(info, overrides); });
  if (strict_ok != all_accepted)
    finding("planner '" + info.name + "': planner_params " + (strict_ok ? "accepts" : "rejects") +
            " a set whose lines are " + (all_accepted ? "all accepted" : "not all accepted") + " one by one");
  if (strict_ok && strict.values() != set.values()) finding("planner_params and set() one by one differ");
  ParamSet lenient;
  if (clean([&] { lenient = planner_params_lenient(info, overrides); }) && all_accepted &&
      lenient.values() != set.values())
    finding("planner_params_lenient and set() one by one differ");

  // The tables the planners read their configuration with (each where the planner has all its names).
  clean([&] { (void)CommonParams::from(set); });
  clean([&] { (void)CommonParams::collision_of(set); });
  if (has_all(set, RrtParams::table().specs())) clean([&] { (void)RrtParams::from(set); });
  if (has_all(set, RrtStarParams::table().specs())) clean([&] { (void)RrtStarParams::from(set); });
  if (has_all(set, MortonParams::table().specs()))
    clean([&] {
      const MortonParams m = MortonParams::from(set);
      (void)m.memo_config(1);
      (void)m.cam_config(1);
      (void)resolve_morton_impl(m.morton);
    });
  clean([&] { (void)params_to_json(set).dump(); });
  (void)time_weight_of(set);
}

void write_seeds(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  std::set<std::string> lines;
  for (const PlannerInfo& info : planner_table()) {
    const ParamSet set = default_params(info);
    for (const ParamSpec& s : set.specs()) {
      const std::string n = s.name + "=";
      lines.insert(n + s.default_value);
      switch (s.kind) {
        case ParamKind::Real:
          lines.insert(n + format_shortest(s.min));
          lines.insert(n + format_shortest(s.max));
          break;
        case ParamKind::Integer:
          lines.insert(n + std::to_string(static_cast<long long>(s.min)));
          lines.insert(n + std::to_string(static_cast<long long>(s.max)));
          break;
        case ParamKind::Bool:
          lines.insert(n + "true");
          lines.insert(n + "off");
          break;
        case ParamKind::Choice:
          for (const std::string& c : s.choices) lines.insert(n + c);
          break;
      }
    }
  }
  int i = 0;
  std::string all;
  for (const std::string& line : lines) {
    std::ofstream(dir / ("param-" + std::to_string(i++))) << line << "\n";
    all += line + "\n";
  }
  std::ofstream(dir / "params-defaults-all") << all;
}

}  // namespace
}  // namespace mortonplan::fuzz

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  mortonplan::fuzz::register_peer_planners();
  if (const char* dir = std::getenv("MORTONPLAN_FUZZ_WRITE_SEEDS")) {
    mortonplan::fuzz::write_seeds(dir);
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;  // a few dozen lines are enough; longer inputs only slow the search
  const mortonplan::ParamOverrides overrides =
      mortonplan::fuzz::parse_lines(std::string_view(reinterpret_cast<const char*>(data), size));
  for (const mortonplan::PlannerInfo& info : mortonplan::planner_table())
    mortonplan::fuzz::clean([&] { mortonplan::fuzz::one_planner(info, overrides); });
  return 0;
}
