#pragma once
// OMPL 1.5's RRT as a peer planner for side-by-side comparison (`--planner ompl-rrt`).
// Available only when the project was built with OMPL (MORTONPLAN_HAVE_OMPL).

namespace mortonplan {

/// Adds "ompl-rrt" to planner_table(). Call once at program start.
void register_ompl_planners();

}  // namespace mortonplan
