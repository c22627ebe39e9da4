// The dense-sampling judge of `stress` (eval/detail/dense_check.hpp). Its geometry is written here
// on purpose, from docs/semantics.md, rather than taken from core/shape.cpp or the collision area:
// it is the second opinion on exactly that code.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <vector>

#include "mortonplan/eval/detail/dense_check.hpp"

namespace mortonplan::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double hyp(double x, double y) { return std::sqrt(x * x + y * y); }

/// Angle difference b - a wrapped into (-pi, pi] [rad].
double shorter_arc(double a, double b) {
  const double two_pi = 2.0 * std::numbers::pi;
  double d = std::fmod(b - a, two_pi);
  if (d > std::numbers::pi) d -= two_pi;
  if (d <= -std::numbers::pi) d += two_pi;
  return d;
}

Vec2 rot(Vec2 v, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}

/// Body-frame shape placed by the pose (position, orientation) in the world.
Shape place(const Shape& s, Vec2 pos, double theta) {
  if (const auto* r = std::get_if<Rectangle>(&s)) {
    Rectangle w = *r;
    w.center = pos + rot(r->center, theta);
    w.orientation = r->orientation + theta;
    return w;
  }
  if (const auto* c = std::get_if<Circle>(&s)) {
    Circle w = *c;
    w.center = pos + rot(c->center, theta);
    return w;
  }
  Polygon w = std::get<Polygon>(s);
  for (Vec2& v : w.vertices) v = pos + rot(v, theta);
  return w;
}

/// Largest distance of a body-frame shape's points from the body origin [map units].
double reach(const Shape& s) {
  if (const auto* r = std::get_if<Rectangle>(&s))
    return hyp(r->center.x, r->center.y) + hyp(0.5 * r->length, 0.5 * r->width);
  if (const auto* c = std::get_if<Circle>(&s)) return hyp(c->center.x, c->center.y) + c->radius;
  double m = 0.0;
  for (Vec2 v : std::get<Polygon>(s).vertices) m = std::max(m, hyp(v.x, v.y));
  return m;
}

double reach(const ShapeSet& set) {
  double m = 0.0;
  for (const Shape& s : set) m = std::max(m, reach(s));
  return m;
}

double segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a, ap = p - a;
  const double len2 = ab.x * ab.x + ab.y * ab.y;
  double s = len2 > 0.0 ? (ap.x * ab.x + ap.y * ab.y) / len2 : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  const Vec2 q = a + ab * s;
  return hyp(p.x - q.x, p.y - q.y);
}

/// Crossing-number test (the boundary is decided by the distance, not here).
bool inside_polygon(const std::vector<Vec2>& v, Vec2 p) {
  bool in = false;
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    if ((v[i].y > p.y) != (v[j].y > p.y)) {
      const double x = v[j].x + (p.y - v[j].y) * (v[i].x - v[j].x) / (v[i].y - v[j].y);
      if (p.x < x) in = !in;
    }
  }
  return in;
}

/// One obstacle prepared for sampling: its reach and its largest point speed.
struct Prepared {
  const Obstacle* obstacle = nullptr;
  double reach = kInf;  ///< bounding radius around the pose's position (Static, Trajectory)
  double speed = 0.0;   ///< largest speed of any of its points [map units per time step]
};

Prepared prepare(const Obstacle& o) {
  Prepared p;
  p.obstacle = &o;
  if (o.motion == ObstacleMotion::OccupancySet) return p;  // sets jump only at integer steps
  p.reach = reach(o.shape);
  if (o.motion == ObstacleMotion::Trajectory)
    for (std::size_t i = 1; i < o.poses.size(); ++i) {
      const Pose& a = o.poses[i - 1];
      const Pose& b = o.poses[i];
      const double v = hyp(b.position.x - a.position.x, b.position.y - a.position.y) +
                       std::abs(shorter_arc(a.orientation, b.orientation)) * p.reach;
      p.speed = std::max(p.speed, v);
    }
  return p;
}

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

std::string motion_label(std::size_t i) {
  return "waypoint " + std::to_string(i) + " -> " + std::to_string(i + 1) + ": ";
}

}  // namespace

double dense_signed_distance(const Shape& s, Vec2 p) {
  if (const auto* r = std::get_if<Rectangle>(&s)) {
    const Vec2 l = rot(p - r->center, -r->orientation);
    const double qx = std::abs(l.x) - 0.5 * r->length;
    const double qy = std::abs(l.y) - 0.5 * r->width;
    return hyp(std::max(qx, 0.0), std::max(qy, 0.0)) + std::min(std::max(qx, qy), 0.0);
  }
  if (const auto* c = std::get_if<Circle>(&s)) return hyp(p.x - c->center.x, p.y - c->center.y) - c->radius;
  const std::vector<Vec2>& v = std::get<Polygon>(s).vertices;
  if (v.empty()) return kInf;
  double d = kInf;
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) d = std::min(d, segment_distance(p, v[j], v[i]));
  return inside_polygon(v, p) ? -d : d;
}

ShapeSet dense_footprint(const Obstacle& o, double t) {
  ShapeSet out;
  if (o.motion == ObstacleMotion::Static) {
    for (const Shape& s : o.shape) out.push_back(place(s, o.static_pose.position, o.static_pose.orientation));
    return out;
  }
  const int count = static_cast<int>(o.motion == ObstacleMotion::Trajectory ? o.poses.size() : o.occupancies.size());
  if (count == 0) return out;
  const double first = o.first_step, last = o.first_step + count - 1;
  if (!(t >= first && t <= last)) return out;
  const double k = std::floor(t);
  if (o.motion == ObstacleMotion::Trajectory) {
    const int i = std::min(static_cast<int>(k - first), count - 1);
    Vec2 pos = o.poses[i].position;
    double theta = o.poses[i].orientation;
    const double s = t - (first + i);
    if (s > 0.0 && i + 1 < count) {
      const Pose& a = o.poses[i];
      const Pose& b = o.poses[i + 1];
      pos = a.position + (b.position - a.position) * s;
      theta = a.orientation + shorter_arc(a.orientation, b.orientation) * s;
    }
    for (const Shape& sh : o.shape) out.push_back(place(sh, pos, theta));
    return out;
  }
  // Occupancy set: [k, k+1] holds sets k and k+1, so an integer t = k holds k-1, k and k+1.
  const bool integer = t == k;
  for (double step = integer ? k - 1 : k; step <= k + 1; step += 1.0) {
    if (step < first || step > last) continue;
    const ShapeSet& set = o.occupancies[static_cast<std::size_t>(step - first)];
    out.insert(out.end(), set.begin(), set.end());
  }
  return out;
}

namespace {

/// Where the obstacle's reference point is at t, linearly between its poses (nullopt: not present).
std::optional<Vec2> obstacle_position(const Obstacle& ob, double t) {
  if (ob.motion == ObstacleMotion::Static) return ob.static_pose.position;
  const double first = ob.first_step, last = ob.first_step + double(ob.poses.size()) - 1;
  if (ob.poses.empty() || !(t >= first && t <= last)) return std::nullopt;
  const int i = std::min(static_cast<int>(std::floor(t) - first), static_cast<int>(ob.poses.size()) - 1);
  const double s = t - (first + i);
  const Vec2 a = ob.poses[i].position;
  return i + 1 < static_cast<int>(ob.poses.size()) ? a + (ob.poses[i + 1].position - a) * s : a;
}

/// The world as the dense check samples it: the sampling resolution (from the map's extent unless
/// given), the obstacles prepared, the lanes' polygons when the road is kept; judge() decides one instant.
class DenseWorld {
 public:
  DenseWorld(const Scenario& scenario, const Constraints& c, std::span<const StateXYT> path,
             const DenseCheckOptions& opt)
      : scenario_(scenario), c_(c), opt_(opt) {
    double lo_x = kInf, lo_y = kInf, hi_x = -kInf, hi_y = -kInf;
    auto grow = [&](Vec2 p) {
      lo_x = std::min(lo_x, p.x), lo_y = std::min(lo_y, p.y), hi_x = std::max(hi_x, p.x), hi_y = std::max(hi_y, p.y);
    };
    for (const Lanelet& l : scenario.lanelets) {
      for (Vec2 p : l.left_bound) grow(p);
      for (Vec2 p : l.right_bound) grow(p);
    }
    if (scenario.bounds) grow(scenario.bounds->lo), grow(scenario.bounds->hi);
    for (const StateXYT& s : path) grow(s.xy());
    const double extent = std::max(hi_x - lo_x, hi_y - lo_y);
    resolution_ = opt.resolution > 0.0 ? opt.resolution : std::max(1e-3 * extent, 1e-6);
    for (const Obstacle& o : scenario.obstacles) {
      obstacles_.push_back(prepare(o));
      obstacle_speed_ = std::max(obstacle_speed_, obstacles_.back().speed);
    }
    if (c.road_keeping)
      for (const Lanelet& l : scenario.lanelets) {
        std::vector<Vec2> poly = l.right_bound;
        poly.insert(poly.end(), l.left_bound.rbegin(), l.left_bound.rend());
        if (poly.size() >= 3) lanes_.push_back(std::move(poly));
      }
  }

  double resolution() const { return resolution_; }
  /// The largest speed of any obstacle point [map units per time step].
  double obstacle_speed() const { return obstacle_speed_; }

  /// Everything judged at one instant; returns the reason or "".
  std::string judge(Vec2 p, double t) const {
    const double tol = opt_.tolerance;
    if (c_.keep_in_bounds && scenario_.bounds) {
      const Aabb2& b = *scenario_.bounds;
      if (p.x < b.lo.x - tol || p.x > b.hi.x + tol || p.y < b.lo.y - tol || p.y > b.hi.y + tol)
        return "out of bounds at (" + fmt(p.x) + ", " + fmt(p.y) + ") t=" + fmt(t);
    }
    if (!lanes_.empty() && !on_road(p)) return "off the road at (" + fmt(p.x) + ", " + fmt(p.y) + ") t=" + fmt(t);
    return obstacle_hit(p, t);
  }

 private:
  bool on_road(Vec2 p) const {
    for (const auto& poly : lanes_) {
      double d = kInf;
      for (std::size_t i = 0, j = poly.size() - 1; i < poly.size() && d > opt_.road_tolerance; j = i++)
        d = std::min(d, segment_distance(p, poly[j], poly[i]));
      if (d <= opt_.road_tolerance || inside_polygon(poly, p)) return true;
    }
    return false;
  }

  std::string obstacle_hit(Vec2 p, double t) const {
    const double tol = opt_.tolerance;
    for (const Prepared& o : obstacles_) {
      if (o.reach < kInf) {  // cheap rejection: the vehicle is beyond the obstacle's bounding circle
        const std::optional<Vec2> at = obstacle_position(*o.obstacle, t);
        if (!at) continue;
        if (hyp(p.x - at->x, p.y - at->y) - o.reach > c_.radius + c_.clearance + tol) continue;
      }
      for (const Shape& s : dense_footprint(*o.obstacle, t)) {
        const double depth = c_.radius + c_.clearance - dense_signed_distance(s, p);
        if (depth > tol)
          return "obstacle " + std::to_string(o.obstacle->id) + " at t=" + fmt(t) + " (" + fmt(p.x) + ", " + fmt(p.y) +
                 "), penetration " + fmt(depth);
      }
    }
    return "";
  }

  const Scenario& scenario_;
  const Constraints& c_;
  const DenseCheckOptions& opt_;
  double resolution_ = 0.0, obstacle_speed_ = 0.0;
  std::vector<Prepared> obstacles_;
  std::vector<std::vector<Vec2>> lanes_;
};

/// The instants sampled along motion a -> b: at least 8 and one per `resolution` of relative
/// displacement (capped at max_samples, `capped` set then), every integer time step, both ends.
void motion_times(const StateXYT& a, const StateXYT& b, double travel, double resolution, std::size_t max_samples,
                  bool& capped, std::vector<double>& times) {
  const double dt = b.t - a.t;
  double n = std::ceil(travel / resolution);
  n = std::max(n, 8.0);
  if (n > double(max_samples)) {
    n = double(max_samples);
    capped = true;
  }
  times.clear();
  const auto count = static_cast<std::size_t>(n);
  for (std::size_t k = 0; k <= count; ++k) times.push_back(k == count ? b.t : a.t + dt * double(k) / n);
  for (double k = std::ceil(a.t); k <= b.t; k += 1.0) times.push_back(k);
  std::sort(times.begin(), times.end());
}

bool in_some_goal(const PlanningProblem& problem, const StateXYT& end, double tol) {
  for (const GoalState& g : problem.goals) {
    if (end.t < g.time.lo - tol || end.t > g.time.hi + tol) continue;
    bool in = g.position.empty();
    for (const Shape& s : g.position) in = in || dense_signed_distance(s, end.xy()) <= tol;
    if (in) return true;
  }
  return false;
}

}  // namespace

DenseVerdict dense_check_path(const Scenario& scenario, const PlanningProblem& problem, const Constraints& c,
                              std::span<const StateXYT> path, const DenseCheckOptions& opt) {
  DenseVerdict v;
  auto fail = [&](std::string why) {
    v.ok = false;
    v.reason = std::move(why);
    return v;
  };
  const double tol = opt.tolerance;
  if (path.empty()) return fail("empty path");
  const StateXYT& s0 = path.front();
  if (std::abs(s0.x - problem.initial.x) > tol || std::abs(s0.y - problem.initial.y) > tol ||
      std::abs(s0.t - problem.initial.t) > tol)
    return fail("waypoint 0 (" + fmt(s0.x) + ", " + fmt(s0.y) + ", " + fmt(s0.t) + ") is not the start (" +
                fmt(problem.initial.x) + ", " + fmt(problem.initial.y) + ", " + fmt(problem.initial.t) + ")");

  const DenseWorld world(scenario, c, path, opt);
  auto judge = [&](Vec2 p, double t) {
    ++v.samples;
    return world.judge(p, t);
  };
  std::vector<double> times;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const StateXYT& a = path[i];
    const StateXYT& b = path[i + 1];
    const double dt = b.t - a.t;
    if (!(dt > 0.0)) return fail(motion_label(i) + "t does not increase (" + fmt(a.t) + " -> " + fmt(b.t) + ")");
    const double len = hyp(b.x - a.x, b.y - a.y);
    if (c.max_speed > 0.0 && len > c.max_speed * dt * (1.0 + 1e-9) + tol)
      return fail(motion_label(i) + "speed " + fmt(len / dt) + " exceeds " + fmt(c.max_speed) + " [per step]");
    // Relative displacement of the motion: its own length plus what any obstacle point covers.
    const double travel = len + world.obstacle_speed() * dt;
    motion_times(a, b, travel, world.resolution(), opt.max_samples_per_motion, v.capped, times);
    for (double t : times) {
      const double s = t == b.t ? 1.0 : (t - a.t) / dt;
      const Vec2 p{a.x + (b.x - a.x) * s, a.y + (b.y - a.y) * s};
      std::string why = judge(p, t);
      if (!why.empty()) return fail(motion_label(i) + why);
    }
  }
  if (path.size() == 1) {
    std::string why = judge(s0.xy(), s0.t);
    if (!why.empty()) return fail("waypoint 0: " + why);
  }
  const StateXYT& end = path.back();
  if (!in_some_goal(problem, end, tol))
    return fail("last waypoint (" + fmt(end.x) + ", " + fmt(end.y) + ", " + fmt(end.t) + ") is in no goal region");
  return v;
}

}  // namespace mortonplan::detail
