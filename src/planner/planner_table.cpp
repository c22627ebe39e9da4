#include <algorithm>
#include <chrono>
#include <string>
#include <utility>

#include "mortonplan/core/error.hpp"
#include "mortonplan/nn/kd_tree_index.hpp"
#include "mortonplan/nn/linear_index.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/planning_space.hpp"
#include "mortonplan/planner/refine.hpp"
#include "mortonplan/planner/rrt.hpp"
#include "mortonplan/planner/rrt_morton.hpp"
#include "mortonplan/planner/rrt_star.hpp"
#include "mortonplan/planner/search_params.hpp"
#include "mortonplan/planner/st_connect.hpp"
#include "mortonplan/planner/st_rrt_star.hpp"

namespace mortonplan {
namespace {

std::vector<PlannerInfo>& table() {
  static std::vector<PlannerInfo> planners = {
      {"rrt",
       "baseline space-time RRT, exact kd-tree nearest neighbour, exact collision checks",
       RrtParams::table().specs(),
       []() -> std::unique_ptr<Planner> { return std::make_unique<RrtPlanner<KdTreeIndex>>(); },
       {.point_mass = true}},
      {"rrt-linear",
       "baseline RRT with a linear-scan nearest neighbour (oracle for testing)",
       RrtParams::table().specs(),
       []() -> std::unique_ptr<Planner> { return std::make_unique<RrtPlanner<LinearIndex>>(); },
       {.point_mass = true}},
      {"rrt-morton",
       "RRT over a Morton store (Luo & Suh, Algorithm 1): software (linear, hashed) or the modelled hardware "
       "CAM; skipped checks verified exactly before a path is returned",
       rrt_morton_params(),
       []() -> std::unique_ptr<Planner> { return std::make_unique<RrtMortonPlanner>(); },
       {.store = true, .store_trace = true, .point_mass = true}},
      {"st-connect",
       "bidirectional space-time RRT-Connect: a forward tree from the start, a backward tree from sampled goal "
       "states, greedy connection; any nearest index and Morton store (store=none: no memo)",
       st_connect_params(),
       []() -> std::unique_ptr<Planner> { return std::make_unique<StConnectPlanner>(); },
       {.store = true, .point_mass = true}},
      {"rrt-star",
       "space-time RRT*: cheapest parent and rewiring within a shrinking radius; anytime (--anytime MS keeps "
       "improving the path)",
       rrt_star_params(),
       []() -> std::unique_ptr<Planner> { return std::make_unique<RrtStarPlanner>(); },
       {.store = true, .anytime = true}},
      {"st-rrt-star",
       "our ST-RRT*: st-connect's two trees with cheapest-parent insertion and rewiring in both, conditional "
       "sampling; anytime (--anytime MS)",
       rrt_star_params(),
       []() -> std::unique_ptr<Planner> { return std::make_unique<StRrtStarPlanner>(); },
       {.store = true, .anytime = true, .point_mass = true}},
  };
  return planners;
}

std::string point_mass_planner_names() {
  std::string out;
  for (const PlannerInfo& p : table())
    if (p.capabilities.point_mass) out += (out.empty() ? "" : ", ") + p.name;
  return out;
}

/// run_planner's refinement, timed into the result: a path by refine_path, a point-mass trajectory
/// by refine_trajectory, with the request's validator (lent, else one built here under the deadline).
PlanResult refine_result(PlanResult result, const PlanRequest& request, const Deadline& deadline) {
  const auto start = std::chrono::steady_clock::now();
  RefineOptions options;
  options.seed = request.seed;
  options.time_weight = time_weight_of(request.params);
  options.deadline = deadline;
  options.keep_arrival = request.constraints.goal_velocity || request.constraints.goal_orientation;
  RefineStats rs;
  const auto refine = [&](const MotionValidator& validator) {
    if (!request.constraints.point_mass) {
      result.path = refine_path(validator, result.path, options, &rs);
      return;
    }
    const PlanningProblem& problem = request.scenario->problems.at(request.problem_index);
    refine_trajectory(validator, result.path, result.velocity, problem.initial_orientation.value_or(0.0), options, &rs);
  };
  try {
    if (request.validator) {
      refine(lent_validator(request));
    } else {
      refine(MotionValidator(*request.scenario, request.constraints, CommonParams::collision_of(request.params),
                             deadline));
    }
  } catch (const TimeLimitReached&) {
    // The refinement's validator was not built in time: the planner's path (it passed validation).
    rs.stopped_at_deadline = true;
    rs.length_xy_before = length_xy(result.path);
    rs.length_xyt_before = length_xyt(result.path, options.time_weight);
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  result.time_ms += ms;
  result.stats.refine =
      RefineRunStats{ms, rs.checks, rs.length_xy_before, rs.length_xyt_before, rs.stopped_at_deadline};
  return result;
}

}  // namespace

const std::vector<PlannerInfo>& planner_table() { return table(); }

void register_planner(PlannerInfo info) {
  auto& t = table();
  if (std::any_of(t.begin(), t.end(), [&](const PlannerInfo& p) { return p.name == info.name; }))
    throw InputError("planner '" + info.name + "' is already registered");
  t.push_back(std::move(info));
}

const PlannerInfo& find_planner(std::string_view name, std::string_view flag) {
  for (const PlannerInfo& p : table())
    if (p.name == name) return p;
  std::string known;
  for (const PlannerInfo& p : table()) known += (known.empty() ? "" : ", ") + p.name;
  const std::string prefix = flag.empty() ? std::string() : std::string(flag) + ": ";
  throw InputError(prefix + "unknown planner '" + std::string(name) + "' (known: " + known + ")");
}

const ParamTable<CommonParams>& CommonParams::table() {
  static const ParamTable<CommonParams> t =
      ParamTable<CommonParams>()
          .real("time-limit", &CommonParams::time_limit_s, 1e-3, 86400.0, "wall-clock limit per planning run [s]")
          .integer("max-iterations", &CommonParams::max_iterations, 1, 1'000'000'000'000LL, "maximum number of samples")
          .boolean("refine", &CommonParams::refine, "shortcut the solved path (docs/refine.md); any planner")
          .choice("collision", &CommonParams::collision, kCollisionBackendChoices,
                  "collision broad phase: bvh (ours), fcl (FCL's dynamic AABB tree) or brute (none); same answers "
                  "(docs/collision.md)");
  return t;
}

CollisionBackend CommonParams::collision_of(const ParamSet& params) {
  if (!params.has("collision")) return CommonParams{}.collision;
  return parse_choice(kCollisionBackendChoices, params.text("collision"), "--collision");
}

const std::vector<ParamSpec>& common_planner_params() {
  static const std::vector<ParamSpec> specs = CommonParams::table().specs();
  return specs;
}

namespace {

/// A failed run under traffic rules says so: a user then knows what to relax.
PlanResult& name_the_rules(PlanResult& r, const Constraints& c) {
  if (r.status == PlanStatus::Failed) {
    const std::string rules = traffic_rules_text(c);
    if (!rules.empty())
      r.message += " (under the traffic rules: " + rules + "; --ignore-traffic-rules plans without them)";
  }
  return r;
}

}  // namespace

PlanResult run_planner(const PlannerInfo& info, const PlanRequest& request) {
  if (request.constraints.point_mass && !info.capabilities.point_mass)
    throw InputError("--vehicle: planner '" + info.name + "' plans without vehicle dynamics (the point-mass model: " +
                     point_mass_planner_names() + "); give --vehicle none");
  if (request.store_trace != nullptr) {
    const bool cam =
        info.capabilities.store_trace && request.params.has("store") && request.params.text("store") == "cam";
    if (!cam) throw InputError("--trace-store: only --planner rrt-morton with --store cam records a store trace");
  }
  // The run's deadline, started here and handed to the planner, so that `time-limit` bounds the whole
  // call: the planner's set-up, search and final validation, the refinement, and the teardown.
  const Deadline deadline =
      request.deadline ? *request.deadline : Deadline::from_now(CommonParams::from(request.params).time_limit_s);
  PlanRequest timed;
  const PlanRequest* req = &request;
  if (!request.deadline) {
    timed = request;
    timed.deadline = deadline;
    req = &timed;
  }
  PlanResult result;
  try {
    result = info.make()->solve(*req);
    // time_ms covers the whole call as its caller waits for it: the planner's teardown too (its
    // trees, stores and collision world are freed after it stopped its own clock). A planner that
    // reports more than that (a test's fake) keeps its figure.
    result.time_ms = std::max(result.time_ms, deadline.elapsed_ms());
  } catch (const TimeLimitReached&) {
    result = PlanResult{};
    result.status = PlanStatus::Failed;
    result.message = "time limit reached";
    result.time_ms = deadline.elapsed_ms();
    return name_the_rules(result, request.constraints);
  }
  if (result.status != PlanStatus::Solved) return name_the_rules(result, request.constraints);
  if (!info.capabilities.refine || !CommonParams::from(request.params).refine) return result;
  return refine_result(std::move(result), request, deadline);
}

ParamSet default_params(const PlannerInfo& info) {
  ParamSet set(common_planner_params());
  set.merge(info.params);
  return set;
}

}  // namespace mortonplan
