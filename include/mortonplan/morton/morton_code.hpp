#pragma once
// 3-D Morton (Z-order) codes of (x, y, t): 21 bits per axis interleaved into 64 bits, x in bit 0,
// y in bit 1, t in bit 2 (then x in bit 3, ...). Bit 63 is always 0.
//
// Three encoders with one static interface, chosen at compile time by the planners' templates; a
// planner's run-time choice among the fast two is a MortonImpl (Auto = BMI2 when the CPU has it):
//   MortonReference - bit by bit, the obviously correct oracle;
//   MortonMagic     - portable shift-and-mask ("magic bits");
//   MortonBmi2      - BMI2 pdep/pext (fast on Intel since Haswell and AMD since Zen 3; some
//                     older AMD CPUs run pdep/pext in microcode, hundreds of cycles).
// All functions are pure and thread-safe.

#include <cstdint>
#include <string_view>

namespace mortonplan {

inline constexpr int kMortonBitsPerAxis = 21;
inline constexpr std::uint32_t kMortonAxisMax = (1u << kMortonBitsPerAxis) - 1;  // 0x1fffff

/// The run-time choice of encoder (the planners' `morton` parameter; planner/morton_params.hpp
/// resolves Auto against the build's default and the CPU).
enum class MortonImpl : std::uint8_t { Auto, Bmi2, Portable };

struct MortonCoords {
  std::uint32_t x = 0, y = 0, t = 0;  ///< each in [0, kMortonAxisMax]
  constexpr bool operator==(const MortonCoords&) const = default;
};

struct MortonReference {
  static constexpr std::string_view name = "reference";
  static constexpr std::uint64_t encode(std::uint32_t x, std::uint32_t y, std::uint32_t t) {
    std::uint64_t code = 0;
    for (int b = 0; b < kMortonBitsPerAxis; ++b) {
      code |= std::uint64_t((x >> b) & 1u) << (3 * b);
      code |= std::uint64_t((y >> b) & 1u) << (3 * b + 1);
      code |= std::uint64_t((t >> b) & 1u) << (3 * b + 2);
    }
    return code;
  }
  static constexpr MortonCoords decode(std::uint64_t code) {
    MortonCoords c;
    for (int b = 0; b < kMortonBitsPerAxis; ++b) {
      c.x |= std::uint32_t((code >> (3 * b)) & 1u) << b;
      c.y |= std::uint32_t((code >> (3 * b + 1)) & 1u) << b;
      c.t |= std::uint32_t((code >> (3 * b + 2)) & 1u) << b;
    }
    return c;
  }
};

namespace detail {
// Spreads the low 21 bits of v so that bit i moves to bit 3i.
constexpr std::uint64_t spread3(std::uint32_t v) {
  std::uint64_t x = v & kMortonAxisMax;
  x = (x | (x << 32)) & 0x1f00000000ffffULL;
  x = (x | (x << 16)) & 0x1f0000ff0000ffULL;
  x = (x | (x << 8)) & 0x100f00f00f00f00fULL;
  x = (x | (x << 4)) & 0x10c30c30c30c30c3ULL;
  x = (x | (x << 2)) & 0x1249249249249249ULL;
  return x;
}
// Inverse of spread3: gathers bits 3i into bit i.
constexpr std::uint32_t compact3(std::uint64_t x) {
  x &= 0x1249249249249249ULL;
  x = (x ^ (x >> 2)) & 0x10c30c30c30c30c3ULL;
  x = (x ^ (x >> 4)) & 0x100f00f00f00f00fULL;
  x = (x ^ (x >> 8)) & 0x1f0000ff0000ffULL;
  x = (x ^ (x >> 16)) & 0x1f00000000ffffULL;
  x = (x ^ (x >> 32)) & 0x1fffffULL;
  return static_cast<std::uint32_t>(x);
}
inline constexpr std::uint64_t kMaskX = 0x1249249249249249ULL;
inline constexpr std::uint64_t kMaskY = kMaskX << 1;
inline constexpr std::uint64_t kMaskT = kMaskX << 2;
}  // namespace detail

struct MortonMagic {
  static constexpr std::string_view name = "portable";
  static constexpr std::uint64_t encode(std::uint32_t x, std::uint32_t y, std::uint32_t t) {
    return detail::spread3(x) | (detail::spread3(y) << 1) | (detail::spread3(t) << 2);
  }
  static constexpr MortonCoords decode(std::uint64_t code) {
    return {detail::compact3(code), detail::compact3(code >> 1), detail::compact3(code >> 2)};
  }
};

/// Requires a CPU with BMI2 (check cpu_has_bmi2() before calling); compiled with a target
/// attribute so the rest of the build needs no -mbmi2.
struct MortonBmi2 {
  static constexpr std::string_view name = "bmi2";
  static std::uint64_t encode(std::uint32_t x, std::uint32_t y, std::uint32_t t);
  static MortonCoords decode(std::uint64_t code);
};

/// True when the running CPU supports BMI2.
bool cpu_has_bmi2();

/// Clears the k least significant bits: the cell of a code (paper: k = 18, 6 bits per axis).
constexpr std::uint64_t morton_cell(std::uint64_t code, int k) {
  return k >= 64 ? 0 : code & ~((std::uint64_t{1} << k) - 1);
}

}  // namespace mortonplan
