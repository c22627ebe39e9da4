#include "mortonplan/collision/motion_validator.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace mortonplan {
namespace {

// Kept here rather than in core/text.hpp: the planner runs this inside run_planner, whose
// instruction count is what `mortonplan profile` reports, so it stays as it was measured.
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string point_text(double x, double y) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g)", x, y);
  return buf;
}

Violation collision_violation(const CollisionHit& h) {
  return {ViolationKind::Collision, h.obstacle_id, h.t,
          "collision with obstacle " + std::to_string(h.obstacle_id) + " at t=" + num(h.t)};
}

}  // namespace

MotionValidator::MotionValidator(const Scenario& scenario, const Constraints& constraints, CollisionBackend collision)
    : scenario_(&scenario),
      constraints_(constraints),
      world_(scenario, constraints.radius, collision),
      area_(scenario.lanelets) {}

std::optional<Violation> MotionValidator::check_state(const StateXYT& s) const {
  if (constraints_.keep_in_bounds && scenario_->bounds && !scenario_->bounds->contains(s.xy()))
    return Violation{ViolationKind::OutOfBounds, std::nullopt, s.t,
                     point_text(s.x, s.y) + " is outside the map bounds"};
  if (constraints_.road_keeping && !area_.empty() && !area_.contains(s.xy()))
    return Violation{ViolationKind::OffRoad, std::nullopt, s.t, point_text(s.x, s.y) + " is outside the drivable area"};
  if (const auto hit = world_.check_state(s)) return collision_violation(*hit);
  return std::nullopt;
}

std::optional<Violation> MotionValidator::check_motion_kinematics(const StateXYT& a, const StateXYT& b) const {
  const double dt = b.t - a.t;
  if (!(dt > 0.0))
    return Violation{ViolationKind::TimeNotIncreasing, std::nullopt, b.t,
                     "time does not increase (t=" + num(a.t) + " -> " + num(b.t) + ")"};
  const double d = norm(b.xy() - a.xy());
  if (constraints_.max_speed > 0.0 && d > constraints_.max_speed * dt + 1e-9)
    return Violation{ViolationKind::Speed, std::nullopt, a.t,
                     "speed " + num(d / dt) + " > max " + num(constraints_.max_speed) + " [map units/step]"};
  if (constraints_.keep_in_bounds && scenario_->bounds &&
      (!scenario_->bounds->contains(a.xy()) || !scenario_->bounds->contains(b.xy())))
    return Violation{ViolationKind::OutOfBounds, std::nullopt, std::nullopt, "leaves the map bounds"};
  if (constraints_.road_keeping && !area_.empty() && !area_.contains_segment(a.xy(), b.xy()))
    return Violation{ViolationKind::OffRoad, std::nullopt, std::nullopt, "leaves the drivable area"};
  return std::nullopt;
}

std::optional<Violation> MotionValidator::check_motion(const StateXYT& a, const StateXYT& b) const {
  if (auto v = check_motion_kinematics(a, b)) return v;
  if (const auto hit = world_.check_motion(a, b)) return collision_violation(*hit);
  return std::nullopt;
}

}  // namespace mortonplan
