#pragma once
// Validity of a whole path for a planning problem (docs/semantics.md).

#include <cstddef>
#include <optional>
#include <span>
#include <string>

#include "mortonplan/collision/motion_validator.hpp"

namespace mortonplan {

struct ValidationReport {
  bool valid = false;
  std::optional<std::size_t> waypoint;  ///< index of the offending waypoint (start of the bad motion)
  std::optional<Violation> violation;
  std::optional<std::size_t> goal_index;  ///< goal alternative reached when valid
  /// One line: "valid" or e.g. "waypoint 12 -> 13: collision with obstacle 438 at t=41.25".
  std::string reason;
};

/// Checks start, every motion, and that the last waypoint reaches one of the goals.
ValidationReport validate_path(const MotionValidator& validator, const PlanningProblem& problem,
                               std::span<const StateXYT> path);

}  // namespace mortonplan
