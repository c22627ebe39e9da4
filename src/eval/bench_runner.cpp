#include "mortonplan/eval/bench_runner.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <set>
#include <sstream>
#include <thread>

#include "mortonplan/collision/motion_validator.hpp"
#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/eval/detail/job_pool.hpp"
#include "mortonplan/eval/detail/text_table.hpp"
#include "mortonplan/service/planning_service.hpp"

namespace mortonplan {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string stem_of(const std::string& label) { return std::filesystem::path(label).stem().string(); }

/// Per scenario: sorted position, chosen problem, constraints and the shared (const, thread-safe) validator.
struct ScenarioJob {
  const Scenario* scenario = nullptr;
  std::string label;
  std::string config;
  std::size_t problem_index = 0;
  Constraints constraints;
  std::unique_ptr<MotionValidator> validator;  ///< bvh: validates every solved path
  /// With BenchRequest::reuse_setup: the validators lent to the runs, by backend (the bvh one is
  /// `validator`); built before the runs for the backends the planners ask for.
  std::array<const MotionValidator*, kCollisionBackendChoices.size()> lent{};
  std::vector<std::unique_ptr<MotionValidator>> others;
};

/// The summary's number text: "-" unless finite, else printf "%.<decimals>f".
std::string fmt(double v, int decimals) { return std::isfinite(v) ? format_fixed(v, decimals) : "-"; }

}  // namespace

std::string bench_label(const Scenario& s) {
  if (!s.source_file.empty()) return s.source_file;
  return s.info.benchmark_id;
}

// "l100_T10_N5" < "l100_T100_N5" < "l200_T10_N5": digit runs compare as numbers.
bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const bool da = std::isdigit(static_cast<unsigned char>(a[i])) != 0;
    const bool db = std::isdigit(static_cast<unsigned char>(b[j])) != 0;
    if (da && db) {
      std::size_t ei = i, ej = j;
      while (ei < a.size() && std::isdigit(static_cast<unsigned char>(a[ei]))) ++ei;
      while (ej < b.size() && std::isdigit(static_cast<unsigned char>(b[ej]))) ++ej;
      std::string na = a.substr(i, ei - i), nb = b.substr(j, ej - j);
      na.erase(0, std::min(na.find_first_not_of('0'), na.size()));
      nb.erase(0, std::min(nb.find_first_not_of('0'), nb.size()));
      if (na.size() != nb.size()) return na.size() < nb.size();
      if (na != nb) return na < nb;
      i = ei;
      j = ej;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  if ((a.size() - i) != (b.size() - j)) return a.size() - i < b.size() - j;
  return a < b;
}

double median(std::vector<double> values) {
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

double geometric_mean(std::span<const double> values) {
  if (values.empty()) return kNaN;
  double sum = 0.0;
  for (double v : values) sum += std::log(v);
  return std::exp(sum / static_cast<double>(values.size()));
}

std::vector<std::filesystem::path> collect_scenario_files(std::span<const std::string> inputs) {
  std::vector<std::filesystem::path> files;
  for (const std::string& in : inputs) {
    const std::filesystem::path p(in);
    std::error_code ec;
    if (std::filesystem::is_directory(p, ec)) {
      std::vector<std::filesystem::path> found;
      for (const auto& e : std::filesystem::directory_iterator(p, ec))
        if (e.is_regular_file() && e.path().extension() == ".xml") found.push_back(e.path());
      if (ec) throw InputError(in + ": cannot list directory (" + ec.message() + ")");
      if (found.empty()) throw InputError(in + ": directory contains no *.xml scenario files");
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else if (std::filesystem::exists(p, ec)) {
      files.push_back(p);
    } else {
      throw InputError(in + ": no such file or directory");
    }
  }
  return files;
}

BenchSummary summarize(std::span<const BenchRow> rows, const std::vector<std::string>& planners) {
  BenchSummary s;
  s.planners = planners;
  for (const BenchRow& r : rows)
    if (std::find(s.configs.begin(), s.configs.end(), r.config) == s.configs.end()) s.configs.push_back(r.config);
  std::sort(s.configs.begin(), s.configs.end(), natural_less);
  const std::size_t np = planners.size();
  for (const std::string& c : s.configs) {
    for (const std::string& p : planners) {
      BenchCell cell;
      cell.config = c;
      cell.planner = p;
      std::vector<double> times, clamped, lengths;
      for (const BenchRow& r : rows) {
        if (r.config != c || r.record.planner != p) continue;
        ++cell.runs;
        if (r.error) {
          ++cell.errors;
          continue;
        }
        times.push_back(r.result.time_ms);
        clamped.push_back(std::max(r.result.time_ms, 1e-3));
        if (r.result.status == PlanStatus::Solved) {
          ++cell.solved;
          if (!r.valid) ++cell.invalid;
          lengths.push_back(length_xy(r.result.path));
        }
      }
      cell.success_rate = cell.runs ? double(cell.solved) / double(cell.runs) : 0.0;
      cell.median_time_ms = median(times);
      cell.geomean_time_ms = geometric_mean(clamped);
      cell.median_length_xy = median(lengths);
      s.invalid += cell.invalid;
      s.errors += cell.errors;
      s.cells.push_back(cell);
    }
  }
  s.median_time_ratio.assign(s.configs.size(), std::vector<double>(np, kNaN));
  for (std::size_t c = 0; c < s.configs.size(); ++c) {
    const double base = s.cells[c * np].median_time_ms;
    for (std::size_t p = 0; p < np; ++p) {
      const double t = s.cells[c * np + p].median_time_ms;
      if (std::isfinite(base) && std::isfinite(t) && base > 0 && t > 0) s.median_time_ratio[c][p] = t / base;
    }
  }
  s.overall_speedup.assign(np, kNaN);
  for (std::size_t p = 0; p < np; ++p) {
    std::vector<double> ratios;
    for (std::size_t c = 0; c < s.configs.size(); ++c)
      if (std::isfinite(s.median_time_ratio[c][p])) ratios.push_back(s.median_time_ratio[c][p]);
    s.overall_speedup[p] = geometric_mean(ratios);
  }
  return s;
}

BenchOutcome run_bench(const BenchRequest& request) {
  if (request.planners.empty()) throw InputError("--planners: expected at least one planner");
  if (request.seeds == 0) throw InputError("--seeds: expected at least 1");
  std::vector<const PlannerInfo*> infos;
  std::vector<ParamSet> params;
  for (const std::string& name : request.planners) {
    const PlannerInfo& info = find_planner(name, "--planners");
    for (const PlannerInfo* seen : infos)
      if (seen->name == name) throw InputError("--planners: '" + name + "' listed twice");
    infos.push_back(&info);
    params.push_back(planner_params_lenient(info, request.params));
  }
  for (const auto& [name, value] : request.params) {
    bool used = false;
    for (const ParamSet& p : params) used = used || p.has(name);
    if (!used)
      throw InputError("--" + name + ": not a parameter of any chosen planner (" + join(request.planners, ", ") + ")");
  }

  // Scenarios in label order (stable for equal labels).
  std::vector<ScenarioJob> scen(request.scenarios.size());
  for (std::size_t i = 0; i < request.scenarios.size(); ++i) {
    scen[i].scenario = &request.scenarios[i];
    scen[i].label = bench_label(request.scenarios[i]);
  }
  std::stable_sort(scen.begin(), scen.end(),
                   [](const ScenarioJob& a, const ScenarioJob& b) { return a.label < b.label; });
  for (ScenarioJob& sj : scen) {
    const Scenario& sc = *sj.scenario;
    if (sc.problems.empty()) throw InputError(sj.label + ": scenario has no planning problem");
    sj.problem_index = request.planning_problem ? sc.problem_index(*request.planning_problem) : 0;
    sj.constraints = apply_constraint_options(default_constraints(sc), sc, request.constraints);
    sj.config = config_key(sc.info.benchmark_id, stem_of(sj.label));
    sj.validator = std::make_unique<MotionValidator>(sc, sj.constraints);
    if (request.reuse_setup) {
      for (const ParamSet& ps : params) {
        const CollisionBackend b = CommonParams::collision_of(ps);
        const auto k = static_cast<std::size_t>(b);
        if (sj.lent[k]) continue;
        if (b == CollisionBackend::Bvh) {
          sj.lent[k] = sj.validator.get();
        } else {
          sj.others.push_back(std::make_unique<MotionValidator>(sc, sj.constraints, b));
          sj.lent[k] = sj.others.back().get();
        }
      }
    }
  }

  const std::size_t np = infos.size();
  const std::size_t per_scenario = np * request.seeds;
  const std::size_t total = scen.size() * per_scenario;
  std::vector<BenchRow> rows(total);

  auto run_job = [&](std::size_t job) {
    const ScenarioJob& sj = scen[job / per_scenario];
    const std::size_t p = (job % per_scenario) / request.seeds;
    const std::uint64_t seed = job % request.seeds + 1;
    BenchRow& row = rows[job];
    row.config = sj.config;
    PlanningRequest run;  // through the planning service, as plan and Python plan
    run.planner = infos[p];
    run.scenario_name = sj.label;
    PlanRequest& req = run.request;
    req.scenario = sj.scenario;
    req.problem_index = sj.problem_index;
    req.constraints = sj.constraints;
    req.seed = seed;
    req.params = params[p];
    if (request.reuse_setup) req.validator = sj.lent[static_cast<std::size_t>(CommonParams::collision_of(req.params))];
    row.record = run_record(req, run.planner->name, run.scenario_name);  // an error row keeps its record too
    row.setup_reused = request.reuse_setup;
    try {
      // Solved paths are judged with the default collision backend, as `validate` judges them.
      PlanningRun done = plan(run, sj.validator.get());
      row.result = std::move(done.result);
      if (done.validation) {
        row.valid = done.validation->valid;
        row.validation = done.validation->reason;
      }
    } catch (const std::exception& e) {
      row.error = true;
      row.result = PlanResult{};
      row.result.message = e.what();
    }
  };

  const unsigned threads = request.threads ? request.threads : std::max(1u, std::thread::hardware_concurrency());
  detail::for_each_job(total, threads, run_job, request.progress);

  BenchOutcome out;
  out.summary = summarize(rows, request.planners);
  out.rows = std::move(rows);
  return out;
}

nlohmann::json bench_row_to_json(const BenchRow& row) {
  nlohmann::json j = run_to_json(row.result, row.record);
  if (row.error) j["status"] = "error";
  j["config"] = row.config;
  j["valid"] = row.valid;
  j["validation"] = row.validation;
  j["error"] = row.error;
  j["setup_reused"] = row.setup_reused;
  return j;
}

std::string format_summary(const BenchSummary& s) {
  using Align = detail::TableColumn::Align;
  std::size_t wc = 6, wp = 7;
  for (const std::string& c : s.configs) wc = std::max(wc, c.size());
  for (const std::string& p : s.planners) wp = std::max(wp, p.size());
  // Fixed widths (a longer cell overflows its row only); the names' widths span every planner.
  auto col = [](Align a, std::size_t width, std::string gap) { return detail::TableColumn{a, width, false, gap}; };
  const std::vector<detail::TableColumn> runs_cols{
      col(Align::Left, wc, ""),  col(Align::Left, wp, "  "), col(Align::Right, 6, " "),  col(Align::Right, 7, " "),
      col(Align::Right, 8, " "), col(Align::Right, 11, " "), col(Align::Right, 11, " "), col(Align::Right, 11, " "),
      col(Align::Right, 7, " "), col(Align::Right, 6, " ")};
  std::vector<std::vector<std::string>> rows{
      {"config", "planner", "runs", "solved", "success", "median_ms", "geomean_ms", "median_len", "invalid", "errors"}};
  for (const BenchCell& c : s.cells)
    rows.push_back({c.config, c.planner, std::to_string(c.runs), std::to_string(c.solved),
                    fmt(100.0 * c.success_rate, 1) + "%", fmt(c.median_time_ms, 3), fmt(c.geomean_time_ms, 3),
                    fmt(c.median_length_xy, 2), std::to_string(c.invalid), std::to_string(c.errors)});
  std::ostringstream os;
  os << detail::format_table(runs_cols, rows);
  if (s.planners.size() >= 2) {
    const std::string& base = s.planners[0];
    os << "\nmedian time ratio vs " << base << " (planner / " << base << "; > 1 means " << base << " is faster)\n";
    std::vector<detail::TableColumn> ratio_cols{col(Align::Left, wc, "")};
    std::vector<std::vector<std::string>> ratios{{"config"}};
    for (std::size_t p = 1; p < s.planners.size(); ++p) {
      ratio_cols.push_back(col(Align::Right, std::max<std::size_t>(wp, 8), "  "));
      ratios[0].push_back(s.planners[p]);
    }
    for (std::size_t c = 0; c < s.configs.size(); ++c) {
      std::vector<std::string> row{s.configs[c]};
      for (std::size_t p = 1; p < s.planners.size(); ++p) {
        const double r = s.median_time_ratio[c][p];
        row.push_back(std::isfinite(r) ? fmt(r, 2) + "x" : "-");
      }
      ratios.push_back(std::move(row));
    }
    os << detail::format_table(ratio_cols, ratios);
    for (std::size_t p = 1; p < s.planners.size(); ++p) {
      const double g = s.overall_speedup[p];
      os << "overall geometric-mean speedup of " << base << " over " << s.planners[p] << ": "
         << (std::isfinite(g) ? fmt(g, 2) + "x" : std::string("-")) << "\n";
    }
  }
  os << "invalid solved paths: " << s.invalid << ", planner errors: " << s.errors << "\n";
  return os.str();
}

}  // namespace mortonplan
