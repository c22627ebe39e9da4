#include "mortonplan/core/scenario.hpp"

#include <algorithm>
#include <string>

#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"

namespace mortonplan {

std::size_t Scenario::problem_index(std::int64_t id) const {
  for (std::size_t i = 0; i < problems.size(); ++i)
    if (problems[i].id == id) return i;
  const std::string known = join(problems, ", ", [](const PlanningProblem& p) { return std::to_string(p.id); });
  throw InputError((source_file.empty() ? info.benchmark_id : source_file) + ": no planning problem with id " +
                   std::to_string(id) + " (known: " + known + ")");
}

Aabb2 Scenario::lanelet_bounds() const {
  Aabb2 box;
  for (const Lanelet& l : lanelets) {
    for (Vec2 p : l.left_bound) box.expand(p);
    for (Vec2 p : l.right_bound) box.expand(p);
  }
  return box;
}

int Scenario::last_obstacle_step() const {
  int last = 0;
  for (const Obstacle& o : obstacles)
    if (o.motion != ObstacleMotion::Static) last = std::max(last, o.last_step());
  return last;
}

}  // namespace mortonplan
