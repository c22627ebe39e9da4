#include "mortonplan/core/planning_problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace mortonplan {

bool GoalState::reached(const StateXYT& s) const {
  if (!time.contains(s.t)) return false;
  return !has_position() || contains(position, s.xy());
}

bool GoalState::heading_ok(double rad) const {
  if (!orientation) return true;
  const double two_pi = 2.0 * std::numbers::pi;
  // The representative of rad at or above lo: in the interval iff it is at most hi.
  double h = orientation->lo + std::fmod(rad - orientation->lo, two_pi);
  if (h < orientation->lo) h += two_pi;
  return h <= orientation->hi || rad == orientation->lo || rad == orientation->hi;
}

Arrival arrival_of(std::span<const StateXYT> path) {
  Arrival a;
  if (path.size() < 2) return a;
  const StateXYT& p = path[path.size() - 2];
  const StateXYT& q = path.back();
  a.speed = std::hypot(q.x - p.x, q.y - p.y) / (q.t - p.t);
  for (std::size_t i = path.size() - 1; i > 0; --i) {
    const double dx = path[i].x - path[i - 1].x, dy = path[i].y - path[i - 1].y;
    if (dx != 0.0 || dy != 0.0) {
      a.heading = std::atan2(dy, dx);
      break;
    }
  }
  return a;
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
