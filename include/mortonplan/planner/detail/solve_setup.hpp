#pragma once
// Pieces every space-time planner's solve() shares (st-connect, rrt-star, st-rrt-star): the clock
// with the deadline and the anytime budget, the final re-validation, and the anytime bookkeeping of
// the best solution so far. Internal.

#include <chrono>
#include <optional>
#include <string>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/planning_space.hpp"
#include "mortonplan/planner/rrt.hpp"
#include "mortonplan/planner/steering.hpp"

namespace mortonplan::detail {

/// The wall clock of one solve(): the request's deadline (run_planner's, started at its entry), else
/// one started at construction from `time-limit`.
class SolveClock {
 public:
  using Clock = Deadline::Clock;
  SolveClock(const CommonParams& limits, const std::optional<Deadline>& given)
      : deadline_(given ? *given : Deadline::from_now(limits.time_limit_s)), poller_(deadline_) {}
  /// Since the start [ms].
  double elapsed_ms() const { return deadline_.elapsed_ms(); }
  bool expired() const { return deadline_.expired(); }
  /// expired(), asked from a search loop at every step (an iteration, a motion of a connection): the
  /// clock is read at every 16th step (DeadlinePoller; docs/planners.md, "Time limits").
  bool poll() const { return poller_.expired(); }
  /// The deadline passed (polled), or (once `solved`) the anytime budget [ms] since the start.
  bool stop(bool solved, double anytime_ms) const { return poll() || (solved && deadline_.elapsed_ms() >= anytime_ms); }
  /// "time limit reached" or "iteration limit reached", for a search that found nothing.
  std::string failure() const { return expired() ? "time limit reached" : "iteration limit reached"; }
  /// What set-up work checks (PlanningSpace).
  const Deadline& deadline() const { return deadline_; }

 private:
  Deadline deadline_;
  mutable DeadlinePoller poller_;  // when to read the clock next: counting state, not a result
};

/// The opening of a space-time planner's solve(): its limits, its clock (started before the planning
/// space is built, so that set-up counts toward the run's time), the space with its validator and
/// problem, and the steering parameters.
struct SolveSetup {
  SolveSetup(const PlanRequest& request, const RrtParams& params)
      : limits(CommonParams::from(request.params)),
        clock(limits, request.deadline),
        space(request, clock.deadline()),
        validator(space.validator()),
        problem(space.problem()),
        steer(steer_params_for(space, params.step, params.time_weight)) {}
  /// The end of every finish: the path re-validated (validate_or_fail, below) and the run's time.
  void conclude(PlanResult& r) const;
  /// The start state's violation as a Failed result's message, if it breaks a rule.
  std::optional<std::string> start_invalid() const {
    if (auto v = validator.constraints().point_mass
                     ? validator.check_pm_state(problem.initial, problem.initial_orientation.value_or(0.0))
                     : validator.check_state(problem.initial))
      return "start state invalid: " + v->detail;
    return std::nullopt;
  }

  const CommonParams limits;
  const SolveClock clock;
  const PlanningSpace space;
  const MotionValidator& validator;
  const PlanningProblem& problem;
  const SteerParams steer;
};

/// A Solved result's path must pass validate_path: otherwise (planner and validator disagree, which
/// must not happen) the result becomes Failed with the reason and no path. Never returns an invalid
/// path.
inline void validate_or_fail(PlanResult& r, const MotionValidator& validator, const PlanningProblem& problem) {
  if (r.status != PlanStatus::Solved) return;
  const ValidationReport report = validator.constraints().point_mass
                                      ? validate_trajectory(validator, problem, r.path, r.velocity)
                                      : validate_path(validator, problem, r.path);
  if (report.valid) return;
  r.path.clear();
  r.velocity.clear();
  r.status = PlanStatus::Failed;
  r.message = "internal error: planned path failed validation: " + report.reason;
}

/// The memo statistics of a planner whose store answers nearest-neighbour queries only (rrt-star,
/// st-rrt-star): the store's answers are the queries the index did not make.
template <class Memo>
void add_nn_memo_stats(PlanResult& result, const SearchStats& search, const Memo& memo) {
  if constexpr (Memo::enabled) {
    MemoSearchStats m;
    m.memo_nn_hits = search.nn_queries - search.kd_queries;
    result.stats.memo = m;
    memo.add_stats(result.stats);
  }
}

inline void SolveSetup::conclude(PlanResult& r) const {
  validate_or_fail(r, validator, problem);
  r.time_ms = clock.elapsed_ms();
}

/// An anytime planner's best solution so far: each solution better than the best before it goes into
/// result.progress (and the first into AnytimeStats).
class AnytimeBest {
 public:
  AnytimeBest(PlanResult& result, AnytimeStats& stats, const SolveClock& clock)
      : result_(result), stats_(stats), clock_(clock) {}
  bool found() const { return !result_.progress.empty(); }
  /// Offers a solution of `cost`; `length_xy()` is called only when it is the new best. True then.
  template <class LengthXy>
  bool offer(double cost, LengthXy&& length_xy) {
    if (found() && !(cost < result_.progress.back().cost)) return false;
    result_.progress.push_back({clock_.elapsed_ms(), cost, length_xy()});
    if (result_.progress.size() == 1) {
      stats_.first_solution_ms = result_.progress.back().time_ms;
      stats_.first_cost = cost;
      stats_.first_length_xy = result_.progress.back().length_xy;
    } else {
      ++stats_.improvements;
    }
    return true;
  }

 private:
  PlanResult& result_;
  AnytimeStats& stats_;
  const SolveClock& clock_;
};

}  // namespace mortonplan::detail
