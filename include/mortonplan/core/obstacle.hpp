#pragma once
// Obstacles: static, moving along a trajectory of poses, or given as an occupancy set.
// Semantics (docs/semantics.md):
//  - Static: exists at all times, occupies transformed(shape, static_pose).
//  - Trajectory: a pose at each integer step first_step .. last_step(); between steps the pose
//    is interpolated linearly (orientation along the shorter arc); exists only for
//    t in [first_step, last_step()].
//  - OccupancySet: occupancies[i] (world frame) at step first_step + i; for t in [k, k+1] it
//    occupies the union of the step-k and step-(k+1) sets; exists for t in [first_step, last_step()].

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mortonplan/core/pose.hpp"
#include "mortonplan/core/shape.hpp"

namespace mortonplan {

enum class ObstacleMotion { Static, Trajectory, OccupancySet };

struct Obstacle {
  std::int64_t id = 0;
  std::string type;  ///< CommonRoad obstacle type ("car", "parkedVehicle", ...), informational.
  ObstacleMotion motion = ObstacleMotion::Static;
  /// Shape in the body frame (Static and Trajectory).
  ShapeSet shape;
  Pose static_pose;                   ///< Static only.
  int first_step = 0;                 ///< [time steps] Trajectory and OccupancySet.
  std::vector<Pose> poses;            ///< Trajectory: poses[i] is the pose at step first_step + i.
  std::vector<ShapeSet> occupancies;  ///< OccupancySet: world-frame sets per step.

  /// Last step at which the obstacle exists (Trajectory / OccupancySet).
  int last_step() const;
  /// True if the obstacle exists at time t [time steps].
  bool exists_at(double t) const;
  /// Pose at time t for Static / Trajectory; nullopt when it does not exist at t or for occupancy sets.
  std::optional<Pose> pose_at(double t) const;
  /// World-frame footprint at time t (union of neighbouring steps for occupancy sets); empty when absent.
  ShapeSet footprint_at(double t) const;

  bool operator==(const Obstacle&) const = default;
};

}  // namespace mortonplan
