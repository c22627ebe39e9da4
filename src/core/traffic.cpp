#include "mortonplan/core/traffic.hpp"

#include <array>
#include <cassert>
#include <utility>

namespace mortonplan {
namespace {

constexpr std::array<std::pair<LightColor, std::string_view>, 5> kColorNames = {{
    {LightColor::Red, "red"},
    {LightColor::RedYellow, "redYellow"},
    {LightColor::Green, "green"},
    {LightColor::Yellow, "yellow"},
    {LightColor::Inactive, "inactive"},
}};

}  // namespace

std::string_view light_color_name(LightColor c) {
  for (const auto& [color, name] : kColorNames)
    if (color == c) return name;
  return "?";
}

std::optional<LightColor> parse_light_color(std::string_view name) {
  for (const auto& [color, n] : kColorNames)
    if (n == name) return color;
  return std::nullopt;
}

std::int64_t TrafficLight::cycle_length() const {
  std::int64_t total = 0;
  for (const LightPhase& p : cycle) total += p.duration;
  return total;
}

LightColor TrafficLight::color_at(std::int64_t step) const {
  if (!active || cycle.empty()) return LightColor::Inactive;
  const std::int64_t length = cycle_length();
  assert(length > 0);
  // Position in the cycle, in [0, length), for steps before the offset too.
  std::int64_t at = (step - time_offset) % length;
  if (at < 0) at += length;
  for (const LightPhase& p : cycle) {
    if (at < p.duration) return p.color;
    at -= p.duration;
  }
  return cycle.back().color;  // not reached: at < length
}

bool is_speed_limit_sign(std::string_view sign_id) { return sign_id == "274" || sign_id == "R2-1"; }

}  // namespace mortonplan
