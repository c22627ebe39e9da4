#include "cli_common.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <utility>

#include "mortonplan/core/error.hpp"
#include "mortonplan/core/params.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/eval/process.hpp"
#include "mortonplan/io/commonroad_reader.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/search_params.hpp"
#include "mortonplan/service/result_json.hpp"

namespace mortonplan::cli {
namespace {

std::optional<std::filesystem::path> find_tool_script(const std::string& name) {
  std::vector<std::filesystem::path> dirs;
  if (const char* env = std::getenv("MORTONPLAN_TOOLS"); env && *env) dirs.emplace_back(env);
  // An installed binary's own share/ (BIN/../share/mortonplan/tools): a package unpacked anywhere
  // (dpkg -x) finds its tools; in the build tree this does not exist.
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back(exe.parent_path().parent_path() / "share" / "mortonplan" / "tools");
#ifdef MORTONPLAN_TOOLS_DIR
  dirs.emplace_back(MORTONPLAN_TOOLS_DIR);
#endif
#ifdef MORTONPLAN_INSTALLED_TOOLS_DIR
  dirs.emplace_back(MORTONPLAN_INSTALLED_TOOLS_DIR);
#endif
  for (const auto& d : dirs) {
    if (std::filesystem::is_regular_file(d / name, ec)) return d / name;
  }
  return std::nullopt;
}

/// A file name of this process's own in the temp dir ("mortonplan-KIND-PID-N.EXT"), removed on
/// every way out of the scope.
struct TempFile {
  std::filesystem::path path;
  TempFile(const std::string& kind, const std::string& ext) {
    static std::atomic<int> counter{0};
    path = std::filesystem::temp_directory_path() /
           ("mortonplan-" + kind + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ext);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
};

}  // namespace

std::uint64_t parse_seed(const std::string& text, const std::string& flag) {
  return static_cast<std::uint64_t>(parse_integer_in(text, flag, 0, std::numeric_limits<long long>::max()));
}

namespace {

/// "default X" when every planner that has the parameter defaults to X, else each default with the
/// planners that have it: "default hashed (rrt-morton, st-connect), none (rrt-star, st-rrt-star)".
std::string defaults_text(const std::string& name) {
  std::vector<std::pair<std::string, std::vector<std::string>>> by_default;  // in planner-table order
  for (const PlannerInfo& info : planner_table()) {
    const ParamSet params = default_params(info);
    for (const ParamSpec& s : params.specs()) {
      if (s.name != name) continue;
      auto it =
          std::find_if(by_default.begin(), by_default.end(), [&](const auto& d) { return d.first == s.default_value; });
      if (it == by_default.end()) it = by_default.insert(by_default.end(), {s.default_value, {}});
      it->second.push_back(info.name);
    }
  }
  if (by_default.size() == 1) return "default " + by_default.front().first;
  return "default " + join(by_default, ", ", [](const auto& d) { return d.first + " (" + join(d.second, ", ") + ")"; });
}

}  // namespace

void ParamFlags::add_to(CLI::App& app) {
  std::vector<ParamSpec> all = common_planner_params();
  for (const PlannerInfo& info : planner_table()) all.insert(all.end(), info.params.begin(), info.params.end());
  std::set<std::string> seen;
  for (const ParamSpec& s : all) {
    if (!seen.insert(s.name).second) continue;
    if (app.get_option_no_throw("--" + s.name) != nullptr) continue;  // never shadow a built-in flag
    std::string& slot = values_[s.name];
    std::string desc = s.description + " (planner parameter, " + defaults_text(s.name) + ")";
    CLI::Option* o = app.add_option("--" + s.name, slot, desc)->group("Planner parameters");
    options_.emplace_back(s.name, o);
  }
}

ParamOverrides ParamFlags::given() const {
  ParamOverrides out;
  for (const auto& [name, opt] : options_)
    if (opt->count() > 0) out.emplace_back(name, values_.at(name));
  return out;
}

void ConstraintFlags::add_to(CLI::App& app) {
  for (const ConstraintOptionSpec& spec : constraint_option_specs()) {
    Flag& f = flags_.emplace_back();
    f.spec = &spec;
    const std::string name = "--" + std::string(spec.name), help(spec.help);
    f.option = spec.number || spec.choice ? app.add_option(name, f.text, help) : app.add_flag(name, f.on, help);
    f.option->group(std::string(spec.group));
  }
}

ConstraintOptions ConstraintFlags::options() const {
  ConstraintOptions o;
  for (const Flag& f : flags_) {
    if ((f.spec->number || f.spec->choice) && f.option->count()) set_constraint_option(o, f.spec->name, f.text);
    if (f.spec->flag) o.*f.spec->flag = f.on;
  }
  return o;
}

void ProblemFlag::add_to(CLI::App& app) {
  opt_ = app.add_option("--planning-problem", text_, "planning problem id (default: the first in the file)");
}

std::optional<std::int64_t> ProblemFlag::id() const {
  if (!opt_->count()) return std::nullopt;
  return parse_integer(text_, "--planning-problem");
}

void InputLimitFlag::add_to(CLI::App& app) {
  opt_ = app.add_option("--max-input-bytes", text_,
                        "refuse an input file larger than this [bytes], 1..2^40 (default " +
                            std::to_string(kDefaultMaxInputBytes) + " = 256 MiB)")
             ->group("Input");
}

std::uint64_t InputLimitFlag::bytes() const {
  if (!opt_->count()) return kDefaultMaxInputBytes;
  return static_cast<std::uint64_t>(
      parse_integer_in(text_, "--max-input-bytes", 1, static_cast<long long>(kMaxInputBytesLimit)));
}

Scenario load_scenario(const std::string& file, std::uint64_t max_bytes) { return load_scenario_file(file, max_bytes); }

std::optional<std::string> given_value(const CLI::Option* opt, const std::string& value) {
  if (opt->count() == 0) return std::nullopt;
  return value;
}

void write_json(const nlohmann::json& doc, const std::string& file, const std::string& flag) {
  write_output_file(file, json_text(doc) + "\n", flag);
}

JsonlOutput::JsonlOutput(const std::optional<std::string>& file) {
  if (!file) return;
  check_output_path(*file, "--json", {}, true);
  out_ = std::make_unique<OutputFile>(*file, "--json");
}

void JsonlOutput::write(const nlohmann::json& row) {
  if (out_) out_->write(json_text(row) + "\n");
}

void JsonlOutput::finish() {
  if (out_) out_->commit();
}

void check_plot_output(const std::string& out, const std::string& flag) {
  const std::string ext = std::filesystem::path(out).extension().string();
  if (ext != ".png" && ext != ".svg" && ext != ".pdf")
    throw InputError(flag + ": " + out + ": expected a file name ending in .png, .svg or .pdf");
}

void run_python_tool(const std::string& script_name, const std::vector<std::string>& args, const std::string& what) {
  const auto script = find_tool_script(script_name);
  if (!script)
    throw InputError(what + ": tools/" + script_name + " not found (set MORTONPLAN_TOOLS to the tools directory)");
  const TempFile temp("tool", ".err");
  const std::filesystem::path& err = temp.path;
  // MORTONPLAN_PYTHON, else python3 from PATH, then the system /usr/bin/python3 (where Debian's
  // python3-matplotlib lives) when the first lacks matplotlib (the tools exit 3) or is missing.
  std::vector<std::string> pythons;
  if (const char* env = std::getenv("MORTONPLAN_PYTHON"); env && *env)
    pythons.emplace_back(env);
  else
    pythons = {"python3", "/usr/bin/python3"};
  std::string error;
  for (const std::string& python : pythons) {
    std::vector<std::string> argv{python, script->string()};
    argv.insert(argv.end(), args.begin(), args.end());
    const ProcessStatus st = run_process(argv, "/dev/null", err);
    if (st.kind == ProcessStatus::Kind::NotStarted) {
      if (st.code != ENOENT && st.code != ENOTDIR)
        error = "cannot start " + python + " (" + std::strerror(st.code) + ")";
      else if (error.empty())
        error = python + " not found (install python3 and python3-matplotlib)";
      continue;
    }
    if (st.kind == ProcessStatus::Kind::Signalled) {
      error = python + " " + st.describe();
      break;
    }
    if (st.code == 0) return;
    // The tool's own one-line message (whitespace-only lines, also "\r", are skipped).
    const std::string msg = last_nonblank_line(err, " \t\r");
    error = msg.empty() ? python + " " + script->string() + " exited with status " + std::to_string(st.code) : msg;
    if (st.code != 3) break;  // only a missing matplotlib is worth another interpreter
  }
  throw InputError(what + ": " + error);
}

void draw_with_tool(const std::string& script_name, const nlohmann::json& data, const std::filesystem::path& out,
                    const std::string& what) {
  const TempFile temp("plot", ".json");
  {
    std::ofstream f(temp.path, std::ios::binary);
    if (!f || !(f << json_text(data)) || !f.flush())
      throw InputError(what + ": cannot write temporary file " + temp.path.string());
  }
  // The tool writes a temporary file beside `out` (with its extension), renamed over it when the
  // tool succeeded: a failed drawing leaves an existing image as it was.
  OutputFile image(out, what);
  run_python_tool(script_name, {temp.path.string(), image.written_path().string()}, what);
  image.commit();
}

void render_plot(const nlohmann::json& plot_data, const std::filesystem::path& out) {
  draw_with_tool("plot.py", plot_data, out, "plot");
}

std::filesystem::path self_binary(const std::string& what) {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw InputError(what + ": cannot locate this binary (/proc/self/exe): " + ec.message());
  return p;
}

std::string summary_text(const PlanningRun& run) {
  const RunRecord& rec = run.record;
  const PlanResult& r = run.result;
  std::ostringstream os;
  os << "scenario     " << rec.scenario << " (" << rec.benchmark_id << ", planning problem " << rec.planning_problem
     << ")\n";
  os << "planner      " << rec.planner << ", seed " << rec.seed << "\n";
  const std::string rules = traffic_rules_text(rec.constraints);
  os << "rules        " << (rules.empty() ? std::string("none") : rules) << "\n";
  os << "status       " << (run.solved() ? "solved" : "failed");
  if (!r.message.empty()) os << " (" << r.message << ")";
  os << "\n";
  if (!r.path.empty()) {
    const StateXYT& end = r.path.back();
    os << "path         " << r.path.size() << " waypoints, ends at (" << end.x << ", " << end.y << ") t=" << end.t
       << " [steps]\n";
    os << "length       " << length_xy(r.path) << " (xy), " << length_xyt(r.path, time_weight_of(rec.params))
       << " (xyt)\n";
  }
  os << "time         " << r.time_ms << " ms\n";
  os << "iterations   " << r.iterations << ", tree nodes " << r.tree_nodes << "\n";
  if (const nlohmann::json stats = r.stats.to_json(); !stats.empty()) {
    os << "stats       ";
    for (const auto& [k, v] : stats.items()) os << " " << k << "=" << v.dump();
    os << "\n";
  }
  return os.str();
}

}  // namespace mortonplan::cli
