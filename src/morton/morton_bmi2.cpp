#include <immintrin.h>

#include "mortonplan/morton/morton_code.hpp"

namespace mortonplan {

__attribute__((target("bmi2"))) std::uint64_t MortonBmi2::encode(std::uint32_t x, std::uint32_t y, std::uint32_t t) {
  return _pdep_u64(x, detail::kMaskX) | _pdep_u64(y, detail::kMaskY) | _pdep_u64(t, detail::kMaskT);
}

__attribute__((target("bmi2"))) MortonCoords MortonBmi2::decode(std::uint64_t code) {
  return {static_cast<std::uint32_t>(_pext_u64(code, detail::kMaskX)),
          static_cast<std::uint32_t>(_pext_u64(code, detail::kMaskY)),
          static_cast<std::uint32_t>(_pext_u64(code, detail::kMaskT))};
}

bool cpu_has_bmi2() { return __builtin_cpu_supports("bmi2"); }

}  // namespace mortonplan
