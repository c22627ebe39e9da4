#pragma once
// Every constraint of one motion between two waypoints (docs/semantics.md): forward time, speed,
// map bounds, road keeping, lane direction, speed limits and traffic lights, collisions. Planners and the path
// validator share it, so what a planner accepts is exactly what the validator accepts. Thread safety: const methods may
// be called concurrently.

#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "mortonplan/collision/collision_world.hpp"
#include "mortonplan/collision/drivable_area.hpp"
#include "mortonplan/collision/lane_rules.hpp"
#include "mortonplan/collision/stop_lines.hpp"
#include "mortonplan/core/constraints.hpp"
#include "mortonplan/core/scenario.hpp"

namespace mortonplan {

enum class ViolationKind {
  TimeNotIncreasing,
  Speed,
  OutOfBounds,
  OffRoad,
  WrongWay,    ///< against a lanelet's direction (Constraints::lane_direction)
  SpeedLimit,  ///< faster than a lanelet's posted limit (Constraints::speed_limits)
  RedLight,    ///< on a stop line while its light binds (Constraints::traffic_lights)
  Collision,
  NotAtStart,
  GoalNotReached,
  Empty,
  Acceleration,  ///< a point-mass step needs |a| > max_accel (Constraints::point_mass)
  NotAStep       ///< point mass: consecutive states not one time step apart, or not one constant-input step
};

struct Violation {
  ViolationKind kind = ViolationKind::Collision;
  std::optional<std::int64_t> obstacle_id;
  std::optional<double> t;  ///< [time steps]
  std::string detail;       ///< one line, human readable
};

class MotionValidator {
 public:
  /// Keeps a reference to scenario: it must outlive the validator. collision: the broad phase of
  /// the collision world (the same answers with each; the default is what `validate` uses).
  /// deadline: checked while the collision world and the drivable area are built (throws
  /// TimeLimitReached once it passed).
  MotionValidator(const Scenario& scenario, const Constraints& constraints,
                  CollisionBackend collision = CollisionBackend::Bvh, const Deadline& deadline = Deadline());

  /// Bounds, road, traffic lights and collision at one state.
  std::optional<Violation> check_state(const StateXYT& s) const;
  /// The whole motion a->b: a.t < b.t, speed, bounds and road along the segment, collisions.
  std::optional<Violation> check_motion(const StateXYT& a, const StateXYT& b) const;
  /// Cheap tests only (time, speed, bounds, road), no collision query.
  std::optional<Violation> check_motion_kinematics(const StateXYT& a, const StateXYT& b) const;
  /// The Collision violation a hit stands for (its message names the clearance when there is one).
  Violation collision_violation(const CollisionHit& hit) const;
  /// The kind of check_state's violation, without its message.
  std::optional<ViolationKind> state_fault(const StateXYT& s) const;
  /// The planners' hot path: the kind of check_motion's violation (the same tests in the same
  /// order, so the same kind), without building its message.
  std::optional<ViolationKind> motion_fault(const StateXYT& a, const StateXYT& b) const;
  /// The kind of check_motion_kinematics' violation, without its message.
  std::optional<ViolationKind> kinematic_fault(const StateXYT& a, const StateXYT& b) const;

  /// With the point-mass model (Constraints::point_mass): every constraint of one step of constant
  /// acceleration from state a with velocity va to state b with velocity vb [map units per time step]
  /// (docs/semantics.md, "Vehicle dynamics"): b.t = a.t + 1 and b = a + (va + vb) / 2 (within
  /// kPmStepTolerance), |vb - va| <= max_accel, |va|, |vb| <= max_speed (the speed is convex along the
  /// step, so its ends bound it) and the lanes' speed limits the chord touches; then the chord's own
  /// checks (check_motion_kinematics: bounds, road, lane direction, lights), the rectangle on the road
  /// while road keeping (DrivableArea::contains_pm_step, its heading `rest_heading` [rad] while at
  /// rest) and collisions of the chord, whose disc is grown by the step's largest distance from it
  /// (pm_chord_deviation(max_accel), built into the collision world), so that the curved step is covered.
  std::optional<Violation> check_pm_step(const StateXYT& a, Vec2 va, const StateXYT& b, Vec2 vb,
                                         double rest_heading) const;
  /// The planners' form: the kind of check_pm_step's violation, without its message.
  std::optional<ViolationKind> pm_step_fault(const StateXYT& a, Vec2 va, const StateXYT& b, Vec2 vb,
                                             double rest_heading) const;
  /// check_pm_step's tests before the collision query.
  std::optional<ViolationKind> pm_kinematic_fault(const StateXYT& a, Vec2 va, const StateXYT& b, Vec2 vb,
                                                  double rest_heading) const;
  /// How far a step's end may lie from a + (va + vb) / 2 [map units]: rounding of the planners' own
  /// steps, far below CommonRoad's 0.02 tolerance.
  static constexpr double kPmStepTolerance = 1e-6;
  /// The body against obstacles, with the point-mass model: the rectangle covered by kPmCoverDiscs
  /// discs of radius Constraints::radius (core/vehicle.hpp pm_cover_radius, pm_cover_offset) along the
  /// heading. Over a step each disc's centre strays from its chord by at most
  /// pm_chord_deviation(max_accel) + pm_offset_deviation(offset, turn), the turn being the heading's
  /// change over the step; the collision world's discs are grown by that bound for the outermost
  /// offset and a turn of kPmHeadingCap [rad], and a step that turns more is split in time
  /// (kPmSplitDepth halvings at most; a step that still turns more, e.g. one whose velocity passes
  /// through 0, is refused).
  static constexpr double kPmHeadingCap = 0.03;
  static constexpr int kPmSplitDepth = 6;
  /// The obstacle id of pm_collision's refusal of a sweep it cannot bound (no obstacle has it).
  static constexpr std::int64_t kUnboundedSweep = std::numeric_limits<std::int64_t>::min();
  /// With the point-mass model: check_state, the rectangle on the road (while road keeping) and the
  /// body's discs against obstacles, at state s with heading `heading` [rad].
  std::optional<Violation> check_pm_state(const StateXYT& s, double heading) const;
  /// A collision of the body's discs at state s, heading `heading` [rad], or nullopt.
  std::optional<CollisionHit> pm_state_collision(const StateXYT& s, double heading) const;
  /// A collision of the body over one point-mass step (check_pm_step's), or nullopt; `report`: the
  /// earliest contact of the first disc that collides (else any hit, obstacle id 0).
  std::optional<CollisionHit> pm_collision(const StateXYT& a, Vec2 va, const StateXYT& b, Vec2 vb, double rest_heading,
                                           bool report, int depth = 0) const;

  const CollisionWorld& collision() const { return world_; }
  const DrivableArea& drivable_area() const { return area_; }
  /// The lanelets' directions and speed limits (empty unless Constraints::lane_direction or
  /// Constraints::speed_limits binds somewhere).
  const LaneRules& lane_rules() const { return lanes_; }
  /// The stop lines of the traffic lights (empty unless Constraints::traffic_lights binds somewhere).
  const StopLines& stop_lines() const { return lights_; }
  const Constraints& constraints() const { return constraints_; }
  const Scenario& scenario() const { return *scenario_; }
  /// The collision world's broad phase (the constructor's `collision`).
  CollisionBackend backend() const { return backend_; }

 private:
  const Scenario* scenario_;
  Constraints constraints_;
  CollisionBackend backend_;
  CollisionWorld world_;
  DrivableArea area_;
  LaneRules lanes_;
  StopLines lights_;
  Violation red_light_violation(const StopLines::Crossing& c) const;
  /// A point-mass step's chord: bounds (on the curve itself), the centre on the road, the lane
  /// direction, the lights (its speeds are judged at its ends instead).
  std::optional<ViolationKind> pm_chord_fault(const StateXYT& a, Vec2 va, const StateXYT& b, Vec2 vb) const;
  /// The violation of kind `kind` of the chord a -> b, with check_motion_kinematics' message when it
  /// finds that kind, else a generic one.
  Violation chord_violation(const StateXYT& a, const StateXYT& b, ViolationKind kind) const;
};

}  // namespace mortonplan
