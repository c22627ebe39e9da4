#pragma once
// The traffic-light rule (docs/semantics.md, "Traffic rules"): while a light shows red (or
// red-and-yellow, or, when asked, yellow), the stop line of every lanelet that refers to it is a
// space-time obstacle. The exact test of a state and of a linear motion of a disc against it.
//
// A lanelet refers to a light through its trafficLightRef or its stop line's; its stop line is the
// one given (two points), else the lanelet's end (the last points of its left and right bounds). A
// light's colour during time step k [time steps] is TrafficLight::color_at(k); a binding phase that
// runs from step s for d steps binds on the closed interval [s, s + d] of continuous time (so the
// instant it turns green is still bound, as an obstacle's existence interval is closed). A disc of
// radius r at (x, y, t) breaks the rule when it touches (distance <= r) a stop line whose light
// binds at t; a motion breaks it when one of its states does. Inactive lights bind no one.
// Cost: linear in the number of stop lines (tens in real scenarios), each one box test first.
// Thread safety: build once; const methods may run concurrently.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "mortonplan/core/deadline.hpp"
#include "mortonplan/core/scenario.hpp"
#include "mortonplan/core/state.hpp"
#include "mortonplan/core/traffic.hpp"

namespace mortonplan {

class StopLines {
 public:
  struct Options {
    bool stop_at_yellow = false;  ///< yellow binds too (red and red-and-yellow always do)
  };
  /// Where a state or motion breaks the rule.
  struct Crossing {
    std::int64_t lanelet = 0;            ///< whose stop line
    std::int64_t light = 0;              ///< the light that binds it
    double t = 0.0;                      ///< an instant of the contact while bound [time steps]
    LightColor color = LightColor::Red;  ///< the colour then
  };

  StopLines() = default;
  /// The stop lines of the lanelets that refer to an active light with a binding colour in its
  /// cycle. radius: the vehicle disc's [map units], >= 0. Checks `deadline` once per lanelet.
  StopLines(const Scenario& scenario, double radius, const Options& options, const Deadline& deadline = Deadline());

  bool empty() const { return lines_.empty(); }
  std::size_t size() const { return lines_.size(); }
  const Options& options() const { return options_; }

  /// The rule at one state.
  std::optional<Crossing> check_state(const StateXYT& s) const;
  /// The rule along the linear motion a -> b (a.t <= b.t): the first stop line found that the disc
  /// touches while it is bound.
  std::optional<Crossing> check_motion(const StateXYT& a, const StateXYT& b) const;

  /// Whether `light` binds at some instant of the closed interval [t0, t1] [time steps], and the
  /// earliest such instant (the interval's start or a binding phase's). Public for tests.
  std::optional<double> first_bound(std::size_t light, double t0, double t1) const;

 private:
  struct Line {
    Vec2 q0, q1;
    std::int64_t lanelet;
    std::size_t light;  ///< index into lights_
  };
  Options options_;
  double r_ = 0.0;
  std::vector<TrafficLight> lights_;
  std::vector<Line> lines_;
  bool binds(LightColor c) const {
    return c == LightColor::Red || c == LightColor::RedYellow || (options_.stop_at_yellow && c == LightColor::Yellow);
  }
};

}  // namespace mortonplan
