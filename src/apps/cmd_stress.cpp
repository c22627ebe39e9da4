// `mortonplan stress`: a thin layer over run_stress (src/eval/stress.cpp).
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <thread>

#include "cli_common.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/eval/stress.hpp"
#include "mortonplan/io/commonroad_writer.hpp"

namespace mortonplan::cli {
namespace {

/// A comma-separated list for `flag`: the names between commas, none empty.
std::vector<std::string> name_list(const std::string& s, const std::string& flag) {
  std::vector<std::string> out;
  for (const std::string_view item : split(s, ',')) {
    if (item.empty()) throw InputError(flag + ": empty name in '" + s + "'");
    out.emplace_back(item);
  }
  return out;
}

class StressCommand : public Command {
 public:
  void add_to(CLI::App& app) override {
    sub = app.add_subcommand(
        "stress", "plan many generated scenarios with every planner and store; judge each solved path twice");
    runs_opt_ = sub->add_option("--runs", runs_, "number of runs, 1..100000000 (default 100000)");
    first_opt_ = sub->add_option("--first", first_,
                                 "index of the first run, >= 0 (default 0; --first I --runs 1 "
                                 "redoes run I)");
    seed_opt_ = sub->add_option("--seed", seed_, "stress seed, integer >= 0 (default 1)");
    threads_opt_ = sub->add_option("--threads", threads_, "worker threads, 1..1024 (default: all cores)");
    const std::string names = join(planner_table(), ", ", &PlannerInfo::name);
    sub->add_option("--planners", planners_, "comma-separated planner names (default: every one: " + names + ")");
    sub->add_option("--store", stores_,
                    "comma-separated stores drawn for the planners that take one: linear, hashed, cam, none "
                    "(default: all four)");
    limit_opt_ = sub->add_option("--time-limit", time_limit_, "time-limit of a run [s], 0.001..86400 (default 0.05)");
    tiny_opt_ = sub->add_option("--tiny-time-limit", tiny_limit_,
                                "time-limit of the tiny-limit runs [s], 0.001..86400 (default 0.002)");
    fraction_opt_ =
        sub->add_option("--tiny-fraction", tiny_fraction_, "share of runs with the tiny limit, 0..1 (default 0.1)");
    iter_opt_ = sub->add_option("--max-iterations", max_iterations_,
                                "max-iterations of every run, 1..1000000000 (default 5000)");
    json_opt_ =
        sub->add_option("--json", json_,
                        "write one JSON line per invalid, rejected or failed-with-error run, with what reproduces it "
                        "(FILE, '-' = stdout; the table then on stderr)");
    summary_opt_ = sub->add_option("--summary", summary_, "write the table's figures as one JSON object to FILE");
    out_opt_ = sub->add_option("--out", out_, "keep the scenario XML of every invalid, rejected or error run in DIR");
  }

  int run() override {
    StressOptions o;
    if (runs_opt_->count()) o.runs = static_cast<std::uint64_t>(parse_integer_in(runs_, "--runs", 1, 100000000));
    if (first_opt_->count())
      o.first =
          static_cast<std::uint64_t>(parse_integer_in(first_, "--first", 0, std::numeric_limits<long long>::max()));
    if (seed_opt_->count()) o.seed = parse_seed(seed_, "--seed");
    o.threads = threads_opt_->count() ? static_cast<unsigned>(parse_integer_in(threads_, "--threads", 1, 1024))
                                      : std::max(1u, std::thread::hardware_concurrency());
    if (!planners_.empty()) o.planners = name_list(planners_, "--planners");
    if (!stores_.empty()) o.stores = name_list(stores_, "--store");
    if (limit_opt_->count()) o.time_limit_s = parse_real_in(time_limit_, "--time-limit", 1e-3, 86400.0);
    if (tiny_opt_->count()) o.tiny_time_limit_s = parse_real_in(tiny_limit_, "--tiny-time-limit", 1e-3, 86400.0);
    if (fraction_opt_->count()) o.tiny_fraction = parse_real_in(tiny_fraction_, "--tiny-fraction", 0.0, 1.0);
    if (iter_opt_->count()) o.max_iterations = parse_integer_in(max_iterations_, "--max-iterations", 1, 1000000000);
    check_stress_options(o);
    if (out_opt_->count()) {
      if (out_.empty()) throw InputError("--out: expected a directory name, found \"\"");
      std::error_code ec;
      std::filesystem::create_directories(out_, ec);
      if (ec || !std::filesystem::is_directory(out_, ec)) throw InputError("--out: cannot create directory " + out_);
    }
    if (summary_opt_->count()) check_output_path(summary_, "--summary", {}, true);
    JsonlOutput jsonl(given_value(json_opt_, json_));
    if (::isatty(STDERR_FILENO) == 1) {
      o.progress = [](std::size_t done, std::size_t total) {
        if (done % 100 != 0 && done != total) return;
        std::fprintf(stderr, "\r%zu/%zu runs", done, total);
        if (done == total) std::fputc('\n', stderr);
        std::fflush(stderr);
      };
    }
    const StressReport rep = run_stress(o);
    for (const StressRun& r : rep.notable) {
      jsonl.write(stress_run_to_json(r, rep.options));
      if (out_.empty()) continue;
      try {
        write_commonroad(generate_synthetic(r.c.scenario),
                         std::filesystem::path(out_) / ("stress-" + std::to_string(r.c.index) + ".xml"));
      } catch (const InputError&) {  // the generator itself failed: that run's error says why
      }
    }
    jsonl.finish();
    if (summary_opt_->count()) write_json(stress_report_to_json(rep), summary_, "--summary");
    (jsonl.to_stdout() || summary_ == "-" ? std::cerr : std::cout) << format_stress_report(rep) << std::flush;
    const StressTally& t = rep.total;
    return t.invalid == 0 && t.rejected == 0 && t.errors == 0 ? 0 : 1;
  }

 private:
  std::string runs_, first_, seed_, threads_, planners_, stores_, time_limit_, tiny_limit_, tiny_fraction_,
      max_iterations_, json_, summary_, out_;
  CLI::Option* json_opt_ = nullptr;
  CLI::Option* summary_opt_ = nullptr;
  CLI::Option* out_opt_ = nullptr;
  CLI::Option *runs_opt_ = nullptr, *first_opt_ = nullptr, *seed_opt_ = nullptr, *threads_opt_ = nullptr,
              *limit_opt_ = nullptr, *tiny_opt_ = nullptr, *fraction_opt_ = nullptr, *iter_opt_ = nullptr;
};

}  // namespace

std::unique_ptr<Command> make_stress_command() { return std::make_unique<StressCommand>(); }

}  // namespace mortonplan::cli
