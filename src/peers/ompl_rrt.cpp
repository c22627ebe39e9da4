// OMPL's geometric RRT as a peer planner ("ompl-rrt"), configured the way an OMPL user would
// configure it for the (x, y, t) problem; built against Debian's OMPL 1.5.2 or OMPL 2.0.2 (the same
// configuration and results with either). Exact configuration, metric, resolution and seeding:
// docs/ompl-peer.md. register_ompl_planners() also registers ompl-strrt (src/peers/ompl_strrt.cpp)
// when OMPL has ST-RRT* (MORTONPLAN_HAVE_OMPL_STRRT), and ompl-sst (src/peers/ompl_sst.cpp) where it is
// built (MORTONPLAN_HAVE_OMPL_SST).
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
#include <ompl/config.h>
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
#include "mortonplan/peers/detail/ompl_common.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/planning_space.hpp"
#include "mortonplan/planner/search_params.hpp"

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

using ompl_detail::copy_counters;
using ompl_detail::Counters;
using ompl_detail::derive_seed32;
using ompl_detail::derive_seed64;
using ompl_detail::GoalXYT;
using ompl_detail::PeerRun;
using ompl_detail::SamplingMotionValidator;
using ompl_detail::SeededSampler;
using ompl_detail::SeedStream;
using ompl_detail::solution_path;
using ompl_detail::StateChecker;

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

/// The state map of the shared callbacks (ompl_common.hpp): states checked along a motion =
/// StateSpace::validSegmentCount(s1, s2) = ceil(|s2 - s1| / (fraction * maximum extent)).
struct RrtStateMap {
  double w;  ///< [map units per time step]
  StateXYT to_xyt(const ob::State* s) const { return from_ompl(s, w); }
  void write(const StateXYT& p, ob::State* s) const { to_ompl(p, w, s); }
  unsigned segments(const ob::SpaceInformation& si, const ob::State* s1, const ob::State* s2) const {
    return si.getStateSpace()->validSegmentCount(s1, s2);
  }
  double time_scale() const { return w; }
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
/// The search's (search_params.hpp: step is RRT's range) and OMPL's motion resolution.
struct OmplRrtParams : SearchParams {
  double segment_fraction = 0.0;  ///< OMPL's longest valid segment fraction; 0 = auto

  static const ParamTable<OmplRrtParams>& table() {
    using P = OmplRrtParams;
    static const ParamTable<P> t =
        with_search_params(ParamTable<P>())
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
  // Throws InputError on a bad problem index / no goal, TimeLimitReached when set-up outlasts the limit.
  PeerRun run(request);
  PlanResult& result = run.result;
  OmplStats& stats = run.stats;
  const PlanningSpace& space = run.space;
  const PlanningProblem& problem = space.problem();
  const OmplRrtParams params = OmplRrtParams::table().read(request.params);
  const CommonParams& limits = run.limits;
  const double step = params.step;
  const double goal_bias = params.goal_bias;
  const double w = params.time_weight;
  const double segment_fraction_param = params.segment_fraction;  // 0: auto
  const double time_limit = limits.time_limit_s;                  // [s]
  const long long max_iterations = limits.max_iterations;

  if (auto settled = run.settle_before_planning()) return std::move(*settled);
  const Aabb2& box = space.sampling_box();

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
    const RrtStateMap map{w};
    auto checker = std::make_shared<StateChecker<RrtStateMap>>(si.get(), space.validator(), map, counters);
    si->setStateValidityChecker(checker);
    si->setMotionValidator(std::make_shared<SamplingMotionValidator<RrtStateMap>>(
        si.get(), *checker, map, space.constraints().max_speed, counters));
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
    pdef->setGoal(std::make_shared<GoalXYT<RrtStateMap>>(si, space, map, derive_seed64(request.seed, SeedStream::Goal),
                                                         counters));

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
          ptc, ob::timedPlannerTerminationCondition(std::max(0.0, time_limit - run.elapsed_s())));
    }
    const ob::PlannerStatus status = rrt->solve(ptc);

    result.iterations = counters.motion_checks;
    result.tree_nodes = rrt->tree_size();
    copy_counters(counters, stats);

    if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) {
      return run.finish_unsolved(status, counters.motion_checks >= iteration_cap,
                                 " within time-limit " + std::to_string(time_limit) + " s", "");
    }
    Path path = solution_path(*pdef, map);
    if (!path.empty()) path.front() = problem.initial;  // exact, without the w round trip
    return run.finish_with_path(std::move(path));
  } catch (const ompl::Exception& e) {
    return run.finish(PlanStatus::Failed, std::string("OMPL error: ") + e.what());
  }
}

std::unique_ptr<Planner> make_ompl_rrt() { return std::make_unique<OmplRrtPlanner>(); }

}  // namespace

void register_ompl_planners() {
  static std::once_flag once;
  std::call_once(once, [] {
    ompl::msg::noOutputHandler();
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    const auto add = [](PlannerInfo info) {
      for (const PlannerInfo& p : planner_table()) {
        if (p.name == info.name) return;  // registered by someone else already
      }
      register_planner(std::move(info));
    };
    const std::string version = std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION);
    add({kName, "OMPL " + version + " RRT (GNAT, sampling motion validator)", OmplRrtParams::table().specs(),
         &make_ompl_rrt});
#ifdef MORTONPLAN_HAVE_OMPL_STRRT
    add(ompl_detail::ompl_strrt_info());
#endif
#ifdef MORTONPLAN_HAVE_OMPL_SST
    add(ompl_detail::ompl_sst_info());
#endif
  });
}

}  // namespace mortonplan
