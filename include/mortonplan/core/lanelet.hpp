#pragma once
// A CommonRoad lanelet: left and right bound polylines; its drivable region is the polygon
// right bound followed by the reversed left bound.

#include <cstdint>
#include <vector>

#include "mortonplan/core/shape.hpp"

namespace mortonplan {

struct Lanelet {
  std::int64_t id = 0;
  std::vector<Vec2> left_bound;
  std::vector<Vec2> right_bound;
  std::vector<std::int64_t> predecessors;
  std::vector<std::int64_t> successors;

  /// right_bound then reversed left_bound.
  Polygon polygon() const;
  bool operator==(const Lanelet&) const = default;
};

}  // namespace mortonplan
