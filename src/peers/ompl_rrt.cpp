// OMPL 1.5's geometric RRT as a peer planner ("ompl-rrt"), configured the way an OMPL user would
// configure it for the (x, y, t) problem. Exact configuration, metric, resolution and seeding:
// docs/ompl-peer.md.
//
// OMPL's API is built on std::shared_ptr (SpaceInformationPtr, ...); those stay inside this file.
// Thread safety: distinct OmplRrtPlanner instances may solve concurrently (every OMPL object is
// local to solve(); the process-wide OMPL console and seed set-up is done once under call_once).

#include "mortonplan/peers/ompl_rrt.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsGNAT.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/util/Console.h>
#include <ompl/util/Exception.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/core/splitmix64.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/planning_space.hpp"

namespace mortonplan {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

constexpr const char* kName = "ompl-rrt";
/// OMPL's defaults: RRT range = 0.2 * maximum extent of the space (SelfConfig), longest valid
/// segment = 0.01 * maximum extent (StateSpace's default fraction), i.e. a full-range edge is
/// checked at 20 states. With our much shorter range ("step"), "segment-fraction" = 0 (auto) keeps
/// that ratio: resolution = step / 20. A positive "segment-fraction" is passed to OMPL as is
/// (0.01 = OMPL's literal default).
constexpr double kOmplDefaultRangeFraction = 0.2;
constexpr double kOmplDefaultSegmentFraction = 0.01;
constexpr double kChecksPerRange = kOmplDefaultRangeFraction / kOmplDefaultSegmentFraction;  // 20

// ---- seeding ----------------------------------------------------------------------------------

/// Independent seed streams derived from the request seed.
enum class SeedStream : std::uint64_t { Global = 0, Sampler = 1, Rrt = 2, Goal = 3 };

std::uint64_t derive_seed64(std::uint64_t seed, SeedStream stream) {
  return splitmix64(splitmix64(seed) ^ (static_cast<std::uint64_t>(stream) * 0xD1B54A32D192ED03ULL));
}

/// OMPL seeds are 32-bit and must be non-zero (0 is ignored / replaced by OMPL).
std::uint32_t derive_seed32(std::uint64_t seed, SeedStream stream) {
  const auto s = static_cast<std::uint32_t>(derive_seed64(seed, stream) >> 32);
  return s == 0 ? 1u : s;
}

/// What happened to OMPL's process-wide seed (ompl::RNG::setSeed), which can be set only once,
/// before the first ompl::RNG is constructed.
struct OmplProcessSeed {
  std::uint32_t requested = 0;  ///< what we passed to setSeed
  std::uint32_t effective = 0;  ///< RNG::getSeed() afterwards
  /// True when an ompl::RNG already existed in this process (someone else used OMPL first):
  /// OMPL keeps its first seed then, so getSeed() differs from what we asked for.
  bool preempted = false;
};

/// Silences OMPL's console and sets its global seed, once per process (from the first request).
const OmplProcessSeed& ompl_process_init(std::uint64_t first_request_seed) {
  static OmplProcessSeed state;
  static std::once_flag once;
  std::call_once(once, [&] {
    ompl::msg::noOutputHandler();
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    state.requested = derive_seed32(first_request_seed, SeedStream::Global);
    ompl::RNG::setSeed(state.requested);
    state.effective = static_cast<std::uint32_t>(ompl::RNG::getSeed());
    state.preempted = state.effective != state.requested;
  });
  return state;
}

// ---- state mapping ----------------------------------------------------------------------------

/// OMPL state = (x, y, w * t); w = time weight [map units per time step].
StateXYT from_ompl(const ob::State* s, double w) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  return {v->values[0], v->values[1], v->values[2] / w};
}

void to_ompl(const StateXYT& p, double w, ob::State* s) {
  auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  v->values[0] = p.x;
  v->values[1] = p.y;
  v->values[2] = p.t * w;
}

/// Counters filled during one solve(); owned by solve(), outlive every OMPL object.
struct Counters {
  std::size_t validity_checks = 0;
  std::size_t motion_checks = 0;  ///< == RRT iterations (RRT::solve calls checkMotion once per loop)
  std::size_t motions_rejected_time = 0;
  std::size_t motions_rejected_speed = 0;
  std::size_t motions_rejected_state = 0;
  std::size_t goal_samples = 0;
};

// ---- OMPL callbacks ---------------------------------------------------------------------------

/// Bounds, road keeping and collision at one state: MotionValidator::check_state (exact).
class StateChecker final : public ob::StateValidityChecker {
 public:
  StateChecker(ob::SpaceInformation* si, const MotionValidator& validator, double w, Counters& counters)
      : ob::StateValidityChecker(si), validator_(&validator), w_(w), counters_(&counters) {}

  bool isValid(const ob::State* state) const override { return check(from_ompl(state, w_)); }

  bool check(const StateXYT& s) const {
    ++counters_->validity_checks;
    return !validator_->check_state(s).has_value();
  }

 private:
  const MotionValidator* validator_;
  double w_;
  Counters* counters_;
};

/// The sampling local planner (like ompl::base::DiscreteMotionValidator): exact tests of forward
/// time (t strictly increases) and planar speed, then StateChecker at n evenly spaced states
/// s1 + (s2 - s1) * i / n, i = 1..n, n = StateSpace::validSegmentCount(s1, s2) =
/// ceil(|s2 - s1| / (fraction * maximum extent)). s1 is assumed valid (OMPL's contract). What
/// happens between the checked states is not looked at: that is why its paths are re-validated.
class SamplingMotionValidator final : public ob::MotionValidator {
 public:
  SamplingMotionValidator(ob::SpaceInformation* si, const StateChecker& checker, double w, double max_speed,
                          Counters& counters)
      : ob::MotionValidator(si), checker_(&checker), w_(w), max_speed_(max_speed), counters_(&counters) {}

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
  /// end_first: test s2 before the interior (fewer checks for RRT extensions; same verdict).
  std::optional<double> first_invalid_fraction(const ob::State* s1, const ob::State* s2, bool end_first) const {
    ++counters_->motion_checks;
    const StateXYT a = from_ompl(s1, w_);
    const StateXYT b = from_ompl(s2, w_);
    if (!(b.t > a.t)) {
      ++counters_->motions_rejected_time;
      return 0.0;
    }
    if (max_speed_ > 0.0 && norm(b.xy() - a.xy()) > max_speed_ * (b.t - a.t)) {
      ++counters_->motions_rejected_speed;
      return 0.0;
    }
    const unsigned n = std::max(1u, si_->getStateSpace()->validSegmentCount(s1, s2));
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

  const StateChecker* checker_;
  double w_;
  double max_speed_;  ///< [map units per time step], 0 = unlimited
  Counters* counters_;
};

/// The problem's goal alternatives: a state is in the goal iff PlanningProblem::goal_reached on the
/// un-scaled state; samples come from PlanningSpace::sample_goal.
class GoalXYT final : public ob::GoalSampleableRegion {
 public:
  GoalXYT(const ob::SpaceInformationPtr& si, const PlanningSpace& space, double w, std::uint64_t seed,
          Counters& counters)
      : ob::GoalSampleableRegion(si), space_(&space), w_(w), rng_(seed), counters_(&counters) {
    setThreshold(0.0);
  }

  bool isSatisfied(const ob::State* st) const override {
    return space_->problem().goal_reached(from_ompl(st, w_)).has_value();
  }
  bool isSatisfied(const ob::State* st, double* distance) const override {
    const bool sat = isSatisfied(st);
    if (distance != nullptr) *distance = sat ? 0.0 : distanceGoal(st);
    return sat;
  }

  /// Distance in the (x, y, w t) metric to the nearest goal alternative (approximate for shapes
  /// without a closed form, see PlanningSpace::goal_target). Used by OMPL for approximate
  /// solutions only, which ompl-rrt never reports.
  double distanceGoal(const ob::State* st) const override {
    const StateXYT s = from_ompl(st, w_);
    const auto& goals = space_->problem().goals;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t g = 0; g < goals.size(); ++g) {
      const double dxy = goals[g].has_position() ? norm(s.xy() - space_->goal_target(g, s.xy())) : 0.0;
      const double dt = w_ * std::max({0.0, goals[g].time.lo - s.t, s.t - goals[g].time.hi});
      best = std::min(best, std::hypot(dxy, dt));
    }
    return best;
  }

  void sampleGoal(ob::State* st) const override {
    ++counters_->goal_samples;
    to_ompl(space_->sample_goal(rng_), w_, st);
  }
  unsigned int maxSampleCount() const override { return std::numeric_limits<unsigned int>::max(); }

 private:
  const PlanningSpace* space_;
  double w_;
  mutable std::mt19937_64 rng_;
  Counters* counters_;
};

/// RealVectorStateSampler whose RNG is seeded from the request (not from OMPL's global seed).
class SeededSampler final : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

/// ompl::geometric::RRT, unchanged, except that its goal-bias RNG is seeded from the request and
/// the tree size is readable.
class SeededRrt final : public og::RRT {
 public:
  SeededRrt(const ob::SpaceInformationPtr& si, std::uint32_t seed) : og::RRT(si) { rng_.setLocalSeed(seed); }
  std::size_t tree_size() const { return nn_ ? nn_->size() : 0; }
};

// ---- the planner ------------------------------------------------------------------------------

/// ompl-rrt's own parameters (the limits are the common ones, CommonParams).
struct OmplRrtParams {
  double step = 1.0;              ///< RRT range [map units]
  double goal_bias = 0.05;        ///< probability of expanding towards a goal sample
  double time_weight = 1.0;       ///< w [map units per time step]
  double segment_fraction = 0.0;  ///< OMPL's longest valid segment fraction; 0 = auto

  static const ParamTable<OmplRrtParams>& table() {
    using P = OmplRrtParams;
    static const ParamTable<P> t =
        ParamTable<P>()
            .real("step", &P::step, 1e-6, 1e9, "RRT range: longest tree edge in the (x, y, w*t) metric [map units]")
            .real("goal-bias", &P::goal_bias, 0.0, 1.0, "probability of expanding towards a goal sample")
            .real("time-weight", &P::time_weight, 1e-6, 1e6,
                  "w in the metric sqrt(dx^2 + dy^2 + (w*dt)^2) [map units per time step]")
            .real("segment-fraction", &P::segment_fraction, 0.0, 1.0,
                  "OMPL longest valid segment fraction (states checked every fraction * maximum extent); 0 = auto, "
                  "resolution = step / 20 (OMPL's default range-to-resolution ratio)");
    return t;
  }
};

class OmplRrtPlanner final : public Planner {
 public:
  PlanResult solve(const PlanRequest& request) override;
};

PlanResult OmplRrtPlanner::solve(const PlanRequest& request) {
  using Clock = std::chrono::steady_clock;
  const auto started = Clock::now();
  const auto elapsed_s = [&] { return std::chrono::duration<double>(Clock::now() - started).count(); };

  PlanResult result;
  const auto finish = [&](PlanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.time_ms = elapsed_s() * 1000.0;
    return result;
  };

  const OmplProcessSeed& process_seed = ompl_process_init(request.seed);
  OmplStats& stats = result.stats.ompl.emplace();
  stats.global_seed = process_seed.effective;
  stats.global_seed_preempted = process_seed.preempted;

  const PlanningSpace space(request);  // throws InputError on a bad problem index / no goal
  const PlanningProblem& problem = space.problem();
  const OmplRrtParams params = OmplRrtParams::table().read(request.params);
  const CommonParams limits = CommonParams::from(request.params);
  const double step = params.step;
  const double goal_bias = params.goal_bias;
  const double w = params.time_weight;
  const double segment_fraction_param = params.segment_fraction;  // 0: auto
  const double time_limit = limits.time_limit_s;                  // [s]
  const long long max_iterations = limits.max_iterations;

  // OMPL's RRT never tests the start against the goal; a start already in the goal is a
  // one-waypoint path.
  if (problem.goal_reached(problem.initial)) {
    const Path path{problem.initial};
    const ValidationReport report = validate_path(space.validator(), problem, path);
    if (report.valid) {
      result.path = path;
      result.tree_nodes = 1;
      return finish(PlanStatus::Solved, "");
    }
  }
  const Aabb2& box = space.sampling_box();
  if (box.empty()) return finish(PlanStatus::Failed, "empty sampling box");
  if (!(space.t_max() > space.t0())) {
    return finish(PlanStatus::Failed, "latest goal time " + std::to_string(space.t_max()) +
                                          " is not after the initial time " + std::to_string(space.t0()));
  }

  Counters counters;
  try {
    auto state_space = std::make_shared<ob::RealVectorStateSpace>(3);
    ob::RealVectorBounds bounds(3);
    bounds.setLow(0, box.lo.x);
    bounds.setHigh(0, box.hi.x);
    bounds.setLow(1, box.lo.y);
    bounds.setHigh(1, box.hi.y);
    bounds.setLow(2, w * space.t0());
    bounds.setHigh(2, w * space.t_max());
    state_space->setBounds(bounds);
    const std::uint32_t sampler_seed = derive_seed32(request.seed, SeedStream::Sampler);
    state_space->setStateSamplerAllocator([sampler_seed](const ob::StateSpace* s) -> ob::StateSamplerPtr {
      return std::make_shared<SeededSampler>(s, sampler_seed);
    });

    auto si = std::make_shared<ob::SpaceInformation>(state_space);
    auto checker = std::make_shared<StateChecker>(si.get(), space.validator(), w, counters);
    si->setStateValidityChecker(checker);
    si->setMotionValidator(
        std::make_shared<SamplingMotionValidator>(si.get(), *checker, w, space.constraints().max_speed, counters));
    const double extent = state_space->getMaximumExtent();
    const double segment_fraction =
        segment_fraction_param > 0.0 ? segment_fraction_param : std::min(1.0, step / (kChecksPerRange * extent));
    si->setStateValidityCheckingResolution(segment_fraction);
    si->setup();
    stats.resolution = state_space->getLongestValidSegmentLength();
    stats.segment_fraction = segment_fraction;

    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<ob::RealVectorStateSpace> start(state_space);
    to_ompl(problem.initial, w, start.get());
    pdef->addStartState(start);
    pdef->setGoal(std::make_shared<GoalXYT>(si, space, w, derive_seed64(request.seed, SeedStream::Goal), counters));

    auto rrt = std::make_shared<SeededRrt>(si, derive_seed32(request.seed, SeedStream::Rrt));
    rrt->setRange(step);
    rrt->setGoalBias(goal_bias);
    rrt->setProblemDefinition(pdef);
    rrt->setNearestNeighbors<ompl::NearestNeighborsGNAT>();
    rrt->setup();

    // Stop on success (RRT returns), on the time limit, or after max-iterations RRT iterations:
    // RRT::solve evaluates the condition once before every iteration and every iteration makes
    // exactly one checkMotion call, so the motion-check counter is the iteration counter.
    const std::size_t iteration_cap =
        max_iterations > 0 ? static_cast<std::size_t>(max_iterations) : std::numeric_limits<std::size_t>::max();
    ob::PlannerTerminationCondition ptc([&counters, iteration_cap] { return counters.motion_checks >= iteration_cap; });
    if (time_limit > 0.0) {
      ptc = ob::plannerOrTerminationCondition(
          ptc, ob::timedPlannerTerminationCondition(std::max(0.0, time_limit - elapsed_s())));
    }
    const ob::PlannerStatus status = rrt->solve(ptc);

    result.iterations = counters.motion_checks;
    result.tree_nodes = rrt->tree_size();
    stats.validity_checks = counters.validity_checks;
    stats.motion_checks = counters.motion_checks;
    stats.motions_rejected_time = counters.motions_rejected_time;
    stats.motions_rejected_speed = counters.motions_rejected_speed;
    stats.motions_rejected_state = counters.motions_rejected_state;
    stats.goal_samples = counters.goal_samples;

    if (status == ob::PlannerStatus::INVALID_START) {
      const auto v = space.validator().check_state(problem.initial);
      return finish(PlanStatus::Failed, "initial state invalid" + (v ? ": " + v->detail : std::string()));
    }
    if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) {
      std::string why = "no exact solution";
      if (counters.motion_checks >= iteration_cap) {
        why += " within max-iterations " + std::to_string(max_iterations);
      } else if (status == ob::PlannerStatus::TIMEOUT || status == ob::PlannerStatus::APPROXIMATE_SOLUTION) {
        why += " within time-limit " + std::to_string(time_limit) + " s";
      } else {
        why += " (OMPL status: " + status.asString() + ")";
      }
      return finish(PlanStatus::Failed, why);
    }

    const auto& ompl_path = *pdef->getSolutionPath()->as<og::PathGeometric>();
    Path path;
    path.reserve(ompl_path.getStateCount());
    for (std::size_t i = 0; i < ompl_path.getStateCount(); ++i) path.push_back(from_ompl(ompl_path.getState(i), w));
    if (!path.empty()) path.front() = problem.initial;  // exact, without the w round trip

    const ValidationReport report = validate_path(space.validator(), problem, path);
    if (!report.valid) {
      stats.invalid_path = true;
      if (report.waypoint) stats.invalid_waypoint = *report.waypoint;
      stats.invalid_path_waypoints = path.size();
      return finish(PlanStatus::Failed, "OMPL path invalid under exact semantics: " + report.reason);
    }
    result.path = std::move(path);
    return finish(PlanStatus::Solved, "");
  } catch (const ompl::Exception& e) {
    return finish(PlanStatus::Failed, std::string("OMPL error: ") + e.what());
  }
}

std::unique_ptr<Planner> make_ompl_rrt() { return std::make_unique<OmplRrtPlanner>(); }

}  // namespace

void register_ompl_planners() {
  static std::once_flag once;
  std::call_once(once, [] {
    ompl::msg::noOutputHandler();
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    for (const PlannerInfo& info : planner_table()) {
      if (info.name == kName) return;  // registered by someone else already
    }
    register_planner(
        {kName, "OMPL 1.5 RRT (GNAT, sampling motion validator)", OmplRrtParams::table().specs(), &make_ompl_rrt});
  });
}

}  // namespace mortonplan
