// `mortonplan reproduce`, phase 2: every figure and number from a run directory's records
// (include/mortonplan/eval/reproduce.hpp, docs/reproduce.md).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/eval/bench_runner.hpp"
#include "mortonplan/eval/detail/reproduce_files.hpp"
#include "mortonplan/eval/reproduce.hpp"

namespace mortonplan {
namespace detail {

std::vector<std::string> perfect_memo_functions(const std::string& baseline_key) {
  const std::string index = baseline_key == "paper" ? "ClassicKdIndex" : "KdTreeIndex";
  // Planners check motions through motion_fault; the final validation of a path through check_motion.
  return {"mortonplan::" + index + "::nearest_before*", "mortonplan::" + index + "::add*",
          "mortonplan::MotionValidator::motion_fault(*", "mortonplan::MotionValidator::check_motion(*"};
}

std::vector<ReproduceVariant> reproduce_variants(const std::string& baseline_key) {
  const auto& bs = reproduce_baselines();
  const auto b = std::find_if(bs.begin(), bs.end(), [&](const ReproduceSetting& s) { return s.key == baseline_key; });
  if (b == bs.end()) throw InputError("reproduce: unknown baseline '" + baseline_key + "'");
  std::vector<ReproduceVariant> out;
  out.push_back({"rrt", b->key, "-", "rrt", b->params, {}, false});
  const std::pair<const char*, const char*> stores[] = {
      {"sw-linear", "linear"}, {"sw-hashed", "hashed"}, {"hw-cam", "cam"}};
  for (const ReproduceSetting& r : reproduce_rules()) {
    for (const auto& [label, store] : stores) {
      ParamOverrides p = b->params;
      p.insert(p.end(), r.params.begin(), r.params.end());
      p.emplace_back("store", store);
      out.push_back({label, b->key, r.key, "rrt-morton", p, {}, false});
    }
  }
  out.push_back({"perfect", b->key, "-", "rrt", b->params, perfect_memo_functions(b->key), true});
  return out;
}

void write_meta(const ReproduceMeta& m, const std::filesystem::path& dir) {
  const nlohmann::json j = {{"version", m.version},
                            {"machines", m.machines},
                            {"protocol", m.protocol.to_json()},
                            {"shard", std::to_string(m.shard.index) + "/" + std::to_string(m.shard.count)},
                            {"merged_from", m.merged_from},
                            {"us101", m.us101},
                            {"binary", m.binary},
                            {"complete", m.complete},
                            {"elapsed_s", m.elapsed_s}};
  // Written beside and renamed over meta.json, so that a run killed while writing it leaves the
  // last whole one (--resume reads it).
  const auto file = dir / kMetaFile, part = dir / kMetaPartFile;
  {
    std::ofstream f(part, std::ios::binary | std::ios::trunc);
    if (!f || !(f << j.dump(2) << '\n') || !f.flush()) throw InputError("--out: cannot write " + part.string());
  }
  std::error_code ec;
  std::filesystem::rename(part, file, ec);
  if (ec) throw InputError("--out: cannot write " + file.string() + ": " + ec.message());
}

ReproduceMeta read_meta(const std::filesystem::path& dir) {
  const auto file = dir / kMetaFile;
  std::ifstream f(file, std::ios::binary);
  if (!f) throw InputError(file.string() + ": cannot read (not a reproduce run directory?)");
  try {
    const nlohmann::json j = nlohmann::json::parse(f);
    ReproduceMeta m;
    m.version = j.at("version").get<std::string>();
    m.machines = j.at("machines").get<std::vector<std::string>>();
    m.protocol = ReproduceProtocol::from_json(j.at("protocol"));
    m.shard = parse_shard(j.at("shard").get<std::string>());
    m.merged_from = j.at("merged_from").get<unsigned>();
    m.us101 = j.at("us101").get<std::string>();
    m.binary = j.value("binary", "");
    m.complete = j.at("complete").get<bool>();
    m.elapsed_s = j.at("elapsed_s").get<double>();
    return m;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string() + ": malformed (" + one_line(e.what()) + ")");
  } catch (const InputError& e) {
    throw InputError(file.string() + ": " + e.what());
  }
}

}  // namespace detail

const std::vector<std::string>& reproduce_summary_keys() {
  static const std::vector<std::string> k = {"sw_linear_speedup",  "sw_hashed_speedup", "hw_speedup",
                                             "hw_speedup_best",    "fig2_share",        "length_ratio_sw",
                                             "length_ratio_hw",    "us101_sw_speedup",  "us101_hw_speedup",
                                             "perfect_memo_bound", "native_sw_speedup", "runs",
                                             "invalid_paths"};
  return k;
}

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kUs101 = "USA_US101-20_1_T-1";
const double kNaN = std::numeric_limits<double>::quiet_NaN();

/// One record of runs.jsonl, the fields the report needs.
struct Rec {
  std::string part, baseline, rules, variant, config, id;
  std::uint64_t seed = 0;
  bool error = false, solved = false, valid = false;
  double time_ms = 0, length = 0, cycles = 0, instructions = 0, store = 0, iterations = 0;
  std::string key() const { return id + "#" + std::to_string(seed); }
  std::string vkey() const { return rules == "-" ? variant : rules + ":" + variant; }
};

Rec parse_record(const json& j) {
  Rec r;
  r.part = j.at("part").get<std::string>();
  r.baseline = j.at("baseline").get<std::string>();
  r.rules = j.at("rules").get<std::string>();
  r.variant = j.at("variant").get<std::string>();
  r.config = j.at("config").get<std::string>();
  r.id = j.at("benchmark_id").get<std::string>();
  r.seed = j.at("seed").get<std::uint64_t>();
  r.error = j.at("error").get<bool>();
  r.iterations = j.value("iterations", 0.0);
  if (r.part == "native") {
    r.solved = j.at("status").get<std::string>() == "solved";
    r.valid = j.value("valid", false);
    r.time_ms = j.value("time_ms", 0.0);
  } else if (r.part == "cycles") {
    r.solved = j.at("solved").get<bool>();
    r.valid = r.solved;  // `plan` validates every path it returns (validate_path) before writing it
    if (!r.error) {
      r.cycles = j.at("cycles").at("total").get<double>();
      r.instructions = j.at("instructions").get<double>();
      r.store = j.at("store_instructions").get<double>();
    }
  } else {
    throw InputError("unknown part '" + r.part + "'");
  }
  if (r.solved) r.length = j.at("length_xy").get<double>();
  return r;
}

double geomean_or_nan(const std::vector<double>& v) {
  std::vector<double> pos;
  for (double x : v)
    if (std::isfinite(x) && x > 0) pos.push_back(x);
  return pos.empty() ? kNaN : geometric_mean(pos);
}

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string fmt_x(double v) { return std::isfinite(v) ? format_fixed(v, 2) + "×" : "—"; }
std::string fmt_pct(double v) { return std::isfinite(v) ? format_fixed(100.0 * v, 1) + " %" : "—"; }

/// The records, indexed for the aggregates.
class Records {
 public:
  explicit Records(std::vector<Rec> recs) : recs_(std::move(recs)) {
    for (std::size_t i = 0; i < recs_.size(); ++i) {
      const Rec& r = recs_[i];
      by_run_[{r.part, r.baseline, r.vkey(), r.key()}] = i;
    }
  }
  const std::vector<Rec>& all() const { return recs_; }

  /// Records of (part, baseline, variant key) in a configuration ("" = every configuration but US101).
  std::vector<const Rec*> select(const std::string& part, const std::string& b, const std::string& vkey,
                                 const std::string& config) const {
    std::vector<const Rec*> out;
    for (const Rec& r : recs_)
      if (r.part == part && r.baseline == b && r.vkey() == vkey && r.config == config) out.push_back(&r);
    return out;
  }
  const Rec* baseline_of(const Rec& r) const {
    const auto it = by_run_.find({r.part, r.baseline, "rrt", r.key()});
    return it == by_run_.end() ? nullptr : &recs_[it->second];
  }

  /// The baseline's run of r's scenario and seed when both ran without error and solved; else null.
  const Rec* solved_pair(const Rec& r) const {
    const Rec* base = baseline_of(r);
    return base && !r.error && !base->error && r.solved && base->solved ? base : nullptr;
  }

  /// Per-run ratios against the baseline's run of the same scenario and seed (both solved).
  std::vector<double> ratios(const std::string& part, const std::string& b, const std::string& vkey,
                             const std::string& config, bool speed) const {
    std::vector<double> out;
    for (const Rec* r : select(part, b, vkey, config)) {
      const Rec* base = solved_pair(*r);
      if (!base) continue;
      if (speed)
        out.push_back(r->cycles > 0 ? base->cycles / r->cycles : kNaN);
      else
        out.push_back(base->length > 0 ? r->length / base->length : kNaN);
    }
    return out;
  }

  /// Modelled speedup of a variant in a configuration: geometric mean over runs.
  double speedup(const std::string& b, const std::string& vkey, const std::string& config) const {
    return geomean_or_nan(ratios("cycles", b, vkey, config, true));
  }
  double length_ratio(const std::string& b, const std::string& vkey, const std::string& config) const {
    return geomean_or_nan(ratios("native", b, vkey, config, false));
  }
  /// Native: median(baseline time) / median(variant time) over every run that did not throw.
  double native_speedup(const std::string& b, const std::string& vkey, const std::string& config) const {
    const double base = median_time(b, "rrt", config), v = median_time(b, vkey, config);
    return base > 0 && v > 0 ? base / v : kNaN;
  }
  double median_time(const std::string& b, const std::string& vkey, const std::string& config) const {
    std::vector<double> t;
    for (const Rec* r : select("native", b, vkey, config))
      if (!r->error) t.push_back(r->time_ms);
    return t.empty() ? kNaN : median(t);
  }
  /// Fig. 2: share of the run's instructions inside the store (geometric mean over runs).
  double store_share(const std::string& b, const std::string& vkey, const std::string& config) const {
    std::vector<double> s;
    for (const Rec* r : select("cycles", b, vkey, config))
      if (!r->error && r->instructions > 0) s.push_back(r->store / r->instructions);
    return geomean_or_nan(s);
  }
  /// Cycle-level runs of a rule set's stores: the median over runs of a field of the run over the
  /// baseline's on the same scenario and seed (both solved; the suite and US101 alike).
  double paired_median(const std::string& b, const std::string& rules, double Rec::*field) const {
    std::vector<double> v;
    for (const Rec& r : recs_) {
      if (r.part != "cycles" || r.baseline != b || r.rules != rules) continue;
      const Rec* base = solved_pair(r);
      if (base && base->*field > 0) v.push_back(r.*field / base->*field);
    }
    return v.empty() ? kNaN : median(v);
  }
  /// The baseline's instructions per iteration (geometric mean over runs).
  double instructions_per_iteration(const std::string& b, const std::string& config) const {
    std::vector<double> s;
    for (const Rec* r : select("cycles", b, "rrt", config))
      if (!r->error && r->iterations > 0) s.push_back(r->instructions / r->iterations);
    return geomean_or_nan(s);
  }

 private:
  std::vector<Rec> recs_;
  std::map<std::tuple<std::string, std::string, std::string, std::string>, std::size_t> by_run_;
};

/// Over configurations: geometric mean, and the best (and where).
struct Over {
  double mean = kNaN, best = kNaN;
  std::string best_config;
};
template <class F>
Over over_configs(const std::vector<std::string>& configs, F&& per_config) {
  std::vector<double> v;
  Over o;
  for (const std::string& c : configs) {
    const double x = per_config(c);
    v.push_back(x);
    if (std::isfinite(x) && !(o.best >= x)) o.best = x, o.best_config = c;
  }
  o.mean = geomean_or_nan(v);
  return o;
}

/// A claim of the paper's evaluation and where our figure for it lives.
struct Claim {
  const char* what;
  const char* paper_text;
  double paper;
  const char* key;  ///< summary key, or a figures-only key
  bool percent;
};

const std::vector<Claim>& claims() {
  static const std::vector<Claim> c = {
      {"Fig. 2: share of instructions in the software store (geometric mean)", "≈ 27 %", 0.27, "fig2_share", true},
      {"software store, native speedup (paper: Intel i7)", "1.96×", 1.96, "native_sw_speedup", false},
      {"software store, simulated speedup (average)", "2.28×", 2.28, "sw_linear_speedup", false},
      {"software store, simulated speedup (best configuration)", "6.74×", 6.74, "sw_linear_speedup_best", false},
      {"hashed software store, simulated speedup (not in the paper)", "—", kNaN, "sw_hashed_speedup", false},
      {"hardware store, simulated speedup (average)", "8×", 8.0, "hw_speedup", false},
      {"hardware store, simulated speedup (best configuration)", "56.3×", 56.3, "hw_speedup_best", false},
      {"solution length vs baseline, software store", "1.42×", 1.42, "length_ratio_sw", false},
      {"solution length vs baseline, hardware store", "1.65×", 1.65, "length_ratio_hw", false},
      {"USA_US101-20_1_T-1, software store", "4.3×", 4.3, "us101_sw_speedup", false},
      {"USA_US101-20_1_T-1, hardware store", "35×", 35.0, "us101_hw_speedup", false},
      {"perfect-memo bound (`profile --free`, not in the paper)", "—", kNaN, "perfect_memo_bound", false},
  };
  return c;
}

/// "paper-style baseline, paper's rules", "our baseline, our rules", ...
std::string setting_name(const std::string& baseline, const std::string& rules) {
  return std::string(baseline == "paper" ? "paper-style baseline" : "our baseline") + ", " +
         (rules == "paper" ? "paper's rules" : "our rules");
}

double get(const json& block, const char* key) {
  const auto it = block.find(key);
  return it == block.end() || it->is_null() ? kNaN : it->get<double>();
}

}  // namespace

ReproduceReport build_report(const fs::path& dir) {
  const detail::ReproduceMeta meta = detail::read_meta(dir);
  if (!meta.complete)
    throw InputError((dir / detail::kMetaFile).string() + ": the run did not finish (complete: false)");
  if (meta.shard.count > 1)
    throw InputError((dir / detail::kMetaFile).string() + ": shard " + std::to_string(meta.shard.index) + "/" +
                     std::to_string(meta.shard.count) +
                     " of a run; merge the shards first (mortonplan reproduce merge)");
  const fs::path runs_file = dir / detail::kRunsFile;
  std::ifstream in(runs_file, std::ios::binary);
  if (!in) throw InputError(runs_file.string() + ": cannot read");
  std::vector<Rec> recs;
  std::string line;
  for (std::size_t n = 1; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    try {
      recs.push_back(parse_record(json::parse(line)));
    } catch (const json::exception& e) {
      throw InputError(runs_file.string() + ":" + std::to_string(n) + ": malformed record (" + one_line(e.what()) +
                       ")");
    } catch (const InputError& e) {
      throw InputError(runs_file.string() + ":" + std::to_string(n) + ": " + e.what());
    }
  }
  const Records R(std::move(recs));
  const std::vector<std::string>& configs = meta.protocol.configs;
  const auto& baselines = reproduce_baselines();
  const auto& rules = reproduce_rules();
  const char* stores[] = {"sw-linear", "sw-hashed", "hw-cam"};

  ReproduceReport out;
  json& S = out.summary;
  json& F = out.figures;
  S["machine"] = join(meta.machines, "; ");
  S["quick"] = meta.protocol.quick;
  S["baselines"] = json::object();
  S["paper_rules"] = json::object();
  F["configs"] = configs;
  F["quick"] = meta.protocol.quick;
  F["machine"] = S["machine"];
  for (const ReproduceSetting& b : baselines) F["baselines"].push_back({{"key", b.key}, {"title", b.title}});
  for (const ReproduceSetting& r : rules) F["rules"].push_back({{"key", r.key}, {"title", r.title}});
  F["paper"] = {{"fig2_share", 0.27},      {"native_sw_speedup", 1.96}, {"sw_linear_speedup", 2.28},
                {"hw_speedup", 8.0},       {"hw_speedup_best", 56.3},   {"length_ratio_sw", 1.42},
                {"length_ratio_hw", 1.65}, {"us101_sw_speedup", 4.3},   {"us101_hw_speedup", 35.0}};

  json extra = json::object();  // figures-only values per (baseline, rules), for the report's table
  for (const ReproduceSetting& b : baselines) {
    const Over perfect = over_configs(configs, [&](const std::string& c) { return R.speedup(b.key, "perfect", c); });
    for (const std::string& c : configs) {
      F["perfect"][b.key][c] = num(R.speedup(b.key, "perfect", c));
      F["instructions_per_iteration"][b.key][c] = num(R.instructions_per_iteration(b.key, c));
      F["native_time_ms"][b.key]["rrt"][c] = num(R.median_time(b.key, "rrt", c));
    }
    for (const ReproduceSetting& r : rules) {
      auto vk = [&](const char* store) { return r.key + ":" + store; };
      json B = json::object();
      const Over lin =
          over_configs(configs, [&](const std::string& c) { return R.speedup(b.key, vk("sw-linear"), c); });
      const Over hashed =
          over_configs(configs, [&](const std::string& c) { return R.speedup(b.key, vk("sw-hashed"), c); });
      const Over hw = over_configs(configs, [&](const std::string& c) { return R.speedup(b.key, vk("hw-cam"), c); });
      B["sw_linear_speedup"] = num(lin.mean);
      B["sw_hashed_speedup"] = num(hashed.mean);
      B["hw_speedup"] = num(hw.mean);
      B["hw_speedup_best"] = num(hw.best);
      B["fig2_share"] = num(
          over_configs(configs, [&](const std::string& c) { return R.store_share(b.key, vk("sw-linear"), c); }).mean);
      B["length_ratio_sw"] = num(
          over_configs(configs, [&](const std::string& c) { return R.length_ratio(b.key, vk("sw-linear"), c); }).mean);
      B["length_ratio_hw"] =
          num(over_configs(configs, [&](const std::string& c) { return R.length_ratio(b.key, vk("hw-cam"), c); }).mean);
      B["us101_sw_speedup"] = num(R.speedup(b.key, vk("sw-linear"), kUs101));
      B["us101_hw_speedup"] = num(R.speedup(b.key, vk("hw-cam"), kUs101));
      B["perfect_memo_bound"] = num(perfect.mean);
      B["native_sw_speedup"] = num(over_configs(configs, [&](const std::string& c) {
                                     return R.native_speedup(b.key, vk("sw-linear"), c);
                                   }).mean);
      std::size_t runs = 0, invalid = 0, solved = 0;
      for (const Rec& x : R.all()) {
        if (x.baseline != b.key || (x.rules != r.key && x.rules != "-")) continue;
        ++runs;
        solved += x.solved;
        if (x.solved && !x.valid) ++invalid;
      }
      extra[b.key][r.key]["solved"] = solved;
      B["runs"] = runs;
      B["invalid_paths"] = invalid;
      (r.key == "paper" ? S["paper_rules"] : S["baselines"])[b.key] = B;
      extra[b.key][r.key]["sw_linear_speedup_best"] = num(lin.best);
      extra[b.key][r.key]["sw_linear_speedup_best_config"] = lin.best_config;
      extra[b.key][r.key]["hw_speedup_best_config"] = hw.best_config;
      extra[b.key][r.key]["sw_hashed_speedup_best"] = num(hashed.best);
      extra[b.key][r.key]["native_sw_hashed_speedup"] = num(over_configs(configs, [&](const std::string& c) {
                                                              return R.native_speedup(b.key, vk("sw-hashed"), c);
                                                            }).mean);

      for (const char* s : stores) {
        for (const std::string& c : configs) {
          F["modelled_speedup"][b.key][r.key][s][c] = num(R.speedup(b.key, vk(s), c));
          F["length_ratio"][b.key][r.key][s][c] = num(R.length_ratio(b.key, vk(s), c));
          F["store_share"][b.key][r.key][s][c] = num(R.store_share(b.key, vk(s), c));
          F["native_time_ms"][b.key][vk(s)][c] = num(R.median_time(b.key, vk(s), c));
          F["native_speedup"][b.key][r.key][s][c] = num(R.native_speedup(b.key, vk(s), c));
          const double x = R.instructions_per_iteration(b.key, c), y = R.speedup(b.key, vk(s), c);
          if (std::isfinite(x) && std::isfinite(y))
            F["sensitivity"].push_back(
                {{"baseline", b.key}, {"rules", r.key}, {"store", s}, {"config", c}, {"x", x}, {"y", y}});
        }
        F["us101"][b.key][r.key][s] = num(R.speedup(b.key, vk(s), kUs101));
        F["us101_native"][b.key][r.key][s] = num(R.native_speedup(b.key, vk(s), kUs101));
      }
    }
  }
  if (!F.contains("sensitivity")) F["sensitivity"] = json::array();

  // ---- report.md ---------------------------------------------------------------------------------
  std::ostringstream md;
  const ReproduceProtocol& p = meta.protocol;
  md << "# The paper's evaluation, reproduced\n\n";
  md << "Luo & Suh, \"Accelerating Path Planning for Autonomous Driving with Hardware-Assisted Memoization\": "
        "every figure and number of its evaluation, regenerated by `mortonplan reproduce"
     << (p.quick ? " --quick" : "") << "` (mortonplan " << meta.version << ").\n\n";
  md << "- machine: " << S["machine"].get<std::string>() << "\n";
  auto list = [&](const std::vector<std::string>& l) {
    return l == configs ? std::string("every configuration") : l.empty() ? std::string("none") : join(l, ", ");
  };
  md << "- " << (p.quick ? "**quick run** (a reduced set: compare with a full run before quoting)" : "full run") << ": "
     << configs.size() << " configurations; native part " << p.native_scenarios << " scenario(s) × " << p.native_seeds
     << " seed(s) per configuration" << (p.native ? "" : " (not run)") << "; cycle-level part " << p.cycle_scenarios
     << " scenario(s) × " << p.cycle_seeds << " seed(s) on " << list(p.cycle_configs) << (p.cycles ? "" : " (not run)")
     << ", under the paper's rules on " << list(p.paper_rules_cycle_configs)
     << "; stores under the paper's rules: " << join(p.paper_rules_variants, ", ");
  md << "; USA_US101-20_1_T-1: " << (meta.us101.empty() ? std::string("not run (no file given)") : meta.us101) << "\n";
  if (meta.merged_from > 0) md << "- merged from " << meta.merged_from << " shards\n";
  md << "- wall time: " << format_fixed(meta.elapsed_s / 60.0, 1) << " min"
     << (meta.merged_from ? " (sum over shards)" : "") << "\n\n";
  md << "Two baselines: **" << baselines[0].title << "**, built as the paper describes its own, and **"
     << baselines[1].title << "**. Two rule sets for the memo: **" << rules[0].title << "** and **" << rules[1].title
     << "**. Simulated figures are modelled cycles on a 2 GHz in-order machine with the paper's caches "
        "(docs/hardware.md); native ones are medians of wall time on the machine above. Speedups are geometric means "
        "over configurations of per-run ratios against the same baseline's run of the same scenario and seed.\n\n";

  md << "## The claims\n\n| claim | paper";
  for (const ReproduceSetting& b : baselines)
    for (const ReproduceSetting& r : rules) md << " | " << setting_name(b.key, r.key);
  md << " |\n|---|---";
  for (std::size_t i = 0; i < baselines.size() * rules.size(); ++i) md << "|---";
  md << "|\n";
  auto value = [&](const std::string& b, const std::string& r, const char* key) {
    const json& block = (r == "paper" ? S["paper_rules"] : S["baselines"])[b];
    if (block.contains(key)) return get(block, key);
    return get(extra[b][r], key);
  };
  for (const Claim& c : claims()) {
    md << "| " << c.what << " | " << c.paper_text;
    for (const ReproduceSetting& b : baselines)
      for (const ReproduceSetting& r : rules) {
        const double v = value(b.key, r.key, c.key);
        md << " | " << (c.percent ? fmt_pct(v) : fmt_x(v));
      }
    md << " |\n";
  }
  for (const char* key : {"runs", "solved", "invalid_paths"}) {
    const std::string k = key;
    md << "| "
       << (k == "runs"     ? "runs"
           : k == "solved" ? "solved runs (the rest hit a limit)"
                           : "invalid paths (must be 0)")
       << " | —";
    for (const ReproduceSetting& b : baselines)
      for (const ReproduceSetting& r : rules) {
        const json& block = (r.key == "paper" ? S["paper_rules"] : S["baselines"])[b.key];
        md << " | " << (block.contains(key) ? block[key] : extra[b.key][r.key][key]).get<std::size_t>();
      }
    md << " |\n";
  }

  // One or two sentences per difference, from the numbers themselves. What several claims share (the
  // perfect-memo bound; why the paper's rules lose) is said once, before them.
  md << "\n### What the differences say\n\n";
  const double bound_paper = get(S["baselines"]["paper"], "perfect_memo_bound");
  const double bound_ours = get(S["baselines"]["ours"], "perfect_memo_bound");
  const double ipi_paper =
      over_configs(configs, [&](const std::string& c) { return R.instructions_per_iteration("paper", c); }).mean;
  const double ipi_ours =
      over_configs(configs, [&](const std::string& c) { return R.instructions_per_iteration("ours", c); }).mean;
  if (std::isfinite(bound_paper) || std::isfinite(bound_ours)) {
    md << "- **The perfect-memo bound** (every nearest-neighbour query and insertion and every exact motion check "
          "free): "
       << fmt_x(bound_paper) << " on the paper-style baseline, " << fmt_x(bound_ours)
       << " on ours (geometric means over the suite). No memo that keeps RRT's tree beats it; the gap between a "
          "store and the bound is what the store does not answer (samples far from the tree, cells not known free) "
          "and the iterations its answers add.\n";
  }
  // The better baseline's bound, for the averages the paper's figures are set against.
  const double bound_hi =
      std::max(std::isfinite(bound_paper) ? bound_paper : 0.0, std::isfinite(bound_ours) ? bound_ours : 0.0);
  {
    const double it_paper = R.paired_median("paper", "paper", &Rec::iterations),
                 it_ours = R.paired_median("ours", "paper", &Rec::iterations);
    const double in_paper = R.paired_median("paper", "paper", &Rec::instructions),
                 in_ours = R.paired_median("ours", "paper", &Rec::instructions);
    const double hw_pp = get(S["paper_rules"]["paper"], "hw_speedup"),
                 hw_po = get(S["paper_rules"]["ours"], "hw_speedup");
    if (std::isfinite(it_paper) || std::isfinite(it_ours))
      md << "- **The paper's rules** (a cell's newest node for the nearest, shared cells, the final check only) cost "
            "iterations: their runs take a median "
         << fmt_x(it_paper) << " (paper-style baseline) and " << fmt_x(it_ours)
         << " (ours) the baseline's iterations on the same scenario and seed, since a failed final check removes "
            "its branch and the search goes on, and "
         << fmt_x(in_paper) << " and " << fmt_x(in_ours)
         << " its instructions, so each of their iterations costs more too. With them the hardware store's "
            "modelled speedup is "
         << fmt_x(hw_pp) << " and " << fmt_x(hw_po) << ".\n";
  }
  for (const Claim& c : claims()) {
    if (!std::isfinite(c.paper)) continue;
    double lo = kNaN, hi = kNaN;
    std::string hi_b, hi_r;
    for (const ReproduceSetting& b : baselines)
      for (const ReproduceSetting& r : rules) {
        const double v = value(b.key, r.key, c.key);
        if (!std::isfinite(v)) continue;
        if (!(lo <= v)) lo = v;
        if (!(hi >= v)) hi = v, hi_b = b.key, hi_r = r.key;
      }
    md << "- **" << c.what << "** (paper " << c.paper_text << "): ";
    if (!std::isfinite(hi)) {
      md << "not measured in this run.\n";
      continue;
    }
    auto show = [&](double v) { return c.percent ? fmt_pct(v) : fmt_x(v); };
    const std::string key = c.key;
    md << "here " << show(lo) << " to " << show(hi) << " (highest: " << setting_name(hi_b, hi_r);
    if (key.ends_with("_best")) {
      const json& where = extra[hi_b][hi_r][key + "_config"];
      if (where.is_string() && !where.get<std::string>().empty()) md << ", on " << where.get<std::string>();
    }
    md << "). ";
    if (key == "fig2_share") {
      // With our rules, per baseline: the share falls as the rest of an iteration gets dearer.
      const double sp = get(S["baselines"]["paper"], "fig2_share"), so = get(S["baselines"]["ours"], "fig2_share");
      md << "The store's share falls as the rest of an iteration gets more expensive: with our rules " << fmt_pct(sp)
         << " on the paper-style baseline (" << format_fixed(ipi_paper, 0)
         << " instructions per baseline iteration) and " << fmt_pct(so) << " on ours (" << format_fixed(ipi_ours, 0)
         << "). ";
      if (std::isfinite(sp) && std::isfinite(so))
        md << ((c.paper - sp) * (c.paper - so) < 0
                   ? "The paper's share lies between the two: its baseline's iterations cost less than the paper-style "
                     "one's here and more than ours."
                   : (c.paper < std::min(sp, so)
                          ? "The paper's share is below both: its baseline's iterations cost more "
                            "than either here, or its store less."
                          : "The paper's share is above both: its baseline's iterations cost less "
                            "than either here, or its store more."));
    } else if (key.rfind("length", 0) == 0) {
      md << (hi >= c.paper
                 ? "The paper's longer paths are reproduced: they come from its rules (a cell's newest node "
                   "stands in for the nearest)."
                 : "Shorter than the paper's: here a failed final check removes the bad branch and the search "
                   "goes on, and with our rules the line's nearest earlier node is used, so the tree stays "
                   "close to the baseline's.");
    } else if (hi >= c.paper) {
      md << "The paper's value is reached under the setting named.";
    } else if (key.starts_with("us101")) {
      md << "Below the paper's value under every setting. One real scenario over its seeds; the perfect memo runs "
            "on the suite only, so set it beside the suite's figure for the same store.";
    } else {
      md << "Below the paper's value under every setting" << (hi > 1 ? "" : ", and no faster than the baseline");
      // Only an average over the suite compares with the bound's average.
      const bool average = key == "sw_linear_speedup" || key == "hw_speedup" || key == "native_sw_speedup";
      if (average && bound_hi > 0 && bound_hi < c.paper)
        md << "; even the perfect-memo bound is below the paper's figure: what holds the rest is the part of an "
              "iteration no memo removes (sampling, steering, the static checks, the tree's bookkeeping).";
      else
        md << "; the perfect-memo bound above is its ceiling.";
    }
    md << "\n";
  }

  md << "\n## Figures\n\n";
  const std::pair<const char*, const char*> figs[] = {
      {"fig2_share.png", "Fig. 2: share of instructions in the software (linear) store, per configuration"},
      {"native_time.png", "Execution time of the baseline and the software stores, native, per configuration"},
      {"modelled_speedup.png", "Modelled speedups of the software and hardware stores, per configuration"},
      {"lengths.png", "Solution length relative to the baseline, per configuration"},
      {"us101.png", "USA_US101-20_1_T-1: modelled speedups"},
      {"sensitivity.png",
       "Sensitivity: memo speedup against the baseline's cost per iteration (one point per baseline, "
       "configuration and store), with the perfect-memo bound"},
  };
  for (const auto& [file, caption] : figs) md << "### " << caption << "\n\n![" << caption << "](" << file << ")\n\n";

  md << "## The perfect-memo bound and the baseline's cost per iteration\n\n"
     << "| baseline | instructions per iteration (rrt) | perfect-memo bound | hardware store, our rules | share of the "
        "bound's gain reached |\n|---|---|---|---|---|\n";
  for (const ReproduceSetting& b : baselines) {
    const double ipi =
        over_configs(configs, [&](const std::string& c) { return R.instructions_per_iteration(b.key, c); }).mean;
    const double bound = get(S["baselines"][b.key], "perfect_memo_bound");
    const double hw = get(S["baselines"][b.key], "hw_speedup");
    // Gain as time removed: (1 - 1/hw) / (1 - 1/bound).
    const double reached =
        std::isfinite(bound) && std::isfinite(hw) && bound > 1 ? (1 - 1 / hw) / (1 - 1 / bound) : kNaN;
    md << "| " << b.title << " | " << (std::isfinite(ipi) ? format_fixed(ipi, 0) : "—") << " | " << fmt_x(bound)
       << " | " << fmt_x(hw) << " | " << fmt_pct(reached) << " |\n";
  }
  md << "\n## Files\n\n"
     << "- `runs.jsonl`: every run (native: bench's record without the path; cycle-level: profile's record), tagged "
        "with `part`, `baseline`, `rules`, `variant`\n"
     << "- `summary.json`: the outcome in the keys docs/reproduce.md lists; `figures.json`: what the figures draw\n"
     << "- `meta.json`: the protocol, machine(s) and version; `scenarios/`: the generated suite\n"
     << "- redraw without running: `mortonplan reproduce --from DIR`\n";
  out.markdown = md.str();
  return out;
}

void write_report(const ReproduceReport& report, const fs::path& dir) {
  auto write = [&](const char* name, const std::string& text) {
    std::ofstream f(dir / name, std::ios::binary | std::ios::trunc);
    if (!f || !(f << text) || !f.flush()) throw InputError("--out: cannot write " + (dir / name).string());
  };
  write("summary.json", report.summary.dump(2) + "\n");
  write("figures.json", report.figures.dump(1) + "\n");
  write("report.md", report.markdown);
}

}  // namespace mortonplan
