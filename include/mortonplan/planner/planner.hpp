#pragma once
// Planner interface, request/result structs, and the name -> factory table.

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mortonplan/collision/collision_backend.hpp"
#include "mortonplan/core/constraints.hpp"
#include "mortonplan/core/deadline.hpp"
#include "mortonplan/core/params.hpp"
#include "mortonplan/core/scenario.hpp"
#include "mortonplan/planner/planner_stats.hpp"

namespace mortonplan {

class StoreTrace;       // mortonplan/memo/store_trace.hpp
class MotionValidator;  // mortonplan/collision/motion_validator.hpp

struct PlanRequest {
  const Scenario* scenario = nullptr;  ///< must outlive solve()
  std::size_t problem_index = 0;
  Constraints constraints;
  std::uint64_t seed = 1;
  /// Planner parameters (step, goal-bias, max-iterations, time-limit, ...), see planner_table().
  ParamSet params;
  /// An observer: when set, the run's CAM appends every Morton instruction it executes, with its
  /// answer, to this trace (CamStore::set_trace; the trace's config becomes the CAM's). Only rrt-morton
  /// with store=cam records; run_planner rejects a trace for any other planner or store. Records are
  /// appended: an empty trace gives one that replays from a fresh CamStore. Must outlive solve().
  StoreTrace* store_trace = nullptr;
  /// A validator to reuse, built for *scenario with these constraints and the backend of the
  /// `collision` parameter (bvh when absent): runs on one scenario then skip its set-up (the collision
  /// world, the drivable area, the lane rules and stop lines), which is not in their time_ms. A
  /// validator for another Scenario object, other constraints or another backend is refused
  /// (InputError). nullptr: the run builds its own. Its checks are const: concurrent runs may share
  /// one. Must outlive solve().
  const MotionValidator* validator = nullptr;
  /// The run's deadline, started by the caller before the call: run_planner starts it from
  /// `time-limit` at its entry, so that the limit bounds the whole call (set-up, search, final
  /// validation, refinement). nullopt: solve() starts its own from `time-limit`.
  std::optional<Deadline> deadline;
};

enum class PlanStatus { Solved, Failed };

/// One point of an anytime planner's progress: the best solution so far.
struct CostPoint {
  double time_ms = 0.0;    ///< since solve() started [ms]
  double cost = 0.0;       ///< length in the (x, y, w*t) metric [map units]
  double length_xy = 0.0;  ///< [map units]
  bool operator==(const CostPoint&) const = default;
};

struct PlanResult {
  PlanStatus status = PlanStatus::Failed;
  Path path;
  double time_ms = 0.0;  ///< wall time of solve(), including the final validation
  std::size_t iterations = 0;
  std::size_t tree_nodes = 0;
  /// Planner counters, typed, by group (PlannerStats::to_json gives the documented names).
  PlannerStats stats;
  std::string message;  ///< why it failed, or empty
  /// With the point-mass model (Constraints::point_mass): the velocity at each state of `path` [map
  /// units per time step] (the path then holds a state at every time step); empty otherwise.
  std::vector<Vec2> velocity;
  /// Anytime planners: the first solution and every later improvement, in time order; empty for the
  /// others.
  std::vector<CostPoint> progress;
};

class Planner {
 public:
  virtual ~Planner() = default;
  /// Plans; deterministic for (request, seed) apart from the deadline. Returned paths in
  /// Solved results have passed validate_path().
  virtual PlanResult solve(const PlanRequest& request) = 0;
};

/// The parameters every planner has (common_planner_params()).
struct CommonParams {
  double time_limit_s = 10.0;         ///< wall-clock limit per planning run [s]
  long long max_iterations = 200000;  ///< samples drawn at most
  bool refine = false;                ///< shortcut the solved path (run_planner)
  /// Broad phase of the planner's collision checks (PlanningSpace) and of refine's; the answers are
  /// the same with each, the cost is not. Validation (`validate`, bench) always uses the default.
  CollisionBackend collision = CollisionBackend::Bvh;

  static const ParamTable<CommonParams>& table();
  static CommonParams from(const ParamSet& params) { return table().read(params); }
  /// The `collision` parameter of `params`; the default (bvh) when the set has none.
  static CollisionBackend collision_of(const ParamSet& params);
};

/// What a planner supports, declared with it in the planner table, so that callers (run_planner's
/// checks, the CLI, bench, stress) ask for a capability instead of a name.
struct PlannerCapabilities {
  bool store = false;        ///< takes a Morton store: the `store` parameter (none, linear, hashed, cam)
  bool store_trace = false;  ///< records a store trace (PlanRequest::store_trace) when its store is the CAM
  bool anytime = false;      ///< keeps improving its path after the first solution: the `anytime` parameter [ms]
  bool refine = true;        ///< run_planner shortcuts its solved paths with `refine` (every planner here)
  /// plans with the point-mass vehicle model (Constraints::point_mass); run_planner refuses the model
  /// for a planner without it
  bool point_mass = false;
  /// plans the disc without vehicle dynamics (every planner but the kinodynamic peer ompl-sst)
  bool disc = true;
};

struct PlannerInfo {
  std::string name;
  std::string description;
  std::vector<ParamSpec> params;
  std::unique_ptr<Planner> (*make)();
  PlannerCapabilities capabilities{};
};

/// The explicit table of planners: the built-in ones (rrt, ...) followed by registered peers.
/// Not thread-safe against concurrent register_planner(); register before planning starts.
const std::vector<PlannerInfo>& planner_table();
/// Adds a planner built outside the core (e.g. ompl-rrt from the OMPL peer library, see
/// mortonplan/peers/ompl_rrt.hpp). Throws InputError when the name is already taken.
void register_planner(PlannerInfo info);
/// The planner called `name`. Throws InputError "unknown planner 'x' (known: a, b, ...)", prefixed
/// with "<flag>: " when `flag` (the caller's option, e.g. "--planner") is not empty.
const PlannerInfo& find_planner(std::string_view name, std::string_view flag = "");
/// Parameters shared by every planner: CommonParams::table().specs().
const std::vector<ParamSpec>& common_planner_params();
/// Makes the planner, solves, and applies the common post-processing: with `refine` on, the solved
/// path is shortcut (refine_path, exact: the result stays valid); the unrefined lengths go into
/// stats (length_xy_unrefined, length_xyt_unrefined) and the refinement time into time_ms and
/// stats.refine_ms. Its time_ms covers the whole call [ms]: making the planner, solve(), the
/// planner's teardown (freeing its trees and collision world after solve() stopped its own clock)
/// and the refinement. Every caller (CLI, bench) plans through this. The time limit covers the planner's
/// set-up and the refinement too: a TimeLimitReached from set-up becomes a Failed result "time limit
/// reached" (a planner's solve() called directly lets it through), and refinement stops with the
/// path it has once the limit passed (docs/planners.md, "Time limits"). With request.store_trace set,
/// throws InputError "--trace-store: only --planner rrt-morton with --store cam records a store trace"
/// before planning unless the planner can record one (PlannerCapabilities::store_trace) and
/// params.store is cam.
PlanResult run_planner(const PlannerInfo& info, const PlanRequest& request);
/// A ParamSet with common params plus the planner's own, all at their defaults.
ParamSet default_params(const PlannerInfo& info);

}  // namespace mortonplan
