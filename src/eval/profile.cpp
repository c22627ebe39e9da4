#include "mortonplan/eval/profile.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "mortonplan/core/error.hpp"
#include "mortonplan/eval/bench_runner.hpp"
#include "mortonplan/memo/cam_store.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/rrt_morton.hpp"

extern char** environ;

namespace mortonplan {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

/// The parts of text between separators (empty parts kept).
std::vector<std::string_view> split_on(std::string_view text, char sep) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t at = text.find(sep, start);
    parts.push_back(text.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start));
    if (at == std::string_view::npos) return parts;
    start = at + 1;
  }
}

bool power_of_two(std::uint64_t v) { return v != 0 && (v & (v - 1)) == 0; }

std::uint64_t parse_u64(std::string_view text, std::string_view flag, std::string_view what) {
  std::uint64_t v = 0;
  if (text.empty()) throw InputError(std::string(flag) + ": empty " + std::string(what));
  for (char c : text) {
    if (c < '0' || c > '9' || v > (std::numeric_limits<std::uint64_t>::max() - 9) / 10)
      throw InputError(std::string(flag) + ": " + std::string(what) + " '" + std::string(text) +
                       "' is not a non-negative integer");
    v = v * 10 + std::uint64_t(c - '0');
  }
  return v;
}

/// Runs argv[0] (searched in PATH) with stdout and stderr sent to files; returns the exit status, or
/// -1 when it could not be started or did not exit normally.
int run_process(const std::vector<std::string>& argv, const std::filesystem::path& out,
                const std::filesystem::path& err) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string last_line(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line))
    if (!trim(line).empty()) last = trim(line);
  return last;
}

std::string param_value(const ParamOverrides& params, std::string_view name) {
  std::string v;
  for (const auto& [k, val] : params)
    if (k == name) v = val;
  return v;
}

/// The parameters a variant's run gets: the common ones its planner has (unless the variant sets
/// them itself), then its own.
ParamOverrides run_params(const ProfileVariant& v, const ParamOverrides& common) {
  const PlannerInfo& info = find_planner(v.planner);
  const ParamSet defaults = default_params(info);
  ParamOverrides out;
  for (const auto& [k, val] : common)
    if (defaults.has(k) && param_value(v.params, k).empty()) out.emplace_back(k, val);  // the variant's own win
  for (const auto& kv : v.params) out.push_back(kv);
  return out;
}

struct Job {
  std::size_t scenario = 0;
  std::uint64_t seed = 1;
  std::size_t variant = 0;
};

std::vector<std::string> valgrind_argv(const ProfileRequest& rq, const CacheGeometry& ll, const ProfileVariant& v,
                                       const std::filesystem::path& cg_out) {
  const MachineModel& m = rq.machine;
  std::vector<std::string> a{rq.valgrind,
                             "--tool=callgrind",
                             "--cache-sim=yes",
                             "--I1=" + m.l1i.valgrind_arg(),
                             "--D1=" + m.l1d.valgrind_arg(),
                             "--LL=" + ll.valgrind_arg(),
                             "--collect-atstart=no",
                             "--toggle-collect=" + std::string(kRunPlannerSymbol),
                             "--compress-strings=no",
                             "--compress-pos=no",
                             "--callgrind-out-file=" + cg_out.string()};
  // Collection toggles on each entry of a matching function: inside run_planner it is on, inside
  // a CAM instruction off again.
  if (v.uses_cam()) a.push_back("--toggle-collect=" + std::string(CamStore::kInstructionSymbols));
  for (const std::string& f : v.free_functions) a.push_back("--toggle-collect=" + f);
  return a;
}

ProfileRecord run_job(const ProfileRequest& rq, const Job& job, std::size_t index) {
  const ProfileVariant& v = rq.variants[job.variant];
  ProfileRecord r;
  r.scenario = rq.scenarios[job.scenario].string();
  r.seed = job.seed;
  r.variant = v.label;
  r.planner = v.planner;
  r.params = run_params(v, rq.params);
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
    const std::filesystem::path cg = dir / ("callgrind." + name + ".out");
    std::vector<std::string> argv = valgrind_argv(rq, ll, v, cg);
    argv.insert(argv.end(), plan.begin(), plan.end());
    const int rc = run_process(argv, dir / (name + ".stdout"), dir / (name + ".stderr"));
    if (rc != 0 && rc != 1) {
      r.error = true;
      r.message = "plan exited with " + std::to_string(rc) + ": " + last_line(dir / (name + ".stderr"));
      return std::nullopt;
    }
    return parse_callgrind(cg, kMemoPolicyScope);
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
    const auto l3 = pass(rq.machine.l3, "l3");
    if (!l3) return r;
    if (l3->ir != l2->ir)
      throw InputError(r.scenario + " seed " + std::to_string(job.seed) + " " + v.label +
                       ": the two cache passes executed different instruction counts (" + std::to_string(l2->ir) +
                       " vs " + std::to_string(l3->ir) + "): the run is not deterministic");
    r.l3_misses = l3->ll_misses();
    r.cam_instructions = static_cast<std::uint64_t>(r.stats.value("cam_instructions", 0.0));
    const auto cam_cycles = static_cast<std::uint64_t>(r.stats.value("cam_cycles", 0.0));
    r.cycles =
        model_cycles(rq.machine, r.l2_pass.ir, r.l2_pass.l1_misses(), r.l2_pass.ll_misses(), r.l3_misses, cam_cycles);
    r.modelled_ms = double(r.cycles.total()) / (rq.machine.clock_ghz * 1e6);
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

std::string fmt(double v, const char* f) {
  if (std::isnan(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

std::string CacheGeometry::valgrind_arg() const {
  return std::to_string(bytes) + "," + std::to_string(ways) + "," + std::to_string(line);
}

CacheGeometry parse_cache_geometry(std::string_view text, std::string_view flag) {
  const std::vector<std::string_view> parts = split_on(text, ',');
  if (parts.size() != 3)
    throw InputError(std::string(flag) + ": expected BYTES,WAYS,LINE (e.g. 262144,8,64), got '" + std::string(text) +
                     "'");
  CacheGeometry g;
  g.bytes = parse_u64(parts[0], flag, "size");
  const std::uint64_t ways = parse_u64(parts[1], flag, "associativity");
  const std::uint64_t line = parse_u64(parts[2], flag, "line size");
  if (ways == 0 || ways > 1024) throw InputError(std::string(flag) + ": associativity must be 1..1024");
  if (line < 16 || line > 4096 || !power_of_two(line))
    throw InputError(std::string(flag) + ": line size must be a power of two in 16..4096");
  if (g.bytes == 0 || g.bytes % (ways * line) != 0 || !power_of_two(g.bytes / (ways * line)))
    throw InputError(std::string(flag) + ": size / (associativity x line) must be a power of two (valgrind's rule)");
  g.ways = unsigned(ways);
  g.line = unsigned(line);
  return g;
}

bool ProfileVariant::uses_cam() const { return param_value(params, "store") == "cam"; }

ProfileVariant parse_variant(std::string_view spec) {
  const std::string whole(spec);
  ProfileVariant v;
  std::string_view rest = spec;
  const std::size_t eq = rest.find('=');
  const std::size_t colon = rest.find(':');
  if (eq != std::string_view::npos && (colon == std::string_view::npos || eq < colon)) {
    v.label = trim(rest.substr(0, eq));
    rest = rest.substr(eq + 1);
    if (v.label.empty()) throw InputError("--variant: empty label in '" + whole + "'");
  } else {
    v.label = trim(spec);
  }
  const std::size_t c = rest.find(':');
  v.planner = trim(rest.substr(0, c));
  if (v.planner.empty()) throw InputError("--variant: empty planner name in '" + whole + "'");
  find_planner(v.planner, "--variant");
  if (c != std::string_view::npos) {
    for (const std::string_view kv : split_on(rest.substr(c + 1), ',')) {
      const std::size_t e = kv.find('=');
      if (e == std::string_view::npos || trim(kv.substr(0, e)).empty())
        throw InputError("--variant: expected KEY=VALUE, got '" + std::string(kv) + "' in '" + whole + "'");
      v.params.emplace_back(trim(kv.substr(0, e)), trim(kv.substr(e + 1)));
    }
  }
  return v;
}

std::vector<ProfileVariant> default_variants() {
  return {parse_variant("rrt"), parse_variant("sw-linear=rrt-morton:store=linear"),
          parse_variant("sw-hashed=rrt-morton:store=hashed"), parse_variant("hw-cam=rrt-morton:store=cam")};
}

CallgrindCounts parse_callgrind(const std::filesystem::path& file, std::string_view scope) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot read the callgrind output");
  std::vector<std::string> events;
  std::vector<std::uint64_t> totals;
  bool have_totals = false, in_scope = false, callee_in_scope = false, call_cost_next = false;
  std::size_t ir_col = 0;
  CallgrindCounts c;
  auto starts = [](const std::string& s, std::string_view p) { return s.compare(0, p.size(), p) == 0; };
  auto numbers = [&](const std::string& s, std::size_t from, std::size_t lineno) {
    std::vector<std::uint64_t> v;
    std::istringstream is(s.substr(from));
    std::string tok;
    while (is >> tok) {
      std::uint64_t x = 0;
      for (char ch : tok) {
        if (ch < '0' || ch > '9')
          throw InputError(file.string() + ":" + std::to_string(lineno) + ": malformed cost '" + tok + "'");
        x = x * 10 + std::uint64_t(ch - '0');
      }
      v.push_back(x);
    }
    return v;
  };
  std::string line;
  std::size_t lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    if (starts(line, "events:")) {
      std::istringstream is(line.substr(7));
      std::string e;
      while (is >> e) events.push_back(e);
      const auto it = std::find(events.begin(), events.end(), "Ir");
      if (it == events.end()) throw InputError(file.string() + ":" + std::to_string(lineno) + ": no Ir event");
      ir_col = std::size_t(it - events.begin());
    } else if (starts(line, "totals:") || (starts(line, "summary:") && !have_totals)) {
      totals = numbers(line, line.find(':') + 1, lineno);
      have_totals = starts(line, "totals:") || have_totals;
    } else if (starts(line, "fn=")) {
      in_scope = !scope.empty() && starts(line.substr(3), scope);
      call_cost_next = false;
    } else if (starts(line, "cfn=")) {
      callee_in_scope = !scope.empty() && starts(line.substr(4), scope);
    } else if (starts(line, "calls=")) {
      call_cost_next = true;
    } else if (std::isdigit(static_cast<unsigned char>(line[0])) || line[0] == '+' || line[0] == '-' ||
               line[0] == '*') {
      // "<position> <costs...>": with --compress-pos=no the position is one absolute number.
      const std::size_t sp = line.find(' ');
      const bool is_call = call_cost_next;
      call_cost_next = false;
      if (!in_scope || sp == std::string::npos) continue;
      if (is_call && callee_in_scope) continue;  // counted in the callee's own block
      const std::vector<std::uint64_t> v = numbers(line, sp + 1, lineno);
      if (ir_col < v.size()) c.scope_ir += v[ir_col];
    }
  }
  if (events.empty() || totals.empty())
    throw InputError(file.string() + ": not a callgrind output file (no events or totals)");
  auto ev = [&](std::string_view name) -> std::uint64_t {
    for (std::size_t i = 0; i < events.size() && i < totals.size(); ++i)
      if (events[i] == name) return totals[i];
    return 0;
  };
  c.ir = ev("Ir");
  c.dr = ev("Dr");
  c.dw = ev("Dw");
  c.i1mr = ev("I1mr");
  c.d1mr = ev("D1mr");
  c.d1mw = ev("D1mw");
  c.llimr = ev("ILmr");
  c.lldmr = ev("DLmr");
  c.lldmw = ev("DLmw");
  return c;
}

CycleBreakdown model_cycles(const MachineModel& m, std::uint64_t ir, std::uint64_t l1_misses, std::uint64_t l2_misses,
                            std::uint64_t l3_misses, std::uint64_t cam_cycles) {
  return {ir, l1_misses * m.l2_latency, l2_misses * m.l3_latency, l3_misses * m.memory_latency, cam_cycles};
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
  if (run_process({rq.valgrind, "--version"}, rq.work_dir / "valgrind.version", rq.work_dir / "valgrind.err") != 0)
    throw InputError("--valgrind: cannot run '" + rq.valgrind + "' (install the Debian package valgrind)");
  if (!std::filesystem::exists(rq.mortonplan))
    throw InputError("profile: the mortonplan binary " + rq.mortonplan.string() + " does not exist");

  std::vector<Job> jobs;
  for (std::size_t s = 0; s < rq.scenarios.size(); ++s)
    for (std::uint64_t seed = 1; seed <= rq.seeds; ++seed)
      for (std::size_t v = 0; v < rq.variants.size(); ++v) jobs.push_back({s, seed, v});
  ProfileOutcome out;
  out.records.resize(jobs.size());
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::mutex mu;
  auto worker = [&] {
    for (std::size_t i = next++; i < jobs.size(); i = next++) {
      out.records[i] = run_job(rq, jobs[i], i);
      std::lock_guard<std::mutex> lock(mu);
      ++done;
      if (rq.progress) rq.progress(done, jobs.size());
    }
  };
  std::vector<std::thread> pool;
  const unsigned n = std::max(1u, std::min<unsigned>(rq.jobs, unsigned(jobs.size())));
  for (unsigned t = 0; t < n; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();

  // Speedups and length ratios against the baseline (variant 0) of the same scenario and seed.
  const std::size_t nv = rq.variants.size();
  for (std::size_t i = 0; i < jobs.size(); i += nv) {
    const ProfileRecord& base = out.records[i];
    for (std::size_t v = 0; v < nv; ++v) {
      ProfileRecord& r = out.records[i + v];
      if (r.error || base.error || !r.solved || !base.solved || r.cycles.total() == 0) continue;
      r.speedup = double(base.cycles.total()) / double(r.cycles.total());
      if (base.length_xy > 0) r.length_ratio = r.length_xy / base.length_xy;
    }
  }
  std::vector<std::string> names;
  for (const ProfileVariant& v : rq.variants) names.push_back(v.label);
  out.summary = summarize_profile(out.records, names);
  return out;
}

ProfileSummary summarize_profile(std::span<const ProfileRecord> records, const std::vector<std::string>& variants) {
  ProfileSummary s;
  s.variants = variants;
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
      s.errors += cell.errors;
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
  std::vector<std::vector<std::string>> rows;
  for (std::size_t c = 0; c < s.configs.size(); ++c) {
    std::vector<std::string> row{s.configs[c]};
    for (std::size_t v = 0; v < s.variants.size(); ++v) {
      const ProfileCell& cell = s.cells[c * s.variants.size() + v];
      row.push_back(std::to_string(cell.solved) + "/" + std::to_string(cell.runs) +
                    (cell.errors ? " (" + std::to_string(cell.errors) + " err)" : ""));
      if (v == 0) {
        row.push_back(fmt(cell.cycles / 1e6, "%.1f"));
        continue;
      }
      row.push_back(fmt(cell.speedup, "%.2fx"));
      row.push_back(fmt(cell.store_share * 100, "%.1f%%"));
      row.push_back(fmt(cell.length_ratio, "%.3f"));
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
    geo.push_back(fmt(s.speedup[v], "%.2fx"));
    geo.push_back(fmt(s.store_share[v] * 100, "%.1f%%"));
    geo.push_back(fmt(s.length_ratio[v], "%.3f"));
    best.push_back(fmt(s.best_speedup[v], "%.2fx"));
    best.push_back(fmt(s.worst_store_share[v] * 100, "%.1f%%"));
    best.push_back("");
  }
  rows.push_back(geo);
  rows.push_back(best);
  std::vector<std::size_t> w(header.size());
  for (std::size_t i = 0; i < header.size(); ++i) w[i] = header[i].size();
  for (const auto& r : rows)
    for (std::size_t i = 0; i < r.size(); ++i) w[i] = std::max(w[i], r[i].size());
  auto put = [&](const std::vector<std::string>& r) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      os << (i ? "  " : "") << r[i] << std::string(w[i] - r[i].size(), ' ');
    }
    os << "\n";
  };
  put(header);
  for (const auto& r : rows) put(r);
  if (s.errors) os << s.errors << " runs failed with an error (see the JSON records)\n";
  return os.str();
}

}  // namespace mortonplan
