#include "mortonplan/core/obstacle.hpp"

#include <cassert>
#include <cmath>
#include <limits>

namespace mortonplan {

int Obstacle::last_step() const {
  switch (motion) {
    case ObstacleMotion::Static:
      return std::numeric_limits<int>::max();
    case ObstacleMotion::Trajectory:
      return first_step + static_cast<int>(poses.size()) - 1;
    case ObstacleMotion::OccupancySet:
      return first_step + static_cast<int>(occupancies.size()) - 1;
  }
  return first_step;
}

bool Obstacle::exists_at(double t) const {
  if (motion == ObstacleMotion::Static) return true;
  return t >= first_step && t <= last_step();
}

std::optional<Pose> Obstacle::pose_at(double t) const {
  if (motion == ObstacleMotion::Static) return static_pose;
  if (motion != ObstacleMotion::Trajectory || !exists_at(t)) return std::nullopt;
  const double rel = t - first_step;
  const auto k = static_cast<std::size_t>(std::floor(rel));
  if (k + 1 >= poses.size()) return poses.back();
  return interpolate(poses[k], poses[k + 1], rel - static_cast<double>(k));
}

ShapeSet Obstacle::footprint_at(double t) const {
  if (!exists_at(t)) return {};
  if (motion == ObstacleMotion::OccupancySet) {
    const double rel = t - first_step;
    const auto k = static_cast<std::size_t>(std::floor(rel));
    ShapeSet out;
    // Union of the two neighbouring steps; at an integer step both [k-1, k] and [k, k+1] apply.
    auto add = [&](std::size_t i) {
      if (i < occupancies.size()) out.insert(out.end(), occupancies[i].begin(), occupancies[i].end());
    };
    add(k);
    if (rel > double(k)) add(k + 1);
    if (rel == double(k) && k > 0) add(k - 1);
    if (rel == double(k)) add(k + 1);
    return out;
  }
  return transformed(shape, *pose_at(t));
}

}  // namespace mortonplan
