// The CommonRoad 2020a enumerations the writer keeps to (the scenario XSD's obstacle types, environment
// obstacle types and scenario tags); a value outside them is written as the XSD's fallback or left out
// (docs/commonroad.md, "What the writer emits").
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <string_view>

namespace mortonplan::detail {

constexpr std::array<std::string_view, 4> kStaticTypes = {"unknown", "parkedVehicle", "constructionZone",
                                                          "roadBoundary"};
constexpr std::array<std::string_view, 10> kDynamicTypes = {
    "unknown", "car", "truck", "bus", "motorcycle", "bicycle", "pedestrian", "priorityVehicle", "train", "taxi"};
constexpr std::array<std::string_view, 3> kEnvironmentTypes = {"building", "pillar", "median_strip"};
constexpr std::array<std::string_view, 28> kTags = {"interstate",
                                                    "highway",
                                                    "urban",
                                                    "comfort",
                                                    "critical",
                                                    "evasive",
                                                    "cut_in",
                                                    "illegal_cutin",
                                                    "intersection",
                                                    "lane_change",
                                                    "lane_following",
                                                    "merging_lanes",
                                                    "multi_lane",
                                                    "no_oncoming_traffic",
                                                    "oncoming_traffic",
                                                    "parallel_lanes",
                                                    "race_track",
                                                    "roundabout",
                                                    "rural",
                                                    "simulated",
                                                    "single_lane",
                                                    "slip_road",
                                                    "speed_limit",
                                                    "traffic_jam",
                                                    "turn_left",
                                                    "turn_right",
                                                    "two_lane",
                                                    "emergency_braking"};

template <std::size_t N>
bool among(const std::array<std::string_view, N>& list, std::string_view v) {
  return std::find(list.begin(), list.end(), v) != list.end();
}

}  // namespace mortonplan::detail
