#include "mortonplan/collision/motion_validator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "mortonplan/core/vehicle.hpp"

namespace mortonplan {
namespace {

// Messages for the validator and for tools; planners take motion_fault/kinematic_fault, which
// build none.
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

Violation collision_violation(const CollisionHit& h, double clearance) {
  if (clearance > 0.0)
    return {ViolationKind::Collision, h.obstacle_id, h.t,
            "within the clearance " + num(clearance) + " of obstacle " + std::to_string(h.obstacle_id) +
                " (or touching it) at t=" + num(h.t)};
  return {ViolationKind::Collision, h.obstacle_id, h.t,
          "collision with obstacle " + std::to_string(h.obstacle_id) + " at t=" + num(h.t)};
}

/// How far a point-mass step strays from its chord at most [map units]: the collision world's and
/// the stop lines' discs are grown by it, so that checking the chord covers the curved step.
double sweep_margin(const Constraints& c) { return c.point_mass ? pm_chord_deviation(c.max_accel) : 0.0; }

}  // namespace

MotionValidator::MotionValidator(const Scenario& scenario, const Constraints& constraints, CollisionBackend collision,
                                 const Deadline& deadline)
    : scenario_(&scenario),
      constraints_(constraints),
      backend_(collision),
      world_(scenario, constraints.radius + constraints.clearance + sweep_margin(constraints), collision, deadline),
      area_(scenario.lanelets, DrivableArea::Pieces::Use, deadline) {
  if (constraints.lane_direction || constraints.speed_limits) {
    LaneRules::Options o;
    o.direction = constraints.lane_direction;
    o.max_angle_deg = constraints.lane_angle_deg;
    o.opposite_both_ways = constraints.opposite_lanes;
    o.speed_limits = constraints.speed_limits;
    o.dt = scenario.dt;
    lanes_ = LaneRules(scenario.lanelets, scenario.traffic_signs, o, deadline);
  }
  if (constraints.traffic_lights) {
    StopLines::Options o;
    o.stop_at_yellow = constraints.stop_at_yellow;
    lights_ = StopLines(scenario, constraints.radius + sweep_margin(constraints), o, deadline);
  }
}

std::optional<Violation> MotionValidator::check_state(const StateXYT& s) const {
  if (constraints_.keep_in_bounds && scenario_->bounds && !scenario_->bounds->contains(s.xy()))
    return Violation{ViolationKind::OutOfBounds, std::nullopt, s.t,
                     point_text(s.x, s.y) + " is outside the map bounds"};
  if (constraints_.road_keeping && !area_.empty() && !area_.contains(s.xy()))
    return Violation{ViolationKind::OffRoad, std::nullopt, s.t, point_text(s.x, s.y) + " is outside the drivable area"};
  if (!lights_.empty())
    if (const auto c = lights_.check_state(s)) return red_light_violation(*c);
  if (const auto hit = world_.check_state(s)) return collision_violation(*hit);
  return std::nullopt;
}

Violation MotionValidator::red_light_violation(const StopLines::Crossing& c) const {
  return Violation{ViolationKind::RedLight, std::nullopt, c.t,
                   "on the stop line of lanelet " + std::to_string(c.lanelet) + " while traffic light " +
                       std::to_string(c.light) + " shows " + std::string(light_color_name(c.color)) +
                       " at t=" + num(c.t)};
}

Violation MotionValidator::collision_violation(const CollisionHit& hit) const {
  return mortonplan::collision_violation(hit, constraints_.clearance);
}

std::optional<ViolationKind> MotionValidator::state_fault(const StateXYT& s) const {
  if (constraints_.keep_in_bounds && scenario_->bounds && !scenario_->bounds->contains(s.xy()))
    return ViolationKind::OutOfBounds;
  if (constraints_.road_keeping && !area_.empty() && !area_.contains(s.xy())) return ViolationKind::OffRoad;
  if (!lights_.empty() && lights_.check_state(s)) return ViolationKind::RedLight;
  if (!world_.state_free(s)) return ViolationKind::Collision;
  return std::nullopt;
}

std::optional<ViolationKind> MotionValidator::kinematic_fault(const StateXYT& a, const StateXYT& b) const {
  const double dt = b.t - a.t;
  if (!(dt > 0.0)) return ViolationKind::TimeNotIncreasing;
  if (constraints_.max_speed > 0.0 && norm(b.xy() - a.xy()) > constraints_.max_speed * dt + 1e-9)
    return ViolationKind::Speed;
  if (constraints_.keep_in_bounds && scenario_->bounds &&
      (!scenario_->bounds->contains(a.xy()) || !scenario_->bounds->contains(b.xy())))
    return ViolationKind::OutOfBounds;
  if (constraints_.road_keeping && !area_.empty() && !area_.contains_segment(a.xy(), b.xy()))
    return ViolationKind::OffRoad;
  if (!lanes_.empty())
    if (const auto w = lanes_.breach(a.xy(), b.xy(), dt))
      return w->rule == LaneRules::Rule::Direction ? ViolationKind::WrongWay : ViolationKind::SpeedLimit;
  if (!lights_.empty() && lights_.check_motion(a, b)) return ViolationKind::RedLight;
  return std::nullopt;
}

std::optional<Violation> MotionValidator::check_motion_kinematics(const StateXYT& a, const StateXYT& b) const {
  const auto kind = kinematic_fault(a, b);
  if (!kind) return std::nullopt;
  switch (*kind) {
    case ViolationKind::TimeNotIncreasing:
      return Violation{*kind, std::nullopt, b.t, "time does not increase (t=" + num(a.t) + " -> " + num(b.t) + ")"};
    case ViolationKind::Speed: {
      const double speed = norm(b.xy() - a.xy()) / (b.t - a.t);
      return Violation{*kind, std::nullopt, a.t,
                       "speed " + num(speed) + " > max " + num(constraints_.max_speed) + " [map units/step]"};
    }
    case ViolationKind::OutOfBounds:
      return Violation{*kind, std::nullopt, std::nullopt, "leaves the map bounds"};
    case ViolationKind::WrongWay:
    case ViolationKind::SpeedLimit: {
      const auto w = lanes_.breach(a.xy(), b.xy(), b.t - a.t);
      if (!w) return Violation{*kind, std::nullopt, std::nullopt, "breaks a lanelet's rule"};  // cannot happen
      const Vec2 at = lerp(a.xy(), b.xy(), w->s);
      const double t = a.t + (b.t - a.t) * w->s;
      if (w->rule == LaneRules::Rule::Direction)
        return Violation{*kind, std::nullopt, t,
                         "drives against lanelet " + std::to_string(w->lanelet) + " at " + point_text(at.x, at.y) +
                             " (" + num(w->angle_deg) + " deg from its direction, at most " +
                             num(lanes_.options().max_angle_deg) + " allowed)"};
      const double per_second = 1.0 / scenario_->dt;  // [time steps per s]
      return Violation{*kind, std::nullopt, t,
                       "exceeds the speed limit of lanelet " + std::to_string(w->lanelet) + " at " +
                           point_text(at.x, at.y) + " (" + num(w->speed * per_second) + " > " +
                           num(w->limit * per_second) + " m/s)"};
    }
    case ViolationKind::RedLight:
      return red_light_violation(*lights_.check_motion(a, b));
    default:
      return Violation{*kind, std::nullopt, std::nullopt, "leaves the drivable area"};
  }
}

std::optional<Violation> MotionValidator::check_motion(const StateXYT& a, const StateXYT& b) const {
  if (auto v = check_motion_kinematics(a, b)) return v;
  if (const auto hit = world_.check_motion(a, b)) return collision_violation(*hit);
  return std::nullopt;
}

std::optional<ViolationKind> MotionValidator::motion_fault(const StateXYT& a, const StateXYT& b) const {
  if (auto kind = kinematic_fault(a, b)) return kind;
  if (!world_.motion_free(a, b)) return ViolationKind::Collision;
  return std::nullopt;
}

std::optional<ViolationKind> MotionValidator::pm_kinematic_fault(const StateXYT& a, Vec2 va, const StateXYT& b, Vec2 vb,
                                                                 double rest_heading) const {
  if (b.t - a.t != 1.0) return b.t > a.t ? ViolationKind::NotAStep : ViolationKind::TimeNotIncreasing;
  if (norm(b.xy() - a.xy() - (va + vb) * 0.5) > kPmStepTolerance) return ViolationKind::NotAStep;
  if (norm(vb - va) > constraints_.max_accel * (1.0 + 1e-12)) return ViolationKind::Acceleration;
  const double fastest = std::max(norm(va), norm(vb));
  if (constraints_.max_speed > 0.0 && fastest > constraints_.max_speed + 1e-9) return ViolationKind::Speed;
  if (!lanes_.empty() && constraints_.speed_limits && fastest > lanes_.speed_bound(a.xy(), b.xy()) + 1e-9)
    return ViolationKind::SpeedLimit;
  if (auto kind = kinematic_fault(a, b)) return kind;
  if (constraints_.road_keeping && !area_.empty() &&
      !area_.contains_pm_step(a.xy(), va, b.xy(), vb, rest_heading, constraints_.vehicle_length,
                              constraints_.vehicle_width))
    return ViolationKind::OffRoad;
  return std::nullopt;
}

std::optional<ViolationKind> MotionValidator::pm_step_fault(const StateXYT& a, Vec2 va, const StateXYT& b, Vec2 vb,
                                                            double rest_heading) const {
  if (auto kind = pm_kinematic_fault(a, va, b, vb, rest_heading)) return kind;
  if (!world_.motion_free(a, b)) return ViolationKind::Collision;
  return std::nullopt;
}

std::optional<Violation> MotionValidator::check_pm_step(const StateXYT& a, Vec2 va, const StateXYT& b, Vec2 vb,
                                                        double rest_heading) const {
  const auto kind = pm_kinematic_fault(a, va, b, vb, rest_heading);
  const double per_second = 1.0 / scenario_->dt;  // [time steps per s]
  if (!kind) {
    if (const auto hit = world_.earliest_contact(a, b)) return collision_violation(*hit);
    return std::nullopt;
  }
  switch (*kind) {
    case ViolationKind::TimeNotIncreasing:
    case ViolationKind::NotAStep:
      if (b.t - a.t != 1.0)
        return Violation{*kind, std::nullopt, a.t,
                         "states not one time step apart (t=" + num(a.t) + " -> " + num(b.t) + ")"};
      return Violation{*kind, std::nullopt, a.t,
                       "no constant acceleration joins the states: the position is " +
                           num(norm(b.xy() - a.xy() - (va + vb) * 0.5)) + " from a + (va + vb) dt / 2"};
    case ViolationKind::Acceleration:
      return Violation{*kind, std::nullopt, a.t,
                       "needs |a| = " + num(norm(vb - va) * per_second * per_second) + " m/s^2 > " +
                           num(constraints_.max_accel * per_second * per_second)};
    case ViolationKind::Speed:
      return Violation{*kind, std::nullopt, a.t,
                       "speed " + num(std::max(norm(va), norm(vb)) * per_second) + " m/s > max " +
                           num(constraints_.max_speed * per_second)};
    case ViolationKind::SpeedLimit:
      if (std::max(norm(va), norm(vb)) > lanes_.speed_bound(a.xy(), b.xy()) + 1e-9)
        return Violation{*kind, std::nullopt, a.t,
                         "speed " + num(std::max(norm(va), norm(vb)) * per_second) +
                             " m/s exceeds the speed limit of a lanelet it touches (" +
                             num(lanes_.speed_bound(a.xy(), b.xy()) * per_second) + " m/s)"};
      return *check_motion_kinematics(a, b);
    case ViolationKind::OffRoad:
      if (!kinematic_fault(a, b))
        return Violation{*kind, std::nullopt, a.t,
                         "the vehicle's rectangle leaves the drivable area between " + point_text(a.x, a.y) + " and " +
                             point_text(b.x, b.y)};
      return *check_motion_kinematics(a, b);
    default:
      return *check_motion_kinematics(a, b);
  }
}

}  // namespace mortonplan
