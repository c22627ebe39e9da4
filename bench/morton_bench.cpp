// Morton encode/decode cost per call [ns] for the three encoders, and Quantizer::encode (quantize +
// interleave) of a space-time state.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <random>
#include <vector>

#include "mortonplan/core/state.hpp"
#include "mortonplan/morton/morton_code.hpp"
#include "mortonplan/morton/quantizer.hpp"

namespace {

using namespace mortonplan;

constexpr std::size_t kN = 1024;  // inputs cycled through (power of two)

const std::vector<MortonCoords>& coords() {
  static const std::vector<MortonCoords> v = [] {
    std::mt19937_64 rng(1);
    std::vector<MortonCoords> out(kN);
    for (auto& c : out) {
      c = {std::uint32_t(rng() & kMortonAxisMax), std::uint32_t(rng() & kMortonAxisMax),
           std::uint32_t(rng() & kMortonAxisMax)};
    }
    return out;
  }();
  return v;
}

const std::vector<std::uint64_t>& codes() {
  static const std::vector<std::uint64_t> v = [] {
    std::vector<std::uint64_t> out;
    for (const auto& c : coords()) out.push_back(MortonMagic::encode(c.x, c.y, c.t));
    return out;
  }();
  return v;
}

template <class E>
bool usable(benchmark::State& state) {
  if constexpr (std::is_same_v<E, MortonBmi2>) {
    if (!cpu_has_bmi2()) {
      state.SkipWithError("CPU has no BMI2");
      return false;
    }
  }
  return true;
}

template <class E>
void BM_Encode(benchmark::State& state) {
  if (!usable<E>(state)) return;
  const auto& in = coords();
  std::size_t i = 0;
  for (auto _ : state) {
    const MortonCoords& c = in[i++ & (kN - 1)];
    benchmark::DoNotOptimize(E::encode(c.x, c.y, c.t));
  }
}

template <class E>
void BM_Decode(benchmark::State& state) {
  if (!usable<E>(state)) return;
  const auto& in = codes();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(E::decode(in[i++ & (kN - 1)]));
}

template <class E>
void BM_QuantizerEncode(benchmark::State& state) {
  if (!usable<E>(state)) return;
  std::mt19937_64 rng(2);
  std::vector<StateXYT> states(kN);
  for (auto& s : states) {
    s = {double(rng() >> 11) * 0x1.0p-53 * 200.0 - 50.0, double(rng() >> 11) * 0x1.0p-53 * 200.0 - 50.0,
         double(rng() >> 11) * 0x1.0p-53 * 100.0};
  }
  Quantizer q;
  q.origin_x = -60.0;
  q.origin_y = -60.0;
  q.res_x = q.res_y = 0.05;
  q.res_t = 0.1;
  std::size_t i = 0;
  for (auto _ : state) {
    const StateXYT& s = states[i++ & (kN - 1)];
    benchmark::DoNotOptimize(q.encode<E>(s.x, s.y, s.t));
  }
}

BENCHMARK(BM_Encode<MortonReference>);
BENCHMARK(BM_Encode<MortonMagic>);
BENCHMARK(BM_Encode<MortonBmi2>);
BENCHMARK(BM_Decode<MortonReference>);
BENCHMARK(BM_Decode<MortonMagic>);
BENCHMARK(BM_Decode<MortonBmi2>);
BENCHMARK(BM_QuantizerEncode<MortonMagic>);
BENCHMARK(BM_QuantizerEncode<MortonBmi2>);

}  // namespace

BENCHMARK_MAIN();
