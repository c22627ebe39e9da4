// Shared pieces of the OMPL peer planners (mortonplan/peers/detail/ompl_common.hpp).

#include "mortonplan/peers/detail/ompl_common.hpp"

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/core/splitmix64.hpp"
#include "mortonplan/core/vehicle.hpp"
#include "mortonplan/planner/pm_steering.hpp"

namespace mortonplan::ompl_detail {

std::uint64_t derive_seed64(std::uint64_t seed, SeedStream stream) {
  return splitmix64(splitmix64(seed) ^ (static_cast<std::uint64_t>(stream) * 0xD1B54A32D192ED03ULL));
}

std::uint32_t derive_seed32(std::uint64_t seed, SeedStream stream) {
  const auto s = static_cast<std::uint32_t>(derive_seed64(seed, stream) >> 32);
  return s == 0 ? 1u : s;
}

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

std::mutex& ompl_seed_sequence_mutex() {
  static std::mutex m;
  return m;
}

namespace {

/// The result's OMPL statistics with the process seed, which is set (once per process) before the
/// planning space is built: a first request whose set-up throws still seeds the process.
OmplStats& seeded_stats(PlanResult& result, std::uint64_t request_seed) {
  const OmplProcessSeed& process_seed = ompl_process_init(request_seed);
  OmplStats& stats = result.stats.ompl.emplace();
  stats.global_seed = process_seed.effective;
  stats.global_seed_preempted = process_seed.preempted;
  return stats;
}

}  // namespace

PeerRun::PeerRun(const PlanRequest& request)
    : started(std::chrono::steady_clock::now()),
      stats(seeded_stats(result, request.seed)),
      limits(CommonParams::from(request.params)),
      space(request, Deadline(started, limits.time_limit_s)) {}

double PeerRun::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
}

PlanResult PeerRun::finish(PlanStatus status, std::string message) {
  result.status = status;
  result.message = std::move(message);
  result.time_ms = elapsed_s() * 1000.0;
  return std::move(result);
}

void copy_counters(const Counters& counters, OmplStats& stats) {
  stats.validity_checks = counters.validity_checks;
  stats.motion_checks = counters.motion_checks;
  stats.motions_rejected_time = counters.motions_rejected_time;
  stats.motions_rejected_speed = counters.motions_rejected_speed;
  stats.motions_rejected_rules = counters.motions_rejected_rules;
  stats.motions_rejected_state = counters.motions_rejected_state;
  stats.goal_samples = counters.goal_samples;
}

std::optional<PlanResult> PeerRun::settle_space() {
  if (space.sampling_box().empty()) return finish(PlanStatus::Failed, "empty sampling box");
  if (!(space.t_max() > space.t0())) {
    return finish(PlanStatus::Failed, "latest goal time " + std::to_string(space.t_max()) +
                                          " is not after the initial time " + std::to_string(space.t0()));
  }
  return std::nullopt;
}

std::optional<PlanResult> PeerRun::settle_before_planning() {
  const PlanningProblem& problem = space.problem();
  if (problem.goal_reached(problem.initial)) {
    const Path path{problem.initial};
    if (validate_path(space.validator(), problem, path).valid) {
      result.path = path;
      result.tree_nodes = 1;
      return finish(PlanStatus::Solved, "");
    }
  }
  return settle_space();
}

std::optional<PlanResult> PeerRun::settle_before_planning_pm(Vec2 initial_velocity) {
  const PlanningProblem& problem = space.problem();
  const double heading = pm_heading(initial_velocity, problem.initial_orientation.value_or(0.0));
  if (const auto v = space.validator().check_pm_state(problem.initial, heading))
    return finish(PlanStatus::Failed, "initial state invalid: " + v->detail);
  if (pm_in_goal(space, PmState{problem.initial, initial_velocity})) {
    const Path path{problem.initial};
    const std::vector<Vec2> velocity{initial_velocity};
    if (validate_trajectory(space.validator(), problem, path, velocity).valid) {
      result.path = path;
      result.velocity = velocity;
      result.tree_nodes = 1;
      return finish(PlanStatus::Solved, "");
    }
  }
  return settle_space();
}

PlanResult PeerRun::finish_unsolved(const ob::PlannerStatus& status, bool iteration_cap_hit,
                                    const std::string& time_limit, const std::string& note) {
  if (status == ob::PlannerStatus::INVALID_START) {
    const auto v = space.validator().check_state(space.problem().initial);
    return finish(PlanStatus::Failed, "initial state invalid" + (v ? ": " + v->detail : std::string()));
  }
  std::string why = "no exact solution";
  if (iteration_cap_hit) {
    why += " within max-iterations " + std::to_string(limits.max_iterations);
  } else if (status == ob::PlannerStatus::TIMEOUT || status == ob::PlannerStatus::APPROXIMATE_SOLUTION) {
    why += time_limit;
  } else {
    why += " (OMPL status: " + status.asString() + ")";
  }
  return finish(PlanStatus::Failed, why + note);
}

PlanResult PeerRun::finish_with_path(Path path) { return finish_with_trajectory(std::move(path), {}); }

PlanResult PeerRun::finish_with_trajectory(Path path, std::vector<Vec2> velocity) {
  const ValidationReport report = velocity.empty()
                                      ? validate_path(space.validator(), space.problem(), path)
                                      : validate_trajectory(space.validator(), space.problem(), path, velocity);
  if (!report.valid) {
    stats.invalid_path = true;
    if (report.waypoint) stats.invalid_waypoint = *report.waypoint;
    stats.invalid_path_waypoints = path.size();
    return finish(PlanStatus::Failed, "OMPL path invalid under exact semantics: " + report.reason);
  }
  result.path = std::move(path);
  result.velocity = std::move(velocity);
  return finish(PlanStatus::Solved, "");
}

}  // namespace mortonplan::ompl_detail
