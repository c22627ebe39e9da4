#pragma once
// Internals of the `mortonplan` command-line tool shared by its subcommands (not installed).

#include <CLI/CLI.hpp>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mortonplan/core/files.hpp"
#include "mortonplan/core/params.hpp"
#include "mortonplan/core/scenario.hpp"
#include "mortonplan/service/planning_service.hpp"
#include "mortonplan/service/run_config.hpp"

namespace mortonplan::cli {

/// A seed flag: an integer in [0, 2^63 - 1] (parse_integer_in, core/params.hpp); InputError "--flag: ...".
std::uint64_t parse_seed(const std::string& text, const std::string& flag);

/// One string option per planner parameter name (union over planner_table() and the common params).
class ParamFlags {
 public:
  void add_to(CLI::App& app);
  /// The flags the user gave, in planner-table order.
  ParamOverrides given() const;

 private:
  std::map<std::string, std::string> values_;
  std::vector<std::pair<std::string, CLI::Option*>> options_;
};

/// The constraint and traffic-rule flags, one per row of constraint_option_specs()
/// (service/constraint_options.hpp): --radius, --clearance, --max-speed, --off-road, --ignore-*, ...
class ConstraintFlags {
 public:
  void add_to(CLI::App& app);
  ConstraintOptions options() const;

 private:
  struct Flag {
    const ConstraintOptionSpec* spec = nullptr;
    std::string text;  ///< a number's value as given
    bool on = false;   ///< a switch
    CLI::Option* option = nullptr;
  };
  std::deque<Flag> flags_;  ///< CLI11 binds to their members: a deque never moves them
};

/// --planning-problem ID.
class ProblemFlag {
 public:
  void add_to(CLI::App& app);
  std::optional<std::int64_t> id() const;

 private:
  std::string text_;
  CLI::Option* opt_ = nullptr;
};

/// --max-input-bytes N: the size limit of every input file a command reads (core/files.hpp).
class InputLimitFlag {
 public:
  void add_to(CLI::App& app);
  /// The flag's value, else kDefaultMaxInputBytes. Throws InputError "--max-input-bytes: ...".
  std::uint64_t bytes() const;

 private:
  std::string text_;
  CLI::Option* opt_ = nullptr;
};

Scenario load_scenario(const std::string& file, std::uint64_t max_bytes = kDefaultMaxInputBytes);

/// The value of an option the user gave (also ""), nullopt when not given.
std::optional<std::string> given_value(const CLI::Option* opt, const std::string& value);

/// Writes `doc` to a file ("-" = stdout), one JSON document plus a newline, whole or not at all
/// (OutputFile, core/files.hpp). Throws InputError "FLAG: cannot write FILE (<reason>)".
void write_json(const nlohmann::json& doc, const std::string& file, const std::string& flag);

/// A `--json FILE` JSONL output (nullopt = none, "-" = stdout): checked and begun at construction,
/// so a bad destination fails before any work (an empty name too); write() adds one object per
/// line; finish() completes the file (until then the rows are in a temporary file beside it, and an
/// existing FILE is untouched). Throw InputError "--json: ...".
class JsonlOutput {
 public:
  explicit JsonlOutput(const std::optional<std::string>& file);
  bool to_stdout() const { return out_ && out_->file() == "-"; }
  void write(const nlohmann::json& row);
  void finish();

 private:
  std::unique_ptr<OutputFile> out_;
};

/// Runs tools/SCRIPT with python3 (MORTONPLAN_PYTHON, else python3, then /usr/bin/python3 when the
/// first lacks matplotlib: the tools exit 3 then) and the arguments. Throws InputError "WHAT: ..."
/// with the tool's last line of stderr when it fails.
void run_python_tool(const std::string& script_name, const std::vector<std::string>& args, const std::string& what);
/// Runs tools/plot.py on plot data. Throws InputError "plot: ..." (python3 / matplotlib missing, bad output).
void render_plot(const nlohmann::json& plot_data, const std::filesystem::path& out);
/// Writes `data` to a temporary JSON file and runs tools/SCRIPT DATA.json OUT (run_python_tool;
/// errors prefixed with `what`).
void draw_with_tool(const std::string& script_name, const nlohmann::json& data, const std::filesystem::path& out,
                    const std::string& what);
/// Throws InputError unless out ends in .png, .svg or .pdf.
void check_plot_output(const std::string& out, const std::string& flag);

/// Human summary of a run for the terminal, from its typed record.
std::string summary_text(const PlanningRun& run);

/// Subcommands: each adds itself to the app; run() is called when it was selected. Returns the exit code.
struct Command {
  virtual ~Command() = default;
  virtual void add_to(CLI::App& app) = 0;
  virtual int run() = 0;
  CLI::App* sub = nullptr;
};

std::unique_ptr<Command> make_plan_command();
std::unique_ptr<Command> make_validate_command();
std::unique_ptr<Command> make_info_command();
std::unique_ptr<Command> make_generate_command();
std::unique_ptr<Command> make_plot_command();
std::unique_ptr<Command> make_demo_command();
std::unique_ptr<Command> make_bench_command();
std::unique_ptr<Command> make_profile_command();
std::unique_ptr<Command> make_reproduce_command();
std::unique_ptr<Command> make_stress_command();

/// This binary (/proc/self/exe), which profile runs under valgrind. Throws InputError "WHAT: ...".
std::filesystem::path self_binary(const std::string& what);

}  // namespace mortonplan::cli
