#pragma once
// The planner tests' judge of a whole path: the project's one dense-sampling path check (stress's,
// eval/detail/dense_check.hpp), which shares no geometry with the collision area or core.

#include <optional>
#include <string>
#include <vector>

#include "mortonplan/core/constraints.hpp"
#include "mortonplan/core/scenario.hpp"
#include "mortonplan/eval/detail/dense_check.hpp"

namespace mortonplan::test {

/// Why `path` breaks a rule of docs/semantics.md, judged independently of the validator and the
/// collision world: the project's one dense-sampling judge of a path, `stress`'s
/// (eval/detail/dense_check.hpp, with its own geometry: start, increasing time, speed, bounds, road
/// keeping, collisions and the goal). nullopt when it finds nothing. A sampled check can miss a
/// graze shallower than its resolution; it never flags a path that is exactly valid (up to
/// floating-point ties at touching).
inline std::optional<std::string> oracle_path_violation(const Scenario& sc, const PlanningProblem& problem,
                                                        const Constraints& c, const std::vector<StateXYT>& path) {
  if (path.empty()) return "empty path";
  const detail::DenseVerdict v = detail::dense_check_path(sc, problem, c, path);
  if (v.ok) return std::nullopt;
  return v.reason;
}

}  // namespace mortonplan::test
