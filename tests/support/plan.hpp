#pragma once
// Test helper: one planning run (run_planner: the planner, then refinement when the "refine"
// parameter asks for it) by planner name, with parameter overrides given as text.

#include <string>
#include <utility>
#include <vector>

#include "mortonplan/planner/planner.hpp"

namespace mortonplan::test {

using ParamOverrides = std::vector<std::pair<std::string, std::string>>;

/// The parameters of the tests that run every planner on a hard problem: an iteration limit and no
/// time limit (so the outcome is a function of the seed), refinement on or off.
inline ParamOverrides iterations_only(long long max_iterations, bool refine) {
  return {{"max-iterations", std::to_string(max_iterations)},
          {"time-limit", "86400"},
          {"refine", refine ? "true" : "false"}};
}

inline PlanResult plan(const Scenario& s, const std::string& planner, std::uint64_t seed, const Constraints& c = {},
                       const ParamOverrides& params = {}) {
  const PlannerInfo& info = find_planner(planner);
  PlanRequest req;
  req.scenario = &s;
  req.constraints = c;
  req.seed = seed;
  req.params = default_params(info);
  for (const auto& [k, v] : params) req.params.set(k, v);
  return run_planner(info, req);
}

}  // namespace mortonplan::test
