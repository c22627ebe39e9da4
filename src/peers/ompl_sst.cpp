// OMPL's kinodynamic SST (ompl::control::SST, Debian's OMPL 1.5.2) as a peer planner ("ompl-sst")
// with the point-mass vehicle model (Constraints::point_mass; core/vehicle.hpp), set up the way an
// OMPL user would: a compound state space (x, y), (vx, vy), t, a RealVectorControlSpace(2) of
// accelerations, a StatePropagator that applies a control for whole time steps with the exact
// point-mass formulas and checks every step it takes with MotionValidator::pm_step_fault, the
// problem's goals as a GoalSampleableRegion under the point-mass goal test (pm_in_goal), and every
// Solved trajectory re-validated with validate_trajectory. Every choice: docs/ompl-peer.md, "ompl-sst".
//
// Units: positions in map units, t in time steps, velocities in map units per step, accelerations
// in map units per step^2.
//
// Thread safety: distinct planner instances may solve concurrently (every OMPL object is local to
// solve(); the re-seeding of OMPL's process-wide seed sequence and the construction of the objects
// that draw from it happen under one process-wide mutex).

#include <ompl/base/Goal.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/StateSpace.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/config.h>
#include <ompl/control/ControlSampler.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/StatePropagator.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/util/Exception.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "mortonplan/collision/motion_validator.hpp"
#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/core/params.hpp"
#include "mortonplan/core/vehicle.hpp"
#include "mortonplan/peers/detail/ompl_common.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/planning_space.hpp"
#include "mortonplan/planner/pm_steering.hpp"
#include "mortonplan/planner/search_params.hpp"

namespace mortonplan::ompl_detail {
namespace {

namespace oc = ompl::control;

constexpr const char* kName = "ompl-sst";

// ---- state layout -----------------------------------------------------------------------------

/// The components of the compound state, in order, with their weights in OMPL's distance (the
/// weighted sum of the components' Euclidean distances).
enum Component : unsigned {
  kPosition = 0,  ///< (x, y) [map units], weight 1, bounds: the sampling box
  kVelocity = 1,  ///< (vx, vy) [map units per step], weight velocity-weight, bounds: +-the speed bound
  kTime = 2,      ///< t [time steps], weight time-weight, bounds [t0, t_max]
  kHeading = 3,   ///< the heading the vehicle last moved in [rad] (rest_heading of pm_step_fault), weight 0
  kVerdict = 4,   ///< the propagator's verdict on the step into the state (StepVerdict), weight 0
};

/// What the propagator found about the step that produced a state. States it did not produce (the
/// start, samples) are Unchecked; StateChecker checks those at the state.
enum class StepVerdict : int { Unchecked = 0, Passed = 1, Failed = 2 };

double* component(ob::State* s, unsigned i) {
  return s->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(i)->values;
}
const double* component(const ob::State* s, unsigned i) {
  return s->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(i)->values;
}

/// A point-mass state with what the step check needs: position and time, velocity, rest heading.
struct PmFull {
  StateXYT s;
  Vec2 v;
  double heading = 0.0;  ///< [rad]
};

PmFull read_pm(const ob::State* st) {
  const double* p = component(st, kPosition);
  const double* v = component(st, kVelocity);
  return {{p[0], p[1], component(st, kTime)[0]}, {v[0], v[1]}, component(st, kHeading)[0]};
}

StepVerdict verdict_of(const ob::State* st) {
  return static_cast<StepVerdict>(std::lround(component(st, kVerdict)[0]));
}

void write_pm(const PmFull& x, StepVerdict verdict, ob::State* st) {
  double* p = component(st, kPosition);
  p[0] = x.s.x;
  p[1] = x.s.y;
  double* v = component(st, kVelocity);
  v[0] = x.v.x;
  v[1] = x.v.y;
  component(st, kTime)[0] = x.s.t;
  component(st, kHeading)[0] = x.heading;
  component(st, kVerdict)[0] = static_cast<double>(verdict);
}

/// The state map of GoalXYT (ompl_common.hpp): (x, y, t) of a state; write() sets position and time
/// only (the goal sampler sets the rest).
struct PmStateMap {
  double w;  ///< the time weight [map units per time step]
  StateXYT to_xyt(const ob::State* s) const { return read_pm(s).s; }
  void write(const StateXYT& p, ob::State* s) const {
    double* xy = component(s, kPosition);
    xy[0] = p.x;
    xy[1] = p.y;
    component(s, kTime)[0] = p.t;
  }
  double time_scale() const { return w; }
};

/// A velocity uniform in the disc |v| <= r [map units per step].
Vec2 uniform_in_disc(ompl::RNG& rng, double r) {
  const double rho = r * std::sqrt(rng.uniform01());
  const double phi = rng.uniformReal(-std::numbers::pi, std::numbers::pi);
  return {rho * std::cos(phi), rho * std::sin(phi)};
}

/// The step that one time step of constant acceleration `a` takes from x (dt = 1): the exact
/// point-mass formulas of core/vehicle.hpp; the rest heading follows the new velocity unless it is 0.
PmFull pm_after(const PmFull& x, Vec2 a) {
  const Vec2 p = pm_position_after(x.s.xy(), x.v, a);
  const Vec2 v = x.v + a;
  return {{p.x, p.y, x.s.t + 1.0}, v, norm(v) > 0.0 ? pm_orientation(v) : x.heading};
}

// ---- OMPL callbacks ---------------------------------------------------------------------------

/// Uniform samples of the compound space from a request-seeded RNG: position in the sampling box,
/// velocity uniform in the speed disc, t in [t0, t_max]; heading 0, verdict Unchecked (neither is
/// in the distance). SST only draws uniform samples; the near and Gaussian forms sample each
/// component around `near` / `mean` within the bounds.
class PmStateSampler final : public ob::StateSampler {
 public:
  PmStateSampler(const ob::StateSpace* space, const Aabb2& box, double speed_bound, double t0, double t_max,
                 std::uint32_t seed)
      : ob::StateSampler(space), box_(box), speed_(speed_bound), t0_(t0), t_max_(t_max) {
    rng_.setLocalSeed(seed);
  }

  void sampleUniform(ob::State* st) override {
    const Vec2 p{rng_.uniformReal(box_.lo.x, box_.hi.x), rng_.uniformReal(box_.lo.y, box_.hi.y)};
    write_pm({{p.x, p.y, rng_.uniformReal(t0_, t_max_)}, uniform_in_disc(rng_, speed_), 0.0}, StepVerdict::Unchecked,
             st);
  }
  void sampleUniformNear(ob::State* st, const ob::State* near, double distance) override {
    const PmFull c = read_pm(near);
    const auto around = [&](double x, double lo, double hi) {
      return rng_.uniformReal(std::max(lo, x - distance), std::min(hi, x + distance));
    };
    write_pm({{around(c.s.x, box_.lo.x, box_.hi.x), around(c.s.y, box_.lo.y, box_.hi.y), around(c.s.t, t0_, t_max_)},
              {around(c.v.x, -speed_, speed_), around(c.v.y, -speed_, speed_)},
              0.0},
             StepVerdict::Unchecked, st);
  }
  void sampleGaussian(ob::State* st, const ob::State* mean, double std_dev) override {
    const PmFull c = read_pm(mean);
    const auto around = [&](double x, double lo, double hi) { return std::clamp(rng_.gaussian(x, std_dev), lo, hi); };
    write_pm({{around(c.s.x, box_.lo.x, box_.hi.x), around(c.s.y, box_.lo.y, box_.hi.y), around(c.s.t, t0_, t_max_)},
              {around(c.v.x, -speed_, speed_), around(c.v.y, -speed_, speed_)},
              0.0},
             StepVerdict::Unchecked, st);
  }

 private:
  Aabb2 box_;
  double speed_;  ///< [map units per step]
  double t0_, t_max_;
};

/// Accelerations uniform in the friction circle |a| <= max_accel (inside the control space's
/// bounds +-max_accel), from a request-seeded RNG. SST draws exactly one control per iteration, so
/// the number drawn is the iteration count (what max-iterations caps).
class FrictionCircleSampler final : public oc::ControlSampler {
 public:
  FrictionCircleSampler(const oc::ControlSpace* space, double max_accel, std::uint32_t seed, std::size_t& drawn)
      : oc::ControlSampler(space), max_accel_(max_accel), drawn_(&drawn) {
    rng_.setLocalSeed(seed);
  }
  void sample(oc::Control* control) override {
    ++*drawn_;
    const Vec2 a = uniform_in_disc(rng_, max_accel_);
    double* u = control->as<oc::RealVectorControlSpace::ControlType>()->values;
    u[0] = a.x;
    u[1] = a.y;
  }

 private:
  double max_accel_;  ///< [map units per step^2]
  std::size_t* drawn_;
};

/// Applies a control (a constant acceleration) for round(duration) whole time steps (SST calls it
/// with the propagation step size, 1) with the exact point-mass formulas, and judges each step with
/// MotionValidator::pm_step_fault from the state's rest heading (the check validate_trajectory makes)
/// after requiring t <= t_max (no goal lies later). The verdict goes into the result (kVerdict):
/// Failed from the first failing step on. StateChecker turns it into OMPL's validity, so that
/// SpaceInformation::propagateWhileValid, which propagates one step at a time and stops at the first
/// invalid state, keeps exactly the steps validate_trajectory accepts.
class PmPropagator final : public oc::StatePropagator {
 public:
  PmPropagator(oc::SpaceInformation* si, const MotionValidator& validator, double t_max, Counters& counters)
      : oc::StatePropagator(si), validator_(&validator), t_max_(t_max), counters_(&counters) {}

  void propagate(const ob::State* state, const oc::Control* control, double duration,
                 ob::State* result) const override {
    const double* u = control->as<oc::RealVectorControlSpace::ControlType>()->values;
    const Vec2 a{u[0], u[1]};
    PmFull x = read_pm(state);
    bool ok = verdict_of(state) != StepVerdict::Failed;
    const long steps = std::max(1L, std::lround(duration));
    for (long k = 0; k < steps; ++k) {
      const PmFull y = pm_after(x, a);
      if (ok) ok = step_ok(x, y);
      x = y;
    }
    write_pm(x, ok ? StepVerdict::Passed : StepVerdict::Failed, result);
  }
  bool canPropagateBackward() const override { return false; }

 private:
  bool step_ok(const PmFull& x, const PmFull& y) const {
    ++counters_->motion_checks;
    if (y.s.t > t_max_) {
      ++counters_->motions_rejected_time;
      return false;
    }
    const auto fault = validator_->pm_step_fault(x.s, x.v, y.s, y.v, x.heading);
    if (!fault) return true;
    switch (*fault) {
      case ViolationKind::TimeNotIncreasing:
      case ViolationKind::NotAStep:
        ++counters_->motions_rejected_time;
        break;
      case ViolationKind::Speed:
      case ViolationKind::Acceleration:
        ++counters_->motions_rejected_speed;
        break;
      case ViolationKind::WrongWay:
      case ViolationKind::SpeedLimit:
      case ViolationKind::RedLight:
        ++counters_->motions_rejected_rules;
        break;
      default:
        ++counters_->motions_rejected_state;
        break;
    }
    return false;
  }

  const MotionValidator* validator_;
  double t_max_;  ///< [time steps]
  Counters* counters_;
};

/// OMPL's validity: a propagated state is valid iff the propagator passed the step into it; any other
/// state (the start) iff t in [t0, t_max], |v| <= max_speed and MotionValidator::check_pm_state passes
/// at its heading (validate_trajectory's test of state 0).
class PmStateChecker final : public ob::StateValidityChecker {
 public:
  PmStateChecker(ob::SpaceInformation* si, const PlanningSpace& space, Counters& counters)
      : ob::StateValidityChecker(si), space_(&space), counters_(&counters) {}

  bool isValid(const ob::State* st) const override {
    ++counters_->validity_checks;
    switch (verdict_of(st)) {
      case StepVerdict::Passed:
        return true;
      case StepVerdict::Failed:
        return false;
      case StepVerdict::Unchecked:
        break;
    }
    const PmFull x = read_pm(st);
    const double max_speed = space_->constraints().max_speed;
    if (x.s.t < space_->t0() || x.s.t > space_->t_max()) return false;
    if (max_speed > 0.0 && norm(x.v) > max_speed + 1e-9) return false;
    return !space_->validator().check_pm_state(x.s, x.heading).has_value();
  }

 private:
  const PlanningSpace* space_;
  Counters* counters_;
};

/// The goals under the point-mass goal test: a state is in the goal iff pm_in_goal (position and time
/// in a goal region, and under the goal rules its speed |v| and heading atan2(vy, vx)), what
/// validate_trajectory requires of the last state. Samples: position and time from
/// PlanningSpace::sample_goal, a velocity the sampled goal accepts (speed uniform in its velocity
/// interval with the goal-velocity rule, else in [0, speed bound]; heading uniform in its orientation
/// interval with the goal-orientation rule, else in [-pi, pi]).
class PmGoal final : public GoalXYT<PmStateMap> {
 public:
  PmGoal(const ob::SpaceInformationPtr& si, const PlanningSpace& space, PmStateMap map, double speed_bound,
         std::uint64_t seed, Counters& counters)
      : GoalXYT<PmStateMap>(si, space, map, seed, counters), speed_(speed_bound) {}

  bool isSatisfied(const ob::State* st) const override {
    const PmFull x = read_pm(st);
    return pm_in_goal(*space_, PmState{x.s, x.v});
  }
  using GoalXYT<PmStateMap>::isSatisfied;

  void sampleGoal(ob::State* st) const override {
    ++counters_->goal_samples;
    const StateXYT s = space_->sample_goal(rng_);
    const PlanningProblem& problem = space_->problem();
    const Constraints& c = space_->constraints();
    const double dt = space_->scenario().dt;
    const auto g = problem.goal_reached(s);
    const GoalState* goal = g ? &problem.goals[*g] : nullptr;
    double lo = 0.0, hi = speed_;
    if (goal && c.goal_velocity && goal->velocity) {
      lo = std::clamp(goal->velocity->lo * dt, 0.0, speed_);
      hi = std::clamp(goal->velocity->hi * dt, lo, speed_);
    }
    double th_lo = -std::numbers::pi, th_hi = std::numbers::pi;
    if (goal && c.goal_orientation && goal->orientation) {
      th_lo = goal->orientation->lo;
      th_hi = goal->orientation->hi;
    }
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    const double speed = lo + (hi - lo) * u01(rng_);
    const double th = th_lo + (th_hi - th_lo) * u01(rng_);
    write_pm({s, {speed * std::cos(th), speed * std::sin(th)}, 0.0}, StepVerdict::Unchecked, st);
  }

 private:
  double speed_;  ///< [map units per step]
};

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

class OmplSstPlanner final : public Planner {
 public:
  PlanResult solve(const PlanRequest& request) override;
};

PlanResult OmplSstPlanner::solve(const PlanRequest& request) {
  if (!request.constraints.point_mass)
    throw InputError("--vehicle: planner 'ompl-sst' plans with the point-mass model only; give --vehicle pm");
  // Throws InputError on a bad problem index / no goal, TimeLimitReached when set-up outlasts the limit.
  PeerRun run(request);
  PlanResult& result = run.result;
  OmplStats& stats = run.stats;
  const PlanningSpace& space = run.space;
  const PlanningProblem& problem = space.problem();
  const Constraints& c = space.constraints();
  const OmplSstParams params = OmplSstParams::table().read(request.params);
  const CommonParams& limits = run.limits;
  const bool anytime = params.anytime_ms > 0.0;
  const double deadline_s = anytime ? std::min(limits.time_limit_s, params.anytime_ms / 1000.0) : limits.time_limit_s;
  const bool anytime_deadline = anytime && params.anytime_ms / 1000.0 < limits.time_limit_s;

  const Vec2 v0 = initial_velocity_vector(problem, space.scenario().dt);
  if (auto settled = run.settle_before_planning_pm(v0)) return std::move(*settled);
  // The start's heading: its velocity's, else the initial orientation (validate_trajectory's).
  const PmFull start{problem.initial, v0,
                     norm(v0) > 0.0 ? pm_orientation(v0) : problem.initial_orientation.value_or(0.0)};
  if (!(c.max_accel > 0.0)) return run.finish(PlanStatus::Failed, "max accel is 0: the vehicle cannot accelerate");
  const Aabb2& box = space.sampling_box();
  // |v| never exceeds max_speed, nor (without one) what max_accel reaches by t_max.
  const double speed_bound = c.max_speed > 0.0 ? c.max_speed : norm(v0) + c.max_accel * (space.t_max() - space.t0());

  Counters counters;
  std::size_t controls_drawn = 0;
  std::size_t solutions = 0;
  try {
    auto state_space = std::make_shared<ob::CompoundStateSpace>();
    const auto real_space = [](unsigned dim, std::vector<double> lo, std::vector<double> hi) {
      auto s = std::make_shared<ob::RealVectorStateSpace>(dim);
      ob::RealVectorBounds b(dim);
      b.low = std::move(lo);
      b.high = std::move(hi);
      s->setBounds(b);
      return s;
    };
    state_space->addSubspace(real_space(2, {box.lo.x, box.lo.y}, {box.hi.x, box.hi.y}), 1.0);
    state_space->addSubspace(real_space(2, {-speed_bound, -speed_bound}, {speed_bound, speed_bound}),
                             params.velocity_weight);
    state_space->addSubspace(real_space(1, {space.t0()}, {space.t_max()}), params.time_weight);
    state_space->addSubspace(
        real_space(1, {std::min(-std::numbers::pi, start.heading)}, {std::max(std::numbers::pi, start.heading)}), 0.0);
    state_space->addSubspace(real_space(1, {0.0}, {2.0}), 0.0);
    state_space->lock();
    const std::uint32_t sampler_seed = derive_seed32(request.seed, SeedStream::Sampler);
    const double t0 = space.t0(), t_max = space.t_max();
    state_space->setStateSamplerAllocator([=](const ob::StateSpace* s) -> ob::StateSamplerPtr {
      return std::make_shared<PmStateSampler>(s, box, speed_bound, t0, t_max, sampler_seed);
    });

    auto control_space = std::make_shared<oc::RealVectorControlSpace>(state_space, 2);
    ob::RealVectorBounds accel(2);
    accel.setLow(-c.max_accel);
    accel.setHigh(c.max_accel);
    control_space->setBounds(accel);
    const std::uint32_t control_seed = derive_seed32(request.seed, SeedStream::Control);
    const double max_accel = c.max_accel;
    control_space->setControlSamplerAllocator([&controls_drawn, max_accel, control_seed](const oc::ControlSpace* s) {
      return std::make_shared<FrictionCircleSampler>(s, max_accel, control_seed, controls_drawn);
    });

    auto si = std::make_shared<oc::SpaceInformation>(state_space, control_space);
    si->setStateValidityChecker(std::make_shared<PmStateChecker>(si.get(), space, counters));
    si->setStatePropagator(std::make_shared<PmPropagator>(si.get(), space.validator(), t_max, counters));
    si->setPropagationStepSize(1.0);
    si->setMinMaxControlDuration(1, params.max_control_steps);
    si->setup();

    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> start_state(state_space);
    write_pm(start, StepVerdict::Unchecked, start_state.get());
    pdef->addStartState(start_state);
    const PmStateMap map{params.time_weight};
    pdef->setGoal(
        std::make_shared<PmGoal>(si, space, map, speed_bound, derive_seed64(request.seed, SeedStream::Goal), counters));
    // OMPL's default objective for SST (path length in the state space's distance); SST asks it
    // whether each improving solution is good enough, which counts them and, unless anytime, stops SST
    // at the first.
    pdef->setOptimizationObjective(std::make_shared<CountingPathLength>(si, !anytime, [&] {
      if (solutions++ == 0) stats.first_solution_ms = run.elapsed_s() * 1000.0;
    }));
    // OMPL versions that report improving solutions (2.x; 1.5's SST does not) add them to
    // result.progress, with our cost (length in (x, y, t), the time weight) and length_xy.
    pdef->setIntermediateSolutionCallback(
        [&](const ob::Planner*, const std::vector<const ob::State*>& states, const ob::Cost) {
          Path p;
          p.reserve(states.size());
          for (const ob::State* st : states) p.push_back(read_pm(st).s);
          result.progress.push_back({run.elapsed_s() * 1000.0, length_xyt(p, params.time_weight), length_xy(p)});
        });

    // Every ompl::RNG draws its seed from OMPL's process-wide sequence when constructed (here: SST's
    // own, re-seeded below, and GNAT's pivot selection, which changes no answer).
    std::shared_ptr<SeededSst> planner;
    {
      const std::lock_guard<std::mutex> lock(ompl_seed_sequence_mutex());
      planner = std::make_shared<SeededSst>(si, derive_seed32(request.seed, SeedStream::Rrt));
      planner->setGoalBias(params.goal_bias);
      planner->setSelectionRadius(params.selection_radius);
      planner->setPruningRadius(params.pruning_radius);
      planner->setProblemDefinition(pdef);
      planner->setup();
    }

    // Stop at the first solution (the objective's threshold, unless anytime), at the deadline, or
    // after max-iterations SST iterations (its loop evaluates the condition once before each, and
    // draws one control in each).
    const std::size_t iteration_cap = static_cast<std::size_t>(limits.max_iterations);
    ob::PlannerTerminationCondition ptc([&controls_drawn, iteration_cap] { return controls_drawn >= iteration_cap; });
    ptc = ob::plannerOrTerminationCondition(
        ptc, ob::timedPlannerTerminationCondition(std::max(0.0, deadline_s - run.elapsed_s())));
    const ob::PlannerStatus status = planner->solve(ptc);

    result.iterations = controls_drawn;
    result.tree_nodes = planner->tree_size();
    copy_counters(counters, stats);
    if (anytime || solutions > 0) stats.solutions = solutions;

    if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) {
      const std::string time_limit = anytime_deadline
                                         ? " within anytime " + std::to_string(params.anytime_ms) + " ms"
                                         : " within time-limit " + std::to_string(limits.time_limit_s) + " s";
      return run.finish_unsolved(status, controls_drawn >= iteration_cap, time_limit, "");
    }
    // The solution's controls re-applied one time step at a time (OMPL's PathControl::interpolate,
    // through the propagator): a state at every time step.
    auto& solution = *pdef->getSolutionPath()->as<oc::PathControl>();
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
    if (!path.empty()) stats.arrival_t = path.back().t;
    return run.finish_with_trajectory(std::move(path), std::move(velocity));
  } catch (const ompl::Exception& e) {
    return run.finish(PlanStatus::Failed, std::string("OMPL error: ") + e.what());
  }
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
