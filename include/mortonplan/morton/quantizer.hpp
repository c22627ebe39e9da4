#pragma once
// Maps a space-time state to integer Morton coordinates: q = clamp((v - origin) / resolution)
// per axis, clamped in floating point to [0, 2^21 - 1] before the integer cast, so negative,
// out-of-range and NaN inputs are well defined (NaN maps to 0). Takes plain coordinates (the morton
// area uses only the standard library; the planner passes a state's x, y, t). Pure, thread-safe.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "mortonplan/morton/morton_code.hpp"

namespace mortonplan {

struct Quantizer {
  double origin_x = 0.0, origin_y = 0.0, origin_t = 0.0;  ///< [map units], [time steps]
  double res_x = 1.0, res_y = 1.0, res_t = 1.0;           ///< size of one integer step, > 0

  static std::uint32_t quantize_axis(double v, double origin, double res) {
    const double q = std::floor((v - origin) / res);
    // NaN fails both comparisons and falls through to 0.
    if (!(q > 0.0)) return 0;
    if (q >= double(kMortonAxisMax)) return kMortonAxisMax;
    return static_cast<std::uint32_t>(q);
  }

  /// x, y [map units], t [time steps].
  MortonCoords quantize(double x, double y, double t) const {
    return {quantize_axis(x, origin_x, res_x), quantize_axis(y, origin_y, res_y), quantize_axis(t, origin_t, res_t)};
  }

  template <class Encoder = MortonMagic>
  std::uint64_t encode(double x, double y, double t) const {
    const MortonCoords c = quantize(x, y, t);
    return Encoder::encode(c.x, c.y, c.t);
  }
};

}  // namespace mortonplan
