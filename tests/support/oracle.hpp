#pragma once
// Slow, obviously-correct references and random scene generators for the collision tests.

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "mortonplan/core/constraints.hpp"
#include "mortonplan/core/scenario.hpp"

namespace mortonplan::test {

/// Distance from the point to obstacle o at time t (+inf when it does not exist at t), via
/// Obstacle::footprint_at and core distance().
inline double obstacle_distance(const Obstacle& o, Vec2 p, double t) {
  if (!o.exists_at(t)) return std::numeric_limits<double>::infinity();
  double d = std::numeric_limits<double>::infinity();
  for (const Shape& s : o.footprint_at(t)) d = std::min(d, distance(s, p));
  return d;
}

/// First sampled instant at which the disc touches some obstacle: >= samples uniform instants,
/// every integer step in [a.t, b.t] and both endpoints. nullopt when all samples are free.
inline std::optional<double> oracle_first_collision(const Scenario& sc, const StateXYT& a, const StateXYT& b, double r,
                                                    int samples = 2000) {
  if (b.t == a.t) {  // a sweep at one instant: sample along the segment
    for (int i = 0; i <= samples; ++i) {
      const Vec2 p = lerp(a.xy(), b.xy(), double(i) / samples);
      for (const Obstacle& o : sc.obstacles)
        if (obstacle_distance(o, p, a.t) <= r) return a.t;
    }
    return std::nullopt;
  }
  std::vector<double> ts;
  ts.reserve(samples + 8);
  for (int i = 0; i <= samples; ++i) ts.push_back(a.t + (b.t - a.t) * i / samples);
  for (double k = std::ceil(a.t); k <= b.t; k += 1.0) ts.push_back(k);
  std::sort(ts.begin(), ts.end());
  for (double t : ts) {
    const Vec2 p = t == b.t ? b.xy() : lerp(a.xy(), b.xy(), (t - a.t) / (b.t - a.t));
    for (const Obstacle& o : sc.obstacles)
      if (obstacle_distance(o, p, t) <= r) return t;
  }
  return std::nullopt;
}

struct SceneOptions {
  bool rotating = true;
  bool occupancy = true;
  bool statics = true;
  int min_obstacles = 1;
  int max_obstacles = 5;
  double extent = 20.0;  ///< obstacles and motions in [0, extent]^2
  int horizon = 10;      ///< steps
  /// Occupancy sets hold runs of equal sets (as an interval occupancy reads): each step repeats the
  /// step before with probability 3/4.
  bool occupancy_runs = false;
};

inline double uni(std::mt19937_64& g, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(g);
}
inline int uni_int(std::mt19937_64& g, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(g); }

/// A random shape around the origin of its frame: rectangle (offset, orientation), circle,
/// convex polygon or non-convex star polygon.
inline Shape random_shape(std::mt19937_64& g, double size) {
  const Vec2 off{uni(g, -0.5, 0.5) * size, uni(g, -0.5, 0.5) * size};
  switch (uni_int(g, 0, 3)) {
    case 0:
      return Rectangle{uni(g, 0.2, 1.5) * size, uni(g, 0.2, 1.0) * size, off, uni(g, -3.2, 3.2)};
    case 1:
      return Circle{uni(g, 0.1, 0.8) * size, off};
    default: {
      const bool star = uni_int(g, 0, 1) == 1;
      const int n = uni_int(g, 3, star ? 9 : 7);
      Polygon p;
      const double a0 = uni(g, 0, 6.3);
      for (int i = 0; i < n; ++i) {
        const double ang = a0 + 2.0 * std::numbers::pi * i / n;
        const double rad = (star && i % 2 == 1) ? uni(g, 0.15, 0.4) * size : uni(g, 0.5, 1.0) * size;
        p.vertices.push_back(off + Vec2{rad * std::cos(ang), rad * std::sin(ang)});
      }
      if (uni_int(g, 0, 1)) std::reverse(p.vertices.begin(), p.vertices.end());
      return p;
    }
  }
}

inline ShapeSet random_set(std::mt19937_64& g, double size) {
  ShapeSet s;
  const int n = uni_int(g, 1, 3);
  for (int i = 0; i < n; ++i) s.push_back(random_shape(g, size));
  return s;
}

inline Obstacle random_obstacle(std::mt19937_64& g, std::int64_t id, const SceneOptions& opt) {
  Obstacle o;
  o.id = id;
  const double size = uni(g, 0.5, 3.0);
  std::vector<int> kinds = {1, 1};
  if (opt.statics) kinds.push_back(0);
  if (opt.occupancy) kinds.push_back(2);
  const int kind = kinds[uni_int(g, 0, int(kinds.size()) - 1)];
  const int first = uni_int(g, 0, opt.horizon / 2);
  const int steps = uni_int(g, 1, opt.horizon / 2 + 1);
  Vec2 p{uni(g, 0, opt.extent), uni(g, 0, opt.extent)};
  const Vec2 v{uni(g, -2, 2), uni(g, -2, 2)};
  double th = uni(g, -3.2, 3.2);
  const double w = opt.rotating && uni_int(g, 0, 1) ? uni(g, -1.2, 1.2) : 0.0;
  if (kind == 0) {
    o.motion = ObstacleMotion::Static;
    o.shape = random_set(g, size);
    o.static_pose = {p, th};
  } else if (kind == 1) {
    o.motion = ObstacleMotion::Trajectory;
    o.shape = random_set(g, size);
    o.first_step = first;
    for (int i = 0; i < steps; ++i) {
      o.poses.push_back({p, th});
      p += v + Vec2{uni(g, -0.5, 0.5), uni(g, -0.5, 0.5)};
      th += w + (opt.rotating && w != 0.0 ? uni(g, -0.3, 0.3) : 0.0);
      if (opt.rotating && uni_int(g, 0, 9) == 0) th += 4.0;  // a wrap across +-pi
    }
  } else {
    o.motion = ObstacleMotion::OccupancySet;
    o.first_step = first;
    for (int i = 0; i < steps; ++i) {
      if (opt.occupancy_runs && i > 0 && uni_int(g, 0, 3) != 0) {
        o.occupancies.push_back(ShapeSet(o.occupancies.back()));
        continue;
      }
      o.occupancies.push_back(transformed(random_set(g, size), Pose{p, th}));
      p += v;
    }
  }
  return o;
}

inline Scenario random_scene(std::mt19937_64& g, const SceneOptions& opt) {
  Scenario sc;
  const int n = uni_int(g, opt.min_obstacles, opt.max_obstacles);
  for (int i = 0; i < n; ++i) sc.obstacles.push_back(random_obstacle(g, 100 + i, opt));
  return sc;
}

/// A random motion in the scene region; a.t <= b.t, sometimes a.t == b.t.
inline std::pair<StateXYT, StateXYT> random_motion(std::mt19937_64& g, const SceneOptions& opt, double max_len) {
  StateXYT a{uni(g, 0, opt.extent), uni(g, 0, opt.extent), uni(g, -1.0, opt.horizon + 1.0)};
  const double ang = uni(g, 0, 6.3), len = uni(g, 0, max_len);
  StateXYT b{a.x + len * std::cos(ang), a.y + len * std::sin(ang), a.t};
  const int mode = uni_int(g, 0, 9);
  if (mode == 0) {
    // pure spatial sweep at one instant; sometimes at an integer step
    if (uni_int(g, 0, 1)) a.t = b.t = std::round(a.t);
  } else if (mode == 1) {
    b.t = a.t + uni(g, 0.0, 0.05);
  } else {
    b.t = a.t + uni(g, 0.0, 3.0);
  }
  if (uni_int(g, 0, 4) == 0) a.t = std::round(a.t), b.t = std::max(b.t, a.t);
  return {a, b};
}

}  // namespace mortonplan::test
