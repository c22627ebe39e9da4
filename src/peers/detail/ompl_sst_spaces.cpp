// ompl-sst's OMPL objects: the state and control spaces with their samplers, the propagator, the
// validity checker and the goal (ompl_sst_spaces.hpp).

#include "ompl_sst_spaces.hpp"

#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/control/ControlSampler.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "mortonplan/collision/motion_validator.hpp"
#include "mortonplan/core/vehicle.hpp"
#include "mortonplan/planner/pm_steering.hpp"

namespace mortonplan::ompl_detail::sst {
namespace {

double* component(ob::State* s, unsigned i) {
  return s->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(i)->values;
}
const double* component(const ob::State* s, unsigned i) {
  return s->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(i)->values;
}

StepVerdict verdict_of(const ob::State* st) {
  return static_cast<StepVerdict>(std::lround(component(st, kVerdict)[0]));
}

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
  return {{p.x, p.y, x.s.t + 1.0}, v, pm_heading(v, x.heading)};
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

}  // namespace

PmFull read_pm(const ob::State* st) {
  const double* p = component(st, kPosition);
  const double* v = component(st, kVelocity);
  return {{p[0], p[1], component(st, kTime)[0]}, {v[0], v[1]}, component(st, kHeading)[0]};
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

void PmStateMap::write(const StateXYT& p, ob::State* s) const {
  double* xy = component(s, kPosition);
  xy[0] = p.x;
  xy[1] = p.y;
  component(s, kTime)[0] = p.t;
}

std::shared_ptr<ob::CompoundStateSpace> make_pm_state_space(const PmSpaceSpec& spec) {
  auto state_space = std::make_shared<ob::CompoundStateSpace>();
  const auto real_space = [](unsigned dim, std::vector<double> lo, std::vector<double> hi) {
    auto s = std::make_shared<ob::RealVectorStateSpace>(dim);
    ob::RealVectorBounds b(dim);
    b.low = std::move(lo);
    b.high = std::move(hi);
    s->setBounds(b);
    return s;
  };
  const Aabb2& box = spec.box;
  const double speed_bound = spec.speed_bound;
  state_space->addSubspace(real_space(2, {box.lo.x, box.lo.y}, {box.hi.x, box.hi.y}), 1.0);
  state_space->addSubspace(real_space(2, {-speed_bound, -speed_bound}, {speed_bound, speed_bound}),
                           spec.velocity_weight);
  state_space->addSubspace(real_space(1, {spec.t0}, {spec.t_max}), spec.time_weight);
  state_space->addSubspace(real_space(1, {std::min(-std::numbers::pi, spec.start_heading)},
                                      {std::max(std::numbers::pi, spec.start_heading)}),
                           0.0);
  state_space->addSubspace(real_space(1, {0.0}, {2.0}), 0.0);
  state_space->lock();
  const std::uint32_t sampler_seed = spec.sampler_seed;
  const double t0 = spec.t0, t_max = spec.t_max;
  state_space->setStateSamplerAllocator([=](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<PmStateSampler>(s, box, speed_bound, t0, t_max, sampler_seed);
  });
  return state_space;
}

std::shared_ptr<oc::RealVectorControlSpace> make_pm_control_space(const ob::StateSpacePtr& state_space,
                                                                  double max_accel, std::uint32_t seed,
                                                                  std::size_t& drawn) {
  auto control_space = std::make_shared<oc::RealVectorControlSpace>(state_space, 2);
  ob::RealVectorBounds accel(2);
  accel.setLow(-max_accel);
  accel.setHigh(max_accel);
  control_space->setBounds(accel);
  control_space->setControlSamplerAllocator([&drawn, max_accel, seed](const oc::ControlSpace* s) {
    return std::make_shared<FrictionCircleSampler>(s, max_accel, seed, drawn);
  });
  return control_space;
}

oc::StatePropagatorPtr make_pm_propagator(oc::SpaceInformation* si, const MotionValidator& validator, double t_max,
                                          Counters& counters) {
  return std::make_shared<PmPropagator>(si, validator, t_max, counters);
}

ob::StateValidityCheckerPtr make_pm_state_checker(ob::SpaceInformation* si, const PlanningSpace& space,
                                                  Counters& counters) {
  return std::make_shared<PmStateChecker>(si, space, counters);
}

ob::GoalPtr make_pm_goal(const ob::SpaceInformationPtr& si, const PlanningSpace& space, PmStateMap map,
                         double speed_bound, std::uint64_t seed, Counters& counters) {
  return std::make_shared<PmGoal>(si, space, map, speed_bound, seed, counters);
}

}  // namespace mortonplan::ompl_detail::sst
