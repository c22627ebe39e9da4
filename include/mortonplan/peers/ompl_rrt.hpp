#pragma once
// OMPL's RRT as a peer planner for side-by-side comparison (`--planner ompl-rrt`), and OMPL's ST-RRT*
// (`--planner ompl-strrt`) when OMPL has it (>= 1.6, MORTONPLAN_HAVE_OMPL_STRRT), and OMPL's kinodynamic
// SST with the point-mass model (`--planner ompl-sst --vehicle pm`, MORTONPLAN_HAVE_OMPL_SST;
// docs/ompl-peer.md).
// Available only when the project was built with OMPL (MORTONPLAN_HAVE_OMPL).

namespace mortonplan {

/// Adds "ompl-rrt" (and "ompl-strrt", "ompl-sst" where built) to planner_table(). Call once at
/// program start; idempotent.
void register_ompl_planners();

}  // namespace mortonplan
