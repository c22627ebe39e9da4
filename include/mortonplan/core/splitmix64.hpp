#pragma once
// splitmix64 (Steele, Lea & Flood; Vigna's constants): a bijective 64-bit bit mixer. Used wherever
// bits must be spread before they index something (the Morton stores' set index and hash index:
// masked Morton cells have many zero low bits) and to derive independent seeds.

#include <cstdint>

namespace mortonplan {

/// splitmix64's output for state x: the finaliser applied to x + 0x9e3779b97f4a7c15. A bijection
/// of the 64-bit values in which every output bit depends on every input bit.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  std::uint64_t z = x + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace mortonplan
