#pragma once
// ompl-sst's OMPL objects (private to src/peers): the compound state space (x, y), (vx, vy), t,
// heading, verdict with its request-seeded sampler, the RealVectorControlSpace(2) of accelerations
// with its friction-circle sampler, the propagator that applies a control for whole time steps with
// the exact point-mass formulas and checks every step with MotionValidator::pm_step_fault, the
// state validity checker, and the goals under the point-mass goal test (pm_in_goal). The planner
// itself: ompl_sst.cpp. Every choice: docs/ompl-peer.md, "ompl-sst".
//
// Units: positions in map units, t in time steps, velocities in map units per step, accelerations
// in map units per step^2, headings in rad.

#include <ompl/base/Goal.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/State.h>
#include <ompl/base/StateSpace.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/StatePropagator.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>

#include <cstddef>
#include <cstdint>
#include <memory>

#include "mortonplan/collision/motion_validator.hpp"
#include "mortonplan/core/aabb.hpp"
#include "mortonplan/core/state.hpp"
#include "mortonplan/core/vec2.hpp"
#include "mortonplan/peers/detail/ompl_common.hpp"
#include "mortonplan/planner/planning_space.hpp"

namespace mortonplan::ompl_detail::sst {

namespace oc = ompl::control;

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

/// A point-mass state with what the step check needs: position and time, velocity, rest heading.
struct PmFull {
  StateXYT s;
  Vec2 v;
  double heading = 0.0;  ///< [rad]
};

/// The point-mass state held by st.
PmFull read_pm(const ob::State* st);
/// Writes x and the verdict on the step into it to st.
void write_pm(const PmFull& x, StepVerdict verdict, ob::State* st);

/// The state map of GoalXYT (ompl_common.hpp): (x, y, t) of a state; write() sets position and time
/// only (the goal sampler sets the rest).
struct PmStateMap {
  double w;  ///< the time weight [map units per time step]
  StateXYT to_xyt(const ob::State* s) const { return read_pm(s).s; }
  void write(const StateXYT& p, ob::State* s) const;
  double time_scale() const { return w; }
};

// ---- the spaces and callbacks -----------------------------------------------------------------

/// What the compound state space is built from.
struct PmSpaceSpec {
  Aabb2 box;                       ///< the sampling box: the position's bounds [map units]
  double speed_bound = 0.0;        ///< the velocity's bounds +-speed_bound [map units per step]
  double t0 = 0.0, t_max = 0.0;    ///< the time's bounds [time steps]
  double start_heading = 0.0;      ///< the start's heading [rad]: the heading's bounds hold it and [-pi, pi]
  double velocity_weight = 1.0;    ///< the velocity's weight in the distance [time steps]
  double time_weight = 1.0;        ///< the time's weight in the distance [map units per time step]
  std::uint32_t sampler_seed = 1;  ///< the state sampler's seed
};

/// The compound state space, locked, with the components of Component at their weights, and a state
/// sampler allocator for uniform samples from a request-seeded RNG (position in the box, velocity
/// uniform in the speed disc, t in [t0, t_max]; heading 0, verdict Unchecked).
std::shared_ptr<ob::CompoundStateSpace> make_pm_state_space(const PmSpaceSpec& spec);

/// The control space of accelerations, bounds +-max_accel [map units per step^2], whose samplers draw
/// uniformly in the friction circle |a| <= max_accel from an RNG seeded with `seed`, counting every
/// control drawn in `drawn` (SST draws one per iteration: the iteration count). `drawn` outlives it.
std::shared_ptr<oc::RealVectorControlSpace> make_pm_control_space(const ob::StateSpacePtr& state_space,
                                                                  double max_accel, std::uint32_t seed,
                                                                  std::size_t& drawn);

/// The propagator: applies a control (a constant acceleration) for round(duration) whole time steps
/// with the exact point-mass formulas and judges each step with MotionValidator::pm_step_fault from
/// the state's rest heading after requiring t <= t_max [time steps]; the verdict goes into the result
/// (Failed from the first failing step on). `validator` and `counters` outlive it.
oc::StatePropagatorPtr make_pm_propagator(oc::SpaceInformation* si, const MotionValidator& validator, double t_max,
                                          Counters& counters);

/// OMPL's validity: a propagated state is valid iff the propagator passed the step into it; any other
/// state (the start) iff t in [t0, t_max], |v| <= max_speed and MotionValidator::check_pm_state passes
/// at its heading. `space` and `counters` outlive it.
ob::StateValidityCheckerPtr make_pm_state_checker(ob::SpaceInformation* si, const PlanningSpace& space,
                                                  Counters& counters);

/// The goals under the point-mass goal test (pm_in_goal, what validate_trajectory requires of the last
/// state), sampled with position and time from PlanningSpace::sample_goal and a velocity the sampled
/// goal accepts (speeds up to speed_bound [map units per step]), from an RNG seeded with `seed`.
/// `space` and `counters` outlive it.
ob::GoalPtr make_pm_goal(const ob::SpaceInformationPtr& si, const PlanningSpace& space, PmStateMap map,
                         double speed_bound, std::uint64_t seed, Counters& counters);

}  // namespace mortonplan::ompl_detail::sst
