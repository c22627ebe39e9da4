// `mortonplan reproduce`, phase 1: the runs (include/mortonplan/eval/reproduce.hpp).
#include "mortonplan/eval/reproduce.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>

#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/eval/bench_runner.hpp"
#include "mortonplan/eval/detail/reproduce_files.hpp"
#include "mortonplan/eval/process.hpp"
#include "mortonplan/eval/profile.hpp"
#include "mortonplan/io/commonroad_reader.hpp"
#include "mortonplan/io/commonroad_writer.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "mortonplan/version.hpp"

namespace mortonplan {
namespace {

namespace fs = std::filesystem;
using detail::ReproduceVariant;

SyntheticConfig config_by_key(const std::string& key) {
  for (const SyntheticConfig& s : paper_suite_configs())
    if (synthetic_config_key(s) == key) return s;
  throw InputError("--configs: unknown configuration '" + key + "' (known: " + join(detail::suite_config_keys(), ", ") +
                   ")");
}

/// One scenario of the run: its file, configuration, and index within the configuration (s1 = 1).
struct RunScenario {
  fs::path file;
  std::string config;
  unsigned index = 0;  ///< 1.. for synthetic scenarios; 0 for US101
};

/// Expected cost of one job relative to a native run of our baseline, for the progress estimate
/// only (measured roughly: valgrind ~250x, the paper-style baseline ~5x, the paper's rules ~10x).
double job_weight(bool cycles, bool paper_rules, bool paper_baseline, bool us101) {
  return (cycles ? 250.0 : 1.0) * (paper_rules ? 10.0 : 1.0) * (paper_baseline ? 5.0 : 1.0) * (us101 ? 2.0 : 1.0);
}

/// The part of a run (a run_bench or run_profile call) that progress reports on.
struct Part {
  std::string name;
  std::size_t jobs = 0;
  double weight = 0.0;  ///< per job
};

class Progress {
 public:
  explicit Progress(const std::function<void(const ReproduceProgress&)>& sink) : sink_(sink) {}
  void plan(const Part& p) { total_ += double(p.jobs) * p.weight; }
  /// A callback for run_bench / run_profile that reports the part's progress.
  std::function<void(std::size_t, std::size_t)> part(const Part& p) {
    if (!sink_) return {};
    const double before = done_;
    done_ += double(p.jobs) * p.weight;
    return [this, p, before](std::size_t done, std::size_t total) {
      ReproduceProgress r;
      r.part = p.name;
      r.part_done = done;
      r.part_total = total;
      const double w = before + double(done) * p.weight;
      r.fraction = total_ > 0 ? std::min(1.0, w / total_) : 1.0;
      r.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      if (r.fraction > 0.0 && done > 0) r.eta_s = r.elapsed_s * (1.0 - r.fraction) / r.fraction;
      sink_(r);
    };
  }

 private:
  const std::function<void(const ReproduceProgress&)>& sink_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  double total_ = 0.0, done_ = 0.0;
};

nlohmann::json tagged(nlohmann::json row, const std::string& part, const ReproduceVariant& v) {
  row["part"] = part;
  row["baseline"] = v.baseline;
  row["rules"] = v.rules;
  row["variant"] = v.label;
  return row;
}

/// What identifies one job's record in runs.jsonl: part, baseline, rules, variant, scenario file name,
/// seed.
std::string job_key(const std::string& part, const ReproduceVariant& v, const fs::path& scenario, std::uint64_t seed) {
  return part + "|" + v.baseline + "|" + v.rules + "|" + v.label + "|" + scenario.filename().string() + "|" +
         std::to_string(seed);
}
std::string job_key(const nlohmann::json& row) {
  ReproduceVariant v;
  v.baseline = row.at("baseline").get<std::string>();
  v.rules = row.at("rules").get<std::string>();
  v.label = row.at("variant").get<std::string>();
  return job_key(row.at("part").get<std::string>(), v, fs::path(row.at("scenario").get<std::string>()),
                 row.at("seed").get<std::uint64_t>());
}

/// The records an interrupted run left (--resume): each kept line by its job key. Cycle-level error
/// records are dropped (a run killed with the process, or worth retrying); so is a line cut short
/// by the kill.
struct EarlierRecords {
  std::map<std::string, std::string> lines;
  std::size_t dropped = 0;
};

EarlierRecords read_earlier_records(const fs::path& file) {
  EarlierRecords e;
  std::ifstream in(file, std::ios::binary);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    try {
      const nlohmann::json row = nlohmann::json::parse(line);
      if (row.value("part", "") == "cycles" && row.value("error", false)) {
        ++e.dropped;
        continue;
      }
      e.lines[job_key(row)] = line;
    } catch (const nlohmann::json::exception&) {
      ++e.dropped;
    }
  }
  return e;
}

/// --resume: the earlier run must be the same evaluation (protocol but for its parts, shard, US101
/// file, build of mortonplan); the parts become the union of both.
void check_resumable(const detail::ReproduceMeta& old, const detail::ReproduceMeta& now, const fs::path& dir) {
  ReproduceProtocol a = old.protocol, b = now.protocol;
  a.native = b.native = a.cycles = b.cycles = false;
  std::string what;
  if (!(a == b))
    what = "protocol (--quick, --configs)";
  else if (!(old.shard == now.shard))
    what = "shard";
  else if (fs::path(old.us101).filename() != fs::path(now.us101).filename())
    what = "US101 file";
  else if (old.binary != now.binary)
    what = "build of mortonplan (" + old.binary + ", now " + now.binary + ")";
  if (!what.empty())
    throw InputError("--resume: " + dir.string() + " was started with a different " + what +
                     "; resume with the same options and binary, or start a new --out");
}

/// A native part: one variant over a set of scenarios and seeds (one run_bench call).
struct NativePart {
  Part part;
  std::vector<fs::path> files;  ///< of `scenarios`, for the records' keys
  std::span<const Scenario> scenarios;
  std::uint64_t seeds;
  ReproduceVariant variant;
  bool us101;
};

/// A cycle-level part: variants over scenario files and seeds (one run_profile call).
struct CyclePart {
  Part part;
  std::vector<fs::path> files;
  std::uint64_t seeds;
  std::vector<ReproduceVariant> variants;
  bool us101;
};

bool listed(const std::vector<std::string>& list, const std::string& c) {
  return std::find(list.begin(), list.end(), c) != list.end();
}

/// One run of `mortonplan reproduce`, in the steps run_reproduce takes in order.
class ReproduceRun {
 public:
  explicit ReproduceRun(const ReproduceRequest& rq)
      : rq_(rq), p_(rq.protocol), runs_file_(rq.out / detail::kRunsFile) {}

  /// Everything that can fail before a run: the configurations, the output directory, the US101 file.
  void check_request() {
    for (const std::string& c : p_.configs) config_by_key(c);
    auto subset = [](const std::vector<std::string>& part, const std::vector<std::string>& whole, const char* what) {
      for (const std::string& c : part)
        if (!listed(whole, c))
          throw std::logic_error(std::string("reproduce protocol: ") + what + " '" + c + "' not in the larger set");
    };
    subset(p_.cycle_configs, p_.configs, "cycle configuration");
    subset(p_.paper_rules_cycle_configs, p_.cycle_configs, "paper-rules cycle configuration");
    std::error_code ec;
    fs::create_directories(rq_.out / "scenarios", ec);
    if (ec || !fs::is_directory(rq_.out / "scenarios"))
      throw InputError("--out: cannot create directory " + (rq_.out / "scenarios").string() +
                       (ec ? " (" + ec.message() + ")" : ""));
    if (rq_.us101) us101_ = read_commonroad(*rq_.us101);  // a bad file fails here, before any run
  }

  /// The scenario list (configuration-major, then index; US101 last): this shard's part of it is
  /// written to DIR/scenarios.
  void write_scenarios() {
    const unsigned per_config = std::max(p_.native_scenarios, p_.cycle_scenarios);
    std::size_t position = 0;
    auto take = [&] { return position++ % rq_.shard.count == rq_.shard.index - 1; };
    for (const std::string& key : p_.configs) {
      for (unsigned s = 1; s <= per_config; ++s) {
        if (!take()) continue;
        SyntheticConfig c = config_by_key(key);
        c.seed = s;
        const fs::path file = rq_.out / "scenarios" / (synthetic_name(c) + ".xml");
        write_commonroad(generate_synthetic(c), file);
        mine_.push_back({file, key, s});
      }
    }
    us101_mine_ = us101_ && take();
  }

  /// meta.json's content; with --resume, the earlier run's records and parts.
  void start_meta() {
    meta_.version = kVersion;
    meta_.machines = {rq_.machine};
    meta_.protocol = p_;
    meta_.shard = rq_.shard;
    meta_.us101 = rq_.us101 ? rq_.us101->string() : "";
    meta_.binary = file_digest(rq_.mortonplan);
    meta_.complete = false;
    if (rq_.resume && fs::exists(rq_.out / detail::kMetaFile)) {
      const detail::ReproduceMeta old = detail::read_meta(rq_.out);
      check_resumable(old, meta_, rq_.out);
      meta_.protocol.native = old.protocol.native || p_.native;
      meta_.protocol.cycles = old.protocol.cycles || p_.cycles;
      for (const std::string& m : old.machines)
        if (!listed(meta_.machines, m)) meta_.machines.push_back(m);
      earlier_ = read_earlier_records(runs_file_);
      earlier_elapsed_s_ = old.elapsed_s;
    }
    started_ = std::chrono::steady_clock::now();
  }

  /// The parts, planned first so that the progress estimate knows the whole. Under the paper's rules
  /// the cycle-level runs are a part of their own, without the baseline: their speedups come from the
  /// baseline's runs of the same scenarios and seeds in the part before (the report pairs them).
  void plan_parts() {
    const ReproduceProtocol& parts = meta_.protocol;  // what this run completes: native, cycles
    for (const RunScenario& s : mine_) {
      if (parts.native && s.index <= p_.native_scenarios)
        native_scenarios_.push_back(read_commonroad(s.file)), native_files_.push_back(s.file);
      if (parts.cycles && s.index <= p_.cycle_scenarios && listed(p_.cycle_configs, s.config)) {
        cycle_files_.push_back(s.file);
        if (listed(p_.paper_rules_cycle_configs, s.config)) paper_cycle_files_.push_back(s.file);
      }
    }
    for (const ReproduceSetting& b : reproduce_baselines()) {
      const std::vector<ReproduceVariant> vs = detail::reproduce_variants(b.key);
      add_native(b, vs, native_scenarios_, native_files_, p_.native_seeds, false);
      if (parts.native && us101_mine_)
        add_native(b, vs, std::span<const Scenario>(&*us101_, 1), {*rq_.us101}, p_.us101_native_seeds, true);
      add_cycles(b, vs, cycle_files_, p_.cycle_seeds, false, false);
      add_cycles(b, vs, paper_cycle_files_, p_.cycle_seeds, true, false);
      if (parts.cycles && us101_mine_) {
        add_cycles(b, vs, {*rq_.us101}, p_.us101_cycle_seeds, false, true);
        if (p_.us101_paper_rules_cycles) add_cycles(b, vs, {*rq_.us101}, p_.us101_cycle_seeds, true, true);
      }
    }
  }

  /// With --resume: a native part whose every record is there is kept whole, any other is run again
  /// (its records are written when it ends); a cycle-level job is skipped when its record is there.
  void mark_done() {
    native_done_.assign(native_parts_.size(), false);
    for (std::size_t i = 0; i < native_parts_.size(); ++i) {
      const NativePart& n = native_parts_[i];
      std::vector<std::string> keys;
      for (const fs::path& f : n.files)
        for (std::uint64_t seed = 1; seed <= n.seeds; ++seed) keys.push_back(job_key("native", n.variant, f, seed));
      native_done_[i] =
          std::all_of(keys.begin(), keys.end(), [&](const std::string& k) { return earlier_.lines.count(k); });
      if (native_done_[i]) done_.insert(keys.begin(), keys.end());
    }
    cycle_left_.assign(cycle_parts_.size(), 0);
    for (std::size_t i = 0; i < cycle_parts_.size(); ++i) {
      const CyclePart& c = cycle_parts_[i];
      for (std::size_t s = 0; s < c.files.size(); ++s)
        for (std::uint64_t seed = 1; seed <= c.seeds; ++seed)
          for (std::size_t v = 0; v < c.variants.size(); ++v) {
            const std::string k = job_key("cycles", c.variants[v], c.files[s], seed);
            if (earlier_.lines.count(k))
              done_.insert(k);
            else
              ++cycle_left_[i];
          }
    }
  }

  /// runs.jsonl, starting with the records this run keeps; the first checkpoint of meta.json.
  void open_records() {
    runs_.open(runs_file_, std::ios::binary | std::ios::trunc);
    if (!runs_) throw InputError("--out: cannot write " + runs_file_.string());
    for (const auto& [key, line] : earlier_.lines)
      if (done_.count(key)) runs_ << line << '\n';
    if (!runs_.flush()) throw InputError("--out: cannot write " + runs_file_.string());
    checkpoint();
  }

  void plan_progress(Progress& progress) const {
    for (std::size_t i = 0; i < native_parts_.size(); ++i)
      if (!native_done_[i]) progress.plan(native_parts_[i].part);
    for (std::size_t i = 0; i < cycle_parts_.size(); ++i)
      if (cycle_left_[i] > 0) progress.plan({cycle_parts_[i].part.name, cycle_left_[i], cycle_parts_[i].part.weight});
  }

  void run_native_parts(Progress& progress) {
    for (std::size_t i = 0; i < native_parts_.size(); ++i) {
      if (native_done_[i]) continue;
      const NativePart& n = native_parts_[i];
      BenchRequest b;
      b.scenarios = n.scenarios;
      b.planners = {n.variant.planner};
      b.seeds = n.seeds;
      b.threads = rq_.jobs;
      b.params = n.variant.params;
      if (n.us101) b.constraints.max_speed_mps = p_.us101_max_speed_mps;
      b.constraints.ignore_traffic_rules = true;  // the paper's setting
      b.progress = progress.part(n.part);
      const BenchOutcome out = run_bench(b);
      for (const BenchRow& row : out.rows) {
        nlohmann::json j = tagged(bench_row_to_json(row), "native", n.variant);
        j.erase("path");  // validated here (valid, validation); the paths would make the file 100x larger
        write_row(j);
      }
      checkpoint();
    }
  }

  void run_cycle_parts(Progress& progress) {
    const fs::path work = rq_.out / "work";
    std::error_code ec;
    fs::remove_all(work, ec);  // job directories of an interrupted run
    for (std::size_t i = 0; i < cycle_parts_.size(); ++i) {
      if (cycle_left_[i] == 0) continue;
      const ProfileOutcome out = run_profile(profile_request(cycle_parts_[i], cycle_left_[i], work, progress));
      if (out.summary.errors == 0) fs::remove_all(work, ec);
    }
  }

  void finish() {
    runs_.close();
    meta_.complete = true;
    checkpoint();
  }

 private:
  void add_native(const ReproduceSetting& b, const std::vector<ReproduceVariant>& vs, std::span<const Scenario> sc,
                  const std::vector<fs::path>& files, std::uint64_t seeds, bool is_us101) {
    if (sc.empty()) return;
    for (const ReproduceVariant& v : vs) {
      if (v.cycles_only || (v.rules == "paper" && !listed(p_.paper_rules_variants, v.label))) continue;
      const std::string where = is_us101 ? "US101" : "suite";
      native_parts_.push_back({{"native " + where + ", " + b.key + " baseline, " + v.title(), sc.size() * seeds,
                                job_weight(false, v.rules == "paper", b.key == "paper", is_us101)},
                               files,
                               sc,
                               seeds,
                               v,
                               is_us101});
    }
  }

  void add_cycles(const ReproduceSetting& b, const std::vector<ReproduceVariant>& vs,
                  const std::vector<fs::path>& files, std::uint64_t seeds, bool paper_rules, bool is_us101) {
    std::vector<ReproduceVariant> chosen;
    for (const ReproduceVariant& v : vs) {
      const bool take_it = paper_rules ? v.rules == "paper" && listed(p_.paper_rules_variants, v.label)
                                       : v.rules == "ours" || v.key() == "rrt" || (v.cycles_only && !is_us101);
      if (take_it) chosen.push_back(v);
    }
    if (files.empty() || chosen.empty()) return;
    const std::string where = is_us101 ? "US101" : "suite";
    cycle_parts_.push_back(
        {{"cycles " + where + ", " + b.key + " baseline, " + (paper_rules ? "paper's" : "our") + " rules",
          files.size() * seeds * chosen.size(), job_weight(true, paper_rules, b.key == "paper", is_us101)},
         files,
         seeds,
         chosen,
         is_us101});
  }

  ProfileRequest profile_request(const CyclePart& c, std::size_t left, const fs::path& work, Progress& progress) {
    ProfileRequest pr;
    pr.scenarios = c.files;
    for (const ReproduceVariant& v : c.variants) {
      ProfileVariant pv;
      pv.label = v.key();
      pv.planner = v.planner;
      pv.params = v.params;
      pv.free_functions = v.free_functions;
      pr.variants.push_back(pv);
    }
    pr.seeds = c.seeds;
    pr.jobs = std::max(1u, rq_.jobs);
    pr.valgrind = rq_.valgrind;
    pr.mortonplan = rq_.mortonplan;
    // Under valgrind a run is 50-100x slower: no wall-clock limit (the iteration limit bounds it).
    pr.params = {{"time-limit", "86400"}};
    pr.extra_args = {"--ignore-traffic-rules"};  // the paper's setting
    if (c.us101) pr.extra_args.insert(pr.extra_args.end(), {"--max-speed", format_general(p_.us101_max_speed_mps, 17)});
    pr.work_dir = work;
    pr.progress = progress.part({c.part.name, left, c.part.weight});
    pr.select = [this, &c](const ProfileJob& j) {
      return !done_.count(job_key("cycles", c.variants[j.variant], c.files[j.scenario], j.seed));
    };
    // Each record is written as soon as its job ends, so that a killed run loses only the jobs in
    // flight (--resume). Speedups are the report's: it pairs each run with the baseline's run of
    // the same scenario and seed, whichever part and process made it.
    pr.on_record = [this, &c](const ProfileRecord& r) {
      const auto it = std::find_if(c.variants.begin(), c.variants.end(),
                                   [&](const ReproduceVariant& v) { return v.key() == r.variant; });
      nlohmann::json row = tagged(profile_record_to_json(r), "cycles", *it);
      row.erase("speedup");
      row.erase("length_ratio");
      write_row(row);
      checkpoint();
    };
    return pr;
  }

  void write_row(const nlohmann::json& row) {
    runs_ << row.dump() << '\n';
    if (!runs_.flush()) throw InputError("--out: cannot write " + runs_file_.string());
  }

  /// meta.json's elapsed time counts this attempt up to its last record, so that an attempt killed
  /// before its end (a session of a multi-session run) still adds its time.
  void checkpoint() {
    meta_.elapsed_s =
        earlier_elapsed_s_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    detail::write_meta(meta_, rq_.out);
  }

  const ReproduceRequest& rq_;
  const ReproduceProtocol& p_;
  const fs::path runs_file_;
  std::optional<Scenario> us101_;
  std::vector<RunScenario> mine_;
  bool us101_mine_ = false;
  detail::ReproduceMeta meta_;
  EarlierRecords earlier_;
  double earlier_elapsed_s_ = 0.0;
  std::chrono::steady_clock::time_point started_;
  std::vector<Scenario> native_scenarios_;  ///< spans of it are in native_parts_: filled before them
  std::vector<fs::path> native_files_, cycle_files_, paper_cycle_files_;
  std::vector<NativePart> native_parts_;
  std::vector<CyclePart> cycle_parts_;
  std::set<std::string> done_;  ///< keys of the jobs whose records are kept
  std::vector<bool> native_done_;
  std::vector<std::size_t> cycle_left_;
  std::ofstream runs_;
};

}  // namespace

void run_reproduce(const ReproduceRequest& rq) {
  ReproduceRun run(rq);
  run.check_request();
  run.write_scenarios();
  run.start_meta();
  run.plan_parts();
  run.mark_done();
  run.open_records();
  Progress progress(rq.progress);
  run.plan_progress(progress);
  run.run_native_parts(progress);
  run.run_cycle_parts(progress);
  run.finish();
}

}  // namespace mortonplan
