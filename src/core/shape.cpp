#include "mortonplan/core/shape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mortonplan/core/detail/overloaded.hpp"

namespace mortonplan {
namespace {

using detail::Overloaded;

// The point of segment a-b nearest to p.
Vec2 closest_on_segment(Vec2 a, Vec2 b, Vec2 p) {
  const Vec2 ab = b - a;
  const double l2 = norm2(ab);
  const double s = l2 > 0.0 ? std::clamp(dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
  return a + ab * s;
}

double segment_point_distance(Vec2 a, Vec2 b, Vec2 p) { return norm(p - closest_on_segment(a, b, p)); }

// Crossing-number test with the boundary counted as inside.
bool polygon_contains(const std::vector<Vec2>& v, Vec2 p) {
  const std::size_t n = v.size();
  if (n == 0) return false;
  bool inside = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2 a = v[j], b = v[i];
    if (segment_point_distance(a, b, p) == 0.0) return true;
    if ((b.y > p.y) != (a.y > p.y)) {
      const double x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (p.x < x) inside = !inside;
    }
  }
  return inside;
}

double polygon_distance(const std::vector<Vec2>& v, Vec2 p) {
  if (polygon_contains(v, p)) return 0.0;
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++)
    d = std::min(d, segment_point_distance(v[j], v[i], p));
  return d;
}

}  // namespace

std::vector<Vec2> corners(const Rectangle& r) {
  const Vec2 u = rotate({r.length * 0.5, 0.0}, r.orientation);
  const Vec2 w = rotate({0.0, r.width * 0.5}, r.orientation);
  return {r.center - u - w, r.center + u - w, r.center + u + w, r.center - u + w};
}

Aabb2 bounds(const Shape& s) {
  Aabb2 box;
  std::visit(Overloaded{[&](const Rectangle& r) {
                          for (Vec2 c : corners(r)) box.expand(c);
                        },
                        [&](const Circle& c) {
                          box.expand(c.center - Vec2{c.radius, c.radius});
                          box.expand(c.center + Vec2{c.radius, c.radius});
                        },
                        [&](const Polygon& p) {
                          for (Vec2 v : p.vertices) box.expand(v);
                        }},
             s);
  return box;
}

Aabb2 bounds(const ShapeSet& s) {
  Aabb2 box;
  for (const Shape& sh : s) box.expand(bounds(sh));
  return box;
}

double max_distance_from(const Shape& s, Vec2 origin) {
  return std::visit(Overloaded{[&](const Rectangle& r) {
                                 double m = 0.0;
                                 for (Vec2 c : corners(r)) m = std::max(m, norm(c - origin));
                                 return m;
                               },
                               [&](const Circle& c) { return norm(c.center - origin) + c.radius; },
                               [&](const Polygon& p) {
                                 double m = 0.0;
                                 for (Vec2 v : p.vertices) m = std::max(m, norm(v - origin));
                                 return m;
                               }},
                    s);
}

double max_distance_from(const ShapeSet& s, Vec2 origin) {
  double m = 0.0;
  for (const Shape& sh : s) m = std::max(m, max_distance_from(sh, origin));
  return m;
}

double distance(const Shape& s, Vec2 p) {
  return std::visit(Overloaded{[&](const Rectangle& r) {
                                 const Vec2 q = rotate(p - r.center, -r.orientation);
                                 const double dx = std::max(std::abs(q.x) - r.length * 0.5, 0.0);
                                 const double dy = std::max(std::abs(q.y) - r.width * 0.5, 0.0);
                                 return std::hypot(dx, dy);
                               },
                               [&](const Circle& c) { return std::max(norm(p - c.center) - c.radius, 0.0); },
                               [&](const Polygon& poly) { return polygon_distance(poly.vertices, p); }},
                    s);
}

bool contains(const Shape& s, Vec2 p) {
  return std::visit(Overloaded{[&](const Rectangle& r) {
                                 const Vec2 q = rotate(p - r.center, -r.orientation);
                                 return std::abs(q.x) <= r.length * 0.5 && std::abs(q.y) <= r.width * 0.5;
                               },
                               [&](const Circle& c) { return norm2(p - c.center) <= c.radius * c.radius; },
                               [&](const Polygon& poly) { return polygon_contains(poly.vertices, p); }},
                    s);
}

bool contains(const ShapeSet& s, Vec2 p) {
  return std::any_of(s.begin(), s.end(), [&](const Shape& sh) { return contains(sh, p); });
}

Shape transformed(const Shape& s, const Pose& pose) {
  return std::visit(
      Overloaded{[&](const Rectangle& r) -> Shape {
                   return Rectangle{r.length, r.width, to_world(pose, r.center), r.orientation + pose.orientation};
                 },
                 [&](const Circle& c) -> Shape {
                   return Circle{c.radius, to_world(pose, c.center)};
                 },
                 [&](const Polygon& p) -> Shape {
                   Polygon out;
                   out.vertices.reserve(p.vertices.size());
                   for (Vec2 v : p.vertices) out.vertices.push_back(to_world(pose, v));
                   return out;
                 }},
      s);
}

ShapeSet transformed(const ShapeSet& s, const Pose& pose) {
  ShapeSet out;
  out.reserve(s.size());
  for (const Shape& sh : s) out.push_back(transformed(sh, pose));
  return out;
}

Vec2 closest_point(const Shape& shape, Vec2 p) {
  if (contains(shape, p)) return p;
  return std::visit(Overloaded{[&](const Rectangle& r) {
                                 const Vec2 q = rotate(p - r.center, -r.orientation);
                                 const Vec2 c{std::clamp(q.x, -r.length * 0.5, r.length * 0.5),
                                              std::clamp(q.y, -r.width * 0.5, r.width * 0.5)};
                                 return r.center + rotate(c, r.orientation);
                               },
                               [&](const Circle& c) {
                                 const Vec2 d = p - c.center;
                                 const double n = norm(d);
                                 return n > 0.0 ? c.center + d * (c.radius / n) : c.center;
                               },
                               [&](const Polygon& poly) {
                                 const auto& v = poly.vertices;
                                 Vec2 best = v.front();
                                 double bd = std::numeric_limits<double>::infinity();
                                 for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
                                   const Vec2 c = closest_on_segment(v[j], v[i], p);
                                   if (norm2(c - p) < bd) {
                                     bd = norm2(c - p);
                                     best = c;
                                   }
                                 }
                                 return best;
                               }},
                    shape);
}

Vec2 center_of(const Shape& s) {
  return std::visit(Overloaded{[](const Rectangle& r) { return r.center; }, [](const Circle& c) { return c.center; },
                               [](const Polygon& p) {
                                 Vec2 c;
                                 for (Vec2 v : p.vertices) c += v;
                                 return p.vertices.empty() ? c : c / double(p.vertices.size());
                               }},
                    s);
}

}  // namespace mortonplan
