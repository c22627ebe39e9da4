// `mortonplan profile`: the cycle-level evaluation (include/mortonplan/eval/profile.hpp, docs/hardware.md).
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <thread>

#include "cli_common.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/eval/bench_runner.hpp"
#include "mortonplan/eval/profile.hpp"

namespace mortonplan::cli {
namespace {

class ProfileCommand : public Command {
 public:
  void add_to(CLI::App& app) override {
    sub = app.add_subcommand(
        "profile",
        "cycle-level evaluation under valgrind: instructions, cache misses and modelled cycles of each variant "
        "(the baseline first), speedups over it (docs/hardware.md)");
    sub->add_option("inputs", inputs_, "scenario files and/or directories (all *.xml inside, sorted)")->required();
    sub->add_option("--variant", variants_,
                    "repeatable: [LABEL=]PLANNER[:KEY=VALUE,...]; the first is the baseline (default: rrt, "
                    "sw-linear=rrt-morton:store=linear, sw-hashed=rrt-morton:store=hashed, "
                    "hw-cam=rrt-morton:store=cam)");
    sub->add_option("--free", free_,
                    "repeatable: LABEL=PATTERN, what-if analysis: the variant LABEL does not count the instructions "
                    "of functions matching PATTERN (callgrind wildcards on demangled names), as if they were free");
    seeds_opt_ = sub->add_option("--seeds", seeds_, "seeds 1..R per scenario and variant, 1..1000 (default 1)");
    jobs_opt_ = sub->add_option("--jobs", jobs_, "valgrind processes at once, 1..256 (default: all cores)");
    json_opt_ = sub->add_option("--json", json_,
                                "write one JSON object per run to FILE (JSONL, '-' = stdout; table on stderr)");
    sub->add_option("--valgrind", valgrind_, "the valgrind binary (default valgrind)");
    sub->add_option("--work-dir", work_dir_, "scratch directory (default: a fresh one under the system temp dir)");
    sub->add_flag("--keep-files", keep_, "keep each run's callgrind outputs in the work directory");
    sub->add_option("--clock-ghz", clock_, "modelled clock [GHz] (default 2)");
    sub->add_option("--l1i", l1i_, "L1 instruction cache BYTES,WAYS,LINE (default 32768,4,64)");
    sub->add_option("--l1d", l1d_, "L1 data cache BYTES,WAYS,LINE (default 32768,8,64)");
    sub->add_option("--l2", l2_, "L2 cache BYTES,WAYS,LINE (default 262144,8,64)");
    sub->add_option("--l3", l3_, "L3 cache BYTES,WAYS,LINE (default 8388608,16,64)");
    sub->add_option("--l2-latency", l2_lat_, "cycles added per L1 miss (default 20)");
    sub->add_option("--l3-latency", l3_lat_, "cycles added per L2 miss (default 20)");
    sub->add_option("--memory-latency", mem_lat_, "cycles added per L3 miss (default 100: DDR3-1600 at 2 GHz)");
    problem_.add_to(*sub);
    constraints_.add_to(*sub);
    params_.add_to(*sub);
  }

  int run() override {
    ProfileRequest rq;
    if (variants_.empty()) {
      rq.variants = default_variants();
    } else {
      for (const std::string& v : variants_) rq.variants.push_back(parse_variant(v));
    }
    for (const std::string& f : free_) {
      const std::size_t eq = f.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == f.size())
        throw InputError("--free: expected LABEL=PATTERN, got '" + f + "'");
      bool found = false;
      for (ProfileVariant& v : rq.variants) {
        if (v.label != f.substr(0, eq)) continue;
        v.free_functions.push_back(f.substr(eq + 1));
        found = true;
      }
      if (!found) throw InputError("--free: no variant labelled '" + f.substr(0, eq) + "'");
    }
    rq.seeds = seeds_opt_->count() ? static_cast<std::uint64_t>(parse_integer_in(seeds_, "--seeds", 1, 1000)) : 1;
    rq.jobs = jobs_opt_->count() ? static_cast<unsigned>(parse_integer_in(jobs_, "--jobs", 1, 256))
                                 : std::max(1u, std::thread::hardware_concurrency());
    rq.valgrind = valgrind_;
    MachineModel& m = rq.machine;
    if (!clock_.empty()) m.clock_ghz = parse_real_in(clock_, "--clock-ghz", 1e-3, 1e3);
    if (!l1i_.empty()) m.l1i = parse_cache_geometry(l1i_, "--l1i");
    if (!l1d_.empty()) m.l1d = parse_cache_geometry(l1d_, "--l1d");
    if (!l2_.empty()) m.l2 = parse_cache_geometry(l2_, "--l2");
    if (!l3_.empty()) m.l3 = parse_cache_geometry(l3_, "--l3");
    if (!l2_lat_.empty()) m.l2_latency = unsigned(parse_integer_in(l2_lat_, "--l2-latency", 0, 1000000));
    if (!l3_lat_.empty()) m.l3_latency = unsigned(parse_integer_in(l3_lat_, "--l3-latency", 0, 1000000));
    if (!mem_lat_.empty()) m.memory_latency = unsigned(parse_integer_in(mem_lat_, "--memory-latency", 0, 1000000));
    rq.params = params_.given();
    // Under valgrind a run is ~50-100x slower: no wall-clock limit unless one is asked for (the
    // iteration limit still bounds every run, and a time limit would make counts machine-dependent).
    bool has_limit = false;
    for (const auto& kv : rq.params) has_limit = has_limit || kv.first == "time-limit";
    if (!has_limit) rq.params.emplace_back("time-limit", "86400");
    rq.extra_args = constraint_option_args(constraints_.options());
    if (problem_.id())
      rq.extra_args.insert(rq.extra_args.end(), {"--planning-problem", std::to_string(*problem_.id())});
    for (const auto& f : collect_scenario_files(inputs_)) {
      load_scenario(f.string());  // a bad file fails here, with its own message, before any valgrind run
      rq.scenarios.push_back(f);
    }
    rq.mortonplan = self_binary("profile");
    // A temp dir of our own is removed on every way out (errors included), unless files are kept
    // or a run failed (its files are then left for inspection).
    struct Scratch {
      std::filesystem::path dir;
      bool remove = false;
      ~Scratch() {
        std::error_code ec;
        if (remove) std::filesystem::remove_all(dir, ec);
      }
    } scratch;
    if (work_dir_.empty()) {
      std::string tmpl = (std::filesystem::temp_directory_path() / "mortonplan-profile-XXXXXX").string();
      if (!::mkdtemp(tmpl.data())) throw InputError("profile: cannot create a scratch directory in the temp dir");
      rq.work_dir = scratch.dir = tmpl;
      scratch.remove = !keep_;
    } else {
      rq.work_dir = work_dir_;
    }
    rq.keep_files = keep_;
    JsonlOutput jsonl(given_value(json_opt_, json_));
    if (::isatty(STDERR_FILENO) == 1) {
      rq.progress = [](std::size_t done, std::size_t total) {
        std::fprintf(stderr, "\r%zu/%zu valgrind runs", done, total);
        if (done == total) std::fputc('\n', stderr);
        std::fflush(stderr);
      };
    }
    const ProfileOutcome out = run_profile(rq);
    if (out.summary.errors > 0) {
      scratch.remove = false;
      std::cerr << "mortonplan profile: the failed runs' files (valgrind's stderr, plan.json) are in "
                << rq.work_dir.string() << "\n";
    }
    for (const ProfileRecord& r : out.records) jsonl.write(profile_record_to_json(r));
    jsonl.finish();
    (jsonl.to_stdout() ? std::cerr : std::cout) << format_profile_summary(out.summary, rq.machine) << std::flush;
    return out.summary.errors == 0 ? 0 : 1;
  }

 private:
  std::vector<std::string> inputs_, variants_, free_;
  std::string seeds_, jobs_, json_, valgrind_ = "valgrind", work_dir_;
  std::string clock_, l1i_, l1d_, l2_, l3_, l2_lat_, l3_lat_, mem_lat_;
  bool keep_ = false;
  CLI::Option* json_opt_ = nullptr;
  CLI::Option *seeds_opt_ = nullptr, *jobs_opt_ = nullptr;
  ProblemFlag problem_;
  ConstraintFlags constraints_;
  ParamFlags params_;
};

}  // namespace

std::unique_ptr<Command> make_profile_command() { return std::make_unique<ProfileCommand>(); }

}  // namespace mortonplan::cli
