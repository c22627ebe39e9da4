// OMPL's ST-RRT* (ompl::geometric::STRRTstar, OMPL >= 1.6) as a peer planner ("ompl-strrt"), set up
// the way an OMPL user would for the (x, y, t) problem: a SpaceTimeStateSpace over the sampling box,
// the problem's goal regions as a GoalSampleableRegion, the same exact state checker and sampling
// motion validator as ompl-rrt (ompl_common.hpp), and every Solved path re-validated exactly. Every
// choice (vMax, range, time bounds, goal sampling, termination, seeding): docs/ompl-peer.md.
//
// Thread safety: distinct planner instances may solve concurrently (every OMPL object is local to
// solve(); the re-seeding of OMPL's process-wide seed sequence and the construction of the planner,
// which draws from it, happen under one process-wide mutex).

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SpaceTimeStateSpace.h>
#include <ompl/base/spaces/TimeStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/STRRTstar.h>
#include <ompl/util/Exception.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/core/choice.hpp"
#include "mortonplan/core/params.hpp"
#include "mortonplan/peers/detail/ompl_common.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/planning_space.hpp"
#include "mortonplan/planner/search_params.hpp"

namespace mortonplan::ompl_detail {
namespace {

namespace og = ompl::geometric;

constexpr const char* kName = "ompl-strrt";
/// SpaceTimeStateSpace's time weight w (its distance is (1 - w) |dxy| + w |dt|): OMPL's default.
constexpr double kTimeWeight = 0.5;
/// Without a speed limit ST-RRT* still needs a finite vMax (its distance is infinite for motions
/// faster than vMax, and it derives its time bounds from distance / vMax): vMax = this factor x the
/// sampling box's diagonal per time step, i.e. crossing the whole box in 1/1000 of a time step is
/// still admitted, so vMax rules out (practically) nothing that the unlimited problem allows.
constexpr double kUnlimitedVMaxFactor = 1000.0;

// ---- state mapping ----------------------------------------------------------------------------

/// OMPL state = ((x, y), t): component 0 a RealVectorStateSpace(2) state [map units], component 1 a
/// TimeStateSpace state [time steps]. States checked along a motion: ceil(|s2 - s1| / segment_length) in
/// the Euclidean (x, y, t) metric (SpaceTimeStateSpace's maximum extent is infinite, so OMPL's
/// validSegmentCount does not apply).
struct SpaceTimeStateMap {
  double segment_length;  ///< [Euclidean (x, y, t) length]

  StateXYT to_xyt(const ob::State* s) const {
    const auto* c = s->as<ob::CompoundState>();
    const auto* xy = c->as<ob::RealVectorStateSpace::StateType>(0);
    return {xy->values[0], xy->values[1], c->as<ob::TimeStateSpace::StateType>(1)->position};
  }
  void write(const StateXYT& p, ob::State* s) const {
    auto* c = s->as<ob::CompoundState>();
    auto* xy = c->as<ob::RealVectorStateSpace::StateType>(0);
    xy->values[0] = p.x;
    xy->values[1] = p.y;
    c->as<ob::TimeStateSpace::StateType>(1)->position = p.t;
  }
  unsigned segments(const ob::SpaceInformation& /*si*/, const ob::State* s1, const ob::State* s2) const {
    const StateXYT a = to_xyt(s1);
    const StateXYT b = to_xyt(s2);
    const double n = std::ceil(std::sqrt(norm2(b.xy() - a.xy()) + (b.t - a.t) * (b.t - a.t)) / segment_length);
    return n < 1e9 ? static_cast<unsigned>(n) : 1'000'000'000u;
  }
  double time_scale() const { return 1.0; }
};

/// The goal regions; a tree connection counts as a solution only when the goal tree's root (a goal
/// sample whose time ST-RRT* chose itself, ignoring the goal's time interval) is in a goal region
/// at that time (OMPL's isStartGoalPairValid hook, which ST-RRT* consults before accepting).
class SpaceTimeGoal final : public GoalXYT<SpaceTimeStateMap> {
 public:
  using GoalXYT<SpaceTimeStateMap>::GoalXYT;

  bool isStartGoalPairValid(const ob::State* /*start*/, const ob::State* goal) const override {
    if (isSatisfied(goal)) return true;
    ++counters_->goal_time_rejections;
    return false;
  }
};

/// ompl::geometric::STRRTstar, unchanged, except that its own RNG is seeded from the request and its
/// counters are readable.
class SeededStrrt final : public og::STRRTstar {
 public:
  SeededStrrt(const ob::SpaceInformationPtr& si, std::uint32_t seed) : og::STRRTstar(si) { rng_.setLocalSeed(seed); }
  std::size_t tree_size() const { return (tStart_ ? tStart_->size() : 0) + (tGoal_ ? tGoal_->size() : 0); }
  std::size_t iterations() const { return numIterations_; }
};

// ---- the planner ------------------------------------------------------------------------------

/// Which time bounds the SpaceTimeStateSpace gets.
enum class TimeBounds {
  Goal,      ///< [t0, t_max] (t_max = latest goal time): ST-RRT* starts time-bounded
  Unbounded  ///< none: ST-RRT* grows its own horizon in batches (OMPL's unbounded-time mode)
};
inline constexpr std::array<Choice<TimeBounds>, 2> kTimeBoundsChoices{
    {{"goal", TimeBounds::Goal}, {"unbounded", TimeBounds::Unbounded}}};

/// ompl-strrt's own parameters (the limits are the common ones, CommonParams).
struct OmplStrrtParams : AnytimeParams {
  double range = 1.0;            ///< STRRTstar::setRange, in SpaceTimeStateSpace's distance
  double segment_length = 0.05;  ///< motion validator: states checked every this much (x, y, t) length
  TimeBounds time_bounds = TimeBounds::Goal;

  static const ParamTable<OmplStrrtParams>& table() {
    using P = OmplStrrtParams;
    static const ParamTable<P> t = with_anytime_param(
        ParamTable<P>()
            .real("range", &P::range, 1e-6, 1e9,
                  "ompl-strrt: longest tree edge in SpaceTimeStateSpace's distance 0.5*|dxy| + 0.5*|dt| [map units, "
                  "time steps]")
            .real("segment-length", &P::segment_length, 1e-6, 1e9,
                  "ompl-strrt's motion validator: states checked every this much Euclidean (x, y, t) length "
                  "(0.05 = ompl-rrt's default resolution)")
            .choice("time-bounds", &P::time_bounds, kTimeBoundsChoices,
                    "ompl-strrt: goal = time bounded by [initial time, latest goal time]; unbounded = ST-RRT* grows "
                    "its own horizon"));
    return t;
  }
};

class OmplStrrtPlanner final : public Planner {
 public:
  PlanResult solve(const PlanRequest& request) override;
};

PlanResult OmplStrrtPlanner::solve(const PlanRequest& request) {
  // Throws InputError on a bad problem index / no goal, TimeLimitReached when set-up outlasts the limit.
  PeerRun run(request);
  PlanResult& result = run.result;
  OmplStats& stats = run.stats;
  const PlanningSpace& space = run.space;
  const PlanningProblem& problem = space.problem();
  const OmplStrrtParams params = OmplStrrtParams::table().read(request.params);
  const CommonParams& limits = run.limits;
  const bool anytime = params.anytime_ms > 0.0;
  // The deadline [s]: time-limit, or the anytime budget when that is shorter.
  const double deadline_s = anytime ? std::min(limits.time_limit_s, params.anytime_ms / 1000.0) : limits.time_limit_s;
  const bool anytime_deadline = anytime && params.anytime_ms / 1000.0 < limits.time_limit_s;

  if (auto settled = run.settle_before_planning()) return std::move(*settled);
  const Aabb2& box = space.sampling_box();
  const double max_speed = space.constraints().max_speed;  // [map units per time step], 0 = unlimited
  const double v_max = max_speed > 0.0 ? max_speed : kUnlimitedVMaxFactor * norm(box.hi - box.lo);

  Counters counters;
  std::size_t solutions = 0;
  try {
    auto xy_space = std::make_shared<ob::RealVectorStateSpace>(2);
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0, box.lo.x);
    bounds.setHigh(0, box.hi.x);
    bounds.setLow(1, box.lo.y);
    bounds.setHigh(1, box.hi.y);
    xy_space->setBounds(bounds);
    const std::uint32_t sampler_seed = derive_seed32(request.seed, SeedStream::Sampler);
    xy_space->setStateSamplerAllocator([sampler_seed](const ob::StateSpace* s) -> ob::StateSamplerPtr {
      return std::make_shared<SeededSampler>(s, sampler_seed);
    });
    auto state_space = std::make_shared<ob::SpaceTimeStateSpace>(xy_space, v_max, kTimeWeight);
    if (params.time_bounds == TimeBounds::Goal) state_space->setTimeBounds(space.t0(), space.t_max());

    auto si = std::make_shared<ob::SpaceInformation>(state_space);
    const SpaceTimeStateMap map{params.segment_length};
    auto checker = std::make_shared<StateChecker<SpaceTimeStateMap>>(si.get(), space.validator(), map, counters);
    si->setStateValidityChecker(checker);
    si->setMotionValidator(
        std::make_shared<SamplingMotionValidator<SpaceTimeStateMap>>(si.get(), *checker, map, max_speed, counters));
    si->setup();
    stats.resolution = params.segment_length;

    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> start(state_space);
    map.write(problem.initial, start.get());
    pdef->addStartState(start);
    pdef->setGoal(
        std::make_shared<SpaceTimeGoal>(si, space, map, derive_seed64(request.seed, SeedStream::Goal), counters));
    // Called by ST-RRT* for every improving solution; its cost is the arrival time [time steps]. Each
    // one also goes into result.progress with our cost (length in (x, y, t), time weight 1) and
    // length_xy, for the anytime curves (bench --anytime-plot); only the returned path is validated.
    pdef->setIntermediateSolutionCallback(
        [&](const ob::Planner*, const std::vector<const ob::State*>& states, const ob::Cost cost) {
          Path p;
          p.reserve(states.size());
          for (const ob::State* st : states) p.push_back(map.to_xyt(st));
          result.progress.push_back({run.elapsed_s() * 1000.0, length_xyt(p, 1.0), length_xy(p)});
          if (solutions++ == 0) {
            stats.first_solution_ms = run.elapsed_s() * 1000.0;
            stats.first_arrival_t = cost.value();
          }
        });

    // Every ompl::RNG draws its seed from OMPL's process-wide sequence when constructed, and the one
    // of ST-RRT*'s time sampler (ConditionalStateSampler) cannot be re-seeded afterwards: re-seed the
    // sequence from the request, then construct, under one lock (docs/ompl-peer.md, "Seeding").
    std::shared_ptr<SeededStrrt> planner;
    {
      const std::lock_guard<std::mutex> lock(ompl_seed_sequence_mutex());
      ompl::RNG::setSeed(derive_seed32(request.seed, SeedStream::RngSequence));
      planner = std::make_shared<SeededStrrt>(si, derive_seed32(request.seed, SeedStream::Rrt));
      planner->setRange(params.range);
      planner->setProblemDefinition(pdef);
      planner->setup();
    }

    // Stop at the first solution (unless anytime), at the deadline, or after max-iterations ST-RRT*
    // iterations (its loop evaluates the condition once before each).
    const std::size_t iteration_cap = static_cast<std::size_t>(limits.max_iterations);
    const SeededStrrt* p = planner.get();
    ob::PlannerTerminationCondition ptc([p, iteration_cap, anytime, &solutions] {
      return p->iterations() >= iteration_cap || (!anytime && solutions > 0);
    });
    ptc = ob::plannerOrTerminationCondition(
        ptc, ob::timedPlannerTerminationCondition(std::max(0.0, deadline_s - run.elapsed_s())));
    const ob::PlannerStatus status = planner->solve(ptc);

    result.iterations = planner->iterations();
    result.tree_nodes = planner->tree_size();
    copy_counters(counters, stats);
    stats.solutions = solutions;
    stats.goal_time_rejections = counters.goal_time_rejections;

    if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) {
      const std::string time_limit = anytime_deadline
                                         ? " within anytime " + std::to_string(params.anytime_ms) + " ms"
                                         : " within time-limit " + std::to_string(limits.time_limit_s) + " s";
      const std::string note =
          counters.goal_time_rejections == 0
              ? ""
              : "; " + std::to_string(counters.goal_time_rejections) +
                    " tree connections reached a goal region outside its time interval (ST-RRT* chooses goal "
                    "times itself, ignoring the goal's time interval)";
      return run.finish_unsolved(status, result.iterations >= iteration_cap, time_limit, note);
    }
    Path path = solution_path(*pdef, map);
    if (!path.empty()) stats.arrival_t = path.back().t;
    return run.finish_with_path(std::move(path));
  } catch (const ompl::Exception& e) {
    return run.finish(PlanStatus::Failed, std::string("OMPL error: ") + e.what());
  }
}

std::unique_ptr<Planner> make_ompl_strrt() { return std::make_unique<OmplStrrtPlanner>(); }

}  // namespace

PlannerInfo ompl_strrt_info() {
  return {kName, "OMPL ST-RRT* (SpaceTimeStateSpace, sampling motion validator)", OmplStrrtParams::table().specs(),
          &make_ompl_strrt};
}

}  // namespace mortonplan::ompl_detail
