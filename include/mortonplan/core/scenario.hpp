#pragma once
// A scenario: road network, obstacles and planning problems. Plain value type.

#include <optional>
#include <string>
#include <vector>

#include "mortonplan/core/aabb.hpp"
#include "mortonplan/core/lanelet.hpp"
#include "mortonplan/core/obstacle.hpp"
#include "mortonplan/core/planning_problem.hpp"
#include "mortonplan/core/traffic.hpp"

namespace mortonplan {

struct ScenarioInfo {
  std::string benchmark_id;
  std::string version;  ///< "2020a" or "2018b"
  std::string author;
  std::string affiliation;
  std::string source;
  std::string date;  ///< YYYY-MM-DD
  std::string tags;
  bool operator==(const ScenarioInfo&) const = default;
};

struct Scenario {
  ScenarioInfo info;
  double dt = 0.1;  ///< [s per time step]
  std::vector<Lanelet> lanelets;
  std::vector<TrafficSign> traffic_signs;
  std::vector<TrafficLight> traffic_lights;
  std::vector<Obstacle> obstacles;
  std::vector<PlanningProblem> problems;
  /// Explicit map bounds (API users); CommonRoad files carry none. Synthetic scenarios express
  /// their bounds as a single square lanelet (the drivable area).
  std::optional<Aabb2> bounds;
  std::string source_file;  ///< where it was read from, for error messages; not compared

  /// Index of the planning problem with that id; throws InputError naming the scenario when absent.
  std::size_t problem_index(std::int64_t id) const;
  /// Bounding box of all lanelets (empty box when none).
  Aabb2 lanelet_bounds() const;
  /// Latest step at which any dynamic obstacle exists (0 when none).
  int last_obstacle_step() const;

  bool operator==(const Scenario& o) const {
    return info == o.info && dt == o.dt && lanelets == o.lanelets && traffic_signs == o.traffic_signs &&
           traffic_lights == o.traffic_lights && obstacles == o.obstacles && problems == o.problems &&
           bounds == o.bounds;
  }
};

}  // namespace mortonplan
