#pragma once
// CommonRoad's traffic control elements (2020a): traffic lights with their cycle, and traffic signs
// with their elements. Plain value types; lanelets refer to them by id (Lanelet::traffic_light_refs,
// Lanelet::traffic_sign_refs, StopLine). What the planners make of them is defined in
// docs/semantics.md ("Traffic rules").

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mortonplan/core/vec2.hpp"

namespace mortonplan {

/// A traffic light's colours (CommonRoad's trafficLightColor, plus commonroad-io's "inactive").
enum class LightColor { Red, RedYellow, Green, Yellow, Inactive };

/// CommonRoad's spelling ("red", "redYellow", "green", "yellow", "inactive").
std::string_view light_color_name(LightColor c);
/// The colour of a CommonRoad spelling; nullopt when it is none of them.
std::optional<LightColor> parse_light_color(std::string_view name);

/// One phase of a light's cycle.
struct LightPhase {
  std::int64_t duration = 1;  ///< [time steps], >= 1
  LightColor color = LightColor::Red;
  bool operator==(const LightPhase&) const = default;
};

struct TrafficLight {
  std::int64_t id = 0;
  /// The phases in order; the cycle repeats. Non-empty.
  std::vector<LightPhase> cycle;
  /// The cycle starts (its first phase begins) at this time step [time steps], >= 0.
  std::int64_t time_offset = 0;
  std::optional<Vec2> position;  ///< where it stands [m]; informational
  /// CommonRoad's `direction` ("right", "straight", "left", "leftStraight", "straightRight",
  /// "leftRight", "all"); empty when not given. Informational.
  std::string direction;
  bool active = true;  ///< an inactive light shows nothing and binds no one

  /// The cycle's length [time steps] (sum of the phase durations).
  std::int64_t cycle_length() const;
  /// The colour shown during time step `step` [time steps], i.e. on [step, step + 1): before the
  /// offset the cycle is extended backwards (the light is taken to have run its cycle before the
  /// scenario's start). Inactive for an inactive light.
  LightColor color_at(std::int64_t step) const;
  bool operator==(const TrafficLight&) const = default;
};

/// One element of a sign: its id in the national catalogue (e.g. "274" (DE) or "R2-1" (US): a speed
/// limit) and its additional values (e.g. the limit) as written.
struct TrafficSignElement {
  std::string sign_id;
  std::vector<std::string> additional_values;
  bool operator==(const TrafficSignElement&) const = default;
};

struct TrafficSign {
  std::int64_t id = 0;
  std::vector<TrafficSignElement> elements;  ///< non-empty
  std::optional<Vec2> position;              ///< [m]; informational
  bool is_virtual = false;                   ///< not physically present (CommonRoad `virtual`)
  bool operator==(const TrafficSign&) const = default;
};

/// Whether a sign element id is a maximum-speed limit whose first additional value is the limit in
/// m/s: "274" (Germany, CommonRoad's 2020a catalogue) and "R2-1" (USA, as the 2020a NGSIM scenarios
/// write it).
bool is_speed_limit_sign(std::string_view sign_id);

}  // namespace mortonplan
