#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "mortonplan/morton/morton_code.hpp"
#include "mortonplan/morton/quantizer.hpp"

namespace mortonplan {
namespace {

template <class E>
void check_against_reference(std::uint32_t x, std::uint32_t y, std::uint32_t t) {
  const std::uint64_t ref = MortonReference::encode(x, y, t);
  ASSERT_EQ(E::encode(x, y, t), ref) << E::name << " " << x << " " << y << " " << t;
  ASSERT_EQ(E::decode(ref), (MortonCoords{x, y, t})) << E::name;
}

template <class E>
void exhaustive_checks() {
  // Every single bit of every axis (each bit window).
  for (int b = 0; b < kMortonBitsPerAxis; ++b) {
    const std::uint32_t v = 1u << b;
    check_against_reference<E>(v, 0, 0);
    check_against_reference<E>(0, v, 0);
    check_against_reference<E>(0, 0, v);
    EXPECT_EQ(E::encode(v, 0, 0), std::uint64_t{1} << (3 * b));
    EXPECT_EQ(E::encode(0, v, 0), std::uint64_t{1} << (3 * b + 1));
    EXPECT_EQ(E::encode(0, 0, v), std::uint64_t{1} << (3 * b + 2));
  }
  // Contiguous windows of bits [lo, hi] on each axis.
  for (int lo = 0; lo < kMortonBitsPerAxis; ++lo)
    for (int hi = lo; hi < kMortonBitsPerAxis; ++hi) {
      const std::uint32_t w = ((hi == 31 ? 0u : (2u << hi)) - 1u) & ~((1u << lo) - 1u) & kMortonAxisMax;
      check_against_reference<E>(w, 0, w);
      check_against_reference<E>(0, w, kMortonAxisMax ^ w);
    }
  // Extremes.
  check_against_reference<E>(0, 0, 0);
  check_against_reference<E>(kMortonAxisMax, kMortonAxisMax, kMortonAxisMax);
  EXPECT_EQ(E::encode(kMortonAxisMax, kMortonAxisMax, kMortonAxisMax), 0x7fffffffffffffffULL);
  // Random round trips, and random 64-bit codes decode like the reference (bit 63 ignored).
  std::mt19937_64 rng(11);
  for (int i = 0; i < 100000; ++i) {
    const std::uint64_t r = rng();
    check_against_reference<E>(std::uint32_t(r) & kMortonAxisMax, std::uint32_t(r >> 21) & kMortonAxisMax,
                               std::uint32_t(r >> 42) & kMortonAxisMax);
    const std::uint64_t code = rng();
    EXPECT_EQ(E::decode(code), MortonReference::decode(code));
    const MortonCoords c = E::decode(code);
    EXPECT_EQ(E::encode(c.x, c.y, c.t), code & 0x7fffffffffffffffULL);
  }
  // Bits above 21 of the inputs are ignored.
  EXPECT_EQ(E::encode(0xffffffffu, 0, 0), E::encode(kMortonAxisMax, 0, 0));
}

TEST(Morton, ReferenceLayout) {
  EXPECT_EQ(MortonReference::encode(1, 0, 0), 1u);
  EXPECT_EQ(MortonReference::encode(0, 1, 0), 2u);
  EXPECT_EQ(MortonReference::encode(0, 0, 1), 4u);
  EXPECT_EQ(MortonReference::encode(2, 0, 0), 8u);
  // 3 = 011, 5 = 101, 6 = 110 -> bit triples (t y x) from high to low: (1 1 0) (1 0 1) (0 1 1)
  EXPECT_EQ(MortonReference::encode(3, 5, 6), 0b110'101'011ULL);
}

TEST(Morton, MagicMatchesReference) { exhaustive_checks<MortonMagic>(); }

TEST(Morton, Bmi2MatchesReference) {
  if (!cpu_has_bmi2()) GTEST_SKIP() << "CPU without BMI2";
  exhaustive_checks<MortonBmi2>();
}

TEST(Morton, CellMasksLowBits) {
  const std::uint64_t code = MortonReference::encode(0x1234, 0x0abc, 0x1fff);
  EXPECT_EQ(morton_cell(code, 0), code);
  EXPECT_EQ(morton_cell(code, 18), code & ~((1ULL << 18) - 1));
  // k = 18 clears the low 6 bits of every axis.
  const MortonCoords c = MortonReference::decode(morton_cell(code, 18));
  EXPECT_EQ(c, (MortonCoords{0x1234u & ~63u, 0x0abcu & ~63u, 0x1fffu & ~63u}));
  EXPECT_EQ(morton_cell(code, 64), 0u);
}

TEST(Quantizer, ClampsBeforeCasting) {
  const Quantizer q{0, 0, 0, 0.5, 0.5, 1.0};
  EXPECT_EQ(q.quantize(1.0, 1.24, 3.9), (MortonCoords{2, 2, 3}));
  EXPECT_EQ(q.quantize(-5.0, -0.1, -1e300), (MortonCoords{0, 0, 0}));
  EXPECT_EQ(q.quantize(1e300, 2e6, 1e7), (MortonCoords{kMortonAxisMax, kMortonAxisMax, kMortonAxisMax}));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(q.quantize(nan, inf, -inf), (MortonCoords{0, kMortonAxisMax, 0}));
  const Quantizer shifted{-10, -10, 5, 1, 1, 1};
  EXPECT_EQ(shifted.quantize(-10, -9.5, 6.5), (MortonCoords{0, 0, 1}));
}

}  // namespace
}  // namespace mortonplan
