// `mortonplan bench`: a thin layer over run_bench (src/eval/bench_runner.cpp).
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>

#include "cli_common.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/eval/bench_runner.hpp"
#include "mortonplan/eval/ompl_log.hpp"

namespace mortonplan::cli {
namespace {

/// --planners A,B,...: the names between commas, none empty.
std::vector<std::string> planner_names(const std::string& s) {
  std::vector<std::string> out;
  for (const std::string_view item : split(s, ',')) {
    if (item.empty()) throw InputError("--planners: empty planner name in '" + s + "'");
    out.emplace_back(item);
  }
  return out;
}

/// --ompl-log FILE: the per-scenario log files, checked before any job runs so that an unwritable
/// path is bad input rather than a lost bench, and written after it, each whole or not at all.
class OmplLogOutput {
 public:
  OmplLogOutput(const std::optional<std::string>& file, const std::vector<Scenario>& scenarios,
                std::vector<UsedFile> used) {
    if (!file) return;
    if (*file == "-") throw InputError("--ompl-log: expected a file name ('-' is not supported: one log per scenario)");
    std::vector<std::string> labels;
    for (const Scenario& s : scenarios) labels.push_back(bench_label(s));
    const std::vector<std::filesystem::path> files = ompl_log_files(*file, labels);
    for (std::size_t i = 0; i < labels.size(); ++i) {
      if (!files_.emplace(labels[i], files[i]).second) continue;
      check_output_path(files[i].string(), "--ompl-log", used);
      used.push_back({files[i], "another scenario's log"});
    }
  }

  void write(const std::vector<BenchRow>& rows, const OmplLogHeader& header) {
    for (const std::span<const BenchRow> group : rows_by_scenario(rows)) {
      OutputFile out(files_.at(group.front().record.scenario), "--ompl-log");
      write_ompl_log(out.stream(), group, header);
      out.commit();
    }
  }

  explicit operator bool() const { return !files_.empty(); }

 private:
  std::map<std::string, std::filesystem::path> files_;  ///< scenario label -> its log
};

/// The anytime curves of a bench (tools/anytime_plot.py): per planner, each run's scenario and
/// progress as [time_ms, length_xy] points (a planner that is not anytime: its one solution at its
/// time).
void draw_anytime_plot(const std::vector<BenchRow>& rows, const std::vector<std::string>& planners,
                       const std::string& out) {
  nlohmann::json data{{"title", "anytime progress"}, {"planners", nlohmann::json::object()}};
  for (const std::string& p : planners) data["planners"][p] = nlohmann::json::array();
  for (const BenchRow& row : rows) {
    nlohmann::json run = nlohmann::json::array();
    const PlanResult& r = row.result;
    if (r.status == PlanStatus::Solved && row.valid) {
      if (r.progress.empty()) run.push_back({r.time_ms, length_xy(r.path)});
      for (const CostPoint& c : r.progress) run.push_back({c.time_ms, c.length_xy});
    }
    data["planners"][row.record.planner].push_back({{"scenario", row.record.scenario}, {"points", std::move(run)}});
  }
  draw_with_tool("anytime_plot.py", data, out, "--anytime-plot");
}

class BenchCommand : public Command {
 public:
  void add_to(CLI::App& app) override {
    sub = app.add_subcommand("bench", "run scenarios x planners x seeds 1..R on a thread pool; summary table");
    sub->add_option("inputs", inputs_, "scenario files and/or directories (all *.xml inside, sorted)")->required();
    const std::string names = join(planner_table(), ", ", &PlannerInfo::name);
    sub->add_option("--planners", planners_,
                    "comma-separated planner names (" + names + "); the first is the baseline (default rrt)");
    seeds_opt_ = sub->add_option("--seeds", seeds_, "seeds 1..R per scenario and planner, 1..1000000 (default 1)");
    threads_opt_ = sub->add_option("--threads", threads_, "worker threads, 1..1024 (default: all cores)");
    json_opt_ = sub->add_option("--json", json_,
                                "write one JSON object per run to FILE (JSONL, '-' = stdout; table then on stderr)");
    ompl_opt_ =
        sub->add_option("--ompl-log", ompl_log_,
                        "write OMPL benchmark logs, one per scenario: FILE with the scenario's stem before its "
                        "extension (runs.log -> runs.<stem>.log), for ompl_benchmark_statistics.py / Planner Arena");
    plot_opt_ = sub->add_option("--anytime-plot", anytime_plot_,
                                "draw each planner's best length_xy over time (median, quartiles, fraction solved) "
                                "into FILE (.png, .svg, .pdf); anytime planners give curves, the others a step");
    sub->add_flag("--reuse-setup", reuse_setup_,
                  "build each scenario's validator (collision world, drivable area, lane rules) once and lend it "
                  "to every run, so time_ms leaves that set-up out (replanning on one map); default: each run "
                  "builds its own");
    problem_.add_to(*sub);
    constraints_.add_to(*sub);
    limit_.add_to(*sub);
    params_.add_to(*sub);
  }

  int run() override {
    BenchRequest req;
    req.reuse_setup = reuse_setup_;
    req.planners = planner_names(planners_);
    req.seeds = seeds_opt_->count() ? static_cast<std::uint64_t>(parse_integer_in(seeds_, "--seeds", 1, 1000000)) : 1;
    req.threads = threads_opt_->count() ? static_cast<unsigned>(parse_integer_in(threads_, "--threads", 1, 1024)) : 0;
    req.params = params_.given();
    req.constraints = constraints_.options();
    req.planning_problem = problem_.id();
    for (const std::string& p : req.planners) find_planner(p, "--planners");  // before reading any file
    const std::vector<std::filesystem::path> files = collect_scenario_files(inputs_);
    std::vector<UsedFile> inputs;
    for (const auto& f : files) inputs.push_back({f, "an input scenario"});
    if (plot_opt_->count()) {
      check_plot_output(anytime_plot_, "--anytime-plot");
      check_output_path(anytime_plot_, "--anytime-plot", inputs);
    }
    if (json_opt_->count()) check_output_path(json_, "--json", inputs, true);
    JsonlOutput jsonl(given_value(json_opt_, json_));
    std::vector<Scenario> scenarios;
    for (const auto& f : files) scenarios.push_back(load_scenario(f.string(), limit_.bytes()));
    req.scenarios = scenarios;
    OmplLogOutput ompl_logs(given_value(ompl_opt_, ompl_log_), scenarios, inputs);
    const bool tty = ::isatty(STDERR_FILENO) == 1;
    if (tty) {
      req.progress = [](std::size_t done, std::size_t total) {
        const int width = 40;
        const int filled = total ? static_cast<int>(width * done / total) : width;
        std::fprintf(stderr, "\r[%.*s%*s] %zu/%zu runs", filled, "########################################",
                     width - filled, "", done, total);
        if (done == total) std::fputc('\n', stderr);
        std::fflush(stderr);
      };
    }
    const OmplLogHeader header = current_ompl_log_header();  // the bench's start
    const BenchOutcome out = run_bench(req);
    for (const BenchRow& row : out.rows) jsonl.write(bench_row_to_json(row));
    jsonl.finish();
    if (ompl_logs) ompl_logs.write(out.rows, header);
    (jsonl.to_stdout() ? std::cerr : std::cout) << format_summary(out.summary) << std::flush;
    if (plot_opt_->count()) draw_anytime_plot(out.rows, req.planners, anytime_plot_);
    return out.summary.invalid == 0 && out.summary.errors == 0 ? 0 : 1;
  }

 private:
  std::vector<std::string> inputs_;
  std::string planners_ = "rrt", seeds_, threads_, json_, ompl_log_, anytime_plot_;
  bool reuse_setup_ = false;
  CLI::Option* json_opt_ = nullptr;
  CLI::Option* ompl_opt_ = nullptr;
  CLI::Option *seeds_opt_ = nullptr, *threads_opt_ = nullptr, *plot_opt_ = nullptr;
  ProblemFlag problem_;
  ConstraintFlags constraints_;
  InputLimitFlag limit_;
  ParamFlags params_;
};

}  // namespace

std::unique_ptr<Command> make_bench_command() { return std::make_unique<BenchCommand>(); }

}  // namespace mortonplan::cli
