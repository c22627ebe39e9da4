// StopLines: the traffic-light rule. Its phase walk against a step-by-step reference built on
// TrafficLight::color_at, and its motion test against dense sampling of the motion.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>
#include <vector>

#include "mortonplan/collision/detail/geometry.hpp"
#include "mortonplan/collision/stop_lines.hpp"

namespace mortonplan {
namespace {

/// An eastbound lanelet over x in [0, 100], y in [0, 4], whose stop line at x = 90 refers to light
/// 31 (the io fixture's cycle: 20 green, 5 yellow, 30 red, offset 7), and a lanelet above it
/// without a light.
Scenario junction(TrafficLight light) {
  Scenario s;
  Lanelet l;
  l.id = 10;
  l.left_bound = {{0, 4}, {100, 4}};
  l.right_bound = {{0, 0}, {100, 0}};
  l.stop_line = StopLine{{{90, 0}, {90, 4}}, "solid", {}, {light.id}};
  s.lanelets.push_back(l);
  Lanelet m = l;
  m.id = 11;
  m.left_bound = {{0, 8}, {100, 8}};
  m.right_bound = {{0, 4}, {100, 4}};
  m.stop_line.reset();
  s.lanelets.push_back(m);
  s.traffic_lights = {light};
  return s;
}

TrafficLight fixture_light() {
  TrafficLight t;
  t.id = 31;
  t.cycle = {{20, LightColor::Green}, {5, LightColor::Yellow}, {30, LightColor::Red}};
  t.time_offset = 7;
  return t;
}

/// The earliest instant of [t0, t1] at which the light binds, step by step: step k's colour holds on
/// the closed interval [k, k + 1].
std::optional<double> reference_first_bound(const TrafficLight& light, bool yellow, double t0, double t1) {
  for (auto k = static_cast<std::int64_t>(std::floor(t0)) - 1; static_cast<double>(k) <= t1; ++k) {
    const LightColor c = light.color_at(k);
    const bool binds = c == LightColor::Red || c == LightColor::RedYellow || (yellow && c == LightColor::Yellow);
    if (binds && static_cast<double>(k + 1) >= t0) return std::max(t0, static_cast<double>(k));
  }
  return std::nullopt;
}

TEST(StopLines, PhasesOfTheFixtureLight) {
  const Scenario s = junction(fixture_light());
  const StopLines lines(s, 0.0, {});
  ASSERT_EQ(lines.size(), 1u);  // lanelet 11 refers to no light
  // Red binds on [-23, 7], [32, 62], [87, 117], ... (the cycle extended before its offset).
  EXPECT_EQ(lines.first_bound(0, 0, 5), 0.0);
  EXPECT_EQ(lines.first_bound(0, 7, 7), 7.0);  // the instant it turns green is still bound
  EXPECT_FALSE(lines.first_bound(0, 7.5, 31.9));
  EXPECT_EQ(lines.first_bound(0, 20, 40), 32.0);
  EXPECT_EQ(lines.first_bound(0, 62, 62), 62.0);
  EXPECT_FALSE(lines.first_bound(0, 62.5, 86.5));
  EXPECT_EQ(lines.first_bound(0, 100, 1e9), 100.0);
  StopLines::Options yellow;
  yellow.stop_at_yellow = true;
  EXPECT_EQ(StopLines(s, 0.0, yellow).first_bound(0, 7.5, 31.9), 27.0);
  // A light that never binds, and an inactive one, give no stop line.
  TrafficLight green = fixture_light();
  green.cycle = {{10, LightColor::Green}, {3, LightColor::Yellow}};
  EXPECT_TRUE(StopLines(junction(green), 0.0, {}).empty());
  EXPECT_FALSE(StopLines(junction(green), 0.0, yellow).empty());
  TrafficLight off = fixture_light();
  off.active = false;
  EXPECT_TRUE(StopLines(junction(off), 0.0, {}).empty());
}

TEST(StopLines, PhaseWalkAgreesWithStepByStepReference) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const LightColor colors[] = {LightColor::Red, LightColor::RedYellow, LightColor::Green, LightColor::Yellow,
                               LightColor::Inactive};
  int bound = 0, free = 0;
  for (int trial = 0; trial < 300; ++trial) {
    TrafficLight light;
    light.id = 5;
    const int phases = 1 + static_cast<int>(rng() % 5);
    for (int i = 0; i < phases; ++i)
      light.cycle.push_back({1 + static_cast<std::int64_t>(rng() % 12), colors[rng() % 5]});
    light.time_offset = static_cast<std::int64_t>(rng() % 50);
    const bool yellow = trial % 3 == 0;
    StopLines::Options o;
    o.stop_at_yellow = yellow;
    const StopLines lines(junction(light), 0.0, o);
    if (lines.empty()) {  // then no phase binds: the reference finds nothing either
      EXPECT_FALSE(reference_first_bound(light, yellow, -100.0, 200.0)) << "trial " << trial;
      continue;
    }
    for (int q = 0; q < 40; ++q) {
      // Intervals of every length, integral ends included.
      double t0 = -60.0 + 200.0 * u(rng);
      if (q % 4 == 0) t0 = std::round(t0);
      double t1 = t0 + (q % 5 == 0 ? 0.0 : std::pow(80.0, u(rng)) - 1.0);
      if (q % 6 == 0) t1 = std::round(t1) < t0 ? t0 : std::round(t1);
      const auto want = reference_first_bound(light, yellow, t0, t1);
      ASSERT_EQ(lines.first_bound(0, t0, t1), want) << "trial " << trial << " [" << t0 << ", " << t1 << "]";
      ++(want ? bound : free);
    }
  }
  EXPECT_GT(bound, 1000);
  EXPECT_GT(free, 1000);
}

TEST(StopLines, MotionsAcrossTheLine) {
  const Scenario s = junction(fixture_light());
  const StopLines point(s, 0.0, {});
  EXPECT_FALSE(point.check_motion({80, 2, 10}, {95, 2, 20}));     // across at t = 16.7: green
  const auto red = point.check_motion({80, 2, 30}, {95, 2, 40});  // across at t = 36.7: red
  ASSERT_TRUE(red);
  EXPECT_EQ(red->lanelet, 10);
  EXPECT_EQ(red->light, 31);
  EXPECT_EQ(red->color, LightColor::Red);
  EXPECT_NEAR(red->t, 30 + 10 * 10.0 / 15.0, 1e-9);
  EXPECT_FALSE(point.check_motion({80, 2, 30}, {89.9, 2, 40}));    // stops short of it
  EXPECT_FALSE(point.check_motion({89.9, 2, 40}, {89.9, 2, 60}));  // waits at red
  EXPECT_FALSE(point.check_motion({80, 6, 30}, {95, 6, 40}));      // the lane without a light
  EXPECT_TRUE(point.check_motion({89.9, 2, 40}, {90, 2, 50}));     // reaches the line at red
  EXPECT_TRUE(point.check_state({90, 4, 35}));                     // on its end point
  EXPECT_FALSE(point.check_state({90, 4.001, 35}));
  // Crossing just as it turns red: contact at t = 32 exactly.
  EXPECT_TRUE(point.check_motion({80, 2, 22}, {100, 2, 42}));
  // A disc of radius 0.2 waiting 0.1 before the line touches it.
  const StopLines disc(s, 0.2, {});
  EXPECT_TRUE(disc.check_motion({89.9, 2, 40}, {89.9, 2, 60}));
  EXPECT_FALSE(disc.check_motion({89.7, 2, 40}, {89.7, 2, 60}));
  EXPECT_TRUE(disc.check_state({89.85, 4.1, 40}));  // beside the line's end, within 0.2
}

TEST(StopLines, MotionsAgreeWithDenseSampling) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int hits = 0, misses = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    TrafficLight light = fixture_light();
    light.time_offset = static_cast<std::int64_t>(rng() % 55);
    Scenario s = junction(light);
    // A random stop line across the lanelet's end region.
    const Vec2 c{90 + 4 * (u(rng) - 0.5), 2 + 2 * (u(rng) - 0.5)};
    const double ang = 3.14159 * u(rng), half = 0.5 + 2.0 * u(rng);
    const Vec2 e{std::cos(ang) * half, std::sin(ang) * half};
    s.lanelets[0].stop_line->points = {c - e, c + e};
    const double r = trial % 3 == 0 ? 0.0 : 1.5 * u(rng);
    const StopLines lines(s, r, {});
    const StateXYT a{c.x + 8 * (u(rng) - 0.5), c.y + 8 * (u(rng) - 0.5), 100 * u(rng)};
    const StateXYT b{c.x + 8 * (u(rng) - 0.5), c.y + 8 * (u(rng) - 0.5), a.t + 30 * u(rng)};
    const auto found = lines.check_motion(a, b);
    // Dense sampling: a sampled instant well within reach of the line while the light binds.
    bool sampled = false;
    for (int i = 0; i <= 2000 && !sampled; ++i) {
      const double w = i / 2000.0;
      const Vec2 p = lerp(a.xy(), b.xy(), w);
      const double t = a.t + w * (b.t - a.t);
      const double d = std::sqrt(detail::point_segment_d2(p, c - e, c + e));
      sampled = d < r - 1e-6 && lines.first_bound(0, t, t).has_value() &&
                !(std::abs(t - std::round(t)) < 1e-9);  // away from phase ends
    }
    if (sampled) {
      EXPECT_TRUE(found) << "trial " << trial;
      ++hits;
    }
    if (found) {
      // The witness: within reach at its instant, and the light binds then.
      const double w = b.t > a.t ? (found->t - a.t) / (b.t - a.t) : 0.0;
      const Vec2 p = lerp(a.xy(), b.xy(), std::clamp(w, 0.0, 1.0));
      EXPECT_LE(std::sqrt(detail::point_segment_d2(p, c - e, c + e)), r + 1e-7) << "trial " << trial;
      EXPECT_TRUE(lines.first_bound(0, found->t, found->t)) << "trial " << trial;
    } else {
      ++misses;
    }
  }
  EXPECT_GT(hits, 300);
  EXPECT_GT(misses, 1000);
}

}  // namespace
}  // namespace mortonplan
