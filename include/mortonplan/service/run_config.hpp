#pragma once
// How the CLI's and the bench runner's flags turn into Constraints and planner ParamSets, so that
// `plan`, `validate` and `bench` agree.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mortonplan/core/constraints.hpp"
#include "mortonplan/core/files.hpp"
#include "mortonplan/core/params.hpp"
#include "mortonplan/core/scenario.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/service/constraint_options.hpp"

namespace mortonplan {

/// Defaults for a scenario: radius 0, unlimited speed (both the vehicle type's on a real scenario,
/// below), road keeping on iff it has lanelets, keep in
/// bounds; the traffic rules it carries on (docs/semantics.md "Traffic rules"): the lane direction
/// when it has lanelets and is not synthetic (io/synthetic.hpp is_synthetic: its bounds lanelet is a
/// map, not a road), speed limits when a lanelet has one, traffic lights when a lanelet refers to one,
/// the goal's velocity and orientation when a goal of a problem has them; and on a scenario that is
/// not synthetic, the point-mass vehicle model of vehicle type 1 (core/vehicle.hpp with_vehicle_type:
/// its a_max, v_max, body and the radius of its covering discs).
Constraints default_constraints(const Scenario& scenario);
/// The constraints `validate` judges a result under, and where they come from ("the result's", "the
/// scenario's defaults"), for its output line.
struct JudgedConstraints {
  Constraints constraints;
  std::string source;
};
/// What a result (`what` names it in messages: its file) is judged under: the constraints it records
/// with `options` applied, when they ask at least as much as the scenario's defaults with `options`
/// applied (weaker_than, core/constraints.hpp); those defaults when it records none. A result whose
/// recorded constraints are weaker is refused (InputError "WHAT: planned under weaker constraints
/// than the scenario's defaults (radius 0 < 2, road keeping off); ...") unless `trust_recorded`, when
/// it is judged under its own.
JudgedConstraints judged_constraints(const Scenario& scenario, const std::optional<Constraints>& recorded,
                                     const ConstraintOptions& options, bool trust_recorded, const std::string& what);

/// The request of one `plan` run (the CLI's and the Python module's): problem `problem_index` of
/// `scenario`, which must outlive the request, under default_constraints with `options` applied,
/// with the seed and the planner's parameters. Throws apply_constraint_options' InputErrors.
PlanRequest plan_request(const Scenario& scenario, std::size_t problem_index, const ConstraintOptions& options,
                         std::uint64_t seed, ParamSet params);

/// Options given by name, in the order given: (flag name without "--", value text).
using ParamOverrides = std::vector<std::pair<std::string, std::string>>;

/// Applies `generate`'s options by flag name (map-size, time-steps, obstacles, seed, style, gap,
/// window, exact-time-goal) to `config`, with the CLI's ranges, checks ("--gap: only with --style
/// gate or corridor") and messages. Throws InputError "--name: not an option of generate (...)" for
/// another name.
void apply_synthetic_options(SyntheticConfig& config, const ParamOverrides& options);

/// default_params(info) with every override set. Throws InputError "--name: not a parameter of planner
/// 'x' (its parameters: ...)" for a name the planner lacks, or ParamSet::set's error for a bad value.
ParamSet planner_params(const PlannerInfo& info, const ParamOverrides& overrides);
/// Same, but overrides the planner lacks are skipped (bench with several planners).
ParamSet planner_params_lenient(const PlannerInfo& info, const ParamOverrides& overrides);

}  // namespace mortonplan
