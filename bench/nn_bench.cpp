// Nearest-neighbour query cost vs tree size: exact kd-tree (nanoflann), the paper-style classic kd-tree
// (libkdtree++, unbalanced, arrival order) and the linear scan.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "mortonplan/nn/classic_kd_index.hpp"
#include "mortonplan/nn/kd_tree_index.hpp"
#include "mortonplan/nn/linear_index.hpp"

namespace {

using namespace mortonplan;

std::vector<StateXYT> random_states(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<StateXYT> out(n);
  for (auto& s : out)
    s = {double(rng() >> 11) * 0x1.0p-53 * 100, double(rng() >> 11) * 0x1.0p-53 * 100,
         double(rng() >> 11) * 0x1.0p-53 * 100};
  return out;
}

template <class Index>
void BM_NearestBefore(benchmark::State& state) {
  const auto pts = random_states(std::size_t(state.range(0)), 1);
  const auto queries = random_states(1024, 2);
  Index index(1.0);
  for (const auto& p : pts) index.add(p);
  std::size_t q = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(index.nearest_before(queries[q++ & 1023]));
  }
  state.SetComplexityN(state.range(0));
}

template <class Index>
void BM_Insert(benchmark::State& state) {
  const auto pts = random_states(std::size_t(state.range(0)), 3);
  for (auto _ : state) {
    Index index(1.0);
    for (const auto& p : pts) index.add(p);
    benchmark::DoNotOptimize(index.size());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

BENCHMARK(BM_NearestBefore<KdTreeIndex>)->RangeMultiplier(4)->Range(64, 65536)->Complexity();
BENCHMARK(BM_NearestBefore<ClassicKdIndex>)->RangeMultiplier(4)->Range(64, 65536)->Complexity();
BENCHMARK(BM_NearestBefore<LinearIndex>)->RangeMultiplier(4)->Range(64, 65536)->Complexity();
BENCHMARK(BM_Insert<KdTreeIndex>)->Arg(1024)->Arg(16384);
BENCHMARK(BM_Insert<ClassicKdIndex>)->Arg(1024)->Arg(16384);

}  // namespace

BENCHMARK_MAIN();
