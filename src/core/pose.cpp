#include "mortonplan/core/pose.hpp"

#include <cmath>

namespace mortonplan {

double wrap_angle(double a) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  a = std::fmod(a, two_pi);
  if (a <= -std::numbers::pi) a += two_pi;
  if (a > std::numbers::pi) a -= two_pi;
  return a;
}

Pose interpolate(const Pose& a, const Pose& b, double s) {
  return {lerp(a.position, b.position, s), a.orientation + wrap_angle(b.orientation - a.orientation) * s};
}

Vec2 to_world(const Pose& pose, Vec2 local) { return pose.position + rotate(local, pose.orientation); }
Vec2 to_local(const Pose& pose, Vec2 world) { return rotate(world - pose.position, -pose.orientation); }

}  // namespace mortonplan
