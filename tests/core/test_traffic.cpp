// TrafficLight::color_at against the obvious oracle: the cycle written out step by step from its
// offset, extended periodically in both directions.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "mortonplan/core/traffic.hpp"

namespace mortonplan {
namespace {

TEST(TrafficLight, ColorAtMatchesTheCycleWrittenOut) {
  std::mt19937_64 rng(5);
  const LightColor colors[] = {LightColor::Red, LightColor::RedYellow, LightColor::Green, LightColor::Yellow};
  for (int trial = 0; trial < 2000; ++trial) {
    TrafficLight light;
    const int phases = 1 + static_cast<int>(rng() % 5);
    std::vector<LightColor> written;  // one entry per step of one cycle, from the offset
    for (int i = 0; i < phases; ++i) {
      const LightPhase p{1 + static_cast<std::int64_t>(rng() % 7), colors[rng() % 4]};
      light.cycle.push_back(p);
      for (std::int64_t k = 0; k < p.duration; ++k) written.push_back(p.color);
    }
    light.time_offset = static_cast<std::int64_t>(rng() % 30);
    const auto n = static_cast<std::int64_t>(written.size());
    ASSERT_EQ(light.cycle_length(), n);
    for (std::int64_t step = -3 * n - 5; step < 3 * n + 40; ++step) {
      const std::int64_t at = ((step - light.time_offset) % n + n) % n;
      ASSERT_EQ(light.color_at(step), written[static_cast<std::size_t>(at)]) << "trial " << trial << " step " << step;
    }
  }
}

TEST(TrafficLight, InactiveShowsNothing) {
  TrafficLight light;
  light.cycle = {{3, LightColor::Red}};
  EXPECT_EQ(light.color_at(0), LightColor::Red);
  light.active = false;
  EXPECT_EQ(light.color_at(0), LightColor::Inactive);
  EXPECT_EQ(TrafficLight{}.color_at(4), LightColor::Inactive);  // no cycle
}

TEST(TrafficLight, ColourNamesRoundTrip) {
  for (LightColor c :
       {LightColor::Red, LightColor::RedYellow, LightColor::Green, LightColor::Yellow, LightColor::Inactive})
    EXPECT_EQ(parse_light_color(light_color_name(c)), c);
  EXPECT_FALSE(parse_light_color("Red").has_value());
  EXPECT_FALSE(parse_light_color("").has_value());
}

TEST(TrafficSign, SpeedLimitIds) {
  EXPECT_TRUE(is_speed_limit_sign("274"));
  EXPECT_TRUE(is_speed_limit_sign("R2-1"));
  EXPECT_FALSE(is_speed_limit_sign("275"));  // a minimum speed
  EXPECT_FALSE(is_speed_limit_sign("206"));
}

}  // namespace
}  // namespace mortonplan
