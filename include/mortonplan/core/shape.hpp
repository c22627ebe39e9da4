#pragma once
// Planar shapes of CommonRoad: rectangle, circle, polygon, and unions of them (ShapeSet).
// A shape's coordinates are in some frame (an obstacle's body frame, or the world); `transformed`
// moves it by a pose.

#include <variant>
#include <vector>

#include "mortonplan/core/aabb.hpp"
#include "mortonplan/core/pose.hpp"
#include "mortonplan/core/vec2.hpp"

namespace mortonplan {

/// Oriented rectangle: `length` along its orientation, `width` across [map units].
struct Rectangle {
  double length = 0.0;
  double width = 0.0;
  Vec2 center;
  double orientation = 0.0;  ///< [rad]
  bool operator==(const Rectangle&) const = default;
};

/// A disc; radius 0 is the point {center} (see point_region).
struct Circle {
  double radius = 0.0;
  Vec2 center;
  bool operator==(const Circle&) const = default;
};

/// Simple polygon (no self-intersections), vertices in either winding; not closed explicitly
/// (the last vertex is joined to the first). Need not be convex.
struct Polygon {
  std::vector<Vec2> vertices;
  bool operator==(const Polygon&) const = default;
};

using Shape = std::variant<Rectangle, Circle, Polygon>;
/// Union of shapes.
using ShapeSet = std::vector<Shape>;

/// The region {p} of zero area as a shape: the Circle of radius 0 at p. It is what a CommonRoad goal
/// <point> reads as; every shape function treats it exactly (contains only p itself, closest point p,
/// bounds the box [p, p]). Readers make no other radius-0 circle (a <circle> radius is positive).
inline Circle point_region(Vec2 p) { return Circle{0.0, p}; }
/// True for a point_region.
inline bool is_point(const Shape& s) {
  const auto* c = std::get_if<Circle>(&s);
  return c != nullptr && c->radius == 0.0;
}

/// The four corners of a rectangle, counter-clockwise.
std::vector<Vec2> corners(const Rectangle& r);
Aabb2 bounds(const Shape& s);
Aabb2 bounds(const ShapeSet& s);
/// Largest distance from `origin` to any point of the shape.
double max_distance_from(const Shape& s, Vec2 origin);
double max_distance_from(const ShapeSet& s, Vec2 origin);
/// Closed-set membership (boundary counts as inside).
bool contains(const Shape& s, Vec2 p);
bool contains(const ShapeSet& s, Vec2 p);
/// Euclidean distance from p to the shape (0 inside).
double distance(const Shape& s, Vec2 p);
/// The shape moved from the frame of `pose` to the world frame.
Shape transformed(const Shape& s, const Pose& pose);
ShapeSet transformed(const ShapeSet& s, const Pose& pose);
/// The point of the closed shape nearest to p (p itself when inside). May lie a rounding error
/// outside the shape.
Vec2 closest_point(const Shape& s, Vec2 p);
/// A representative interior point (the center, or the vertex centroid of a polygon).
Vec2 center_of(const Shape& s);

}  // namespace mortonplan
