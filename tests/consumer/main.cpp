// Plans a tiny scenario through the installed library; exit 0 when solved and valid.
#include <iostream>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/planning_space.hpp"
#include "mortonplan/version.hpp"

int main() {
  using namespace mortonplan;
  const Scenario scenario = generate_synthetic({100.0, 100, 5, 3});
  const PlannerInfo& info = find_planner("rrt");
  PlanRequest request;
  request.scenario = &scenario;
  request.constraints.road_keeping = true;
  request.params = default_params(info);
  const PlanResult result = info.make()->solve(request);
  if (result.status != PlanStatus::Solved) return 1;
  const MotionValidator validator(scenario, request.constraints);
  const ValidationReport report = validate_path(validator, scenario.problems[0], result.path);
  std::cout << "consumer (mortonplan " << kVersion << "): " << report.reason << " in " << result.path.size()
            << " waypoints\n";
  if (!report.valid) return 1;
  // The fcl collision backend (FCL linked privately into the installed static library): same path.
  request.params.set("collision", "fcl");
  const PlanResult with_fcl = info.make()->solve(request);
  if (with_fcl.status != PlanStatus::Solved || with_fcl.path != result.path) return 1;
  std::cout << "consumer: collision=fcl gives the same path\n";
  return 0;
}
