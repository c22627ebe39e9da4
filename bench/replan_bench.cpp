// Replanning on one scenario, as a driving stack does: runs that each build their own validator
// (the collision world, the drivable area, the lane rules, the stop lines) against runs that share
// one built beforehand (PlanRequest::validator). Each iteration is one run_planner call with the
// next seed, under the scenario's default constraints (those of `mortonplan plan`).
// Scenarios: USA_US101-20_1_T-1 from ../shared ($MORTONPLAN_SHARED overrides; skipped when absent)
// and the synthetic l200_T100_N20 with road keeping.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "mortonplan/collision/motion_validator.hpp"
#include "mortonplan/io/commonroad_reader.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/service/run_config.hpp"

namespace {

using namespace mortonplan;

/// USA_US101-20_1_T-1, or nullptr when the shared data is not there.
const Scenario* us101() {
  static const std::unique_ptr<Scenario> s = []() -> std::unique_ptr<Scenario> {
    const char* env = std::getenv("MORTONPLAN_SHARED");
    const std::filesystem::path root = env ? env : MORTONPLAN_DEFAULT_SHARED;
    const auto file = root / "data/commonroad/scenarios/2020a/USA_US101-20_1_T-1.xml";
    if (!std::filesystem::is_regular_file(file)) return nullptr;
    return std::make_unique<Scenario>(load_scenario_file(file.string()));
  }();
  return s.get();
}

const Scenario* synthetic() {
  static const Scenario s = generate_synthetic({200.0, 100, 20, 1});
  return &s;
}

void replan(benchmark::State& state, const Scenario* (*scenario)(), const char* planner, bool lent) {
  const Scenario* s = scenario();
  if (!s) {
    state.SkipWithError("USA_US101-20_1_T-1.xml not found (set MORTONPLAN_SHARED to the shared folder)");
    return;
  }
  const PlannerInfo& info = find_planner(planner);
  ConstraintOptions road;  // the scenario's defaults; the synthetic map's lanelet is kept to as well
  PlanRequest req = plan_request(*s, 0, road, 1, default_params(info));
  req.constraints.road_keeping = true;
  std::unique_ptr<MotionValidator> validator;
  if (lent) {
    validator = std::make_unique<MotionValidator>(*s, req.constraints);
    req.validator = validator.get();
  }
  double solved = 0, runs = 0, iterations = 0;
  for (auto _ : state) {
    req.seed = static_cast<std::uint64_t>(runs) + 1;
    const PlanResult r = run_planner(info, req);
    solved += r.status == PlanStatus::Solved;
    iterations += double(r.iterations);
    ++runs;
  }
  state.counters["success"] = solved / runs;
  state.counters["iterations"] = iterations / runs;  // per run: equal for a pair (the same runs)
}

// A fixed number of runs, so that both variants of a pair plan the same seeds (a run's time depends
// much on its seed).
BENCHMARK_CAPTURE(replan, us101_st_connect_own, us101, "st-connect", false)
    ->Iterations(200)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(replan, us101_st_connect_lent, us101, "st-connect", true)
    ->Iterations(200)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(replan, us101_rrt_own, us101, "rrt", false)->Iterations(20)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(replan, us101_rrt_lent, us101, "rrt", true)->Iterations(20)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(replan, l200_T100_N20_st_connect_own, synthetic, "st-connect", false)
    ->Iterations(50)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(replan, l200_T100_N20_st_connect_lent, synthetic, "st-connect", true)
    ->Iterations(50)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
