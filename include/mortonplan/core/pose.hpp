#pragma once
// Rigid planar pose and its interpolation.

#include <numbers>

#include "mortonplan/core/vec2.hpp"

namespace mortonplan {

/// Planar pose: position [map units] and orientation theta [rad], counter-clockwise from +x.
struct Pose {
  Vec2 position;
  double orientation = 0.0;
  constexpr bool operator==(const Pose&) const = default;
};

/// Wraps an angle difference into (-pi, pi].
double wrap_angle(double a);

/// Linear interpolation of position; orientation interpolated along the shorter arc. s in [0, 1].
Pose interpolate(const Pose& a, const Pose& b, double s);

/// Maps a point given in the frame of `pose` to the world frame.
Vec2 to_world(const Pose& pose, Vec2 local);
/// Maps a world point into the frame of `pose`.
Vec2 to_local(const Pose& pose, Vec2 world);

}  // namespace mortonplan
