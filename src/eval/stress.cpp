// `mortonplan stress`'s engine (eval/stress.hpp): the draw of each run, planning, the two judges,
// the tallies and the report.
#include "mortonplan/eval/stress.hpp"

#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>

#include "mortonplan/collision/motion_validator.hpp"
#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/core/splitmix64.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/eval/detail/dense_check.hpp"
#include "mortonplan/eval/detail/job_pool.hpp"
#include "mortonplan/eval/detail/text_table.hpp"
#include "mortonplan/memo/store_kind.hpp"
#include "mortonplan/service/planning_service.hpp"
#include "mortonplan/service/run_config.hpp"

namespace mortonplan {
namespace {

/// A stream of draws for one run: splitmix64 of consecutive counters from a per-run base, so that
/// run i's draws depend on (seed, i) only.
class Draw {
 public:
  Draw(std::uint64_t seed, std::uint64_t index) : base_(splitmix64(splitmix64(seed) ^ splitmix64(~index))) {}
  std::uint64_t bits() { return splitmix64(base_ + counter_++); }
  /// Uniform in [0, 1) from the top 53 bits.
  double unit() { return static_cast<double>(bits() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  bool chance(double p) { return unit() < p; }
  template <class T>
  const T& pick(const std::vector<T>& items) {
    return items[bits() % items.size()];
  }

 private:
  std::uint64_t base_;
  std::uint64_t counter_ = 0;
};

/// The choices of a planner's choice parameter (empty when it has none of that name).
std::vector<std::string> choices_of(const ParamSet& set, const std::string& name) {
  for (const ParamSpec& s : set.specs())
    if (s.name == name && s.kind == ParamKind::Choice) return s.choices;
  return {};
}

std::string digits_to_hash(const std::string& text) {
  std::string out;
  for (char ch : text) {
    const bool digit = ch >= '0' && ch <= '9';
    if (digit && !out.empty() && out.back() == '#') continue;
    out += digit ? '#' : ch;
  }
  return out;
}

std::string fmt_ms(double v) { return format_fixed(v, 1); }

/// CPU time of the calling thread [ms].
double thread_cpu_ms() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}

long peak_rss_kib() {
  rusage u{};
  if (::getrusage(RUSAGE_SELF, &u) != 0) return 0;
  return u.ru_maxrss;
}

}  // namespace

void StressTally::add(const StressRun& r) {
  ++runs;
  if (r.c.tiny_limit) ++tiny_runs;
  if (r.error) {
    ++errors;
    return;
  }
  worst_time_ms = std::max(worst_time_ms, r.time_ms);
  if (r.at_limit()) {
    const double limit_ms = r.c.time_limit_s * 1000.0;
    if (at_limit == 0 || r.time_ms - limit_ms > worst_overrun_ms) {
      worst_overrun_ms = r.time_ms - limit_ms;
      worst_overrun_run = r.c.index;
    }
    if (at_limit == 0 || r.cpu_ms - limit_ms > worst_cpu_overrun_ms) {
      worst_cpu_overrun_ms = r.cpu_ms - limit_ms;
      worst_cpu_overrun_run = r.c.index;
    }
    ++at_limit;
  }
  dense_samples += r.dense_samples;
  if (r.solved()) {
    ++solved;
    if (r.invalid()) ++invalid;
    if (r.rejected()) ++rejected;
    if (r.disagreement()) ++disagreements;
  } else {
    ++failed;
    ++failed_by_reason[digits_to_hash(r.message)];
  }
}

std::vector<std::string> stress_planners(const StressOptions& o) {
  std::vector<std::string> out;
  if (o.planners.empty()) {
    for (const PlannerInfo& p : planner_table())
      if (p.capabilities.disc) out.push_back(p.name);  // stress plans the disc on synthetic scenarios
    return out;
  }
  for (const std::string& name : o.planners) {
    if (!find_planner(name, "--planners").capabilities.disc)
      throw InputError("--planners: '" + name +
                       "' plans only with the point-mass vehicle; stress plans the disc on synthetic scenarios");
    if (std::find(out.begin(), out.end(), name) != out.end())
      throw InputError("--planners: '" + name + "' listed twice");
    out.push_back(name);
  }
  return out;
}

std::vector<std::string> stress_stores(const StressOptions& o) {
  std::vector<std::string> out;
  if (o.stores.empty()) {
    for (const auto& c : kStoreChoices) out.emplace_back(c.name);
    return out;
  }
  for (const std::string& name : o.stores) {
    parse_choice(std::span<const Choice<StoreKind>>(kStoreChoices), name, "--store");
    if (std::find(out.begin(), out.end(), name) != out.end()) throw InputError("--store: '" + name + "' listed twice");
    out.push_back(name);
  }
  return out;
}

void check_stress_options(const StressOptions& o) {
  if (o.runs < 1) throw InputError("--runs: expected at least 1");
  if (o.threads < 1) throw InputError("--threads: expected at least 1");
  if (!(o.time_limit_s >= 1e-3 && o.time_limit_s <= 86400.0))
    throw InputError("--time-limit: expected a number of seconds in [0.001, 86400]");
  if (!(o.tiny_time_limit_s >= 1e-3 && o.tiny_time_limit_s <= 86400.0))
    throw InputError("--tiny-time-limit: expected a number of seconds in [0.001, 86400]");
  if (!(o.tiny_fraction >= 0.0 && o.tiny_fraction <= 1.0))
    throw InputError("--tiny-fraction: expected a number in [0, 1]");
  if (o.max_iterations < 1) throw InputError("--max-iterations: expected at least 1");
  stress_planners(o);
  stress_stores(o);
}

StressCase draw_stress_case(const StressOptions& o, const std::vector<std::string>& planners,
                            const std::vector<std::string>& stores, std::uint64_t index) {
  Draw d(o.seed, index);
  StressCase c;
  c.index = index;
  // The scenario: map size and horizon set the obstacles' speeds (they cross up to l*sqrt(2) in T
  // steps), N their density.
  SyntheticConfig& s = c.scenario;
  s.map_size = d.pick(std::vector<double>{20.0, 50.0, 100.0, 200.0});
  s.time_steps = d.pick(std::vector<int>{3, 10, 30, 100});
  s.obstacles = d.pick(std::vector<int>{0, 2, 5, 10, 20, 40});
  s.seed = 1 + d.bits() % 1000000000ULL;
  const double l = s.map_size;
  // The style: the paper's boxes, a gate open for a narrow time window, a corridor of narrow gaps, or
  // every obstacle kind; gap and window at the style's default or narrower / shorter.
  s.style = kSyntheticStyleChoices[d.bits() % kSyntheticStyleChoices.size()].value;
  if (s.style == SyntheticStyle::Gate && s.time_steps < 3) s.time_steps = 10;  // a gate needs T >= 3
  if (s.style == SyntheticStyle::Gate || s.style == SyntheticStyle::Corridor)
    s.gap = d.pick(std::vector<double>{0.0, l / 10.0, l / 30.0});
  if (s.style == SyntheticStyle::Gate) s.window = std::min(d.pick(std::vector<int>{0, 1, 2}), s.time_steps - 2);
  s.exact_time_goal = d.chance(0.25);

  // Constraints: radius none, small or larger; speed limit off or a little above the straight
  // line's need (start (0, 0) to goal (l, l) by the latest goal time).
  c.constraints.road_keeping = true;  // the square lanelet is the map
  c.constraints.radius = d.pick(std::vector<double>{0.0, l / 200.0, l / 50.0});
  if (d.chance(0.5)) c.constraints.max_speed = std::sqrt(2.0) * l / s.time_steps * d.uniform(1.1, 3.0);

  const PlannerInfo& info = find_planner(d.pick(planners));
  c.planner = info.name;
  c.plan_seed = 1 + d.bits() % 1000000000ULL;
  c.tiny_limit = d.chance(o.tiny_fraction);
  c.time_limit_s = c.tiny_limit ? o.tiny_time_limit_s : o.time_limit_s;
  ParamSet p = default_params(info);
  auto set = [&](const std::string& name, const std::string& value) {
    if (p.has(name)) p.set(name, value);
  };
  auto set_choice = [&](const std::string& name) {
    const std::vector<std::string> ch = choices_of(p, name);
    if (!ch.empty()) p.set(name, d.pick(ch));
  };
  set("time-limit", format_shortest(c.time_limit_s));
  set("max-iterations", std::to_string(o.max_iterations));
  if (p.has("store")) p.set("store", d.pick(stores));
  if (info.name != "rrt-linear") set_choice("nn");  // rrt-linear's index is fixed (kd only)
  set_choice("collision");
  set_choice("memo-nn");
  set_choice("memo-key");
  set_choice("verify");
  set_choice("replacement");
  set("mask-bits", d.pick(std::vector<std::string>{"12", "18", "24"}));
  set("col-mask-bits", d.pick(std::vector<std::string>{"-1", "6", "12"}));
  set("step", format_shortest(l / 100.0 * d.pick(std::vector<double>{0.5, 1.0, 2.0, 4.0})));
  set("goal-bias", d.pick(std::vector<std::string>{"0.05", "0.2"}));
  if (d.chance(0.15)) set("refine", "true");
  if (p.has("anytime") && d.chance(0.2)) set("anytime", format_shortest(c.time_limit_s * 500.0));
  c.params = std::move(p);
  return c;
}

StressRun run_stress_case(const StressCase& c) {
  StressRun r;
  r.c = c;
  try {
    const Scenario scenario = generate_synthetic(c.scenario);
    PlanningRequest run;  // through the planning service
    run.planner = &find_planner(c.planner);
    run.scenario_name = scenario.info.benchmark_id;
    PlanRequest& req = run.request;
    req.scenario = &scenario;
    req.problem_index = 0;
    req.constraints = c.constraints;
    req.seed = c.plan_seed;
    req.params = c.params;
    const double cpu0 = thread_cpu_ms();
    const PlanResult result = plan(run).result;
    r.cpu_ms = thread_cpu_ms() - cpu0;
    r.status = result.status;
    r.message = result.message;
    r.time_ms = result.time_ms;
    r.iterations = result.iterations;
    r.waypoints = result.path.size();
    if (result.status == PlanStatus::Solved) {
      const MotionValidator validator(scenario, c.constraints);
      const ValidationReport rep = validate_path(validator, scenario.problems[0], result.path);
      r.validator_ok = rep.valid;
      if (!rep.valid) r.validator_reason = rep.reason;
      const detail::DenseVerdict dv =
          detail::dense_check_path(scenario, scenario.problems[0], c.constraints, result.path);
      r.dense_ok = dv.ok;
      r.dense_reason = dv.reason;
      r.dense_samples = dv.samples;
    }
  } catch (const std::exception& e) {
    r.error = true;
    r.message = one_line(e.what());
  } catch (...) {
    r.error = true;
    r.message = "unknown exception";
  }
  return r;
}

StressReport run_stress(const StressOptions& o) {
  check_stress_options(o);
  StressReport rep;
  rep.options = o;
  rep.options.progress = nullptr;
  rep.planners = stress_planners(o);
  const std::vector<std::string> stores = stress_stores(o);
  for (const std::string& p : rep.planners) rep.by_planner[p];
  const auto start = std::chrono::steady_clock::now();
  std::mutex mu;
  detail::for_each_job(
      static_cast<std::size_t>(o.runs), o.threads,
      [&](std::size_t i) {
        const StressRun r = run_stress_case(draw_stress_case(o, rep.planners, stores, o.first + i));
        const bool notable = r.error || r.invalid() || r.rejected();
        std::lock_guard lock(mu);
        rep.total.add(r);
        rep.by_planner[r.c.planner].add(r);
        rep.by_style[std::string(choice_name(kSyntheticStyleChoices, r.c.scenario.style))].add(r);
        if (notable) rep.notable.push_back(r);
      },
      o.progress);
  rep.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::sort(rep.notable.begin(), rep.notable.end(),
            [](const StressRun& a, const StressRun& b) { return a.c.index < b.c.index; });
  rep.peak_rss_kib = peak_rss_kib();
  return rep;
}

std::string format_stress_report(const StressReport& rep) {
  using detail::TableColumn;
  std::vector<std::vector<std::string>> rows;
  rows.push_back({"planner", "runs", "solved", "failed", "invalid", "rejected", "disagree", "errors", "worst ms",
                  "at limit", "worst over ms (run)", "cpu over ms (run)"});
  auto over = [](const StressTally& t, double ms, std::uint64_t run) {
    return t.at_limit ? fmt_ms(ms) + " (" + std::to_string(run) + ")" : std::string("-");
  };
  auto row = [&](const std::string& name, const StressTally& t) {
    rows.push_back({name, std::to_string(t.runs), std::to_string(t.solved), std::to_string(t.failed),
                    std::to_string(t.invalid), std::to_string(t.rejected), std::to_string(t.disagreements),
                    std::to_string(t.errors), fmt_ms(t.worst_time_ms), std::to_string(t.at_limit),
                    over(t, t.worst_overrun_ms, t.worst_overrun_run),
                    over(t, t.worst_cpu_overrun_ms, t.worst_cpu_overrun_run)});
  };
  for (const std::string& p : rep.planners) row(p, rep.by_planner.at(p));
  row("total", rep.total);
  rows.push_back({});
  rows.push_back(rows.front());
  rows.back()[0] = "style";
  for (const auto& c : kSyntheticStyleChoices)
    if (const auto it = rep.by_style.find(std::string(c.name)); it != rep.by_style.end()) row(it->first, it->second);
  std::vector<TableColumn> cols = detail::fitted_columns(rows.front().size());
  for (std::size_t i = 1; i < cols.size(); ++i) cols[i].align = TableColumn::Align::Right;
  std::string out = detail::format_table(cols, rows);

  out += "\nfailed by reason (digits as #):\n";
  std::vector<std::pair<std::string, std::uint64_t>> reasons(rep.total.failed_by_reason.begin(),
                                                             rep.total.failed_by_reason.end());
  std::sort(reasons.begin(), reasons.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  for (const auto& [why, n] : reasons)
    out += "  " + std::to_string(n) + "  " + (why.empty() ? "(no message)" : why) + "\n";
  if (reasons.empty()) out += "  none\n";
  const StressOptions& o = rep.options;
  out += "\nruns " + std::to_string(o.first) + ".." + std::to_string(o.first + o.runs - 1) + ", seed " +
         std::to_string(o.seed) + ", time limit " + format_shortest(o.time_limit_s) + " s (" +
         std::to_string(rep.total.tiny_runs) + " runs at " + format_shortest(o.tiny_time_limit_s) +
         " s), max-iterations " + std::to_string(o.max_iterations) + ", " + std::to_string(o.threads) + " threads\n";
  out += "dense check: " + std::to_string(rep.total.dense_samples) + " instants sampled\n";
  out += "wall " + format_fixed(rep.wall_s, 1) + " s, peak RSS " + format_fixed(double(rep.peak_rss_kib) / 1024.0, 1) +
         " MiB\n";
  return out;
}

namespace {

nlohmann::json tally_json(const StressTally& t) {
  nlohmann::json j{{"runs", t.runs},
                   {"solved", t.solved},
                   {"failed", t.failed},
                   {"invalid", t.invalid},
                   {"rejected", t.rejected},
                   {"disagreements", t.disagreements},
                   {"errors", t.errors},
                   {"worst_time_ms", t.worst_time_ms},
                   {"at_limit", t.at_limit},
                   {"worst_overrun_ms", t.worst_overrun_ms},
                   {"worst_overrun_run", t.worst_overrun_run},
                   {"worst_cpu_overrun_ms", t.worst_cpu_overrun_ms},
                   {"worst_cpu_overrun_run", t.worst_cpu_overrun_run},
                   {"tiny_runs", t.tiny_runs},
                   {"dense_samples", t.dense_samples}};
  j["failed_by_reason"] = nlohmann::json::object();
  for (const auto& [why, n] : t.failed_by_reason) j["failed_by_reason"][why] = n;
  return j;
}

nlohmann::json options_json(const StressOptions& o) {
  return {{"runs", o.runs},
          {"first", o.first},
          {"seed", o.seed},
          {"threads", o.threads},
          {"planners", o.planners},
          {"stores", o.stores},
          {"time_limit_s", o.time_limit_s},
          {"tiny_time_limit_s", o.tiny_time_limit_s},
          {"tiny_fraction", o.tiny_fraction},
          {"max_iterations", o.max_iterations}};
}

/// `mortonplan stress` arguments that redo exactly run `index`.
std::string reproduce_command(const StressOptions& o, std::uint64_t index) {
  std::string cmd = "mortonplan stress --seed " + std::to_string(o.seed) + " --first " + std::to_string(index) +
                    " --runs 1 --time-limit " + format_shortest(o.time_limit_s) + " --tiny-time-limit " +
                    format_shortest(o.tiny_time_limit_s) + " --tiny-fraction " + format_shortest(o.tiny_fraction) +
                    " --max-iterations " + std::to_string(o.max_iterations);
  if (!o.planners.empty()) cmd += " --planners " + join(o.planners, ",");
  if (!o.stores.empty()) cmd += " --store " + join(o.stores, ",");
  return cmd;
}

}  // namespace

nlohmann::json stress_report_to_json(const StressReport& rep) {
  nlohmann::json j{{"total", tally_json(rep.total)},
                   {"options", options_json(rep.options)},
                   {"wall_s", rep.wall_s},
                   {"peak_rss_kib", rep.peak_rss_kib}};
  j["planners"] = nlohmann::json::object();
  for (const std::string& p : rep.planners) j["planners"][p] = tally_json(rep.by_planner.at(p));
  j["styles"] = nlohmann::json::object();
  for (const auto& [name, t] : rep.by_style) j["styles"][name] = tally_json(t);
  return j;
}

nlohmann::json stress_run_to_json(const StressRun& r, const StressOptions& o) {
  const std::string kind = r.error ? "error" : r.invalid() ? "invalid" : r.rejected() ? "rejected" : "run";
  const SyntheticConfig& s = r.c.scenario;
  nlohmann::json scen{{"style", std::string(choice_name(kSyntheticStyleChoices, s.style))},
                      {"gap", s.gap},
                      {"window", s.window},
                      {"exact_time_goal", s.exact_time_goal},
                      {"map_size", s.map_size},
                      {"time_steps", s.time_steps},
                      {"obstacles", s.obstacles},
                      {"seed", s.seed},
                      {"benchmark_id", synthetic_name(s)}};
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [k, v] : r.c.params.values()) params[k] = v;
  // `plan` on the scenario kept under --out (stress-<run>.xml); --max-speed is per second, dt = 1.
  std::string plan = "mortonplan plan stress-" + std::to_string(r.c.index) + ".xml --planner " + r.c.planner +
                     " --seed " + std::to_string(r.c.plan_seed) + " --radius " +
                     format_shortest(r.c.constraints.radius) + " --max-speed " +
                     format_shortest(r.c.constraints.max_speed);
  const ParamSet defaults = default_params(find_planner(r.c.planner));
  for (const auto& [k, v] : r.c.params.values())
    if (!defaults.has(k) || defaults.text(k) != v) plan += " --" + k + " " + v;
  std::string generate = "mortonplan generate --map-size " + format_shortest(s.map_size) + " --time-steps " +
                         std::to_string(s.time_steps) + " --obstacles " + std::to_string(s.obstacles) + " --seed " +
                         std::to_string(s.seed) + " --style " + scen["style"].get<std::string>();
  if (s.gap > 0) generate += " --gap " + format_shortest(s.gap);
  if (s.window > 0) generate += " --window " + std::to_string(s.window);
  if (s.exact_time_goal) generate += " --exact-time-goal";
  generate += " -o stress-" + std::to_string(r.c.index) + ".xml";
  return {{"run", r.c.index},
          {"kind", kind},
          {"stress_seed", o.seed},
          {"scenario", scen},
          {"constraints",
           {{"radius", r.c.constraints.radius},
            {"max_speed", r.c.constraints.max_speed},
            {"road_keeping", r.c.constraints.road_keeping}}},
          {"planner", r.c.planner},
          {"plan_seed", r.c.plan_seed},
          {"time_limit_s", r.c.time_limit_s},
          {"params", params},
          {"status", r.error                          ? "error"
                     : r.status == PlanStatus::Solved ? "solved"
                                                      : "failed"},
          {"message", r.message},
          {"time_ms", r.time_ms},
          {"cpu_ms", r.cpu_ms},
          {"iterations", r.iterations},
          {"waypoints", r.waypoints},
          {"validator", {{"valid", r.validator_ok}, {"reason", r.validator_reason}}},
          {"dense", {{"valid", r.dense_ok}, {"reason", r.dense_reason}, {"samples", r.dense_samples}}},
          {"reproduce", reproduce_command(o, r.c.index)},
          {"generate", generate},
          {"plan", plan}};
}

}  // namespace mortonplan
