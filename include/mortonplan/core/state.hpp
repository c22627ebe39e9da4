#pragma once
// Space-time states and closed intervals.

#include <cmath>
#include <vector>

#include "mortonplan/core/vec2.hpp"

namespace mortonplan {

/// A point in space-time: position [map units, metres for CommonRoad] and time t [time steps].
/// seconds = t * Scenario::dt.
struct StateXYT {
  double x = 0.0;
  double y = 0.0;
  double t = 0.0;

  constexpr Vec2 xy() const { return {x, y}; }
  constexpr bool operator==(const StateXYT&) const = default;
};

/// Linear interpolation between two states, s in [0, 1].
constexpr StateXYT lerp(const StateXYT& a, const StateXYT& b, double s) {
  return {a.x + (b.x - a.x) * s, a.y + (b.y - a.y) * s, a.t + (b.t - a.t) * s};
}

/// A path: waypoints joined by straight space-time segments. See docs/semantics.md.
using Path = std::vector<StateXYT>;

/// Closed interval [lo, hi].
struct Interval {
  double lo = 0.0;
  double hi = 0.0;
  constexpr bool contains(double v) const { return v >= lo && v <= hi; }
  constexpr double length() const { return hi - lo; }
  constexpr bool operator==(const Interval&) const = default;
};

/// Planar length of a path [map units].
double length_xy(const Path& path);
/// Length in the (x, y, w*t) metric used by the planners, w = time_weight [map units per time step].
double length_xyt(const Path& path, double time_weight);

}  // namespace mortonplan
