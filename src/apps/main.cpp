// mortonplan: command-line tool (docs/cli.md). Exit codes: 0 success, 1 not solved / invalid, 2 bad input or usage.
#include <cerrno>
#include <cstring>
#include <exception>
#include <iostream>
#include <string>

#include "cli_common.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/version.hpp"
#ifdef MORTONPLAN_HAVE_OMPL
#include "mortonplan/peers/ompl_rrt.hpp"
#endif

namespace {

/// Prints "mortonplan: <what>" as exactly one line on stderr and returns 2.
int usage_error(const std::string& what) {
  std::cerr << "mortonplan: " << mortonplan::trim_right(mortonplan::one_line(what), " ") << std::endl;
  return 2;
}

int run(int argc, char** argv) {
  using namespace mortonplan::cli;
#ifdef MORTONPLAN_HAVE_OMPL
  mortonplan::register_ompl_planners();
#endif
  CLI::App app{"mortonplan: space-time path planning among moving obstacles on CommonRoad scenarios", "mortonplan"};
  app.require_subcommand(1);
  std::vector<std::unique_ptr<Command>> commands;
  commands.push_back(make_plan_command());
  commands.push_back(make_validate_command());
  commands.push_back(make_info_command());
  commands.push_back(make_generate_command());
  commands.push_back(make_plot_command());
  commands.push_back(make_demo_command());
  commands.push_back(make_bench_command());
  commands.push_back(make_profile_command());
  commands.push_back(make_reproduce_command());
  commands.push_back(make_stress_command());
  for (auto& c : commands) c->add_to(app);
  app.set_version_flag("--version", std::string("mortonplan ") + mortonplan::kVersion);
  // The subcommands' names as the messages list them: "plan, validate, ..., reproduce or stress".
  std::string names;
  for (std::size_t i = 0; i < commands.size(); ++i)
    names += (i == 0 ? "" : i + 1 == commands.size() ? " or " : ", ") + commands[i]->sub->get_name();
  bool known = false;
  for (auto& c : commands) known = known || (argc >= 2 && c->sub->get_name() == argv[1]);
  if (argc >= 2 && argv[1][0] != '-' && !known)
    return usage_error(std::string(argv[1]) + ": unknown subcommand (expected " + names + "; see mortonplan --help)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return usage_error(e.what());
  }
  for (auto& c : commands)
    if (c->sub->parsed()) return c->run();
  return usage_error("expected a subcommand (" + names + ")");
}

/// What a command printed must have reached standard output: a full disk (`> /dev/full`) or a
/// closed stdout is an error (exit 2), not a success whose output was lost.
int checked_stdout(int code) {
  errno = 0;
  if (std::cout.flush()) return code;
  return usage_error(std::string("cannot write standard output") +
                     (errno ? std::string(" (") + std::strerror(errno) + ")" : ""));
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return checked_stdout(run(argc, argv));
  } catch (const mortonplan::InputError& e) {
    return usage_error(e.what());
  } catch (const std::exception& e) {
    return usage_error(std::string("error: ") + e.what());
  } catch (...) {
    return usage_error("unknown error");
  }
}
