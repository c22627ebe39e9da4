// Cost per operation of the Morton stores by capacity [KB] (paper: 32 KB = 512 lines of eight
// 8-byte entries): SetAssociativeStore in its linear configuration scans every line's tag (O(lines)),
// in its hashed one one set (O(ways)); CamStore (the hardware model, functionally the linear store) a
// hash index: its native cost is that of the simulation, not of the modelled CAM (which is charged a
// fixed latency, docs/hardware.md).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "mortonplan/memo/cam_store.hpp"
#include "mortonplan/memo/set_associative_store.hpp"

namespace {

using namespace mortonplan;

MemoConfig config_kb(std::int64_t kb, Replacement r = Replacement::Lru) {
  MemoConfig c;
  c.capacity_bytes = std::size_t(kb) * 1024;
  c.replacement = r;
  return c;
}

// The stores built from a MemoConfig: the two configurations of the software store, and the CAM with
// the same lines, entries and policy.
struct Linear : SetAssociativeStore {
  explicit Linear(const MemoConfig& m) : SetAssociativeStore(m, SetLayout::Linear) {}
};
struct Hashed : SetAssociativeStore {
  explicit Hashed(const MemoConfig& m) : SetAssociativeStore(m, SetLayout::Hashed) {}
};
struct Cam : CamStore {
  explicit Cam(const MemoConfig& m) : CamStore(CamConfig{m}) {}
};

// Masked cells (paper: k = 18 low bits cleared).
std::uint64_t cell(std::uint64_t i) { return (i + 1) << 18; }

// Fills the store with one write per line; returns the cells that are present (all of them for
// the linear store and the CAM, those that survived set conflicts for the hashed store).
template <class Store>
std::vector<std::uint64_t> fill(Store& s, std::size_t lines) {
  for (std::uint64_t i = 0; i < lines; ++i) s.update(cell(i), std::uint32_t(i), CollisionState::NoCollision);
  std::vector<std::uint64_t> present;
  for (std::uint64_t i = 0; i < lines; ++i) {
    if (s.collision(cell(i)) != CollisionState::Miss) present.push_back(cell(i));
  }
  return present;
}

template <class Store>
void BM_NearestHit(benchmark::State& state) {
  const MemoConfig c = config_kb(state.range(0));
  Store s(c);
  const auto present = fill(s, c.lines());
  std::size_t q = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.nearest(present[q]));
    if (++q == present.size()) q = 0;
  }
}

template <class Store>
void BM_NearestMiss(benchmark::State& state) {
  const MemoConfig c = config_kb(state.range(0));
  Store s(c);
  fill(s, c.lines());
  std::uint64_t q = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.nearest(cell(c.lines() + (q++ & 1023))));
  }
}

template <class Store>
void BM_CollisionHit(benchmark::State& state) {
  const MemoConfig c = config_kb(state.range(0));
  Store s(c);
  const auto present = fill(s, c.lines());
  std::size_t q = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.collision(present[q]));
    if (++q == present.size()) q = 0;
  }
}

// A write to a line that is present (appends / overwrites an entry).
template <class Store>
void BM_UpdateHit(benchmark::State& state) {
  const MemoConfig c = config_kb(state.range(0));
  Store s(c);
  const auto present = fill(s, c.lines());
  std::size_t q = 0;
  std::uint32_t node = 0;
  for (auto _ : state) {
    s.update(present[q], node++, CollisionState::NoCollision);
    if (++q == present.size()) q = 0;
  }
  benchmark::DoNotOptimize(s.stats());
}

// Writes cycling over 4x the capacity in distinct cells: (nearly) every write misses and evicts.
template <class Store, Replacement R>
void BM_UpdateEvict(benchmark::State& state) {
  const MemoConfig c = config_kb(state.range(0), R);
  Store s(c);
  const std::uint64_t pool = 4 * c.lines();
  fill(s, c.lines());
  std::uint64_t q = 0;
  for (auto _ : state) {
    s.update(cell(q), std::uint32_t(q), CollisionState::NoCollision);
    if (++q == pool) q = 0;
  }
  state.counters["evictions/op"] = double(s.stats().evictions) / double(state.iterations() + c.lines());
}

#define MEMO_SIZES ->Arg(4)->Arg(8)->Arg(16)->Arg(32)->Arg(64)

BENCHMARK(BM_NearestHit<Linear>) MEMO_SIZES;
BENCHMARK(BM_NearestHit<Hashed>) MEMO_SIZES;
BENCHMARK(BM_NearestHit<Cam>) MEMO_SIZES;
BENCHMARK(BM_NearestMiss<Linear>) MEMO_SIZES;
BENCHMARK(BM_NearestMiss<Hashed>) MEMO_SIZES;
BENCHMARK(BM_NearestMiss<Cam>) MEMO_SIZES;
BENCHMARK(BM_CollisionHit<Linear>) MEMO_SIZES;
BENCHMARK(BM_CollisionHit<Hashed>) MEMO_SIZES;
BENCHMARK(BM_CollisionHit<Cam>) MEMO_SIZES;
BENCHMARK(BM_UpdateHit<Linear>) MEMO_SIZES;
BENCHMARK(BM_UpdateHit<Hashed>) MEMO_SIZES;
BENCHMARK(BM_UpdateHit<Cam>) MEMO_SIZES;
BENCHMARK(BM_UpdateEvict<Linear, Replacement::Lru>) MEMO_SIZES;
BENCHMARK(BM_UpdateEvict<Linear, Replacement::Fifo>) MEMO_SIZES;
BENCHMARK(BM_UpdateEvict<Linear, Replacement::Random>) MEMO_SIZES;
BENCHMARK(BM_UpdateEvict<Hashed, Replacement::Lru>) MEMO_SIZES;
BENCHMARK(BM_UpdateEvict<Hashed, Replacement::Fifo>) MEMO_SIZES;
BENCHMARK(BM_UpdateEvict<Hashed, Replacement::Random>) MEMO_SIZES;
BENCHMARK(BM_UpdateEvict<Cam, Replacement::Lru>) MEMO_SIZES;
BENCHMARK(BM_UpdateEvict<Cam, Replacement::Fifo>) MEMO_SIZES;
BENCHMARK(BM_UpdateEvict<Cam, Replacement::Random>) MEMO_SIZES;

}  // namespace

BENCHMARK_MAIN();
