// The callgrind patterns `mortonplan profile` depends on (kRunPlannerSymbol,
// kCamInstructionSymbols, kMemoPolicyScope) against the function names of the built CLI
// binary (nm -C, demangled like valgrind does), so that renaming a function, a class or a namespace
// without its pattern fails here instead of silently changing what the profile counts. Also: the
// script and the page that spell the patterns out agree with them.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "mortonplan/eval/callgrind.hpp"
#include "mortonplan/eval/detail/reproduce_files.hpp"
#include "mortonplan/eval/process.hpp"
#include "mortonplan/eval/profile.hpp"
#include "mortonplan/memo/cam_store.hpp"
#include "mortonplan/planner/memo_policy.hpp"
#include "mortonplan/planner/planner.hpp"

namespace mortonplan {
namespace {

/// callgrind's wildcard match of a whole name (valgrind's string_match): '*' any run of characters,
/// '?' any one character, '\' takes the next character literally.
bool wildcard_match(std::string_view pattern, std::string_view name) {
  if (pattern.empty()) return name.empty();
  if (pattern[0] == '*') {
    for (std::size_t skip = 0; skip <= name.size(); ++skip)
      if (wildcard_match(pattern.substr(1), name.substr(skip))) return true;
    return false;
  }
  if (pattern[0] == '?') return !name.empty() && wildcard_match(pattern.substr(1), name.substr(1));
  if (pattern[0] == '\\' && pattern.size() > 1) pattern.remove_prefix(1);
  return !name.empty() && pattern[0] == name[0] && wildcard_match(pattern.substr(1), name.substr(1));
}

/// The demangled names of the functions defined in the CLI binary.
const std::vector<std::string>& cli_functions() {
  static const std::vector<std::string> names = [] {
    const auto dir = std::filesystem::temp_directory_path() / ("mortonplan_symbols_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::vector<std::string> argv{"nm", "-C", "--defined-only", MORTONPLAN_CLI};
    const ProcessStatus st = run_process(argv, dir / "nm.out", dir / "nm.err");
    std::vector<std::string> out;
    if (st.exited_with(0)) {
      std::ifstream in(dir / "nm.out");
      std::string line;
      while (std::getline(in, line)) {
        // "<address> <type> <name>"; functions are in the text section (T, t) or weak (W, w).
        std::istringstream is(line);
        std::string address, type;
        if (!(is >> address >> type) || type.size() != 1 || std::string_view("TtWw").find(type[0]) == std::string::npos)
          continue;
        std::string name;
        std::getline(is >> std::ws, name);
        out.push_back(name);
      }
    }
    std::filesystem::remove_all(dir);
    return out;
  }();
  return names;
}

std::vector<std::string> matching(std::string_view pattern) {
  std::vector<std::string> m;
  for (const std::string& n : cli_functions())
    if (wildcard_match(pattern, n)) m.push_back(n);
  return m;
}

class ProfileSymbols : public testing::Test {
 protected:
  void SetUp() override {
    if (cli_functions().empty()) GTEST_SKIP() << "nm -C found no function names in " << MORTONPLAN_CLI;
  }
};

TEST(ProfileSymbolsWildcard, FollowsCallgrindRules) {
  EXPECT_TRUE(wildcard_match("a::f*", "a::f(int)"));
  EXPECT_TRUE(wildcard_match("a::f*", "a::f"));
  EXPECT_TRUE(wildcard_match("a::?(*", "a::g(int)"));
  EXPECT_TRUE(wildcard_match("*::g(*", "ns::g(int)"));
  EXPECT_FALSE(wildcard_match("a::f*", "b::a::f(int)"));  // the whole name: no implicit leading *
  EXPECT_FALSE(wildcard_match("a::?(*", "a::gh(int)"));
  EXPECT_FALSE(wildcard_match("a::f", "a::f(int)"));
  EXPECT_TRUE(wildcard_match("a\\*", "a*"));
  EXPECT_FALSE(wildcard_match("a\\*", "ab"));
}

// Collection is toggled on entering run_planner: the pattern must name it and nothing else (a
// second matching function called from it would switch counting off inside it).
TEST_F(ProfileSymbols, RunPlannerPatternNamesRunPlanner) {
  const std::vector<std::string> m = matching(kRunPlannerSymbol);
  ASSERT_FALSE(m.empty()) << kRunPlannerSymbol << " matches no function of " << MORTONPLAN_CLI;
  for (const std::string& n : m) EXPECT_TRUE(n.starts_with("mortonplan::run_planner(")) << n;
}

// The CAM's emulation is left uncounted through this pattern: every instruction must match it.
TEST_F(ProfileSymbols, CamPatternNamesEveryInstruction) {
  const std::vector<std::string> m = matching(kCamInstructionSymbols);
  ASSERT_FALSE(m.empty()) << kCamInstructionSymbols << " matches no function of " << MORTONPLAN_CLI;
  for (const char* instruction : {"morton_update(", "morton_col(", "morton_nn(", "morton_line(", "morton_inval("}) {
    bool found = false;
    for (const std::string& n : m)
      found = found || n.find("CamStore::" + std::string(instruction)) != std::string::npos;
    EXPECT_TRUE(found) << "CamStore::" << instruction << "...) does not match " << kCamInstructionSymbols;
  }
}

// store_instructions are the instructions inside kMemoPolicyScope: every operation of both policies
// (class templates, noinline; nearest is a member template, whose name begins with its return type)
// must lie in it, as parse_callgrind decides.
TEST_F(ProfileSymbols, MemoPolicyScopeHoldsThePolicyOperations) {
  for (const char* op : {"nearest", "collision", "record_collision", "record_node", "mark_collision"}) {
    // MortonMemo<Store, Encoding>::op and CamMemo::op, as a member (op followed by its template
    // arguments or its parameters), in whatever namespace they are.
    const std::vector<std::string> members[2] = {
        {">::" + std::string(op) + "(", ">::" + std::string(op) + "<"},
        {"CamMemo::" + std::string(op) + "(", "CamMemo::" + std::string(op) + "<"}};
    const char* classes[2] = {"::MortonMemo<", "::CamMemo::"};
    for (int c = 0; c < 2; ++c) {
      std::size_t found = 0;
      for (const std::string& n : cli_functions()) {
        if (n.find(classes[c]) == std::string::npos) continue;
        // The member must be the policy's own: right after MortonMemo<...> (its template arguments
        // balanced), not a member of a class that merely takes the policy as an argument
        // (SearchTree<Index, MortonMemo<...> >::nearest).
        std::size_t at = n.find(classes[c]);
        if (c == 0) {
          int depth = 0;
          for (at += std::string_view(classes[c]).size() - 1; at < n.size(); ++at) {
            depth += n[at] == '<';
            if (n[at] == '>' && --depth == 0) break;
          }
        }
        bool member = false;
        for (const std::string& m : members[c]) member = member || n.compare(at, m.size(), m) == 0;
        if (c == 1)
          for (const std::string& m : members[c]) member = member || n.find(m) != std::string::npos;
        if (!member) continue;
        ++found;
        EXPECT_TRUE(in_callgrind_scope(n, kMemoPolicyScope)) << n << "\nis not in " << kMemoPolicyScope;
      }
      EXPECT_GT(found, 0u) << "no function " << classes[c] << "..." << op << " in " << MORTONPLAN_CLI;
    }
  }
}

// reproduce's perfect memo makes these free for each baseline: each pattern must name functions of
// the binary (out of line, so that callgrind sees their calls), or the bound silently counts them.
TEST_F(ProfileSymbols, PerfectMemoPatternsNameFunctions) {
  for (const ReproduceSetting& b : reproduce_baselines())
    for (const std::string& pattern : detail::perfect_memo_functions(b.key))
      EXPECT_FALSE(matching(pattern).empty())
          << pattern << " (" << b.key << " baseline) matches no function of " << MORTONPLAN_CLI;
}

std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// tools/icount.sh counts what the profile counts; docs/hardware.md names the patterns.
TEST(ProfileSymbolsText, ScriptAndDocsSpellThePatterns) {
  const std::filesystem::path src = MORTONPLAN_SOURCE_DIR;
  const std::string script = slurp(src / "tools/icount.sh");
  EXPECT_NE(script.find("--toggle-collect=" + std::string(kRunPlannerSymbol)), std::string::npos)
      << "tools/icount.sh does not toggle on " << kRunPlannerSymbol;
  const std::string doc = slurp(src / "docs/hardware.md");
  for (const std::string_view pattern : {kRunPlannerSymbol, kCamInstructionSymbols, kMemoPolicyScope})
    EXPECT_NE(doc.find(pattern), std::string::npos) << "docs/hardware.md does not name " << pattern;
}

}  // namespace
}  // namespace mortonplan
