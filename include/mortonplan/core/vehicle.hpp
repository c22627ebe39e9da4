#pragma once
// The vehicles a path can be planned for: CommonRoad's vehicle types 1-3 (their body and the
// point-mass model's limits, as CommonRoad's vehicle models publish them) and the point-mass (PM)
// model's step (docs/semantics.md, "Vehicle dynamics").
//
// The PM model: state (x, y, vx, vy), input (ax, ay) with |a| <= a_max (the friction circle) and
// |v| <= v_max. A trajectory is a state at every time step; between two consecutive states the input
// is constant, so that over one step of dt
//   x1 = x0 + v0 dt + a dt^2 / 2,   v1 = v0 + a dt.
// In the planners' units (t in time steps, positions in map units) dt is 1: velocities are in map
// units per step and accelerations in map units per step^2 (a [m/s^2] * dt^2).

#include <array>
#include <cmath>
#include <optional>
#include <string_view>

#include "mortonplan/core/constraints.hpp"
#include "mortonplan/core/planning_problem.hpp"
#include "mortonplan/core/vec2.hpp"

namespace mortonplan {

/// A CommonRoad vehicle type: its body and the limits its PM model keeps.
struct VehicleType {
  int id = 1;              ///< CommonRoad's vehicle type id (1, 2, 3)
  std::string_view name;   ///< the car the parameters come from
  double length = 0.0;     ///< [m]
  double width = 0.0;      ///< [m]
  double max_accel = 0.0;  ///< a_max, the radius of the friction circle [m/s^2]
  double max_speed = 0.0;  ///< v_max, the longitudinal maximum [m/s]
};

/// CommonRoad's published parameters of vehicle types 1 (Ford Escort), 2 (BMW 320i), 3 (VW Vanagon).
inline constexpr std::array<VehicleType, 3> kVehicleTypes{{
    {1, "Ford Escort", 4.298, 1.674, 11.5, 45.8},
    {2, "BMW 320i", 4.508, 1.610, 11.5, 50.8},
    {3, "VW Vanagon", 4.569, 1.844, 11.5, 41.7},
}};

/// The type with CommonRoad id `id`, or nullopt.
inline std::optional<VehicleType> vehicle_type(int id) {
  for (const VehicleType& t : kVehicleTypes)
    if (t.id == id) return t;
  return std::nullopt;
}

/// The discs that cover the vehicle's rectangle against obstacles: kPmCoverDiscs equal discs whose
/// centres split its length into equal parts along the heading.
inline constexpr int kPmCoverDiscs = 5;
/// The radius of each [map units]: the half diagonal of one part, length / kPmCoverDiscs x width.
inline double pm_cover_radius(double length, double width) {
  return std::hypot(length / (2.0 * kPmCoverDiscs), width / 2.0);
}
/// The offset of disc k (0 <= k < kPmCoverDiscs) from the centre along the heading [map units].
constexpr double pm_cover_offset(int k, double length) {
  return (2.0 * k - (kPmCoverDiscs - 1)) * length / (2.0 * kPmCoverDiscs);
}

/// How far a point at distance `offset` from the centre along the heading strays from its chord over
/// a step whose heading turns by `turn` [rad] (<= pi): the arc against the chord of the unit heading,
/// at most 2 sin(turn / 2), scaled by the offset [map units].
inline double pm_offset_deviation(double offset, double turn) { return std::abs(offset) * 2.0 * std::sin(turn / 2.0); }

/// `c` with the point-mass model of vehicle type `t` (dt [s per time step] converts its limits): the
/// type's id, a_max * dt^2, v_max * dt as max_speed, its length and width, and radius =
/// pm_cover_radius (each of the discs that cover the rectangle against obstacles).
inline Constraints with_vehicle_type(Constraints c, const VehicleType& t, double dt) {
  c.point_mass = true;
  c.vehicle_type = t.id;
  c.max_accel = t.max_accel * dt * dt;
  c.max_speed = t.max_speed * dt;
  c.vehicle_length = t.length;
  c.vehicle_width = t.width;
  c.radius = pm_cover_radius(t.length, t.width);
  return c;
}

/// `c` without a vehicle model: the point-mass fields cleared, radius 0 and unlimited speed.
inline Constraints without_vehicle(Constraints c) {
  c.point_mass = false;
  c.vehicle_type = 0;
  c.max_accel = c.vehicle_length = c.vehicle_width = 0.0;
  c.radius = 0.0;
  c.max_speed = 0.0;
  return c;
}

/// The velocity a point-mass trajectory starts with [map units per time step]: the problem's initial
/// velocity [m/s] (0 when it gives none) along its initial orientation (0 when none), times dt.
inline Vec2 initial_velocity_vector(const PlanningProblem& p, double dt) {
  const double v = p.initial_velocity.value_or(0.0) * dt, th = p.initial_orientation.value_or(0.0);
  return {v * std::cos(th), v * std::sin(th)};
}

/// The heading of a point-mass state as CommonRoad computes it: atan2(vy, vx) (0 at rest).
inline double pm_orientation(Vec2 v) { return std::atan2(v.y, v.x); }
/// The vehicle rectangle's heading at a state of velocity v [rad]: v's while it moves, else `before`
/// (the heading it had when it stopped, or the initial orientation), since a body at rest keeps its heading.
inline double pm_heading(Vec2 v, double before) { return norm(v) > 0.0 ? pm_orientation(v) : before; }

/// One PM step of constant acceleration `a` from (p, v) over one time step (dt = 1 in the planners'
/// units): the position after it.
constexpr Vec2 pm_position_after(Vec2 p, Vec2 v, Vec2 a) { return {p.x + v.x + 0.5 * a.x, p.y + v.y + 0.5 * a.y}; }

/// The largest distance of a PM step of acceleration magnitude `accel` [map units per step^2] from
/// the chord between its end positions [map units]: the deviation a (s^2 - s) / 2, s in [0, 1], is
/// largest at s = 1/2. Inflating the vehicle's disc by it makes a check of the chord (a straight
/// space-time segment) cover the curved step exactly.
constexpr double pm_chord_deviation(double accel) { return accel / 8.0; }

/// The constant per-step accelerations that take (p0, v0) at step 0 to (p1, v1) at step `steps`
/// (>= 2): `a1` for the first `first` steps, `a2` for the rest. The double integrator's two-point
/// boundary value problem with two constant pieces, in closed form (a 2x2 linear system per axis,
/// determinant -m n (m + n) / 2 with m = first, n = steps - first).
struct PmConnection {
  Vec2 a1, a2;
  int first = 1;
};
inline PmConnection pm_connect(Vec2 p0, Vec2 v0, Vec2 p1, Vec2 v1, int steps) {
  const int m = steps / 2, n = steps - m;
  // v1 - v0 = m a1 + n a2;  p1 - p0 - T v0 = (m^2/2 + m n) a1 + (n^2/2) a2.
  const double a11 = m, a12 = n, a21 = 0.5 * m * m + double(m) * n, a22 = 0.5 * n * n;
  const double det = a11 * a22 - a12 * a21;
  const auto solve = [&](double dv, double dp) {
    return std::array<double, 2>{(dv * a22 - a12 * dp) / det, (a11 * dp - a21 * dv) / det};
  };
  const double T = steps;
  const auto x = solve(v1.x - v0.x, p1.x - p0.x - T * v0.x);
  const auto y = solve(v1.y - v0.y, p1.y - p0.y - T * v0.y);
  return {{x[0], y[0]}, {x[1], y[1]}, m};
}

}  // namespace mortonplan
