#include "mortonplan/core/planning_problem.hpp"

#include <algorithm>
#include <limits>

namespace mortonplan {

bool GoalState::reached(const StateXYT& s) const {
  if (!time.contains(s.t)) return false;
  return !has_position() || contains(position, s.xy());
}

std::optional<std::size_t> PlanningProblem::goal_reached(const StateXYT& s) const {
  for (std::size_t i = 0; i < goals.size(); ++i)
    if (goals[i].reached(s)) return i;
  return std::nullopt;
}

double PlanningProblem::latest_goal_time() const {
  double t = -std::numeric_limits<double>::infinity();
  for (const GoalState& g : goals) t = std::max(t, g.time.hi);
  return t;
}

}  // namespace mortonplan
