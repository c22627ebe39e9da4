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

const std::vector<std::string>& all_configs() {
  static const std::vector<std::string> configs = [] {
    std::vector<std::string> c;
    for (const SyntheticConfig& s : paper_suite_configs()) c.push_back(synthetic_config_key(s));
    return c;
  }();
  return configs;
}

SyntheticConfig config_by_key(const std::string& key) {
  for (const SyntheticConfig& s : paper_suite_configs())
    if (synthetic_config_key(s) == key) return s;
  throw InputError("--configs: unknown configuration '" + key + "' (known: " + join(all_configs(), ", ") + ")");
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

}  // namespace

const std::vector<ReproduceSetting>& reproduce_baselines() {
  static const std::vector<ReproduceSetting> b = {
      {"paper", "paper-style baseline (classic kd-tree, FCL)", {{"nn", "classic"}, {"collision", "fcl"}}},
      {"ours", "our baseline (nanoflann kd-tree, BVH)", {}},
  };
  return b;
}

const std::vector<ReproduceSetting>& reproduce_rules() {
  static const std::vector<ReproduceSetting> r = {
      {"paper",
       "the paper's memo rules (newest node, shared cells, final check only)",
       {{"memo-nn", "newest"}, {"col-mask-bits", "-1"}, {"verify", "goal"}}},
      {"ours", "our memo rules (the defaults)", {}},
  };
  return r;
}

Shard parse_shard(std::string_view text) {
  const std::size_t slash = text.find('/');
  const std::string t(text);
  auto number = [&](std::string_view part) -> long long {
    if (part.empty() || part.size() > 5 ||
        !std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; }))
      throw InputError("--shard: expected I/N with 1 <= I <= N <= 10000, got '" + t + "'");
    return std::stoll(std::string(part));
  };
  if (slash == std::string_view::npos) number("");
  const long long i = number(text.substr(0, slash)), n = number(text.substr(slash + 1));
  if (i < 1 || n < 1 || n > 10000 || i > n)
    throw InputError("--shard: expected I/N with 1 <= I <= N <= 10000, got '" + t + "'");
  return {unsigned(i), unsigned(n)};
}

ReproduceProtocol ReproduceProtocol::full() {
  ReproduceProtocol p;
  p.configs = p.cycle_configs = p.paper_rules_cycle_configs = all_configs();
  return p;
}

ReproduceProtocol ReproduceProtocol::quick_set() {
  ReproduceProtocol p;
  p.quick = true;
  p.configs = all_configs();
  // Native: one scenario per configuration (the paper-style baseline under the paper's rules takes
  // 2-10 s a run, half of the native part's time).
  p.native_scenarios = 1;
  p.native_seeds = 2;
  // Cycle-level: every configuration once; the paper's rules (whose runs under the paper-style
  // baseline take minutes to hours under valgrind) on the smallest map with 10 obstacles only, with
  // the two stores the paper evaluates.
  p.cycle_configs = all_configs();
  p.cycle_scenarios = 1;
  p.cycle_seeds = 1;
  p.paper_rules_cycle_configs = {"l100_T10_N10"};
  p.paper_rules_variants = {"sw-linear", "hw-cam"};
  p.us101_native_seeds = 3;
  p.us101_cycle_seeds = 1;
  p.us101_paper_rules_cycles = false;
  return p;
}

void ReproduceProtocol::restrict_to(const std::vector<std::string>& subset) {
  for (const std::string& c : subset)
    if (!std::count(configs.begin(), configs.end(), c))
      throw InputError("--configs: unknown configuration '" + c + "' (known: " + join(configs, ", ") + ")");
  auto keep = [&](std::vector<std::string>& list) {
    std::erase_if(list, [&](const std::string& c) { return !std::count(subset.begin(), subset.end(), c); });
  };
  keep(configs);
  keep(cycle_configs);
  keep(paper_rules_cycle_configs);
  if (cycle_configs.empty() && !configs.empty()) cycle_configs = {configs.front()};
}

nlohmann::json ReproduceProtocol::to_json() const {
  return {{"quick", quick},
          {"native", native},
          {"cycles", cycles},
          {"configs", configs},
          {"native_scenarios", native_scenarios},
          {"native_seeds", native_seeds},
          {"cycle_configs", cycle_configs},
          {"cycle_scenarios", cycle_scenarios},
          {"cycle_seeds", cycle_seeds},
          {"paper_rules_cycle_configs", paper_rules_cycle_configs},
          {"paper_rules_variants", paper_rules_variants},
          {"us101_native_seeds", us101_native_seeds},
          {"us101_cycle_seeds", us101_cycle_seeds},
          {"us101_paper_rules_cycles", us101_paper_rules_cycles},
          {"us101_max_speed_mps", us101_max_speed_mps}};
}

ReproduceProtocol ReproduceProtocol::from_json(const nlohmann::json& j) {
  ReproduceProtocol p;
  p.quick = j.at("quick").get<bool>();
  p.native = j.at("native").get<bool>();
  p.cycles = j.at("cycles").get<bool>();
  p.configs = j.at("configs").get<std::vector<std::string>>();
  p.native_scenarios = j.at("native_scenarios").get<unsigned>();
  p.native_seeds = j.at("native_seeds").get<unsigned>();
  p.cycle_configs = j.at("cycle_configs").get<std::vector<std::string>>();
  p.cycle_scenarios = j.at("cycle_scenarios").get<unsigned>();
  p.cycle_seeds = j.at("cycle_seeds").get<unsigned>();
  p.paper_rules_cycle_configs = j.at("paper_rules_cycle_configs").get<std::vector<std::string>>();
  p.paper_rules_variants = j.at("paper_rules_variants").get<std::vector<std::string>>();
  p.us101_native_seeds = j.at("us101_native_seeds").get<unsigned>();
  p.us101_cycle_seeds = j.at("us101_cycle_seeds").get<unsigned>();
  p.us101_paper_rules_cycles = j.at("us101_paper_rules_cycles").get<bool>();
  p.us101_max_speed_mps = j.at("us101_max_speed_mps").get<double>();
  return p;
}

void run_reproduce(const ReproduceRequest& rq) {
  const ReproduceProtocol& p = rq.protocol;
  for (const std::string& c : p.configs) config_by_key(c);
  auto subset = [](const std::vector<std::string>& part, const std::vector<std::string>& whole, const char* what) {
    for (const std::string& c : part)
      if (!std::count(whole.begin(), whole.end(), c))
        throw std::logic_error(std::string("reproduce protocol: ") + what + " '" + c + "' not in the larger set");
  };
  subset(p.cycle_configs, p.configs, "cycle configuration");
  subset(p.paper_rules_cycle_configs, p.cycle_configs, "paper-rules cycle configuration");
  std::error_code ec;
  fs::create_directories(rq.out / "scenarios", ec);
  if (ec || !fs::is_directory(rq.out / "scenarios"))
    throw InputError("--out: cannot create directory " + (rq.out / "scenarios").string() +
                     (ec ? " (" + ec.message() + ")" : ""));
  std::optional<Scenario> us101;
  if (rq.us101) us101 = read_commonroad(*rq.us101);  // a bad file fails here, before any run

  // The scenario list (configuration-major, then index; US101 last) and this shard's part of it.
  const unsigned per_config = std::max(p.native_scenarios, p.cycle_scenarios);
  std::vector<RunScenario> mine;
  std::size_t position = 0;
  auto take = [&] { return position++ % rq.shard.count == rq.shard.index - 1; };
  for (const std::string& key : p.configs) {
    for (unsigned s = 1; s <= per_config; ++s) {
      if (!take()) continue;
      SyntheticConfig c = config_by_key(key);
      c.seed = s;
      const fs::path file = rq.out / "scenarios" / (synthetic_name(c) + ".xml");
      write_commonroad(generate_synthetic(c), file);
      mine.push_back({file, key, s});
    }
  }
  const bool us101_mine = us101 && take();

  detail::ReproduceMeta meta;
  meta.version = kVersion;
  meta.machines = {rq.machine};
  meta.protocol = p;
  meta.shard = rq.shard;
  meta.us101 = rq.us101 ? rq.us101->string() : "";
  meta.binary = file_digest(rq.mortonplan);
  meta.complete = false;
  EarlierRecords earlier;
  double earlier_elapsed_s = 0.0;
  const fs::path runs_file = rq.out / detail::kRunsFile;
  if (rq.resume && fs::exists(rq.out / detail::kMetaFile)) {
    const detail::ReproduceMeta old = detail::read_meta(rq.out);
    check_resumable(old, meta, rq.out);
    meta.protocol.native = old.protocol.native || p.native;
    meta.protocol.cycles = old.protocol.cycles || p.cycles;
    for (const std::string& m : old.machines)
      if (std::find(meta.machines.begin(), meta.machines.end(), m) == meta.machines.end()) meta.machines.push_back(m);
    earlier = read_earlier_records(runs_file);
    earlier_elapsed_s = old.elapsed_s;
  }
  const ReproduceProtocol& parts = meta.protocol;  // what this run completes: native, cycles
  const auto started = std::chrono::steady_clock::now();

  // The scenarios each part runs.
  std::vector<Scenario> native_scenarios;
  std::vector<fs::path> native_files, cycle_files, paper_cycle_files;
  auto in = [](const std::vector<std::string>& list, const std::string& c) {
    return std::find(list.begin(), list.end(), c) != list.end();
  };
  for (const RunScenario& s : mine) {
    if (parts.native && s.index <= p.native_scenarios)
      native_scenarios.push_back(read_commonroad(s.file)), native_files.push_back(s.file);
    if (parts.cycles && s.index <= p.cycle_scenarios && in(p.cycle_configs, s.config)) {
      cycle_files.push_back(s.file);
      if (in(p.paper_rules_cycle_configs, s.config)) paper_cycle_files.push_back(s.file);
    }
  }

  // Parts, planned first so that the progress estimate knows the whole. Under the paper's rules the
  // cycle-level runs are a part of their own, without the baseline: their speedups come from the
  // baseline's runs of the same scenarios and seeds in the part before (the report pairs them).
  struct NativePart {
    Part part;
    std::vector<fs::path> files;  ///< of `scenarios`, for the records' keys
    std::span<const Scenario> scenarios;
    std::uint64_t seeds;
    ReproduceVariant variant;
    bool us101;
  };
  struct CyclePart {
    Part part;
    std::vector<fs::path> files;
    std::uint64_t seeds;
    std::vector<ReproduceVariant> variants;
    bool us101;
  };
  std::vector<NativePart> native_parts;
  std::vector<CyclePart> cycle_parts;
  auto chosen_paper_store = [&](const ReproduceVariant& v) { return in(p.paper_rules_variants, v.label); };
  for (const ReproduceSetting& b : reproduce_baselines()) {
    const std::vector<ReproduceVariant> vs = detail::reproduce_variants(b.key);
    auto add_native = [&](std::span<const Scenario> sc, std::vector<fs::path> files, std::uint64_t seeds,
                          bool is_us101) {
      if (sc.empty()) return;
      for (const ReproduceVariant& v : vs) {
        if (v.cycles_only || (v.rules == "paper" && !chosen_paper_store(v))) continue;
        const std::string where = is_us101 ? "US101" : "suite";
        native_parts.push_back({{"native " + where + ", " + b.key + " baseline, " + v.title(), sc.size() * seeds,
                                 job_weight(false, v.rules == "paper", b.key == "paper", is_us101)},
                                files,
                                sc,
                                seeds,
                                v,
                                is_us101});
      }
    };
    add_native(native_scenarios, native_files, p.native_seeds, false);
    if (parts.native && us101_mine)
      add_native(std::span<const Scenario>(&*us101, 1), {*rq.us101}, p.us101_native_seeds, true);

    auto add_cycles = [&](const std::vector<fs::path>& files, std::uint64_t seeds, bool paper_rules, bool is_us101) {
      std::vector<ReproduceVariant> chosen;
      for (const ReproduceVariant& v : vs) {
        const bool take_it = paper_rules ? v.rules == "paper" && chosen_paper_store(v)
                                         : v.rules == "ours" || v.key() == "rrt" || (v.cycles_only && !is_us101);
        if (take_it) chosen.push_back(v);
      }
      if (files.empty() || chosen.empty()) return;
      const std::string where = is_us101 ? "US101" : "suite";
      cycle_parts.push_back(
          {{"cycles " + where + ", " + b.key + " baseline, " + (paper_rules ? "paper's" : "our") + " rules",
            files.size() * seeds * chosen.size(), job_weight(true, paper_rules, b.key == "paper", is_us101)},
           files,
           seeds,
           chosen,
           is_us101});
    };
    add_cycles(cycle_files, p.cycle_seeds, false, false);
    add_cycles(paper_cycle_files, p.cycle_seeds, true, false);
    if (parts.cycles && us101_mine) {
      add_cycles({*rq.us101}, p.us101_cycle_seeds, false, true);
      if (p.us101_paper_rules_cycles) add_cycles({*rq.us101}, p.us101_cycle_seeds, true, true);
    }
  }

  // With --resume: a native part whose every record is there is kept whole, any other is run again
  // (its records are written when it ends); a cycle-level job is skipped when its record is there.
  std::set<std::string> done;
  std::vector<bool> native_done(native_parts.size(), false);
  for (std::size_t i = 0; i < native_parts.size(); ++i) {
    const NativePart& n = native_parts[i];
    std::vector<std::string> keys;
    for (const fs::path& f : n.files)
      for (std::uint64_t seed = 1; seed <= n.seeds; ++seed) keys.push_back(job_key("native", n.variant, f, seed));
    native_done[i] =
        std::all_of(keys.begin(), keys.end(), [&](const std::string& k) { return earlier.lines.count(k); });
    if (native_done[i]) done.insert(keys.begin(), keys.end());
  }
  auto cycle_job_done = [&](const CyclePart& c, const ProfileJob& j) {
    const std::string k = job_key("cycles", c.variants[j.variant], c.files[j.scenario], j.seed);
    if (!earlier.lines.count(k)) return false;
    done.insert(k);
    return true;
  };
  std::vector<std::size_t> cycle_left(cycle_parts.size(), 0);
  for (std::size_t i = 0; i < cycle_parts.size(); ++i) {
    const CyclePart& c = cycle_parts[i];
    for (std::size_t s = 0; s < c.files.size(); ++s)
      for (std::uint64_t seed = 1; seed <= c.seeds; ++seed)
        for (std::size_t v = 0; v < c.variants.size(); ++v) cycle_left[i] += !cycle_job_done(c, {s, seed, v});
  }

  std::ofstream runs(runs_file, std::ios::binary | std::ios::trunc);
  if (!runs) throw InputError("--out: cannot write " + runs_file.string());
  auto write_row = [&](const nlohmann::json& row) {
    runs << row.dump() << '\n';
    if (!runs.flush()) throw InputError("--out: cannot write " + runs_file.string());
  };
  for (const auto& [key, line] : earlier.lines)  // the records this run keeps, then its own
    if (done.count(key)) runs << line << '\n';
  if (!runs.flush()) throw InputError("--out: cannot write " + runs_file.string());
  // meta.json's elapsed time counts this attempt up to its last record, so that an attempt killed
  // before its end (a session of a multi-session run) still adds its time.
  auto checkpoint = [&] {
    meta.elapsed_s =
        earlier_elapsed_s + std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    detail::write_meta(meta, rq.out);
  };
  checkpoint();

  Progress progress(rq.progress);
  for (std::size_t i = 0; i < native_parts.size(); ++i)
    if (!native_done[i]) progress.plan(native_parts[i].part);
  for (std::size_t i = 0; i < cycle_parts.size(); ++i)
    if (cycle_left[i] > 0) progress.plan({cycle_parts[i].part.name, cycle_left[i], cycle_parts[i].part.weight});

  for (std::size_t i = 0; i < native_parts.size(); ++i) {
    if (native_done[i]) continue;
    const NativePart& n = native_parts[i];
    BenchRequest b;
    b.scenarios = n.scenarios;
    b.planners = {n.variant.planner};
    b.seeds = n.seeds;
    b.threads = rq.jobs;
    b.params = n.variant.params;
    if (n.us101) b.constraints.max_speed_mps = p.us101_max_speed_mps;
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

  const fs::path work = rq.out / "work";
  fs::remove_all(work, ec);  // job directories of an interrupted run
  for (std::size_t i = 0; i < cycle_parts.size(); ++i) {
    const CyclePart& c = cycle_parts[i];
    if (cycle_left[i] == 0) continue;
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
    pr.jobs = std::max(1u, rq.jobs);
    pr.valgrind = rq.valgrind;
    pr.mortonplan = rq.mortonplan;
    // Under valgrind a run is 50-100x slower: no wall-clock limit (the iteration limit bounds it).
    pr.params = {{"time-limit", "86400"}};
    pr.extra_args = {"--ignore-traffic-rules"};  // the paper's setting
    if (c.us101) pr.extra_args.insert(pr.extra_args.end(), {"--max-speed", format_general(p.us101_max_speed_mps, 17)});
    pr.work_dir = work;
    pr.progress = progress.part({c.part.name, cycle_left[i], c.part.weight});
    pr.select = [&](const ProfileJob& j) {
      return !done.count(job_key("cycles", c.variants[j.variant], c.files[j.scenario], j.seed));
    };
    // Each record is written as soon as its job ends, so that a killed run loses only the jobs in
    // flight (--resume). Speedups are the report's: it pairs each run with the baseline's run of
    // the same scenario and seed, whichever part and process made it.
    pr.on_record = [&](const ProfileRecord& r) {
      const auto it = std::find_if(c.variants.begin(), c.variants.end(),
                                   [&](const ReproduceVariant& v) { return v.key() == r.variant; });
      nlohmann::json row = tagged(profile_record_to_json(r), "cycles", *it);
      row.erase("speedup");
      row.erase("length_ratio");
      write_row(row);
      checkpoint();
    };
    const ProfileOutcome out = run_profile(pr);
    if (out.summary.errors == 0) fs::remove_all(work, ec);
  }
  runs.close();
  meta.complete = true;
  checkpoint();
}

void merge_shards(std::span<const fs::path> dirs, const fs::path& out) {
  if (dirs.empty()) throw InputError("reproduce merge: no shard directories given");
  std::vector<detail::ReproduceMeta> metas;
  for (const fs::path& d : dirs) {
    std::error_code ec;
    if (fs::exists(out, ec) && fs::equivalent(d, out, ec))
      throw InputError("reproduce merge: --out " + out.string() + " is one of the shards");
    metas.push_back(detail::read_meta(d));
    if (!metas.back().complete)
      throw InputError("reproduce merge: " + d.string() + ": the run did not finish (meta.json: complete false)");
  }
  const unsigned n = metas[0].shard.count;
  std::vector<int> by_index(n + 1, -1);
  for (std::size_t i = 0; i < metas.size(); ++i) {
    const detail::ReproduceMeta& m = metas[i];
    if (m.shard.count != n || !(m.protocol == metas[0].protocol) ||
        fs::path(m.us101).filename() != fs::path(metas[0].us101).filename())
      throw InputError("reproduce merge: " + dirs[i].string() +
                       " belongs to another run (shard count, protocol or "
                       "US101 file differ from " +
                       dirs[0].string() + ")");
    if (by_index[m.shard.index] >= 0)
      throw InputError("reproduce merge: shard " + std::to_string(m.shard.index) + "/" + std::to_string(n) +
                       " given twice (" + dirs[by_index[m.shard.index]].string() + ", " + dirs[i].string() + ")");
    by_index[m.shard.index] = int(i);
  }
  for (unsigned k = 1; k <= n; ++k)
    if (by_index[k] < 0)
      throw InputError("reproduce merge: shard " + std::to_string(k) + "/" + std::to_string(n) + " is missing");
  std::error_code ec;
  fs::create_directories(out, ec);
  if (!fs::is_directory(out)) throw InputError("--out: cannot create directory " + out.string());
  std::ofstream runs(out / detail::kRunsFile, std::ios::binary | std::ios::trunc);
  detail::ReproduceMeta merged = metas[0];
  merged.machines.clear();
  merged.shard = {1, 1};
  merged.merged_from = n;
  merged.elapsed_s = 0;
  for (const detail::ReproduceMeta& m : metas)
    if (m.binary != merged.binary) merged.binary = "several builds";
  for (unsigned k = 1; k <= n; ++k) {
    const detail::ReproduceMeta& m = metas[by_index[k]];
    for (const std::string& machine : m.machines)
      if (std::find(merged.machines.begin(), merged.machines.end(), machine) == merged.machines.end())
        merged.machines.push_back(machine);
    merged.elapsed_s += m.elapsed_s;
    std::ifstream in(dirs[by_index[k]] / detail::kRunsFile, std::ios::binary);
    if (!in) throw InputError("reproduce merge: cannot read " + (dirs[by_index[k]] / detail::kRunsFile).string());
    if (in.peek() != std::char_traits<char>::eof()) runs << in.rdbuf();
  }
  if (!runs.flush()) throw InputError("--out: cannot write " + (out / detail::kRunsFile).string());
  detail::write_meta(merged, out);
}

}  // namespace mortonplan
