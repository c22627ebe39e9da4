// RRT iterations per second and time per solve on the paper's synthetic configurations, for the
// baseline and for rrt-morton (same scenarios and seeds).
#include <benchmark/benchmark.h>

#include "mortonplan/io/synthetic.hpp"
#include "mortonplan/planner/planner.hpp"

namespace {

using namespace mortonplan;

void solve_loop(benchmark::State& state, const char* planner) {
  const SyntheticConfig cfg{double(state.range(0)), int(state.range(1)), int(state.range(2)), 1};
  const Scenario scenario = generate_synthetic(cfg);
  const PlannerInfo& info = find_planner(planner);
  PlanRequest req;
  req.scenario = &scenario;
  req.constraints.road_keeping = true;
  req.params = default_params(info);
  std::uint64_t seed = 1;
  double iterations = 0, solved = 0, runs = 0;
  for (auto _ : state) {
    req.seed = seed++;
    const PlanResult r = info.make()->solve(req);
    iterations += double(r.iterations);
    solved += r.status == PlanStatus::Solved;
    ++runs;
  }
  state.counters["iterations/s"] = benchmark::Counter(iterations, benchmark::Counter::kIsRate);
  state.counters["success"] = solved / runs;
}

void BM_RrtSolve(benchmark::State& state) { solve_loop(state, "rrt"); }
void BM_RrtMortonSolve(benchmark::State& state) { solve_loop(state, "rrt-morton"); }

BENCHMARK(BM_RrtSolve)
    ->ArgsProduct({{100, 200}, {10, 100}, {5, 20}})
    ->ArgNames({"l", "T", "N"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RrtMortonSolve)
    ->ArgsProduct({{100, 200}, {10, 100}, {5, 20}})
    ->ArgNames({"l", "T", "N"})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
