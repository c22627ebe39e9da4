// splitmix64 against the published outputs of the reference generator (Vigna's splitmix64.c).
#include <gtest/gtest.h>

#include <cstdint>
#include <set>

#include "mortonplan/core/splitmix64.hpp"

namespace mortonplan {
namespace {

constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ULL;

// The generator's first outputs from state 0 and from state 1234567 (state += kGolden per step).
static_assert(splitmix64(0) == 0xe220a8397b1dcdafULL);
static_assert(splitmix64(1234567) == 6457827717110365317ULL);
static_assert(splitmix64(1234567 + kGolden) == 3203168211198807973ULL);

TEST(Splitmix64, SpreadsMaskedCellsOverTheHighBits) {
  // Cells with 18 zero low bits (the stores' masked Morton cells) give distinct high 32-bit halves.
  std::set<std::uint64_t> high;
  for (std::uint64_t i = 0; i < 4096; ++i) high.insert(splitmix64(i << 18) >> 32);
  EXPECT_EQ(high.size(), 4096u);
}

}  // namespace
}  // namespace mortonplan
