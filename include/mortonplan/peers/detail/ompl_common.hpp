#pragma once
// What the OMPL peer planners (ompl-rrt, ompl-strrt, ompl-sst) share: seeding, counters, the exact state
// checker, the sampling motion validator, the goal region and the exact re-validation of OMPL's
// answer. Internal to mortonplan_ompl (it includes OMPL headers); docs/ompl-peer.md.
//
// The OMPL state layout differs per planner (ompl-rrt: RealVectorStateSpace(3) holding (x, y, w t);
// ompl-strrt: SpaceTimeStateSpace holding ((x, y), t)), so the classes are templates over a state
// map M with
//   StateXYT to_xyt(const ob::State*) const;            the un-scaled state
//   void write(const StateXYT&, ob::State*) const;      its inverse
//   unsigned segments(const ob::SpaceInformation&, const ob::State*, const ob::State*) const;
//                                                       states the motion validator checks
//   double time_scale() const;                          w of the goal distance [map units per time step]

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerStatus.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "mortonplan/collision/motion_validator.hpp"
#include "mortonplan/core/state.hpp"
#include "mortonplan/core/vec2.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/planning_space.hpp"

namespace mortonplan::ompl_detail {

namespace ob = ompl::base;

// ---- seeding ----------------------------------------------------------------------------------

/// Independent seed streams derived from the request seed (values are part of the seeding
/// contract: changing one changes every run of that planner).
enum class SeedStream : std::uint64_t { Global = 0, Sampler = 1, Rrt = 2, Goal = 3, RngSequence = 4, Control = 5 };

std::uint64_t derive_seed64(std::uint64_t seed, SeedStream stream);
/// OMPL seeds are 32-bit and must be non-zero (0 is ignored / replaced by OMPL).
std::uint32_t derive_seed32(std::uint64_t seed, SeedStream stream);

/// What happened to OMPL's process-wide seed (ompl::RNG::setSeed), which takes effect as the
/// *first* seed only before the first ompl::RNG is constructed.
struct OmplProcessSeed {
  std::uint32_t requested = 0;  ///< what we passed to setSeed
  std::uint32_t effective = 0;  ///< RNG::getSeed() afterwards
  /// True when an ompl::RNG already existed in this process (someone else used OMPL first):
  /// OMPL keeps its first seed then, so getSeed() differs from what we asked for.
  bool preempted = false;
};

/// Silences OMPL's console and sets its global seed, once per process (from the first request of
/// either OMPL peer).
const OmplProcessSeed& ompl_process_init(std::uint64_t first_request_seed);

/// Serialises the OMPL peers' re-seeding of OMPL's process-wide seed sequence and the construction
/// of the objects that draw from it (ompl-strrt: see docs/ompl-peer.md, "Seeding").
std::mutex& ompl_seed_sequence_mutex();

/// RealVectorStateSampler whose RNG is seeded from the request (not from OMPL's global seed).
class SeededSampler final : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

// ---- a run's opening --------------------------------------------------------------------------

/// What both peers' solve() begin with: the run's clock (started before anything else, so set-up
/// counts toward time_ms and the deadline), the result with its OMPL statistics (the process seed
/// recorded), the common limits, and the planning space built against the run's deadline.
/// The constructor throws as PlanningSpace does: InputError on a bad problem index or a problem
/// without goal, TimeLimitReached when set-up outlasts the limit. Not copyable: `stats` refers into
/// `result`.
struct PeerRun {
  explicit PeerRun(const PlanRequest& request);
  PeerRun(const PeerRun&) = delete;
  PeerRun& operator=(const PeerRun&) = delete;

  /// Time since the run started [s].
  double elapsed_s() const;
  /// The result with `status`, `message` and the time so far; the run ends with it (result is moved).
  PlanResult finish(PlanStatus status, std::string message);
  /// What both peers settle before building OMPL's objects: a start already in the goal is a
  /// one-waypoint path (neither OMPL planner tests the start against the goal); an empty sampling box,
  /// or a latest goal time not after the initial time, fails. nullopt: plan.
  std::optional<PlanResult> settle_before_planning();
  /// The end of a solve without an exact solution: "initial state invalid" (and why) for
  /// INVALID_START, else "no exact solution" and what stopped it: max-iterations when
  /// `iteration_cap_hit`, `time_limit` (" within time-limit 1.000000 s") on a timeout or an
  /// approximate solution, the OMPL status otherwise; then `note` ("; ..." or "").
  PlanResult finish_unsolved(const ob::PlannerStatus& status, bool iteration_cap_hit, const std::string& time_limit,
                             const std::string& note);
  /// The end of a solve with OMPL's solution already converted to our states: Solved with it when it
  /// is valid under the exact semantics, else Failed ("OMPL path invalid under exact semantics:
  /// <reason>", stats' invalid_* fields filled).
  PlanResult finish_with_path(Path path);
  /// The checks both settle_before_planning forms end with: a Failed result for an empty sampling box
  /// or a latest goal time not after the initial time, else nullopt.
  std::optional<PlanResult> settle_space();
  /// settle_before_planning under the point-mass model (Constraints::point_mass): the start is the
  /// problem's initial state with `initial_velocity` [map units per time step]. Failed "initial state
  /// invalid: ..." when MotionValidator::check_pm_state refuses it (at validate_trajectory's heading);
  /// a one-state trajectory when it lies in a goal that accepts its speed and heading and passes
  /// validate_trajectory; then the same failures as settle_before_planning. nullopt: plan.
  std::optional<PlanResult> settle_before_planning_pm(Vec2 initial_velocity);
  /// finish_with_path for a point-mass trajectory (a state per time step, `velocity` [map units per
  /// time step] per state): Solved with both when validate_trajectory accepts them, else Failed
  /// ("OMPL path invalid under exact semantics: <reason>", stats' invalid_* fields filled).
  PlanResult finish_with_trajectory(Path path, std::vector<Vec2> velocity);

  std::chrono::steady_clock::time_point started;
  PlanResult result;
  OmplStats& stats;
  CommonParams limits;
  PlanningSpace space;
};

// ---- counters ---------------------------------------------------------------------------------

/// Counters filled during one solve(); owned by solve(), outlive every OMPL object.
struct Counters {
  std::size_t validity_checks = 0;
  std::size_t motion_checks = 0;  ///< ompl-rrt: == RRT iterations (RRT::solve calls checkMotion once per loop)
  std::size_t motions_rejected_time = 0;
  std::size_t motions_rejected_speed = 0;
  std::size_t motions_rejected_rules = 0;  ///< the lanes' direction or speed limit, a red light (exact)
  std::size_t motions_rejected_state = 0;
  std::size_t goal_samples = 0;
  std::size_t goal_time_rejections = 0;  ///< ompl-strrt: tree connections to a goal outside its time interval
};

/// Copies the counters into the result's OMPL statistics.
void copy_counters(const Counters& counters, OmplStats& stats);

// ---- OMPL callbacks ---------------------------------------------------------------------------

/// Bounds, road keeping and collision at one state: MotionValidator::check_state (exact).
template <class M>
class StateChecker final : public ob::StateValidityChecker {
 public:
  StateChecker(ob::SpaceInformation* si, const MotionValidator& validator, M map, Counters& counters)
      : ob::StateValidityChecker(si), validator_(&validator), map_(map), counters_(&counters) {}

  bool isValid(const ob::State* state) const override { return check(map_.to_xyt(state)); }

  bool check(const StateXYT& s) const {
    ++counters_->validity_checks;
    return !validator_->state_fault(s).has_value();
  }
  const MotionValidator& validator() const { return *validator_; }

 private:
  const MotionValidator* validator_;
  M map_;
  Counters* counters_;
};

/// The sampling local planner (like ompl::base::DiscreteMotionValidator): exact tests of forward
/// time (t strictly increases), planar speed and the traffic rules that belong to a motion rather
/// than a state (the lanes' direction and speed limits, the stop lines at red: no state check can
/// see them), then StateChecker at n evenly spaced states
/// s1 + (s2 - s1) * i / n, i = 1..n, n = max(1, M::segments(s1, s2)). s1 is assumed valid (OMPL's
/// contract). What happens between the checked states is not looked at: that is why the peers'
/// paths are re-validated (validate_result).
template <class M>
class SamplingMotionValidator final : public ob::MotionValidator {
 public:
  SamplingMotionValidator(ob::SpaceInformation* si, const StateChecker<M>& checker, M map, double max_speed,
                          Counters& counters)
      : ob::MotionValidator(si), checker_(&checker), map_(map), max_speed_(max_speed), counters_(&counters) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    if (first_invalid_fraction(s1, s2, /*end_first=*/true)) {
      ++invalid_;
      return false;
    }
    ++valid_;
    return true;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    const std::optional<double> first_bad = first_invalid_fraction(s1, s2, /*end_first=*/false);
    if (!first_bad) {
      ++valid_;
      return true;
    }
    // The last checked-valid fraction before the failure (0 = s1 for time / speed failures).
    last_valid.second = *first_bad;
    if (last_valid.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, *first_bad, last_valid.first);
    ++invalid_;
    return false;
  }

 private:
  /// nullopt when the motion passes; otherwise the fraction of the last state known valid (0 = s1).
  /// end_first: test s2 before the interior (fewer checks for tree extensions; same verdict).
  std::optional<double> first_invalid_fraction(const ob::State* s1, const ob::State* s2, bool end_first) const {
    ++counters_->motion_checks;
    const StateXYT a = map_.to_xyt(s1);
    const StateXYT b = map_.to_xyt(s2);
    if (!(b.t > a.t)) {
      ++counters_->motions_rejected_time;
      return 0.0;
    }
    if (max_speed_ > 0.0 && norm(b.xy() - a.xy()) > max_speed_ * (b.t - a.t)) {
      ++counters_->motions_rejected_speed;
      return 0.0;
    }
    const mortonplan::MotionValidator& v = checker_->validator();
    if ((!v.lane_rules().empty() && !v.lane_rules().allows(a.xy(), b.xy(), b.t - a.t)) ||
        (!v.stop_lines().empty() && v.stop_lines().check_motion(a, b))) {
      ++counters_->motions_rejected_rules;
      return 0.0;
    }
    const unsigned n = std::max(1u, map_.segments(*si_, s1, s2));
    if (end_first && !checker_->check(b)) {
      ++counters_->motions_rejected_state;
      return 0.0;
    }
    for (unsigned i = 1; i <= n; ++i) {
      if (end_first && i == n) break;  // s2 already checked
      const StateXYT s = i == n ? b : lerp(a, b, static_cast<double>(i) / n);
      if (!checker_->check(s)) {
        ++counters_->motions_rejected_state;
        return static_cast<double>(i - 1) / n;
      }
    }
    return std::nullopt;
  }

  const StateChecker<M>* checker_;
  M map_;
  double max_speed_;  ///< [map units per time step], 0 = unlimited
  Counters* counters_;
};

/// The problem's goal alternatives: a state is in the goal iff PlanningProblem::goal_reached on the
/// un-scaled state (position AND time interval); samples come from PlanningSpace::sample_goal.
template <class M>
class GoalXYT : public ob::GoalSampleableRegion {
 public:
  GoalXYT(const ob::SpaceInformationPtr& si, const PlanningSpace& space, M map, std::uint64_t seed, Counters& counters)
      : ob::GoalSampleableRegion(si), space_(&space), map_(map), rng_(seed), counters_(&counters) {
    setThreshold(0.0);
  }

  bool isSatisfied(const ob::State* st) const override {
    return space_->problem().goal_reached(map_.to_xyt(st)).has_value();
  }
  bool isSatisfied(const ob::State* st, double* distance) const override {
    const bool sat = isSatisfied(st);
    if (distance != nullptr) *distance = sat ? 0.0 : distanceGoal(st);
    return sat;
  }

  /// Distance in the (x, y, w t) metric to the nearest goal alternative (approximate for shapes
  /// without a closed form, see PlanningSpace::goal_target). Used by OMPL for approximate
  /// solutions only, which the peers never report.
  double distanceGoal(const ob::State* st) const override {
    const StateXYT s = map_.to_xyt(st);
    const double w = map_.time_scale();
    const auto& goals = space_->problem().goals;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t g = 0; g < goals.size(); ++g) {
      const double dxy = goals[g].has_position() ? norm(s.xy() - space_->goal_target(g, s.xy())) : 0.0;
      const double dt = w * std::max({0.0, goals[g].time.lo - s.t, s.t - goals[g].time.hi});
      best = std::min(best, std::hypot(dxy, dt));
    }
    return best;
  }

  void sampleGoal(ob::State* st) const override {
    ++counters_->goal_samples;
    map_.write(space_->sample_goal(rng_), st);
  }
  unsigned int maxSampleCount() const override { return std::numeric_limits<unsigned int>::max(); }

 protected:
  const PlanningSpace* space_;
  M map_;
  mutable std::mt19937_64 rng_;
  Counters* counters_;
};

// ---- the answer -------------------------------------------------------------------------------

/// The problem definition's solution path in our states.
template <class M>
Path solution_path(const ob::ProblemDefinition& pdef, const M& map) {
  const auto& ompl_path = *pdef.getSolutionPath()->as<ompl::geometric::PathGeometric>();
  Path path;
  path.reserve(ompl_path.getStateCount());
  for (std::size_t i = 0; i < ompl_path.getStateCount(); ++i) path.push_back(map.to_xyt(ompl_path.getState(i)));
  return path;
}

#ifdef MORTONPLAN_HAVE_OMPL_SST
/// ompl-sst's planner-table entry (src/peers/ompl_sst.cpp), registered by register_ompl_planners().
PlannerInfo ompl_sst_info();
#endif

#ifdef MORTONPLAN_HAVE_OMPL_STRRT
/// ompl-strrt's planner-table entry (src/peers/ompl_strrt.cpp), registered by register_ompl_planners().
PlannerInfo ompl_strrt_info();
#endif

}  // namespace mortonplan::ompl_detail
