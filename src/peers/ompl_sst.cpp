// OMPL's kinodynamic SST (ompl::control::SST, Debian's OMPL 1.5.2) as a peer planner ("ompl-sst")
// with the point-mass vehicle model (Constraints::point_mass; core/vehicle.hpp), set up the way an
// OMPL user would: a compound state space (x, y), (vx, vy), t, a RealVectorControlSpace(2) of
// accelerations, a StatePropagator that applies a control for whole time steps with the exact
// point-mass formulas and checks every step it takes with MotionValidator::pm_step_fault, the
// problem's goals as a GoalSampleableRegion under the point-mass goal test (pm_in_goal), and every
// Solved trajectory re-validated with validate_trajectory. Every choice: docs/ompl-peer.md, "ompl-sst".
// The spaces, propagator, validity checker and goal: detail/ompl_sst_spaces.hpp; here the planner.
//
// Units: positions in map units, t in time steps, velocities in map units per step, accelerations
// in map units per step^2.
//
// Thread safety: distinct planner instances may solve concurrently (every OMPL object is local to
// solve(); the re-seeding of OMPL's process-wide seed sequence and the construction of the objects
// that draw from it happen under one process-wide mutex).

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/config.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/util/Exception.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "detail/ompl_sst_spaces.hpp"
#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/core/params.hpp"
#include "mortonplan/core/vehicle.hpp"
#include "mortonplan/peers/detail/ompl_common.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/planning_space.hpp"
#include "mortonplan/planner/search_params.hpp"

namespace mortonplan::ompl_detail {
namespace {

using namespace sst;  // NOLINT: ompl-sst's own spaces and callbacks

constexpr const char* kName = "ompl-sst";

/// OMPL's PathLengthOptimizationObjective whose isSatisfied, which SST consults once per improving
/// solution, reports the solution (on_solution) and answers `stop` (true: the first solution is good
/// enough, false: keep improving).
class CountingPathLength final : public ob::PathLengthOptimizationObjective {
 public:
  CountingPathLength(const ob::SpaceInformationPtr& si, bool stop, std::function<void()> on_solution)
      : ob::PathLengthOptimizationObjective(si), stop_(stop), on_solution_(std::move(on_solution)) {}
  bool isSatisfied(ob::Cost /*c*/) const override {
    on_solution_();
    return stop_;
  }

 private:
  bool stop_;
  std::function<void()> on_solution_;
};

/// ompl::control::SST, unchanged, except that its own RNG (goal bias, control durations) is seeded
/// from the request and the tree size is readable.
class SeededSst final : public oc::SST {
 public:
  SeededSst(const oc::SpaceInformationPtr& si, std::uint32_t seed) : oc::SST(si) { rng_.setLocalSeed(seed); }
  std::size_t tree_size() const { return nn_ ? nn_->size() : 0; }
};

// ---- the planner ------------------------------------------------------------------------------

/// ompl-sst's own parameters (the limits are the common ones, CommonParams).
struct OmplSstParams : AnytimeParams {
  double goal_bias = 0.05;          ///< SST::setGoalBias (OMPL's default)
  double time_weight = 1.0;         ///< weight of t in the distance [map units per time step]
  double velocity_weight = 1.0;     ///< weight of (vx, vy) in the distance [time steps]
  double selection_radius = 0.2;    ///< SST::setSelectionRadius (OMPL's default), in the distance
  double pruning_radius = 0.1;      ///< SST::setPruningRadius (OMPL's default), in the distance
  unsigned max_control_steps = 10;  ///< the longest control duration [time steps] (OMPL's default when unset)

  static const ParamTable<OmplSstParams>& table() {
    using P = OmplSstParams;
    static const ParamTable<P> t = with_anytime_param(
        ParamTable<P>()
            .real("goal-bias", &P::goal_bias, 0.0, 1.0,
                  "probability of sampling the goal region instead of the whole space")
            .real("time-weight", &P::time_weight, 1e-6, 1e6,
                  "ompl-sst: weight of |dt| in the distance |dxy| + velocity-weight*|dv| + time-weight*|dt| [map "
                  "units per time step]")
            .real("velocity-weight", &P::velocity_weight, 0.0, 1e6,
                  "ompl-sst: weight of |dv| in the distance |dxy| + velocity-weight*|dv| + time-weight*|dt| [time "
                  "steps]")
            .real("selection-radius", &P::selection_radius, 0.0, 1e9,
                  "ompl-sst: SST's selection radius (the cheapest node within it is extended), in the distance")
            .real("pruning-radius", &P::pruning_radius, 0.0, 1e9,
                  "ompl-sst: SST's pruning radius (one witness per ball of it keeps its cheapest node), in the "
                  "distance")
            .integer("max-control-steps", &P::max_control_steps, 1, 1000000,
                     "ompl-sst: longest control duration: a control is applied for 1..this many time steps"));
    return t;
  }
};

/// One solve after the checks that need no OMPL object: builds SST's space information, problem
/// definition and planner, runs it, and turns its answer into the result. The OMPL objects are local
/// to plan(); the counters they write, and the run, outlive them.
class SstSolve {
 public:
  /// `start`: the start state; `speed_bound`: the velocity bound [map units per step].
  SstSolve(PeerRun& run, const PlanRequest& request, const OmplSstParams& params, const PmFull& start,
           double speed_bound)
      : run_(run), request_(request), params_(params), start_(start), speed_bound_(speed_bound) {}
  SstSolve(const SstSolve&) = delete;
  SstSolve& operator=(const SstSolve&) = delete;

  /// The run's result; OMPL's exceptions end it Failed ("OMPL error: ...").
  PlanResult plan();

 private:
  bool anytime() const { return params_.anytime_ms > 0.0; }
  /// The state and control spaces, the validity checker and the propagator, set up.
  std::shared_ptr<oc::SpaceInformation> make_space_information();
  /// The start, the goal, the objective (which counts the solutions) and the progress callback.
  std::shared_ptr<ob::ProblemDefinition> make_problem(const std::shared_ptr<oc::SpaceInformation>& si);
  /// SST, seeded from the request and set up on `pdef`, built under the seed-sequence mutex.
  std::shared_ptr<SeededSst> make_planner(const std::shared_ptr<oc::SpaceInformation>& si,
                                          const std::shared_ptr<ob::ProblemDefinition>& pdef) const;
  /// Runs `planner` until the first solution (unless anytime), the deadline or max-iterations, and
  /// ends the run with its answer.
  PlanResult run_planner(SeededSst& planner, ob::ProblemDefinition& pdef);
  /// The end of a run with an exact solution: the solution's controls re-applied one time step at a
  /// time, validated as a trajectory.
  PlanResult finish_solved(ob::ProblemDefinition& pdef);

  PeerRun& run_;
  const PlanRequest& request_;
  const OmplSstParams& params_;
  const PmFull start_;
  const double speed_bound_;  ///< [map units per step]
  Counters counters_;
  std::size_t controls_drawn_ = 0;  ///< SST's iterations (one control each)
  std::size_t solutions_ = 0;       ///< improving solutions reported to the objective
};

PlanResult SstSolve::plan() {
  try {
    const std::shared_ptr<oc::SpaceInformation> si = make_space_information();
    const std::shared_ptr<ob::ProblemDefinition> pdef = make_problem(si);
    const std::shared_ptr<SeededSst> planner = make_planner(si, pdef);
    return run_planner(*planner, *pdef);
  } catch (const ompl::Exception& e) {
    return run_.finish(PlanStatus::Failed, std::string("OMPL error: ") + e.what());
  }
}

std::shared_ptr<oc::SpaceInformation> SstSolve::make_space_information() {
  const PlanningSpace& space = run_.space;
  auto state_space = make_pm_state_space({.box = space.sampling_box(),
                                          .speed_bound = speed_bound_,
                                          .t0 = space.t0(),
                                          .t_max = space.t_max(),
                                          .start_heading = start_.heading,
                                          .velocity_weight = params_.velocity_weight,
                                          .time_weight = params_.time_weight,
                                          .sampler_seed = derive_seed32(request_.seed, SeedStream::Sampler)});
  auto control_space = make_pm_control_space(state_space, space.constraints().max_accel,
                                             derive_seed32(request_.seed, SeedStream::Control), controls_drawn_);
  auto si = std::make_shared<oc::SpaceInformation>(state_space, control_space);
  si->setStateValidityChecker(make_pm_state_checker(si.get(), space, counters_));
  si->setStatePropagator(make_pm_propagator(si.get(), space.validator(), space.t_max(), counters_));
  si->setPropagationStepSize(1.0);
  si->setMinMaxControlDuration(1, params_.max_control_steps);
  si->setup();
  return si;
}

std::shared_ptr<ob::ProblemDefinition> SstSolve::make_problem(const std::shared_ptr<oc::SpaceInformation>& si) {
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start_state(si->getStateSpace());
  write_pm(start_, StepVerdict::Unchecked, start_state.get());
  pdef->addStartState(start_state);
  const PmStateMap map{params_.time_weight};
  pdef->setGoal(
      make_pm_goal(si, run_.space, map, speed_bound_, derive_seed64(request_.seed, SeedStream::Goal), counters_));
  // OMPL's default objective for SST (path length in the state space's distance); SST asks it
  // whether each improving solution is good enough, which counts them and, unless anytime, stops SST
  // at the first.
  pdef->setOptimizationObjective(std::make_shared<CountingPathLength>(si, !anytime(), [this] {
    if (solutions_++ == 0) run_.stats.first_solution_ms = run_.elapsed_s() * 1000.0;
  }));
  // OMPL versions that report improving solutions (2.x; 1.5's SST does not) add them to
  // result.progress, with our cost (length in (x, y, t), the time weight) and length_xy.
  pdef->setIntermediateSolutionCallback(
      [this](const ob::Planner*, const std::vector<const ob::State*>& states, const ob::Cost) {
        Path p;
        p.reserve(states.size());
        for (const ob::State* st : states) p.push_back(read_pm(st).s);
        run_.result.progress.push_back({run_.elapsed_s() * 1000.0, length_xyt(p, params_.time_weight), length_xy(p)});
      });
  return pdef;
}

std::shared_ptr<SeededSst> SstSolve::make_planner(const std::shared_ptr<oc::SpaceInformation>& si,
                                                  const std::shared_ptr<ob::ProblemDefinition>& pdef) const {
  // Every ompl::RNG draws its seed from OMPL's process-wide sequence when constructed (here: SST's
  // own, re-seeded below, and GNAT's pivot selection, which changes no answer).
  const std::lock_guard<std::mutex> lock(ompl_seed_sequence_mutex());
  auto planner = std::make_shared<SeededSst>(si, derive_seed32(request_.seed, SeedStream::Rrt));
  planner->setGoalBias(params_.goal_bias);
  planner->setSelectionRadius(params_.selection_radius);
  planner->setPruningRadius(params_.pruning_radius);
  planner->setProblemDefinition(pdef);
  planner->setup();
  return planner;
}

PlanResult SstSolve::run_planner(SeededSst& planner, ob::ProblemDefinition& pdef) {
  const CommonParams& limits = run_.limits;
  const double deadline_s =
      anytime() ? std::min(limits.time_limit_s, params_.anytime_ms / 1000.0) : limits.time_limit_s;
  const bool anytime_deadline = anytime() && params_.anytime_ms / 1000.0 < limits.time_limit_s;
  // Stop at the first solution (the objective's threshold, unless anytime), at the deadline, or
  // after max-iterations SST iterations (its loop evaluates the condition once before each, and
  // draws one control in each).
  const std::size_t iteration_cap = static_cast<std::size_t>(limits.max_iterations);
  const std::size_t& controls_drawn = controls_drawn_;
  ob::PlannerTerminationCondition ptc([&controls_drawn, iteration_cap] { return controls_drawn >= iteration_cap; });
  ptc = ob::plannerOrTerminationCondition(
      ptc, ob::timedPlannerTerminationCondition(std::max(0.0, deadline_s - run_.elapsed_s())));
  const ob::PlannerStatus status = planner.solve(ptc);

  run_.result.iterations = controls_drawn_;
  run_.result.tree_nodes = planner.tree_size();
  copy_counters(counters_, run_.stats);
  if (anytime() || solutions_ > 0) run_.stats.solutions = solutions_;

  if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef.hasExactSolution()) {
    const std::string time_limit = anytime_deadline
                                       ? " within anytime " + std::to_string(params_.anytime_ms) + " ms"
                                       : " within time-limit " + std::to_string(limits.time_limit_s) + " s";
    return run_.finish_unsolved(status, controls_drawn_ >= iteration_cap, time_limit, "");
  }
  return finish_solved(pdef);
}

PlanResult SstSolve::finish_solved(ob::ProblemDefinition& pdef) {
  // The solution's controls re-applied one time step at a time (OMPL's PathControl::interpolate,
  // through the propagator): a state at every time step.
  auto& solution = *pdef.getSolutionPath()->as<oc::PathControl>();
  solution.interpolate();
  Path path;
  std::vector<Vec2> velocity;
  path.reserve(solution.getStateCount());
  velocity.reserve(solution.getStateCount());
  for (std::size_t i = 0; i < solution.getStateCount(); ++i) {
    const PmFull x = read_pm(solution.getState(static_cast<unsigned>(i)));
    path.push_back(x.s);
    velocity.push_back(x.v);
  }
  if (!path.empty()) run_.stats.arrival_t = path.back().t;
  return run_.finish_with_trajectory(std::move(path), std::move(velocity));
}

class OmplSstPlanner final : public Planner {
 public:
  PlanResult solve(const PlanRequest& request) override;
};

PlanResult OmplSstPlanner::solve(const PlanRequest& request) {
  if (!request.constraints.point_mass)
    throw InputError("--vehicle: planner 'ompl-sst' plans with the point-mass model only; give --vehicle pm");
  // Throws InputError on a bad problem index / no goal, TimeLimitReached when set-up outlasts the limit.
  PeerRun run(request);
  const PlanningSpace& space = run.space;
  const PlanningProblem& problem = space.problem();
  const Constraints& c = space.constraints();
  const OmplSstParams params = OmplSstParams::table().read(request.params);

  const Vec2 v0 = initial_velocity_vector(problem, space.scenario().dt);
  if (auto settled = run.settle_before_planning_pm(v0)) return std::move(*settled);
  // The start's heading: its velocity's, else the initial orientation (validate_trajectory's).
  const PmFull start{problem.initial, v0, pm_heading(v0, problem.initial_orientation.value_or(0.0))};
  if (!(c.max_accel > 0.0)) return run.finish(PlanStatus::Failed, "max accel is 0: the vehicle cannot accelerate");
  // |v| never exceeds max_speed, nor (without one) what max_accel reaches by t_max.
  const double speed_bound = c.max_speed > 0.0 ? c.max_speed : norm(v0) + c.max_accel * (space.t_max() - space.t0());
  SstSolve sst(run, request, params, start, speed_bound);
  return sst.plan();
}

std::unique_ptr<Planner> make_ompl_sst() { return std::make_unique<OmplSstPlanner>(); }

}  // namespace

PlannerInfo ompl_sst_info() {
  const std::string version = std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION);
  return {kName,
          "OMPL " + version +
              " SST (kinodynamic, point-mass model only: random accelerations for 1..max-control-steps time steps, "
              "every step checked exactly); anytime (--anytime MS)",
          OmplSstParams::table().specs(), &make_ompl_sst,
          PlannerCapabilities{.anytime = true, .point_mass = true, .disc = false}};
}

}  // namespace mortonplan::ompl_detail
