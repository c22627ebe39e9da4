// `mortonplan reproduce`'s report, steps 1 and 2: the run directory's records, and every figure
// computed from them (include/mortonplan/eval/detail/reproduce_figures.hpp).
#include "mortonplan/eval/detail/reproduce_figures.hpp"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/eval/bench_runner.hpp"

namespace mortonplan::detail {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kUs101 = "USA_US101-20_1_T-1";
/// The stores of the evaluation, in the report's order.
constexpr const char* kStores[] = {"sw-linear", "sw-hashed", "hw-cam"};

RunRecordLine parse_record(const json& j) {
  RunRecordLine r;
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
  return pos.empty() ? kReproduceNaN : geometric_mean(pos);
}

template <class F>
OverConfigs over_configs(const std::vector<std::string>& configs, F&& per_config) {
  std::vector<double> v;
  OverConfigs o;
  for (const std::string& c : configs) {
    const double x = per_config(c);
    v.push_back(x);
    if (std::isfinite(x) && !(o.best >= x)) o.best = x, o.best_config = c;
  }
  o.mean = geomean_or_nan(v);
  return o;
}

/// One rule set's figures under a baseline.
SettingFigures setting_figures(const RunRecords& R, const std::vector<std::string>& configs, const std::string& b,
                               const std::string& rules, double perfect_bound) {
  const auto vk = [&](const char* store) { return rules + ":" + store; };
  const auto over = [&](auto per_config) { return over_configs(configs, per_config); };
  SettingFigures f;
  f.baseline = b;
  f.rules = rules;
  f.sw_linear = over([&](const std::string& c) { return R.speedup(b, vk("sw-linear"), c); });
  f.sw_hashed = over([&](const std::string& c) { return R.speedup(b, vk("sw-hashed"), c); });
  f.hw = over([&](const std::string& c) { return R.speedup(b, vk("hw-cam"), c); });
  f.fig2_share = over([&](const std::string& c) { return R.store_share(b, vk("sw-linear"), c); }).mean;
  f.length_ratio_sw = over([&](const std::string& c) { return R.length_ratio(b, vk("sw-linear"), c); }).mean;
  f.length_ratio_hw = over([&](const std::string& c) { return R.length_ratio(b, vk("hw-cam"), c); }).mean;
  f.us101_sw_speedup = R.speedup(b, vk("sw-linear"), kUs101);
  f.us101_hw_speedup = R.speedup(b, vk("hw-cam"), kUs101);
  f.perfect_memo_bound = perfect_bound;
  f.native_sw_speedup = over([&](const std::string& c) { return R.native_speedup(b, vk("sw-linear"), c); }).mean;
  f.native_sw_hashed_speedup = over([&](const std::string& c) { return R.native_speedup(b, vk("sw-hashed"), c); }).mean;
  for (const RunRecordLine& x : R.all()) {
    if (x.baseline != b || (x.rules != rules && x.rules != "-")) continue;
    ++f.runs;
    f.solved += x.solved;
    if (x.solved && !x.valid) ++f.invalid_paths;
  }
  for (const char* s : kStores) {
    StoreFigures st;
    st.store = s;
    for (const std::string& c : configs) {
      st.modelled_speedup[c] = R.speedup(b, vk(s), c);
      st.length_ratio[c] = R.length_ratio(b, vk(s), c);
      st.store_share[c] = R.store_share(b, vk(s), c);
      st.native_time_ms[c] = R.median_time(b, vk(s), c);
      st.native_speedup[c] = R.native_speedup(b, vk(s), c);
    }
    st.us101 = R.speedup(b, vk(s), kUs101);
    st.us101_native = R.native_speedup(b, vk(s), kUs101);
    f.stores.push_back(std::move(st));
  }
  return f;
}

}  // namespace

// ---- the records ------------------------------------------------------------------------------------

RunRecords::RunRecords(std::vector<RunRecordLine> records) : records_(std::move(records)) {
  for (std::size_t i = 0; i < records_.size(); ++i) {
    const RunRecordLine& r = records_[i];
    by_run_[{r.part, r.baseline, r.variant_key(), r.run_key()}] = i;
  }
}

std::vector<const RunRecordLine*> RunRecords::select(const std::string& part, const std::string& b,
                                                     const std::string& vkey, const std::string& config) const {
  std::vector<const RunRecordLine*> out;
  for (const RunRecordLine& r : records_)
    if (r.part == part && r.baseline == b && r.variant_key() == vkey && r.config == config) out.push_back(&r);
  return out;
}

const RunRecordLine* RunRecords::baseline_of(const RunRecordLine& r) const {
  const auto it = by_run_.find({r.part, r.baseline, "rrt", r.run_key()});
  return it == by_run_.end() ? nullptr : &records_[it->second];
}

const RunRecordLine* RunRecords::solved_pair(const RunRecordLine& r) const {
  const RunRecordLine* base = baseline_of(r);
  return base && !r.error && !base->error && r.solved && base->solved ? base : nullptr;
}

std::vector<double> RunRecords::ratios(const std::string& part, const std::string& b, const std::string& vkey,
                                       const std::string& config, bool speed) const {
  std::vector<double> out;
  for (const RunRecordLine* r : select(part, b, vkey, config)) {
    const RunRecordLine* base = solved_pair(*r);
    if (!base) continue;
    if (speed)
      out.push_back(r->cycles > 0 ? base->cycles / r->cycles : kReproduceNaN);
    else
      out.push_back(base->length > 0 ? r->length / base->length : kReproduceNaN);
  }
  return out;
}

double RunRecords::speedup(const std::string& b, const std::string& vkey, const std::string& config) const {
  return geomean_or_nan(ratios("cycles", b, vkey, config, true));
}

double RunRecords::length_ratio(const std::string& b, const std::string& vkey, const std::string& config) const {
  return geomean_or_nan(ratios("native", b, vkey, config, false));
}

double RunRecords::native_speedup(const std::string& b, const std::string& vkey, const std::string& config) const {
  const double base = median_time(b, "rrt", config), v = median_time(b, vkey, config);
  return base > 0 && v > 0 ? base / v : kReproduceNaN;
}

double RunRecords::median_time(const std::string& b, const std::string& vkey, const std::string& config) const {
  std::vector<double> t;
  for (const RunRecordLine* r : select("native", b, vkey, config))
    if (!r->error) t.push_back(r->time_ms);
  return t.empty() ? kReproduceNaN : median(t);
}

double RunRecords::store_share(const std::string& b, const std::string& vkey, const std::string& config) const {
  std::vector<double> s;
  for (const RunRecordLine* r : select("cycles", b, vkey, config))
    if (!r->error && r->instructions > 0) s.push_back(r->store / r->instructions);
  return geomean_or_nan(s);
}

double RunRecords::paired_median(const std::string& b, const std::string& rules, double RunRecordLine::*field) const {
  std::vector<double> v;
  for (const RunRecordLine& r : records_) {
    if (r.part != "cycles" || r.baseline != b || r.rules != rules) continue;
    const RunRecordLine* base = solved_pair(r);
    if (base && base->*field > 0) v.push_back(r.*field / base->*field);
  }
  return v.empty() ? kReproduceNaN : median(v);
}

double RunRecords::instructions_per_iteration(const std::string& b, const std::string& config) const {
  std::vector<double> s;
  for (const RunRecordLine* r : select("cycles", b, "rrt", config))
    if (!r->error && r->iterations > 0) s.push_back(r->instructions / r->iterations);
  return geomean_or_nan(s);
}

// ---- step 1: reading ---------------------------------------------------------------------------------

ReproduceRecords read_run_records(const fs::path& dir) {
  ReproduceMeta meta = read_meta(dir);
  if (!meta.complete) throw InputError((dir / kMetaFile).string() + ": the run did not finish (complete: false)");
  if (meta.shard.count > 1)
    throw InputError((dir / kMetaFile).string() + ": shard " + std::to_string(meta.shard.index) + "/" +
                     std::to_string(meta.shard.count) +
                     " of a run; merge the shards first (mortonplan reproduce merge)");
  const fs::path runs_file = dir / kRunsFile;
  std::ifstream in(runs_file, std::ios::binary);
  if (!in) throw InputError(runs_file.string() + ": cannot read");
  std::vector<RunRecordLine> recs;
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
  return {std::move(meta), RunRecords(std::move(recs))};
}

// ---- step 2: the figures -------------------------------------------------------------------------------

const SettingFigures& ReproduceFigures::setting(const std::string& b, const std::string& rules) const {
  for (const SettingFigures& s : settings)
    if (s.baseline == b && s.rules == rules) return s;
  throw InputError("reproduce: no setting " + b + "/" + rules);
}

const BaselineFigures& ReproduceFigures::baseline(const std::string& key) const {
  for (const BaselineFigures& b : baselines)
    if (b.key == key) return b;
  throw InputError("reproduce: no baseline " + key);
}

ReproduceFigures compute_figures(const ReproduceRecords& in) {
  const RunRecords& R = in.records;
  const std::vector<std::string>& configs = in.meta.protocol.configs;
  ReproduceFigures out;
  out.meta = in.meta;
  for (const ReproduceSetting& b : reproduce_baselines()) {
    BaselineFigures bf;
    bf.key = b.key;
    for (const std::string& c : configs) {
      bf.perfect[c] = R.speedup(b.key, "perfect", c);
      bf.instructions_per_iteration[c] = R.instructions_per_iteration(b.key, c);
      bf.native_time_rrt[c] = R.median_time(b.key, "rrt", c);
    }
    bf.instructions_per_iteration_mean =
        over_configs(configs, [&](const std::string& c) { return R.instructions_per_iteration(b.key, c); }).mean;
    bf.paper_rules_iterations = R.paired_median(b.key, "paper", &RunRecordLine::iterations);
    bf.paper_rules_instructions = R.paired_median(b.key, "paper", &RunRecordLine::instructions);
    const double bound =
        over_configs(configs, [&](const std::string& c) { return R.speedup(b.key, "perfect", c); }).mean;
    out.baselines.push_back(std::move(bf));
    for (const ReproduceSetting& r : reproduce_rules()) {
      SettingFigures sf = setting_figures(R, configs, b.key, r.key, bound);
      for (const StoreFigures& st : sf.stores)
        for (const std::string& c : configs) {
          const double x = R.instructions_per_iteration(b.key, c), y = st.modelled_speedup.at(c);
          if (std::isfinite(x) && std::isfinite(y)) out.sensitivity.push_back({b.key, r.key, st.store, c, x, y});
        }
      out.settings.push_back(std::move(sf));
    }
  }
  return out;
}

}  // namespace mortonplan::detail
