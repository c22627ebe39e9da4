#pragma once
// Nearest-neighbour indexes over tree nodes in the (x, y, w*t) metric, with the forward-time
// constraint of space-time planning: a query returns the nearest stored point whose t is
// strictly smaller than the query's t. Chosen at compile time (a concept), not virtually.

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "mortonplan/core/state.hpp"

namespace mortonplan {

/// Result of a nearest query: the point's index (insertion order, 0-based) and the squared
/// distance in the (x, y, w*t) metric.
struct NearestResult {
  std::uint32_t index = 0;
  double distance2 = std::numeric_limits<double>::infinity();
};

/// Squared distance in the (x, y, w*t) metric; w = time weight [map units per time step].
inline double distance2_xyt(const StateXYT& a, const StateXYT& b, double time_weight) {
  const double dx = a.x - b.x, dy = a.y - b.y, dt = (a.t - b.t) * time_weight;
  return dx * dx + dy * dy + dt * dt;
}

template <class T>
concept NearestIndex = requires(T index, const T cindex, const StateXYT& s, std::uint32_t i) {
  { index.add(s) } -> std::same_as<std::uint32_t>;  ///< returns the new point's index
  {index.remove(i)};                                ///< later queries skip point i
  { cindex.nearest_before(s) } -> std::same_as<std::optional<NearestResult>>;
  { cindex.size() } -> std::convertible_to<std::size_t>;
};

/// An index that also answers range queries (for the rewiring planners): every stored point within a
/// radius, whatever its time. enable_range_queries() is called once before the first within() (an
/// index may keep a structure for it that costs its insertions something only when enabled).
template <class T>
concept RangeIndex = NearestIndex<T> &&
    requires(T index, const T cindex, const StateXYT& s, double r, std::vector<NearestResult>& out) {
  {index.enable_range_queries()};
  /// Appends every point not removed with distance2_xyt <= r * r to out (any order).
  {cindex.within(s, r, out)};
};

}  // namespace mortonplan
