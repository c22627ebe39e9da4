#pragma once
// Planner statistics as typed fields, one group per concern; a planner fills the groups that apply
// to it and leaves the others empty. to_json() writes every field of the present groups under the
// names documented in docs/cli.md ("stats" of the result JSON); a non-finite number is written as
// null. Value types.

#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <optional>

#include "mortonplan/memo/cam_store.hpp"
#include "mortonplan/memo/memo_store.hpp"

namespace mortonplan {

/// The tree search of the RRT loop (rrt, rrt-linear, rrt-morton).
struct SearchStats {
  std::uint64_t nn_queries = 0;         ///< nearest-neighbour answers: kd_queries + memo hits
  std::uint64_t kd_queries = 0;         ///< exact nearest-neighbour searches
  std::uint64_t motion_checks = 0;      ///< exact motion checks (full, or the collision part of a deferred one)
  std::uint64_t kinematic_rejects = 0;  ///< motions rejected by the static rules (time, speed, bounds, road)
  std::uint64_t collision_rejects = 0;  ///< motions rejected by a collision
  std::uint64_t goal_attempts = 0;      ///< direct connections to the goal tried
};

/// The memo of Algorithm 1 (rrt-morton): what it answered, the deferred checks, the repairs and the
/// store's own counters.
struct MemoSearchStats {
  std::uint64_t memo_nn_hits = 0;          ///< nearest-neighbour answers from the store
  std::uint64_t collision_memo_hits = 0;   ///< exact collision checks skipped (NO_COLLISION cells)
  std::uint64_t final_checks = 0;          ///< deferred collision checks run
  std::uint64_t final_check_failures = 0;  ///< deferred checks that failed: one subtree removal each
  std::uint64_t removed_nodes = 0;         ///< nodes removed with their subtrees
  MemoStats store;                         ///< the store's counters (memo_nn_lookups, store_updates, ...)
  int mask_bits = 0;                       ///< k of the node cells
  double cell_size_xy = 0.0;               ///< node cell edge [map units]
};

/// The modelled hardware store (rrt-morton --store cam).
struct CamStats {
  CamCounts counts;           ///< instructions executed, per kind
  std::uint64_t latency = 0;  ///< cycles charged per instruction
  std::uint64_t cycles = 0;   ///< counts.total() * latency
};

/// The common post-processing of run_planner with refine on.
struct RefineRunStats {
  double ms = 0.0;                    ///< wall time of the refinement [ms]
  std::uint64_t checks = 0;           ///< motion checks it made
  double length_xy_unrefined = 0.0;   ///< [map units]
  double length_xyt_unrefined = 0.0;  ///< with the run's time weight
  bool stopped_at_deadline = false;   ///< time-limit passed during refinement: the path is refined less, or not at all
};

/// An anytime planner (rrt-star): its first solution and how far it improved on it.
struct AnytimeStats {
  double first_solution_ms = 0.0;  ///< wall time to the first solution [ms]
  double first_cost = 0.0;         ///< its cost: length in the (x, y, w*t) metric [map units]
  double first_length_xy = 0.0;    ///< [map units]
  std::uint64_t improvements = 0;  ///< later solutions better than the best before them
  std::uint64_t rewires = 0;       ///< nodes given a cheaper parent
};

/// The OMPL peer planners (docs/ompl-peer.md).
struct OmplStats {
  std::uint64_t global_seed = 0;                  ///< ompl::RNG's process-wide seed in effect
  bool global_seed_preempted = false;             ///< OMPL was seeded by someone else first
  bool invalid_path = false;                      ///< OMPL returned a path that is invalid under the exact semantics
  std::optional<std::uint64_t> invalid_waypoint;  ///< the first bad waypoint of such a path
  std::optional<std::uint64_t> invalid_path_waypoints;  ///< its length [waypoints]
  std::optional<double> resolution;                     ///< longest valid segment [OMPL state-space units]
  std::optional<double> segment_fraction;               ///< of the maximum extent
  std::uint64_t validity_checks = 0;
  std::uint64_t motion_checks = 0;
  std::uint64_t motions_rejected_time = 0;
  std::uint64_t motions_rejected_speed = 0;
  std::uint64_t motions_rejected_rules = 0;  ///< the lanes' direction or speed limits, a red light
  std::uint64_t motions_rejected_state = 0;
  std::uint64_t goal_samples = 0;
  // ST-RRT* (ompl-strrt) only:
  std::optional<std::uint64_t> solutions;             ///< improving solutions OMPL found (its cost: arrival time)
  std::optional<double> first_solution_ms;            ///< wall time from solve() start to the first one [ms]
  std::optional<double> first_arrival_t;              ///< the first one's arrival time [time steps]
  std::optional<double> arrival_t;                    ///< the reported one's arrival time (final cost) [time steps]
  std::optional<std::uint64_t> goal_time_rejections;  ///< connections to a goal outside its time interval
};

struct PlannerStats {
  std::optional<SearchStats> search;
  std::optional<MemoSearchStats> memo;
  std::optional<CamStats> cam;
  std::optional<RefineRunStats> refine;
  std::optional<OmplStats> ompl;
  std::optional<AnytimeStats> anytime;

  /// Every field of the present groups by its documented name (an object; empty when none).
  nlohmann::json to_json() const;
};

}  // namespace mortonplan
