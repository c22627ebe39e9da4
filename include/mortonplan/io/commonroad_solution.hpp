#pragma once
// CommonRoad solution files (commonroad-io's CommonRoadSolution_schema.xsd): a planned path written
// as a point-mass (PM) trajectory of states at the scenario's integer time steps, and read back.
// docs/commonroad.md, "Solution files", gives the resampling rule, the units and what a CommonRoad
// solution checker makes of such a trajectory.
//
// Units: positions in map units (metres for CommonRoad), velocities in map units per second
// (per-step velocity / Scenario::dt), times in time steps.
// Errors: InputError, one line; the reader's are "FILE:LINE: <element path>: <what was expected>",
// as the scenario reader's (commonroad_reader.hpp).
// Thread safety: the functions are reentrant (no shared state).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mortonplan/core/files.hpp"
#include "mortonplan/core/scenario.hpp"
#include "mortonplan/core/state.hpp"

namespace mortonplan {

/// The cost function id written: JB1, one of those commonroad-io accepts for the PM model.
inline constexpr std::string_view kSolutionCostId = "JB1";

/// One state of a solution trajectory: the path's position at an integer time step and its velocity
/// there (docs/commonroad.md, "Solution files").
struct SolutionState {
  std::int64_t step = 0;  ///< [time steps]
  double x = 0.0;         ///< [map units]
  double y = 0.0;         ///< [map units]
  double vx = 0.0;        ///< [map units per second]
  double vy = 0.0;        ///< [map units per second]
  bool operator==(const SolutionState&) const = default;
};

/// The states written for `path` (dt [s per time step] converts the velocities):
/// - one state at every integer step k from path.front().t (which must be a whole step) to
///   K = ceil(path.back().t);
/// - the position at k <= path.back().t is the path's at t = k (a waypoint's own coordinates when
///   one lies at k, else the linear interpolation of the segment that contains k); when the path
///   ends between steps, the state at K holds the last waypoint's position: the vehicle waits
///   there, so the last state stays in the goal region, and K, like the arrival, lies in the goal's
///   integer time interval;
/// - the velocity at k is that of the motion that starts at k (the right-hand derivative, the
///   segment with w_i.t <= k < w_{i+1}.t); at the last state, that of the motion that arrives at
///   it: the last segment's when the path ends at K, 0 (waiting) when it ends before K.
/// A path of one waypoint gives one state of velocity 0.
/// Throws InputError ("solution: ...") for an empty path, non-finite values, a first time that is
/// not a whole step, times that do not strictly increase, steps outside xs:int [0, 2147483647], or
/// more than 10^7 states.
std::vector<SolutionState> solution_states(const Path& path, double dt);
/// A point-mass trajectory's states as they are (Constraints::point_mass: `path` holds a state at
/// every whole time step, `velocity` their velocities [map units per step], converted to [map units
/// per second]); solution_states(path, dt) when `velocity` is empty. Throws InputError ("solution:
/// ...") for sizes that differ, non-finite values and times that are not consecutive whole steps.
std::vector<SolutionState> solution_states(const Path& path, std::span<const Vec2> velocity, double dt);

/// The states' positions as a path (x, y, t = step), linear between states: the trajectory a
/// solution file describes, in the form validate_path checks.
Path solution_path(const std::vector<SolutionState>& states);

/// A CommonRoadSolution document with one pmTrajectory for scenario.problems[problem_index]:
/// root attributes benchmark_id = "PM1:JB1:<scenario.info.benchmark_id>:<scenario.info.version>"
/// (commonroad-io's vehicle:cost:scenario:version form; the version 2020a when the scenario has
/// none) and date (now, UTC, xs:dateTime); pmTrajectory planningProblem = the problem's id; one
/// pmState (x, y, xVelocity, yVelocity, time) per solution_states(path, scenario.dt). Numbers are
/// the shortest fixed-notation text that reads back as the identical double. Throws InputError for
/// a problem index out of range, a scenario without a benchmark id (or one holding ':'), and as
/// solution_states.
/// With `velocity` (a point-mass trajectory) its states are written as they are (solution_states with
/// velocities) and the benchmark id names vehicle type `vehicle_type` (PM1, PM2, PM3).
std::string write_solution_string(const Scenario& scenario, std::size_t problem_index, const Path& path,
                                  std::span<const Vec2> velocity = {}, int vehicle_type = 1);
/// The same, written to `file` whole or not at all (OutputFile, core/files.hpp); also throws
/// InputError "cannot write FILE (<reason>)".
void write_solution(const Scenario& scenario, std::size_t problem_index, const Path& path,
                    const std::filesystem::path& file, std::span<const Vec2> velocity = {}, int vehicle_type = 1);

/// One trajectory of a solution file.
struct SolutionTrajectory {
  std::int64_t planning_problem = 0;  ///< the planningProblem attribute
  std::string kind;                   ///< "pmTrajectory", "ksTrajectory", "stTrajectory" or "mbTrajectory"
  /// (x, y, t = time step) of every state, in file order; steps increase by exactly one.
  Path path;
  /// pmTrajectory: (xVelocity, yVelocity) of every state [map units per second]; empty otherwise.
  std::vector<Vec2> velocity;
};

/// What read_solution reads.
struct SolutionFile {
  /// The scenario's benchmark id: the third field of "VEHICLE:COST:SCENARIO:VERSION", or the whole
  /// attribute when it holds no ':'.
  std::string benchmark_id;
  std::string benchmark_attribute;  ///< the benchmark_id attribute as written
  std::string vehicle;              ///< "PM1", ...; "" for the one-field form
  std::string cost_function;        ///< "JB1", ...; "" for the one-field form
  std::string version;              ///< "2020a", ...; "" for the one-field form
  std::string date;                 ///< the date attribute as written ("" when absent)
  /// At least one; file order; their planning problems are distinct.
  std::vector<SolutionTrajectory> trajectories;

  /// The trajectory for planning problem `id`, or nullptr.
  const SolutionTrajectory* find(std::int64_t id) const;
  /// The point-mass vehicle type the file names ("PM1", "PM2", "PM3"), or nullopt.
  std::optional<int> pm_vehicle_type() const {
    if (vehicle.size() == 3 && vehicle.starts_with("PM") && vehicle[2] >= '1' && vehicle[2] <= '3')
      return vehicle[2] - '0';
    return std::nullopt;
  }
};

/// Reads a CommonRoadSolution file. Reads pmTrajectory, ksTrajectory, stTrajectory and
/// mbTrajectory (of each state x, y and time; xVelocity and yVelocity of pmState); refuses input
/// vectors (pmInputVector, inputVector: no positions to check), a missing or empty benchmark_id, a
/// benchmark id of other than 1 or 4 ':'-separated fields, a file without trajectories, a
/// trajectory without states, two trajectories for one planning problem, a non-integer
/// planningProblem, non-numeric, NaN or infinite numbers, times that are not integers in xs:int's
/// [0, 2147483647] or that do not increase by one from state to state, and a missing or repeated
/// state field. Other elements under the root are ignored. A file over `max_bytes` or holding a NUL
/// byte is refused before it is parsed (core/files.hpp).
SolutionFile read_solution(const std::filesystem::path& file, std::uint64_t max_bytes = kDefaultMaxInputBytes);
/// Same, from text in memory; `name` stands for the file in messages.
SolutionFile read_solution_string(std::string_view xml, std::string_view name);

/// Whether `text` is XML (its first character other than a byte-order mark and white space is '<'):
/// how `mortonplan validate` tells a solution file from a result JSON.
bool looks_like_xml(std::string_view text);
/// Whether a file's text is XML by looks_like_xml, reading only up to its first character other than
/// a byte-order mark and white space; false when it is not a regular file or cannot be read (so that
/// the reader of the other kind names the problem).
bool file_looks_like_xml(const std::filesystem::path& file);

}  // namespace mortonplan
