// `mortonplan reproduce`: the paper's whole evaluation in one command (include/mortonplan/eval/reproduce.hpp,
// docs/reproduce.md).
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <thread>

#include "cli_common.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/eval/reproduce.hpp"

namespace mortonplan::cli {
namespace {

namespace fs = std::filesystem;

/// "AMD EPYC 7B13, 2 cores, host NAME": what the report names as the machine.
std::string describe_machine() {
  std::string model;
  std::ifstream cpu("/proc/cpuinfo");
  for (std::string line; model.empty() && std::getline(cpu, line);)
    if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos)
      model = std::string(trim(line.substr(line.find(':') + 1), " \t"));
  char host[256] = {};
  if (::gethostname(host, sizeof host - 1) != 0) host[0] = 0;
  return (model.empty() ? std::string("unknown CPU") : model) + ", " +
         std::to_string(std::max(1u, std::thread::hardware_concurrency())) + " cores" +
         (host[0] ? std::string(", host ") + host : std::string());
}

/// The shared CommonRoad copy of USA_US101-20_1_T-1: under $MORTONPLAN_SHARED, ../shared (from the
/// working directory) or the source tree's sibling ../shared.
std::optional<fs::path> find_us101() {
  const fs::path rel = fs::path("data/commonroad/scenarios/2020a/USA_US101-20_1_T-1.xml");
  std::vector<fs::path> roots;
  if (const char* env = std::getenv("MORTONPLAN_SHARED"); env && *env) roots.emplace_back(env);
  roots.emplace_back("../shared");
#ifdef MORTONPLAN_TOOLS_DIR
  roots.push_back(fs::path(MORTONPLAN_TOOLS_DIR).parent_path().parent_path() / "shared");
#endif
  for (const fs::path& r : roots) {
    std::error_code ec;
    if (fs::is_regular_file(r / rel, ec)) return fs::absolute(r / rel, ec);
  }
  return std::nullopt;
}

/// The PNGs of a report directory, drawn by tools/reproduce_plots.py from figures.json.
void draw_figures(const fs::path& dir) {
  run_python_tool("reproduce_plots.py", {(dir / "figures.json").string(), dir.string()}, "reproduce");
}

/// The claims table of report.md (from "## The claims" to the next heading), for the terminal.
std::string claims_table(const std::string& markdown) {
  const std::size_t a = markdown.find("## The claims");
  if (a == std::string::npos) return "";
  const std::size_t b = markdown.find("\n### ", a);
  return markdown.substr(a, b == std::string::npos ? std::string::npos : b - a) + "\n";
}

int report(const fs::path& dir, bool draw) {
  const ReproduceReport r = build_report(dir);
  write_report(r, dir);
  std::string note;
  if (draw) {
    try {
      draw_figures(dir);
    } catch (const InputError& e) {
      note = std::string("figures not drawn: ") + e.what();
    }
  }
  std::cout << claims_table(r.markdown);
  std::cout << "report: " << (dir / "report.md").string() << " (summary.json, figures.json, runs.jsonl beside it)\n";
  if (!note.empty()) std::cerr << "mortonplan reproduce: " << one_line(note) << "\n";
  std::size_t invalid = 0;
  for (const char* block : {"baselines", "paper_rules"})
    for (const auto& [k, b] : r.summary[block].items()) invalid += b.value("invalid_paths", std::size_t(0));
  return invalid == 0 && note.empty() ? 0 : 1;
}

class ReproduceCommand : public Command {
 public:
  void add_to(CLI::App& app) override {
    sub = app.add_subcommand(
        "reproduce",
        "the paper's whole evaluation (figures, text numbers, report.md) under the paper-style baseline and ours, "
        "with the paper's memo rules and ours (docs/reproduce.md)");
    sub->add_flag("--quick", quick_, "every figure on a reduced set (at most about 15 minutes on 2 cores)");
    out_opt_ = sub->add_option("--out", out_, "output directory (default ./mortonplan-reproduce)");
    from_opt_ = sub->add_option("--from", from_, "redraw the report of an earlier run's directory; runs nothing");
    shard_opt_ = sub->add_option("--shard", shard_, "I/N: run only the I-th of N parts (merge them with `merge`)");
    jobs_opt_ =
        sub->add_option("--jobs", jobs_, "bench threads and valgrind processes at once, 1..256 (default: all cores)");
    us101_opt_ = sub->add_option("--us101", us101_,
                                 "USA_US101-20_1_T-1.xml, or 'none' (default: found under ../shared or "
                                 "$MORTONPLAN_SHARED)");
    configs_opt_ = sub->add_option("--configs", configs_,
                                   "comma-separated subset of the 12 configurations (e.g. l100_T10_N5,l200_T100_N20)");
    parts_opt_ = sub->add_option("--parts", parts_,
                                 "native,cycles (default both): the native part (wall time) and/or the cycle-level "
                                 "part (under valgrind)");
    sub->add_option("--valgrind", valgrind_, "the valgrind binary (default valgrind)");
    resume_opt_ = sub->add_flag("--resume", resume_,
                                "continue an interrupted run in --out (same options and binary): keep its finished "
                                "runs, run the rest");
    merge_ = sub->add_subcommand("merge", "join the directories of --shard runs (all shards 1..N) and draw the report");
    merge_->add_option("dirs", merge_dirs_, "the shard directories")->required();
    merge_->add_option("--out", merge_out_, "the merged directory")->required();
  }

  int run() override {
    if (merge_->parsed()) {
      for (CLI::Option* o :
           {out_opt_, from_opt_, shard_opt_, jobs_opt_, us101_opt_, configs_opt_, parts_opt_, resume_opt_})
        if (o->count()) throw InputError(o->get_name() + ": not allowed before 'merge' (give merge --out DIR)");
      std::vector<fs::path> dirs(merge_dirs_.begin(), merge_dirs_.end());
      merge_shards(dirs, merge_out_);
      return report(merge_out_, true);
    }
    if (from_opt_->count()) {
      for (CLI::Option* o : {out_opt_, shard_opt_, jobs_opt_, us101_opt_, configs_opt_, parts_opt_, resume_opt_})
        if (o->count()) throw InputError(o->get_name() + ": not allowed with --from (it runs nothing)");
      if (quick_) throw InputError("--quick: not allowed with --from (the run directory says what was run)");
      return report(from_, true);
    }
    ReproduceRequest rq;
    rq.protocol = quick_ ? ReproduceProtocol::quick_set() : ReproduceProtocol::full();
    if (configs_opt_->count()) {
      std::vector<std::string> chosen;
      for (std::string_view c : split(configs_, ',')) {
        if (c.empty()) throw InputError("--configs: empty configuration name in '" + configs_ + "'");
        chosen.emplace_back(c);
      }
      rq.protocol.restrict_to(chosen);
    }
    if (parts_opt_->count()) {
      rq.protocol.native = rq.protocol.cycles = false;
      for (std::string_view part : split(parts_, ',')) {
        if (part == "native")
          rq.protocol.native = true;
        else if (part == "cycles")
          rq.protocol.cycles = true;
        else
          throw InputError("--parts: expected native and/or cycles (comma-separated), got '" + parts_ + "'");
      }
    }
    rq.out = out_opt_->count() ? fs::path(out_) : fs::path("mortonplan-reproduce");
    if (shard_opt_->count()) rq.shard = parse_shard(shard_);
    rq.jobs = jobs_opt_->count() ? unsigned(parse_integer_in(jobs_, "--jobs", 1, 256))
                                 : std::max(1u, std::thread::hardware_concurrency());
    if (us101_opt_->count()) {
      if (us101_ != "none") {
        load_scenario(us101_);  // its own one-line error for a bad file
        rq.us101 = fs::absolute(us101_);
      }
    } else {
      rq.us101 = find_us101();
      if (!rq.us101)
        std::cerr << "mortonplan reproduce: USA_US101-20_1_T-1.xml not found under ../shared or $MORTONPLAN_SHARED; "
                     "its figures are left out (give --us101 FILE)\n";
    }
    rq.valgrind = valgrind_;
    rq.resume = resume_;
    rq.mortonplan = self_binary("reproduce");
    rq.machine = describe_machine();
    const bool tty = ::isatty(STDERR_FILENO) == 1;
    std::string last_part;
    int last_percent = -1;
    double last_line_s = 0.0;
    rq.progress = [&](const ReproduceProgress& p) {
      const int width = 30, filled = int(p.fraction * width + 0.5);
      const std::string eta = p.eta_s < 0 ? "?" : format_fixed(p.eta_s / 60.0, 1) + " min";
      if (tty) {
        std::fprintf(stderr, "\r[%s%s] %3.0f%% ETA %s  %s %zu/%zu\033[K", std::string(filled, '#').c_str(),
                     std::string(width - filled, '.').c_str(), 100.0 * p.fraction, eta.c_str(), p.part.c_str(),
                     p.part_done, p.part_total);
        if (p.fraction >= 1.0) std::fputc('\n', stderr);
      } else if (p.part != last_part || int(p.fraction * 100) != last_percent || p.elapsed_s - last_line_s >= 300.0) {
        // A log line per part, per whole percent, and at least every 5 minutes while jobs finish: a
        // full run takes many hours and its log should show that it moves.
        std::fprintf(stderr, "mortonplan reproduce: %3.0f%% at %.1f min, ETA %s  %s %zu/%zu\n", 100.0 * p.fraction,
                     p.elapsed_s / 60.0, eta.c_str(), p.part.c_str(), p.part_done, p.part_total);
        last_line_s = p.elapsed_s;
      }
      last_part = p.part;
      last_percent = int(p.fraction * 100);
      std::fflush(stderr);
    };
    run_reproduce(rq);
    if (rq.shard.count > 1) {
      std::cout << "shard " << rq.shard.index << "/" << rq.shard.count << " done in " << rq.out.string()
                << "; join all shards with: mortonplan reproduce merge DIR... --out DIR\n";
      return 0;
    }
    return report(rq.out, true);
  }

 private:
  bool quick_ = false, resume_ = false;
  std::string out_, from_, shard_, jobs_, us101_, configs_, parts_, valgrind_ = "valgrind", merge_out_;
  std::vector<std::string> merge_dirs_;
  CLI::Option *out_opt_ = nullptr, *from_opt_ = nullptr, *shard_opt_ = nullptr, *jobs_opt_ = nullptr,
              *us101_opt_ = nullptr, *configs_opt_ = nullptr, *parts_opt_ = nullptr, *resume_opt_ = nullptr;
  CLI::App* merge_ = nullptr;
};

}  // namespace

std::unique_ptr<Command> make_reproduce_command() { return std::make_unique<ReproduceCommand>(); }

}  // namespace mortonplan::cli
