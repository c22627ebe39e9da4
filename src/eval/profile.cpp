#include "mortonplan/eval/profile.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>

#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/eval/bench_runner.hpp"
#include "mortonplan/eval/detail/job_pool.hpp"
#include "mortonplan/eval/detail/text_table.hpp"
#include "mortonplan/eval/process.hpp"
#include "mortonplan/planner/planner.hpp"

namespace mortonplan {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The --toggle-collect patterns of a variant's passes: count inside run_planner, except inside the
/// CAM's emulation and the variant's free functions. The CAM's toggle is given to every variant: a
/// run without the hardware store never enters those functions, so it changes nothing there, and a
/// run with it is handled whichever way `store=cam` reached it (the variant or the common flags).
std::vector<std::string> counting_toggles(const ProfileVariant& v) {
  std::vector<std::string> t{std::string(kRunPlannerSymbol), std::string(kCamInstructionSymbols)};
  t.insert(t.end(), v.free_functions.begin(), v.free_functions.end());
  return t;
}

/// What a failed `plan` said: its own one-line error ("mortonplan: ...", printed before valgrind's
/// summary) when there is one, else the last non-blank line of its stderr.
std::string plan_error(const std::filesystem::path& stderr_file) {
  std::ifstream in(stderr_file);
  std::string line, own;
  while (std::getline(in, line))
    if (line.rfind("mortonplan: ", 0) == 0) own = line;
  const std::string text = own.empty() ? last_nonblank_line(stderr_file, kBlank) : own;
  return std::string(trim(text, kBlank));
}

/// Runs one job's two passes. `digest` is the binary's file_digest when the profile started.
ProfileRecord run_job(const ProfileRequest& rq, const ProfileJob& job, std::size_t index, const std::string& digest) {
  const ProfileVariant& v = rq.variants[job.variant];
  ProfileRecord r;
  r.scenario = rq.scenarios[job.scenario].string();
  r.seed = job.seed;
  r.variant = v.label;
  r.planner = v.planner;
  r.params = run_params(v, rq.params);
  // The group of the scenario by its file name until the run's JSON names its benchmark, so that a
  // run that fails before writing one still counts in its group's errors.
  const std::string stem = std::filesystem::path(r.scenario).stem().string();
  r.config = config_key(stem, stem);
  const std::filesystem::path dir = rq.work_dir / ("job-" + std::to_string(index));
  std::filesystem::create_directories(dir);
  const std::filesystem::path json = dir / "plan.json";
  std::vector<std::string> plan{rq.mortonplan.string(),   "plan",   r.scenario,   "--planner", v.planner, "--seed",
                                std::to_string(job.seed), "--json", json.string()};
  for (const auto& [k, val] : r.params) {
    plan.push_back("--" + k);
    plan.push_back(val);
  }
  for (const std::string& a : rq.extra_args) plan.push_back(a);
  auto pass = [&](const CacheGeometry& ll, const std::string& name) -> std::optional<CallgrindCounts> {
    CallgrindPass p;
    p.valgrind = rq.valgrind;
    p.l1i = rq.machine.l1i;
    p.l1d = rq.machine.l1d;
    p.last_level = ll;
    p.toggles = counting_toggles(v);
    p.out_file = dir / ("callgrind." + name + ".out");
    std::vector<std::string> argv = callgrind_argv(p);
    argv.insert(argv.end(), plan.begin(), plan.end());
    const ProcessStatus st = run_process(argv, dir / (name + ".stdout"), dir / (name + ".stderr"));
    if (!st.exited_with(0) && !st.exited_with(1)) {  // 1: not solved, still a measurement
      r.error = true;
      r.message = "plan " + st.describe() + ": " + plan_error(dir / (name + ".stderr"));
      return std::nullopt;
    }
    return parse_callgrind(p.out_file, kMemoPolicyScope);
  };
  try {
    const auto l2 = pass(rq.machine.l2, "l2");
    if (!l2) return r;
    r.l2_pass = *l2;
    std::ifstream in(json);
    const nlohmann::json j = nlohmann::json::parse(in);
    r.benchmark_id = j.value("benchmark_id", "");
    r.config = config_key(r.benchmark_id, std::filesystem::path(r.scenario).stem().string());
    r.solved = j.value("status", "") == "solved";
    r.message = j.value("message", "");
    r.iterations = j.value("iterations", 0LL);
    r.length_xy = r.solved ? j.value("length_xy", 0.0) : 0.0;
    r.native_ms = j.value("time_ms", 0.0);
    r.stats = j.value("stats", nlohmann::json::object());
    // The second pass starts as the first did, without plan.json: `plan` checks its --json
    // destination before planning, and an existing file takes another path there, which leaves the
    // heap in another state for the counted run (a few instructions apart).
    in.close();
    std::filesystem::remove(json);
    const auto l3 = pass(rq.machine.l3, "l3");
    if (!l3) return r;
    // A binary rebuilt under a running profile would otherwise show as two passes that disagree.
    if (file_digest(rq.mortonplan) != digest) {
      r.error = true;
      r.message = "the binary " + rq.mortonplan.string() +
                  " changed while the profile ran (rebuilt?): its runs are not all of one build";
      return r;
    }
    record_passes(r, *l2, *l3, rq.machine);
  } catch (const std::exception& e) {
    r.error = true;
    r.message = e.what();
  }
  if (!rq.keep_files && !r.error) {  // a failed run's files stay for inspection
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  return r;
}

double geomean_or_nan(const std::vector<double>& v) { return v.empty() ? kNaN : geometric_mean(v); }

/// The summary's number text: "-" for NaN, else printf "%.<decimals>f" and the suffix.
std::string fmt(double v, int decimals, std::string_view suffix = "") {
  if (std::isnan(v)) return "-";
  return format_fixed(v, decimals) + std::string(suffix);
}

}  // namespace

void record_passes(ProfileRecord& r, const CallgrindCounts& l2_pass, const CallgrindCounts& l3_pass,
                   const MachineModel& m) {
  if (l3_pass.ir != l2_pass.ir)
    throw NondeterministicRun(r.scenario + " seed " + std::to_string(r.seed) + " " + r.variant +
                              ": the two cache passes executed different instruction counts (" +
                              std::to_string(l2_pass.ir) + " vs " + std::to_string(l3_pass.ir) +
                              "): the run is not deterministic");
  r.l2_pass = l2_pass;
  r.l3_misses = l3_pass.ll_misses();
  r.cam_instructions = static_cast<std::uint64_t>(r.stats.value("cam_instructions", 0.0));
  const auto cam_cycles = static_cast<std::uint64_t>(r.stats.value("cam_cycles", 0.0));
  r.cycles = model_cycles(m, l2_pass.ir, l2_pass.l1_misses(), l2_pass.ll_misses(), r.l3_misses, cam_cycles);
  r.modelled_ms = double(r.cycles.total()) / (m.clock_ghz * 1e6);
}

ProfileOutcome run_profile(const ProfileRequest& rq) {
  if (rq.variants.empty()) throw InputError("--variant: no variants");
  if (rq.seeds == 0) throw InputError("--seeds: must be >= 1");
  if (rq.scenarios.empty()) throw InputError("profile: no scenarios");
  std::set<std::string> labels;
  for (const ProfileVariant& v : rq.variants) {
    if (!labels.insert(v.label).second) throw InputError("--variant: duplicate label '" + v.label + "'");
    const PlannerInfo& info = find_planner(v.planner);
    ParamOverrides all = run_params(v, rq.params);
    try {
      planner_params(info, all);
    } catch (const InputError& e) {
      throw InputError("--variant " + v.label + ": " + e.what());
    }
  }
  for (const auto& [k, val] : rq.params) {
    bool used = false;
    for (const ProfileVariant& v : rq.variants) used = used || default_params(find_planner(v.planner)).has(k);
    if (!used) throw InputError("--" + k + ": not a parameter of any profiled planner");
  }
  std::filesystem::create_directories(rq.work_dir);
  const std::vector<std::string> version{rq.valgrind, "--version"};
  if (!run_process(version, rq.work_dir / "valgrind.version", rq.work_dir / "valgrind.err").exited_with(0))
    throw InputError("--valgrind: cannot run '" + rq.valgrind + "' (install the Debian package valgrind)");
  if (!std::filesystem::exists(rq.mortonplan))
    throw InputError("profile: the mortonplan binary " + rq.mortonplan.string() + " does not exist");

  const std::string digest = file_digest(rq.mortonplan);
  std::vector<ProfileJob> jobs;
  for (std::size_t s = 0; s < rq.scenarios.size(); ++s)
    for (std::uint64_t seed = 1; seed <= rq.seeds; ++seed)
      for (std::size_t v = 0; v < rq.variants.size(); ++v)
        if (!rq.select || rq.select({s, seed, v})) jobs.push_back({s, seed, v});
  ProfileOutcome out;
  std::mutex record_mutex;
  out.records = detail::map_jobs(
      jobs.size(), rq.jobs,
      [&](std::size_t i) {
        ProfileRecord r = run_job(rq, jobs[i], i, digest);
        if (rq.on_record) {
          const std::lock_guard lock(record_mutex);
          rq.on_record(r);
        }
        return r;
      },
      rq.progress);

  // Speedups and length ratios against the baseline (variant 0) of the same scenario and seed.
  std::map<std::pair<std::size_t, std::uint64_t>, std::size_t> baseline_of;
  for (std::size_t i = 0; i < jobs.size(); ++i)
    if (jobs[i].variant == 0) baseline_of[{jobs[i].scenario, jobs[i].seed}] = i;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const auto it = baseline_of.find({jobs[i].scenario, jobs[i].seed});
    if (it == baseline_of.end()) continue;
    const ProfileRecord& base = out.records[it->second];
    ProfileRecord& r = out.records[i];
    if (r.error || base.error || !r.solved || !base.solved || r.cycles.total() == 0) continue;
    r.speedup = double(base.cycles.total()) / double(r.cycles.total());
    if (base.length_xy > 0) r.length_ratio = r.length_xy / base.length_xy;
  }
  std::vector<std::string> names;
  for (const ProfileVariant& v : rq.variants) names.push_back(v.label);
  out.summary = summarize_profile(out.records, names);
  return out;
}

ProfileSummary summarize_profile(std::span<const ProfileRecord> records, const std::vector<std::string>& variants) {
  ProfileSummary s;
  s.variants = variants;
  for (const ProfileRecord& r : records) s.errors += r.error;  // every failed run, in a group or not
  std::set<std::string> cfgs;
  for (const ProfileRecord& r : records)
    if (!r.config.empty()) cfgs.insert(r.config);
  s.configs.assign(cfgs.begin(), cfgs.end());
  std::sort(s.configs.begin(), s.configs.end(), natural_less);
  const std::size_t nv = variants.size();
  s.speedup.assign(nv, kNaN);
  s.best_speedup.assign(nv, kNaN);
  s.store_share.assign(nv, kNaN);
  s.worst_store_share.assign(nv, kNaN);
  s.length_ratio.assign(nv, kNaN);
  std::vector<std::vector<double>> sp(nv), sh(nv), lr(nv);
  for (const std::string& cfg : s.configs) {
    for (std::size_t v = 0; v < nv; ++v) {
      ProfileCell cell;
      cell.config = cfg;
      cell.variant = variants[v];
      std::vector<double> speed, share, len, cyc;
      for (const ProfileRecord& r : records) {
        if (r.config != cfg || r.variant != variants[v]) continue;
        ++cell.runs;
        if (r.error) {
          ++cell.errors;
          continue;
        }
        cell.solved += r.solved;
        if (r.speedup > 0) speed.push_back(r.speedup);
        if (r.length_ratio > 0) len.push_back(r.length_ratio);
        if (v > 0 && r.l2_pass.ir > 0 && r.l2_pass.scope_ir > 0)
          share.push_back(double(r.l2_pass.scope_ir) / double(r.l2_pass.ir));
        if (r.cycles.total() > 0) cyc.push_back(double(r.cycles.total()));
      }
      cell.speedup = geomean_or_nan(speed);
      cell.store_share = geomean_or_nan(share);
      cell.length_ratio = geomean_or_nan(len);
      cell.cycles = geomean_or_nan(cyc);
      if (!std::isnan(cell.speedup)) {
        sp[v].push_back(cell.speedup);
        s.best_speedup[v] = std::isnan(s.best_speedup[v]) ? cell.speedup : std::max(s.best_speedup[v], cell.speedup);
      }
      if (!std::isnan(cell.store_share)) {
        sh[v].push_back(cell.store_share);
        s.worst_store_share[v] =
            std::isnan(s.worst_store_share[v]) ? cell.store_share : std::max(s.worst_store_share[v], cell.store_share);
      }
      if (!std::isnan(cell.length_ratio)) lr[v].push_back(cell.length_ratio);
      s.cells.push_back(cell);
    }
  }
  for (std::size_t v = 0; v < nv; ++v) {
    s.speedup[v] = geomean_or_nan(sp[v]);
    s.store_share[v] = geomean_or_nan(sh[v]);
    s.length_ratio[v] = geomean_or_nan(lr[v]);
  }
  return s;
}

nlohmann::json profile_record_to_json(const ProfileRecord& r) {
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [k, v] : r.params) params[k] = v;
  nlohmann::json j{{"scenario", r.scenario},
                   {"benchmark_id", r.benchmark_id},
                   {"config", r.config},
                   {"seed", r.seed},
                   {"variant", r.variant},
                   {"planner", r.planner},
                   {"params", params},
                   {"error", r.error},
                   {"message", r.message},
                   {"solved", r.solved},
                   {"iterations", r.iterations},
                   {"length_xy", r.length_xy},
                   {"native_ms_under_valgrind", r.native_ms},
                   {"instructions", r.l2_pass.ir},
                   {"store_instructions", r.l2_pass.scope_ir},
                   {"data_reads", r.l2_pass.dr},
                   {"data_writes", r.l2_pass.dw},
                   {"l1i_misses", r.l2_pass.i1mr},
                   {"l1d_misses", r.l2_pass.d1mr + r.l2_pass.d1mw},
                   {"l2_misses", r.l2_pass.ll_misses()},
                   {"l3_misses", r.l3_misses},
                   {"cam_instructions", r.cam_instructions},
                   {"cycles",
                    {{"instructions", r.cycles.instructions},
                     {"l2_access", r.cycles.l2_access},
                     {"l3_access", r.cycles.l3_access},
                     {"memory", r.cycles.memory},
                     {"cam", r.cycles.cam},
                     {"total", r.cycles.total()}}},
                   {"modelled_ms", r.modelled_ms},
                   {"stats", r.stats}};
  if (r.speedup > 0) j["speedup"] = r.speedup;
  if (r.length_ratio > 0) j["length_ratio"] = r.length_ratio;
  return j;
}

std::string format_profile_summary(const ProfileSummary& s, const MachineModel& m) {
  std::ostringstream os;
  os << "modelled machine: " << m.clock_ghz << " GHz in-order, 1 cycle/instruction; L1-i " << m.l1i.bytes / 1024
     << " KB " << m.l1i.ways << "-way, L1-d " << m.l1d.bytes / 1024 << " KB " << m.l1d.ways << "-way, L2 "
     << m.l2.bytes / 1024 << " KB " << m.l2.ways << "-way +" << m.l2_latency << " cycles, L3 " << m.l3.bytes / 1024
     << " KB " << m.l3.ways << "-way +" << m.l3_latency << " cycles, memory +" << m.memory_latency << " cycles\n";
  os << "speedup = baseline cycles / cycles (same scenario and seed, both solved); store = share of instructions in "
        "the memo policy; length = path length / baseline's\n";
  std::vector<std::string> header{"config"};
  for (std::size_t v = 0; v < s.variants.size(); ++v) {
    header.push_back(s.variants[v] + " solved");
    if (v == 0) {
      header.push_back(s.variants[v] + " Mcycles");
      continue;
    }
    header.push_back(s.variants[v] + " speedup");
    header.push_back(s.variants[v] + " store");
    header.push_back(s.variants[v] + " length");
  }
  std::vector<std::vector<std::string>> rows{header};
  for (std::size_t c = 0; c < s.configs.size(); ++c) {
    std::vector<std::string> row{s.configs[c]};
    for (std::size_t v = 0; v < s.variants.size(); ++v) {
      const ProfileCell& cell = s.cells[c * s.variants.size() + v];
      row.push_back(std::to_string(cell.solved) + "/" + std::to_string(cell.runs) +
                    (cell.errors ? " (" + std::to_string(cell.errors) + " err)" : ""));
      if (v == 0) {
        row.push_back(fmt(cell.cycles / 1e6, 1));
        continue;
      }
      row.push_back(fmt(cell.speedup, 2, "x"));
      row.push_back(fmt(cell.store_share * 100, 1, "%"));
      row.push_back(fmt(cell.length_ratio, 3));
    }
    rows.push_back(row);
  }
  std::vector<std::string> geo{"geomean"}, best{"best / worst"};
  for (std::size_t v = 0; v < s.variants.size(); ++v) {
    geo.push_back("");
    best.push_back("");
    if (v == 0) {
      geo.push_back("");
      best.push_back("");
      continue;
    }
    geo.push_back(fmt(s.speedup[v], 2, "x"));
    geo.push_back(fmt(s.store_share[v] * 100, 1, "%"));
    geo.push_back(fmt(s.length_ratio[v], 3));
    best.push_back(fmt(s.best_speedup[v], 2, "x"));
    best.push_back(fmt(s.worst_store_share[v] * 100, 1, "%"));
    best.push_back("");
  }
  rows.push_back(geo);
  rows.push_back(best);
  os << detail::format_table(detail::fitted_columns(header.size()), rows);
  if (s.errors) os << s.errors << " runs failed with an error (see the JSON records)\n";
  return os.str();
}

}  // namespace mortonplan
