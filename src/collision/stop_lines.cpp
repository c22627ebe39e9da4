#include "mortonplan/collision/stop_lines.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mortonplan/collision/detail/geometry.hpp"

namespace mortonplan {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Narrows [lo, hi] to the parameters u with c0 + c1 u >= 0; false when that leaves nothing.
bool clip(double c0, double c1, double& lo, double& hi) {
  if (c1 == 0.0) return c0 >= 0.0;
  const double u = -c0 / c1;
  if (c1 > 0.0) {
    lo = std::max(lo, u);
  } else {
    hi = std::min(hi, u);
  }
  return lo <= hi;
}

/// The parameters u in [0, 1] at which a + u d lies within r of the point q, as [lo, hi].
bool disc_span(Vec2 a, Vec2 d, Vec2 q, double r, double& lo, double& hi) {
  const Vec2 w = a - q;
  const double A = norm2(d), B = 2.0 * dot(d, w), C = norm2(w) - r * r;
  if (A == 0.0) {
    if (C > 0.0) return false;
    lo = 0.0;
    hi = 1.0;
    return true;
  }
  const double disc = B * B - 4.0 * A * C;
  if (disc < 0.0) return false;
  const double s = std::sqrt(disc);
  lo = std::max(0.0, (-B - s) / (2.0 * A));
  hi = std::min(1.0, (-B + s) / (2.0 * A));
  return lo <= hi;
}

/// The parameters u in [0, 1] at which the point a + u d lies within r of the segment q0 - q1
/// (inside its capsule), as [lo, hi]: the capsule is convex, so they form one interval, the union
/// of those of its slab and its two end discs.
bool capsule_span(Vec2 a, Vec2 d, Vec2 q0, Vec2 q1, double r, double& lo, double& hi) {
  lo = kInf;
  hi = -kInf;
  const auto add = [&](double l, double h) {
    lo = std::min(lo, l);
    hi = std::max(hi, h);
  };
  double l = 0.0, h = 1.0;
  if (disc_span(a, d, q0, r, l, h)) add(l, h);
  if (q1 != q0 && disc_span(a, d, q1, r, l, h)) add(l, h);
  const Vec2 e = q1 - q0;
  if (e.x != 0.0 || e.y != 0.0) {
    // The slab: 0 <= dot(p - q0, e) <= |e|^2 and |cross(e, p - q0)| <= r |e|.
    const double re = r * norm(e);
    l = 0.0;
    h = 1.0;
    const double along0 = dot(a - q0, e), along1 = dot(d, e);
    const double across0 = cross(e, a - q0), across1 = cross(e, d);
    if (clip(along0, along1, l, h) && clip(norm2(e) - along0, -along1, l, h) && clip(re - across0, -across1, l, h) &&
        clip(re + across0, across1, l, h))
      add(l, h);
  }
  return lo <= hi;
}

/// floor(t) as an integer step, clamped far inside the int64 range (times there are not exact anyway).
std::int64_t step_floor(double t) {
  constexpr double kLimit = 0x1.0p61;
  return static_cast<std::int64_t>(std::floor(std::clamp(t, -kLimit, kLimit)));
}

}  // namespace

StopLines::StopLines(const Scenario& scenario, double radius, const Options& options, const Deadline& deadline)
    : options_(options), r_(radius) {
  std::vector<std::int64_t> refs;
  for (const Lanelet& l : scenario.lanelets) {
    deadline.check("the stop lines build");
    refs = l.traffic_light_refs;
    if (l.stop_line)
      refs.insert(refs.end(), l.stop_line->traffic_light_refs.begin(), l.stop_line->traffic_light_refs.end());
    std::sort(refs.begin(), refs.end());
    refs.erase(std::unique(refs.begin(), refs.end()), refs.end());
    for (const std::int64_t ref : refs) {
      const auto it = std::find_if(scenario.traffic_lights.begin(), scenario.traffic_lights.end(),
                                   [&](const TrafficLight& t) { return t.id == ref; });
      if (it == scenario.traffic_lights.end() || !it->active || it->cycle.empty()) continue;
      // The reader guarantees durations >= 1; a light built otherwise without one binds no one.
      if (std::any_of(it->cycle.begin(), it->cycle.end(), [](const LightPhase& p) { return p.duration < 1; })) continue;
      if (std::none_of(it->cycle.begin(), it->cycle.end(), [&](const LightPhase& p) { return binds(p.color); }))
        continue;
      Line line{};
      if (l.stop_line && l.stop_line->points.size() == 2) {
        line.q0 = l.stop_line->points[0];
        line.q1 = l.stop_line->points[1];
      } else if (!l.left_bound.empty() && !l.right_bound.empty()) {
        line.q0 = l.left_bound.back();
        line.q1 = l.right_bound.back();
      } else {
        continue;
      }
      line.lanelet = l.id;
      const auto known =
          std::find_if(lights_.begin(), lights_.end(), [&](const TrafficLight& t) { return t.id == ref; });
      line.light = static_cast<std::size_t>(known - lights_.begin());
      if (known == lights_.end()) lights_.push_back(*it);
      lines_.push_back(line);
    }
  }
}

std::optional<double> StopLines::first_bound(std::size_t light, double t0, double t1) const {
  const TrafficLight& L = lights_[light];
  const std::int64_t length = L.cycle_length();
  const std::size_t n = L.cycle.size();
  // Start at the phase of step floor(t0) - 1: a phase that ends at floor(t0) still binds there.
  const std::int64_t k = step_floor(t0) - 1;
  std::int64_t at = (k - L.time_offset) % length;
  if (at < 0) at += length;
  std::size_t i = 0;
  while (at >= L.cycle[i].duration) at -= L.cycle[i++].duration;
  double start = static_cast<double>(k - at);  // [time steps] the phase's first step
  // Within 2n + 2 phases the walk passes a whole cycle, hence a binding phase, or t1.
  for (std::size_t walked = 0; walked < 2 * n + 2 && start <= t1; ++walked) {
    const double end = start + static_cast<double>(L.cycle[i].duration);
    if (binds(L.cycle[i].color) && end >= t0) return std::max(t0, start);
    start = end;
    i = (i + 1) % n;
  }
  return std::nullopt;
}

std::optional<StopLines::Crossing> StopLines::check_state(const StateXYT& s) const {
  std::optional<Crossing> best;
  for (const Line& line : lines_) {
    if (detail::point_segment_d2(s.xy(), line.q0, line.q1) > r_ * r_) continue;
    if (best && best->t <= s.t) continue;
    if (first_bound(line.light, s.t, s.t))
      best = Crossing{line.lanelet, lights_[line.light].id, s.t, lights_[line.light].color_at(step_floor(s.t))};
  }
  return best;
}

std::optional<StopLines::Crossing> StopLines::check_motion(const StateXYT& a, const StateXYT& b) const {
  std::optional<Crossing> best;
  const Vec2 d = b.xy() - a.xy();
  const double lo_x = std::min(a.x, b.x) - r_, hi_x = std::max(a.x, b.x) + r_;
  const double lo_y = std::min(a.y, b.y) - r_, hi_y = std::max(a.y, b.y) + r_;
  for (const Line& line : lines_) {
    if (std::max(line.q0.x, line.q1.x) < lo_x || std::min(line.q0.x, line.q1.x) > hi_x ||
        std::max(line.q0.y, line.q1.y) < lo_y || std::min(line.q0.y, line.q1.y) > hi_y)
      continue;
    double u0 = 0.0, u1 = 0.0;
    if (!capsule_span(a.xy(), d, line.q0, line.q1, r_, u0, u1)) continue;
    const double t0 = a.t + u0 * (b.t - a.t), t1 = a.t + u1 * (b.t - a.t);
    if (best && best->t <= t0) continue;
    if (const auto t = first_bound(line.light, t0, t1)) {
      if (best && best->t <= *t) continue;
      // The colour during the step of the contact (the phase that binds it may have just ended: then
      // the one before).
      LightColor c = lights_[line.light].color_at(step_floor(*t));
      if (!binds(c)) c = lights_[line.light].color_at(step_floor(*t) - 1);
      best = Crossing{line.lanelet, lights_[line.light].id, *t, c};
    }
  }
  return best;
}

}  // namespace mortonplan
