#pragma once
// The variants of `mortonplan profile` (docs/cli.md, `--variant`): a planner with parameters under
// a label, and the parameters each variant's run gets. Pure functions, thread-safe.

#include <string>
#include <string_view>
#include <vector>

#include "mortonplan/service/run_config.hpp"

namespace mortonplan {

/// One column of the evaluation: a planner and its parameters under a label.
struct ProfileVariant {
  std::string label;
  std::string planner;
  ParamOverrides params;  ///< on top of the request's common parameters
  /// What-if analysis: functions (callgrind patterns on demangled names, e.g.
  /// "mortonplan::KdTreeIndex::nearest_before*") whose instructions are not counted, as if they
  /// were free. They must not call one another (each entry toggles counting).
  std::vector<std::string> free_functions;
};

/// "[LABEL=]PLANNER[:KEY=VALUE[,KEY=VALUE...]]", each part trimmed of spaces and tabs; LABEL
/// defaults to the whole text. Throws InputError "--variant: ..." on an empty part or an unknown
/// planner.
ProfileVariant parse_variant(std::string_view spec);

/// rrt (the baseline), sw-linear (the paper's software store), sw-hashed, hw-cam.
std::vector<ProfileVariant> default_variants();

/// The parameters a variant's run gets: the common ones its planner has, except those the variant
/// sets itself (to a non-empty value), in the common order; then the variant's own, in its order.
/// Throws InputError for an unknown planner.
ParamOverrides run_params(const ProfileVariant& v, const ParamOverrides& common);

}  // namespace mortonplan
