#include "mortonplan/planner/planner_stats.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

namespace mortonplan {
namespace {

void put(nlohmann::json& j, const char* name, double v) {
  if (std::isfinite(v)) {
    j[name] = v;
  } else {
    j[name] = nullptr;
  }
}

void put(nlohmann::json& j, const char* name, std::uint64_t v) { j[name] = v; }

}  // namespace

nlohmann::json PlannerStats::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  if (search) {
    const SearchStats& s = *search;
    put(j, "nn_queries", s.nn_queries);
    put(j, "kd_queries", s.kd_queries);
    put(j, "motion_checks", s.motion_checks);
    put(j, "kinematic_rejects", s.kinematic_rejects);
    put(j, "collision_rejects", s.collision_rejects);
    put(j, "goal_attempts", s.goal_attempts);
  }
  if (memo) {
    const MemoSearchStats& m = *memo;
    put(j, "memo_nn_hits", m.memo_nn_hits);
    put(j, "collision_memo_hits", m.collision_memo_hits);
    put(j, "final_checks", m.final_checks);
    put(j, "final_check_failures", m.final_check_failures);
    put(j, "removed_nodes", m.removed_nodes);
    put(j, "memo_nn_lookups", m.store.nn_lookups);
    put(j, "memo_col_lookups", m.store.col_lookups);
    put(j, "memo_col_hits", m.store.col_hits);
    put(j, "store_updates", m.store.updates);
    put(j, "store_evictions", m.store.evictions);
    put(j, "store_invalidations", m.store.invalidations);
    put(j, "store_occupancy", std::uint64_t(m.store.occupancy));
    put(j, "store_capacity", std::uint64_t(m.store.capacity));
    j["mask_bits"] = m.mask_bits;
    put(j, "cell_size_xy", m.cell_size_xy);
  }
  if (cam) {
    const CamStats& c = *cam;
    put(j, "cam_cycles", c.cycles);
    put(j, "cam_latency", c.latency);
    put(j, "cam_instructions", c.counts.total());
    put(j, "cam_update", c.counts.update);
    put(j, "cam_col", c.counts.col);
    put(j, "cam_nn", c.counts.nn);
    put(j, "cam_line", c.counts.line);
    put(j, "cam_inval", c.counts.inval);
  }
  if (refine) {
    const RefineRunStats& r = *refine;
    put(j, "refine_ms", r.ms);
    put(j, "refine_checks", r.checks);
    put(j, "length_xy_unrefined", r.length_xy_unrefined);
    put(j, "length_xyt_unrefined", r.length_xyt_unrefined);
    if (r.stopped_at_deadline) put(j, "refine_stopped_at_deadline", std::uint64_t{1});
  }
  if (anytime) {
    const AnytimeStats& a = *anytime;
    put(j, "first_solution_ms", a.first_solution_ms);
    put(j, "first_cost", a.first_cost);
    put(j, "first_length_xy", a.first_length_xy);
    put(j, "improvements", a.improvements);
    put(j, "rewires", a.rewires);
  }
  if (ompl) {
    const OmplStats& o = *ompl;
    // The two flags are written as 0 / 1, as docs/ompl-peer.md documents them.
    put(j, "ompl_global_seed", o.global_seed);
    put(j, "ompl_global_seed_preempted", std::uint64_t(o.global_seed_preempted));
    put(j, "ompl_invalid_path", std::uint64_t(o.invalid_path));
    if (o.invalid_waypoint) put(j, "ompl_invalid_waypoint", *o.invalid_waypoint);
    if (o.invalid_path_waypoints) put(j, "ompl_invalid_path_waypoints", *o.invalid_path_waypoints);
    if (o.resolution) put(j, "resolution", *o.resolution);
    if (o.segment_fraction) put(j, "segment_fraction", *o.segment_fraction);
    put(j, "validity_checks", o.validity_checks);
    put(j, "motion_checks", o.motion_checks);
    put(j, "motions_rejected_time", o.motions_rejected_time);
    put(j, "motions_rejected_speed", o.motions_rejected_speed);
    put(j, "motions_rejected_rules", o.motions_rejected_rules);
    put(j, "motions_rejected_state", o.motions_rejected_state);
    put(j, "goal_samples", o.goal_samples);
    if (o.solutions) put(j, "ompl_solutions", *o.solutions);
    if (o.first_solution_ms) put(j, "ompl_first_solution_ms", *o.first_solution_ms);
    if (o.first_arrival_t) put(j, "ompl_first_arrival_t", *o.first_arrival_t);
    if (o.arrival_t) put(j, "ompl_arrival_t", *o.arrival_t);
    if (o.goal_time_rejections) put(j, "ompl_goal_time_rejections", *o.goal_time_rejections);
  }
  return j;
}

}  // namespace mortonplan
