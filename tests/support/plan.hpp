#pragma once
// Test helper: one planning run by planner name, with parameter overrides given as text.

#include <string>
#include <utility>
#include <vector>

#include "mortonplan/planner/planner.hpp"

namespace mortonplan::test {

using ParamOverrides = std::vector<std::pair<std::string, std::string>>;

inline PlanResult plan(const Scenario& s, const std::string& planner, std::uint64_t seed, const Constraints& c = {},
                       const ParamOverrides& params = {}) {
  const PlannerInfo& info = find_planner(planner);
  PlanRequest req;
  req.scenario = &s;
  req.constraints = c;
  req.seed = seed;
  req.params = default_params(info);
  for (const auto& [k, v] : params) req.params.set(k, v);
  return info.make()->solve(req);
}

}  // namespace mortonplan::test
