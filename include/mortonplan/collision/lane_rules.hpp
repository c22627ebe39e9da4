#pragma once
// The rules of a road network that bind a motion where it lies on a lanelet: the lanelet's
// direction and its posted speed limit (docs/semantics.md, "Traffic rules"), and the exact test of
// a motion against them.
//
// Each lanelet is cut into stretches: between consecutive points i, i + 1 of its bounds (resampled
// to equal counts, below), the quad [r_i, r_i+1, l_i+1, l_i] split along a diagonal that lies in
// it into two triangles, each with the direction m_i+1 - m_i of the centre line, m_i = (l_i + r_i) / 2,
// and the lanelet's speed limit (lanelet_speed_limit_mps; none = unlimited).
// A motion a -> b taking dt time steps agrees with a stretch when
// - (lane direction on) the angle between b - a and the stretch's direction is at most the allowed
//   angle: dot(b - a, u) >= |b - a| |u| cos(angle), with cos 90 deg taken as exactly 0 (so a motion
//   across the lane, perpendicular to it, agrees). A stretch whose direction is the zero vector
//   agrees with every direction. With `opposite_both_ways`, a lanelet with an opposite-direction
//   neighbour (adjacentLeft / adjacentRight drivingDir="opposite") agrees with both its direction
//   and the reverse one (overtaking on the oncoming lane);
// - (speed limits on) its planar speed is within the stretch's limit: |b - a| <= limit * dt + 1e-9
//   (the tolerance of the global speed limit), the limit in map units per time step.
// The rules: every point of the segment a - b that lies on some stretch lies on one it agrees with
// (a car on overlapping lanelets, at a junction or on a shared bound, is on one of them and keeps
// its rules); stretches are closed, and each piece of the segment that breaks them but is shorter
// than 1e-4 map units is forgiven (the seam tolerance of road keeping). Points on no stretch are
// free, and so is a motion that does not move in the plane.
//
// Bounds of different point counts are resampled at the union of their normalised arc-length
// parameters (the added points lie on the bounds' segments up to rounding). A quad whose two
// triangulations both leave it (a "bow tie": its rungs cross) gives no stretch.
// Thread safety: build once; const methods may run concurrently.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>

#include "mortonplan/core/deadline.hpp"
#include "mortonplan/core/lanelet.hpp"
#include "mortonplan/core/traffic.hpp"
#include "mortonplan/core/vec2.hpp"

namespace mortonplan {

/// The lowest speed limit posted for a lanelet [m/s]: its speed-limit signs (is_speed_limit_sign;
/// the element's first additional value) among `signs`, and 2018b's <speedLimit>; nullopt when it
/// has none. Signs are not carried over to successors: each lanelet states its own.
std::optional<double> lanelet_speed_limit_mps(const Lanelet& lanelet, std::span<const TrafficSign> signs);

class LaneRules {
 public:
  struct Options {
    bool direction = true;            ///< the lane-direction rule
    double max_angle_deg = 90.0;      ///< the allowed angle to the lane's direction [deg], in [0, 180]
    bool opposite_both_ways = false;  ///< lanelets with an opposite neighbour may be driven both ways
    bool speed_limits = false;        ///< the lanelets' speed limits
    double dt = 0.1;                  ///< [s per time step]: converts the limits [m/s] into [map units per step]
  };
  enum class Rule { Direction, SpeedLimit };
  /// Where a motion breaks a rule.
  struct Breach {
    double s = 0.0;            ///< a parameter in [0, 1] along a -> b of a point that breaks it
    std::int64_t lanelet = 0;  ///< the lanelet of a stretch there that the motion disagrees with
    Rule rule = Rule::Direction;
    double angle_deg = 0.0;  ///< the angle between the motion and that stretch's direction [deg]
    double speed = 0.0;      ///< the motion's planar speed [map units per time step]
    double limit = 0.0;      ///< that stretch's speed limit [map units per time step] (SpeedLimit)
  };

  LaneRules();
  /// Checks `deadline` once per lanelet (throws TimeLimitReached). Builds no stretch when neither
  /// rule is on, or when speed limits alone are on and no lanelet has one.
  LaneRules(std::span<const Lanelet> lanelets, std::span<const TrafficSign> signs, const Options& options,
            const Deadline& deadline = Deadline());
  ~LaneRules();
  LaneRules(LaneRules&&) noexcept;
  LaneRules& operator=(LaneRules&&) noexcept;

  bool empty() const;
  std::size_t stretch_count() const;
  const Options& options() const;
  /// How many lanelets have a speed limit (whether or not speed limits are on).
  std::size_t limited_lanelets() const;

  /// The rules above for the planar motion a -> b over dt time steps (dt > 0).
  bool allows(Vec2 a, Vec2 b, double dt) const;
  /// nullopt when allows(a, b, dt); else where and against which lanelet and rule it breaks.
  std::optional<Breach> breach(Vec2 a, Vec2 b, double dt) const;

  /// For steering: the lowest speed limit [map units per time step] of the stretches the segment
  /// a - b touches (+inf when none, or speed limits are off). A motion along the segment, or along
  /// any part of it, at most this fast keeps every speed limit.
  double speed_bound(Vec2 a, Vec2 b) const;
  /// For steering: the planar step d from p (length kept) turned, when no stretch at p agrees with
  /// its direction, toward the direction of the stretch at p nearest in angle, to 0.9 of the allowed
  /// angle from it (into the cone, away from its rounding-sensitive edge). d itself when the
  /// direction rule is off, p lies on no stretch, or one there agrees.
  Vec2 steer_direction(Vec2 p, Vec2 d) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mortonplan
