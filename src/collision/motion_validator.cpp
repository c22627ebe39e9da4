#include "mortonplan/collision/motion_validator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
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
double sweep_margin(const Constraints& c) {
  return c.point_mass ? pm_chord_deviation(c.max_accel) +
                            pm_offset_deviation(pm_cover_offset(0, c.vehicle_length), MotionValidator::kPmHeadingCap)
                      : 0.0;
}

/// Whether b.t is one time step after a.t (up to the rounding of t + 1 at any time).
bool one_step_apart(const StateXYT& a, const StateXYT& b) {
  return std::abs(b.t - a.t - 1.0) <= 1e-9 * std::max(1.0, std::abs(a.t));
}

/// Whether the curve p(s) = p0 + v0 s + acc s^2 / 2, s in [0, 1], lies in the box: per axis its
/// extremes are at the ends and where the velocity crosses 0.
bool curve_in_box(const Aabb2& box, Vec2 p0, Vec2 v0, Vec2 acc) {
  const auto at = [&](double s) { return p0 + v0 * s + acc * (0.5 * s * s); };
  if (!box.contains(at(0.0)) || !box.contains(at(1.0))) return false;
  for (const double s : {acc.x != 0.0 ? -v0.x / acc.x : -1.0, acc.y != 0.0 ? -v0.y / acc.y : -1.0})
    if (s > 0.0 && s < 1.0 && !box.contains(at(s))) return false;
  return true;
}

/// The stop lines' disc: with the point mass, one that covers the discs of the body.
double light_radius(const Constraints& c) {
  return c.point_mass ? c.radius + std::abs(pm_cover_offset(0, c.vehicle_length)) + sweep_margin(c) : c.radius;
}

/// The unit heading of a velocity, `rest` [rad] while it is 0.
Vec2 unit_heading(Vec2 v, double rest) {
  const double n = norm(v);
  return n > 0.0 ? v / n : Vec2{std::cos(rest), std::sin(rest)};
}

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
    lights_ = StopLines(scenario, light_radius(constraints), o, deadline);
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
  if (hit.obstacle_id == kUnboundedSweep)
    return {ViolationKind::Collision, std::nullopt, hit.t,
            "the body's sweep cannot be bounded at t=" + num(hit.t) + " (its heading turns by more than " +
                num(kPmHeadingCap) + " rad within 1/" + std::to_string(1 << kPmSplitDepth) + " step): refused"};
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

std::optional<Violation> MotionValidator::check_pm_state(const StateXYT& s, double heading) const {
  if (auto v = check_state(s)) return v;
  if (constraints_.road_keeping && !area_.empty() &&
      !area_.contains_rectangle(s.xy(), heading, constraints_.vehicle_length, constraints_.vehicle_width))
    return Violation{ViolationKind::OffRoad, std::nullopt, s.t,
                     "the vehicle's rectangle at " + point_text(s.x, s.y) + " leaves the drivable area"};
  if (const auto hit = pm_state_collision(s, heading)) return collision_violation(*hit);
  return std::nullopt;
}

std::optional<CollisionHit> MotionValidator::pm_state_collision(const StateXYT& s, double heading) const {
  const Vec2 u{std::cos(heading), std::sin(heading)};
  for (int k = 0; k < kPmCoverDiscs; ++k) {
    const double d = pm_cover_offset(k, constraints_.vehicle_length);
    const StateXYT c{s.x + d * u.x, s.y + d * u.y, s.t};
    if (const auto hit = world_.check_state(c)) return hit;
  }
  return std::nullopt;
}

std::optional<CollisionHit> MotionValidator::pm_collision(const StateXYT& a, Vec2 va, const StateXYT& b, Vec2 vb,
                                                          double rest_heading, bool report, int depth) const {
  // Leaving rest the heading is the motion's from the first instant on (v(s) = s vb is parallel to
  // vb), coming to rest it stays the last one moved in: no turn. The body at the rest instant itself
  // (at rest_heading) is checked as a state.
  const Vec2 ub0 = norm(vb) > 0.0 ? vb / norm(vb) : unit_heading(va, rest_heading);
  const Vec2 ua = norm(va) > 0.0 ? va / norm(va) : ub0;
  const Vec2 ub = norm(vb) > 0.0 ? ub0 : ua;
  if (depth == 0 && norm(va) == 0.0 && norm(vb) > 0.0)  // the body at rest, before it turns
    if (auto hit = pm_state_collision(a, rest_heading)) return hit;
  if (cross(va, vb) == 0.0 && dot(va, vb) < 0.0) {
    // The velocity passes through 0 inside the step (va and vb opposite): the heading flips by pi
    // there, which leaves the discs' centres where they are (they lie symmetric about the centre).
    // Split at that instant; each part keeps one heading.
    const double h = b.t - a.t, s0 = norm(va) / (norm(va) + norm(vb));
    const Vec2 acc = (vb - va) / h;
    const Vec2 pm = a.xy() + va * (s0 * h) + acc * (0.5 * s0 * s0 * h * h);
    const StateXYT m{pm.x, pm.y, a.t + s0 * h};
    if (auto hit = pm_collision(a, va, m, Vec2{}, rest_heading, report, depth + 1)) return hit;
    return pm_collision(m, Vec2{}, b, vb, std::atan2(ua.y, ua.x), report, depth + 1);
  }
  const double turn = std::acos(std::clamp(dot(ua, ub), -1.0, 1.0));
  if (turn > kPmHeadingCap) {
    if (depth >= kPmSplitDepth) return CollisionHit{kUnboundedSweep, a.t};  // cannot bound it: refused
    // The state halfway: p(1/2) with a = vb - va over the step's duration (t in steps).
    const double h = b.t - a.t, s = 0.5;
    const Vec2 acc = (vb - va) / h;
    const Vec2 vm = va + acc * (s * h);
    const Vec2 pm = a.xy() + va * (s * h) + acc * (0.5 * s * s * h * h);
    const StateXYT m{pm.x, pm.y, a.t + s * h};
    const double rest_m = norm(va) > 0.0 ? std::atan2(ua.y, ua.x) : rest_heading;
    if (auto hit = pm_collision(a, va, m, vm, rest_heading, report, depth + 1)) return hit;
    return pm_collision(m, vm, b, vb, norm(vm) > 0.0 ? std::atan2(vm.y, vm.x) : rest_m, report, depth + 1);
  }
  for (int k = 0; k < kPmCoverDiscs; ++k) {
    const double d = pm_cover_offset(k, constraints_.vehicle_length);
    const StateXYT qa{a.x + d * ua.x, a.y + d * ua.y, a.t}, qb{b.x + d * ub.x, b.y + d * ub.y, b.t};
    if (report) {
      if (auto hit = world_.earliest_contact(qa, qb)) return hit;
    } else if (!world_.motion_free(qa, qb)) {
      return CollisionHit{0, a.t};
    }
  }
  return std::nullopt;
}

Violation MotionValidator::chord_violation(const StateXYT& a, const StateXYT& b, ViolationKind kind) const {
  if (auto v = check_motion_kinematics(a, b); v && v->kind == kind) return *v;
  const char* what = kind == ViolationKind::WrongWay      ? "drives against a lanelet's direction"
                     : kind == ViolationKind::OffRoad     ? "leaves the drivable area"
                     : kind == ViolationKind::OutOfBounds ? "leaves the map bounds"
                     : kind == ViolationKind::RedLight    ? "crosses a stop line while its light binds"
                                                          : "breaks a rule";
  return Violation{kind, std::nullopt, a.t,
                   std::string(what) + " between " + point_text(a.x, a.y) + " and " + point_text(b.x, b.y)};
}

std::optional<ViolationKind> MotionValidator::pm_chord_fault(const StateXYT& a, Vec2 va, const StateXYT& b,
                                                             Vec2 vb) const {
  if (constraints_.keep_in_bounds && scenario_->bounds && !curve_in_box(*scenario_->bounds, a.xy(), va, vb - va))
    return ViolationKind::OutOfBounds;
  if (constraints_.road_keeping && !area_.empty() && !area_.contains_segment(a.xy(), b.xy()))
    return ViolationKind::OffRoad;
  // The lane direction of the chord only: the speeds were judged at the step's ends (an infinite
  // duration gives the chord no speed to breach a limit with).
  if (!lanes_.empty())
    if (const auto w = lanes_.breach(a.xy(), b.xy(), std::numeric_limits<double>::infinity());
        w && w->rule == LaneRules::Rule::Direction)
      return ViolationKind::WrongWay;
  if (!lights_.empty() && lights_.check_motion(a, b)) return ViolationKind::RedLight;
  return std::nullopt;
}

std::optional<ViolationKind> MotionValidator::pm_kinematic_fault(const StateXYT& a, Vec2 va, const StateXYT& b, Vec2 vb,
                                                                 double rest_heading) const {
  if (!one_step_apart(a, b)) return b.t > a.t ? ViolationKind::NotAStep : ViolationKind::TimeNotIncreasing;
  if (norm(b.xy() - a.xy() - (va + vb) * 0.5) > kPmStepTolerance) return ViolationKind::NotAStep;
  if (norm(vb - va) > constraints_.max_accel * (1.0 + 1e-12)) return ViolationKind::Acceleration;
  const double fastest = std::max(norm(va), norm(vb));
  if (constraints_.max_speed > 0.0 && fastest > constraints_.max_speed + 1e-9) return ViolationKind::Speed;
  // A speed limit binds a vehicle that is not slowing down: one that enters (or starts) above it
  // keeps the rule by braking.
  if (!lanes_.empty() && constraints_.speed_limits && norm(vb) >= norm(va) &&
      fastest > lanes_.speed_bound(a.xy(), b.xy()) + 1e-9)
    return ViolationKind::SpeedLimit;
  if (auto kind = pm_chord_fault(a, va, b, vb)) return kind;
  if (constraints_.road_keeping && !area_.empty() &&
      !area_.contains_pm_step(a.xy(), va, b.xy(), vb, rest_heading, constraints_.vehicle_length,
                              constraints_.vehicle_width))
    return ViolationKind::OffRoad;
  return std::nullopt;
}

std::optional<ViolationKind> MotionValidator::pm_step_fault(const StateXYT& a, Vec2 va, const StateXYT& b, Vec2 vb,
                                                            double rest_heading) const {
  if (auto kind = pm_kinematic_fault(a, va, b, vb, rest_heading)) return kind;
  if (pm_collision(a, va, b, vb, rest_heading, false)) return ViolationKind::Collision;
  return std::nullopt;
}

std::optional<Violation> MotionValidator::check_pm_step(const StateXYT& a, Vec2 va, const StateXYT& b, Vec2 vb,
                                                        double rest_heading) const {
  const auto kind = pm_kinematic_fault(a, va, b, vb, rest_heading);
  const double per_second = 1.0 / scenario_->dt;  // [time steps per s]
  if (!kind) {
    if (const auto hit = pm_collision(a, va, b, vb, rest_heading, true)) return collision_violation(*hit);
    return std::nullopt;
  }
  switch (*kind) {
    case ViolationKind::TimeNotIncreasing:
    case ViolationKind::NotAStep:
      if (!one_step_apart(a, b))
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
      if (norm(vb) >= norm(va) && std::max(norm(va), norm(vb)) > lanes_.speed_bound(a.xy(), b.xy()) + 1e-9)
        return Violation{*kind, std::nullopt, a.t,
                         "speed " + num(std::max(norm(va), norm(vb)) * per_second) +
                             " m/s exceeds the speed limit of a lanelet it touches (" +
                             num(lanes_.speed_bound(a.xy(), b.xy()) * per_second) + " m/s)"};
      return chord_violation(a, b, *kind);
    case ViolationKind::OffRoad:
      if (!kinematic_fault(a, b))
        return Violation{*kind, std::nullopt, a.t,
                         "the vehicle's rectangle leaves the drivable area between " + point_text(a.x, a.y) + " and " +
                             point_text(b.x, b.y)};
      return chord_violation(a, b, *kind);
    default:
      return chord_violation(a, b, *kind);
  }
}

}  // namespace mortonplan
