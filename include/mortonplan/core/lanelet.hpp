#pragma once
// A CommonRoad lanelet: left and right bound polylines; its drivable region is the polygon
// right bound followed by the reversed left bound.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mortonplan/core/shape.hpp"

namespace mortonplan {

/// A lanelet beside this one (CommonRoad adjacentLeft / adjacentRight).
struct AdjacentLanelet {
  std::int64_t id = 0;
  bool same_direction = true;  ///< drivingDir="same" (else "opposite")
  bool operator==(const AdjacentLanelet&) const = default;
};

/// Where traffic on the lanelet stops for its signs and lights (CommonRoad 2020a stopLine).
struct StopLine {
  /// The line's two end points [m]; empty when not given (then it is the lanelet's end: the last
  /// points of its left and right bounds).
  std::vector<Vec2> points;
  std::string line_marking;  ///< as written ("solid", "dashed", ...)
  std::vector<std::int64_t> traffic_sign_refs;
  std::vector<std::int64_t> traffic_light_refs;
  bool operator==(const StopLine&) const = default;
};

struct Lanelet {
  std::int64_t id = 0;
  std::vector<Vec2> left_bound;
  std::vector<Vec2> right_bound;
  std::vector<std::int64_t> predecessors;
  std::vector<std::int64_t> successors;
  std::optional<AdjacentLanelet> adjacent_left;
  std::optional<AdjacentLanelet> adjacent_right;
  std::optional<StopLine> stop_line;
  std::vector<std::int64_t> traffic_sign_refs;   ///< 2020a trafficSignRef (TrafficSign ids)
  std::vector<std::int64_t> traffic_light_refs;  ///< 2020a trafficLightRef (TrafficLight ids)
  /// 2018b's <speedLimit> [m/s]; 2020a gives limits as traffic signs.
  std::optional<double> speed_limit;

  /// right_bound then reversed left_bound.
  Polygon polygon() const;
  bool operator==(const Lanelet&) const = default;
};

}  // namespace mortonplan
