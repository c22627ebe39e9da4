#pragma once
// The driving directions of a road network, and the exact test of a planar motion against them
// (the lane-direction rule; docs/semantics.md, "Traffic rules").
//
// Each lanelet is cut into stretches: between consecutive points i, i + 1 of its bounds (resampled
// to equal counts, below), the quad [r_i, r_i+1, l_i+1, l_i] split along a diagonal that lies in
// it into two triangles, each with the direction m_i+1 - m_i of the centre line, m_i = (l_i + r_i) / 2.
// A motion a -> b agrees with a stretch when the angle between b - a and the stretch's direction is
// at most the allowed angle: dot(b - a, u) >= |b - a| |u| cos(angle), with cos 90 deg taken as
// exactly 0 (so a motion across the lane, perpendicular to it, agrees). A stretch whose direction
// is the zero vector agrees with every motion. With `opposite_both_ways`, a lanelet with an
// opposite-direction neighbour (adjacentLeft / adjacentRight drivingDir="opposite") agrees with
// both its direction and the reverse one (overtaking on the oncoming lane).
// The rule: every point of the segment a - b that lies on some stretch lies on one it agrees with;
// stretches are closed, and each piece of the segment that breaks it but is shorter than 1e-4 map
// units is forgiven (the seam tolerance of road keeping). Points on no stretch are free, and so is
// a motion that does not move in the plane.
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
#include "mortonplan/core/vec2.hpp"

namespace mortonplan {

class LaneDirections {
 public:
  struct Options {
    double max_angle_deg = 90.0;      ///< the allowed angle to the lane's direction [deg], in [0, 180]
    bool opposite_both_ways = false;  ///< lanelets with an opposite neighbour may be driven both ways
  };
  /// Where a motion breaks the rule.
  struct Breach {
    double s = 0.0;            ///< a parameter in [0, 1] along a -> b of a point that breaks it
    std::int64_t lanelet = 0;  ///< the lanelet of a stretch there that the motion disagrees with
    double angle_deg = 0.0;    ///< the angle between the motion and that stretch's direction [deg]
  };

  LaneDirections();
  /// Checks `deadline` once per lanelet (throws TimeLimitReached).
  LaneDirections(std::span<const Lanelet> lanelets, const Options& options, const Deadline& deadline = Deadline());
  ~LaneDirections();
  LaneDirections(LaneDirections&&) noexcept;
  LaneDirections& operator=(LaneDirections&&) noexcept;

  bool empty() const;
  std::size_t stretch_count() const;
  const Options& options() const;

  /// The rule above for the planar motion a -> b.
  bool allows(Vec2 a, Vec2 b) const;
  /// nullopt when allows(a, b); else where and against which lanelet it breaks.
  std::optional<Breach> breach(Vec2 a, Vec2 b) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mortonplan
