// core/vehicle.hpp: CommonRoad's vehicle types and the point-mass model's helpers. pm_connect is
// checked against a step-by-step simulation of the two constant-acceleration pieces it returns.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "mortonplan/core/vehicle.hpp"

namespace mortonplan {
namespace {

/// One PM step of constant acceleration a over one time step (dt = 1): x1 = x0 + v0 + a / 2, v1 = v0 + a.
void simulate_step(Vec2& p, Vec2& v, Vec2 a) {
  p = p + v + a * 0.5;
  v = v + a;
}

// Thousands of random boundary value problems: simulating a1 for `first` steps then a2 for the rest
// ends at the target position and velocity within 1e-9 relative to the problem's scale.
TEST(PmConnect, SimulationReachesTheTarget) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> up(-500.0, 500.0), uv(-30.0, 30.0), small(-1.0, 1.0);
  std::uniform_int_distribution<int> usteps(2, 120);
  int cases = 0;
  for (int i = 0; i < 5000; ++i) {
    // Mostly large random problems; some small ones and some with the target at rest or on the start.
    const double scale = i % 4 == 0 ? 0.01 : 1.0;
    const Vec2 p0{up(rng) * scale, up(rng) * scale}, v0{uv(rng) * scale, uv(rng) * scale};
    Vec2 p1{up(rng) * scale, up(rng) * scale}, v1{uv(rng) * scale, uv(rng) * scale};
    if (i % 7 == 0) v1 = {0.0, 0.0};
    if (i % 11 == 0) p1 = p0 + Vec2{small(rng), small(rng)};
    const int steps = usteps(rng);
    const PmConnection c = pm_connect(p0, v0, p1, v1, steps);
    ASSERT_EQ(c.first, steps / 2) << "case " << i;
    Vec2 p = p0, v = v0;
    for (int k = 0; k < steps; ++k) simulate_step(p, v, k < c.first ? c.a1 : c.a2);
    const double size = std::max({1.0, norm(p0), norm(p1), steps * norm(v0), steps * norm(v1)});
    EXPECT_LE(norm(p - p1), 1e-9 * size) << "case " << i << " steps " << steps;
    EXPECT_LE(norm(v - v1), 1e-9 * std::max({1.0, norm(v0), norm(v1), size / steps})) << "case " << i;
    ++cases;
  }
  EXPECT_EQ(cases, 5000);
}

// The smallest problems: two steps (one of each piece) and three (one, then two).
TEST(PmConnect, TwoAndThreeSteps) {
  // From rest at the origin to rest at (2, 0) in 2 steps: +2 then -2 (x: 0 -> 1 -> 2).
  const PmConnection c = pm_connect({0, 0}, {0, 0}, {2, 0}, {0, 0}, 2);
  EXPECT_EQ(c.first, 1);
  EXPECT_NEAR(c.a1.x, 2.0, 1e-12);
  EXPECT_NEAR(c.a2.x, -2.0, 1e-12);
  EXPECT_NEAR(c.a1.y, 0.0, 1e-12);
  EXPECT_NEAR(c.a2.y, 0.0, 1e-12);
  // Constant velocity already on target: no acceleration at all.
  const PmConnection d = pm_connect({1, 2}, {0.5, -0.25}, {2.5, 1.25}, {0.5, -0.25}, 3);
  EXPECT_EQ(d.first, 1);
  EXPECT_NEAR(norm(d.a1), 0.0, 1e-12);
  EXPECT_NEAR(norm(d.a2), 0.0, 1e-12);
}

TEST(PmModel, PositionAfterAndChordDeviation) {
  const Vec2 p = pm_position_after({1, 2}, {3, -1}, {0.5, 2});
  EXPECT_DOUBLE_EQ(p.x, 4.25);
  EXPECT_DOUBLE_EQ(p.y, 2.0);
  // The largest distance of p(s) = p0 + v0 s + a s^2 / 2, s in [0, 1], from the chord p0 -> p1 is |a| / 8.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int i = 0; i < 200; ++i) {
    const Vec2 p0{u(rng), u(rng)}, v0{u(rng), u(rng)}, a{u(rng), u(rng)};
    const Vec2 p1 = pm_position_after(p0, v0, a);
    double worst = 0.0;
    for (int k = 0; k <= 1000; ++k) {
      const double s = k / 1000.0;
      const Vec2 on_curve = p0 + v0 * s + a * (0.5 * s * s), on_chord = p0 + (p1 - p0) * s;
      worst = std::max(worst, norm(on_curve - on_chord));
    }
    EXPECT_NEAR(worst, pm_chord_deviation(norm(a)), 1e-12) << i;
    EXPECT_LE(worst, pm_chord_deviation(norm(a)) * (1 + 1e-12) + 1e-15) << i;
  }
  EXPECT_DOUBLE_EQ(pm_chord_deviation(11.5), 11.5 / 8.0);
}

TEST(VehicleTypes, PublishedParameters) {
  struct Want {
    int id;
    double length, width, v_max;
  };
  for (const Want w : {Want{1, 4.298, 1.674, 45.8}, Want{2, 4.508, 1.610, 50.8}, Want{3, 4.569, 1.844, 41.7}}) {
    const auto t = vehicle_type(w.id);
    ASSERT_TRUE(t) << w.id;
    EXPECT_EQ(t->id, w.id);
    EXPECT_DOUBLE_EQ(t->length, w.length);
    EXPECT_DOUBLE_EQ(t->width, w.width);
    EXPECT_DOUBLE_EQ(t->max_accel, 11.5);
    EXPECT_DOUBLE_EQ(t->max_speed, w.v_max);
    EXPECT_FALSE(t->name.empty());
  }
  EXPECT_EQ(vehicle_type(1)->name, "Ford Escort");
  EXPECT_EQ(vehicle_type(2)->name, "BMW 320i");
  EXPECT_EQ(vehicle_type(3)->name, "VW Vanagon");
  EXPECT_FALSE(vehicle_type(0));
  EXPECT_FALSE(vehicle_type(4));
  EXPECT_FALSE(vehicle_type(-1));
}

// with_vehicle_type converts the limits with dt (a_max dt^2 per step^2, v_max dt per step), sets the
// body and its covering disc, and keeps the fields it does not own.
TEST(VehicleTypes, WithVehicleTypeConvertsUnits) {
  Constraints base;
  base.clearance = 0.3;
  base.road_keeping = true;
  base.lane_direction = true;
  base.goal_velocity = true;
  for (int id = 1; id <= 3; ++id)
    for (const double dt : {0.1, 0.04, 1.0, 0.5}) {
      const VehicleType t = *vehicle_type(id);
      const Constraints c = with_vehicle_type(base, t, dt);
      EXPECT_TRUE(c.point_mass);
      EXPECT_EQ(c.vehicle_type, id);
      EXPECT_DOUBLE_EQ(c.max_accel, 11.5 * dt * dt) << id << " " << dt;
      EXPECT_DOUBLE_EQ(c.max_speed, t.max_speed * dt) << id << " " << dt;
      EXPECT_DOUBLE_EQ(c.vehicle_length, t.length);
      EXPECT_DOUBLE_EQ(c.vehicle_width, t.width);
      EXPECT_DOUBLE_EQ(c.radius, pm_cover_radius(t.length, t.width));
      EXPECT_DOUBLE_EQ(c.radius, std::hypot(t.length / (2.0 * kPmCoverDiscs), t.width / 2.0));
      EXPECT_DOUBLE_EQ(c.clearance, 0.3);
      EXPECT_TRUE(c.road_keeping);
      EXPECT_TRUE(c.lane_direction);
      EXPECT_TRUE(c.goal_velocity);
    }
  // Type 1 at dt = 0.1, by value.
  const Constraints c = with_vehicle_type({}, *vehicle_type(1), 0.1);
  EXPECT_NEAR(c.max_accel, 0.115, 1e-15);
  EXPECT_NEAR(c.max_speed, 4.58, 1e-15);

  const Constraints none = without_vehicle(c);
  EXPECT_FALSE(none.point_mass);
  EXPECT_EQ(none.vehicle_type, 0);
  EXPECT_EQ(none.max_accel, 0.0);
  EXPECT_EQ(none.vehicle_length, 0.0);
  EXPECT_EQ(none.vehicle_width, 0.0);
  EXPECT_EQ(none.radius, 0.0);
  EXPECT_EQ(none.max_speed, 0.0);
  EXPECT_EQ(without_vehicle(with_vehicle_type(base, *vehicle_type(2), 0.1)).clearance, 0.3);
}

// The kPmCoverDiscs discs of radius pm_cover_radius at pm_cover_offset along the heading cover the
// rectangle: every point of a fine grid over it lies in one of them; the offsets are symmetric,
// increasing and inside the body.
TEST(VehicleTypes, CoverDiscsCoverTheRectangle) {
  ASSERT_GE(kPmCoverDiscs, 1);
  for (const VehicleType& t : kVehicleTypes) {
    const double r = pm_cover_radius(t.length, t.width);
    for (int k = 0; k < kPmCoverDiscs; ++k) {
      EXPECT_NEAR(pm_cover_offset(k, t.length), -pm_cover_offset(kPmCoverDiscs - 1 - k, t.length), 1e-12);
      EXPECT_LE(std::abs(pm_cover_offset(k, t.length)), 0.5 * t.length);
      if (k > 0) {
        EXPECT_GT(pm_cover_offset(k, t.length), pm_cover_offset(k - 1, t.length));
      }
    }
    for (int i = 0; i <= 100; ++i)
      for (int j = 0; j <= 20; ++j) {
        const Vec2 q{(i / 100.0 - 0.5) * t.length, (j / 20.0 - 0.5) * t.width};
        double nearest = 1e300;
        for (int k = 0; k < kPmCoverDiscs; ++k)
          nearest = std::min(nearest, norm(q - Vec2{pm_cover_offset(k, t.length), 0.0}));
        EXPECT_LE(nearest, r * (1 + 1e-12)) << t.id << " " << q.x << " " << q.y;
      }
    // Tight: the corners of the body are exactly r from the outermost centre.
    EXPECT_NEAR(norm(Vec2{0.5 * t.length - pm_cover_offset(kPmCoverDiscs - 1, t.length), 0.5 * t.width}), r, 1e-12);
  }
}

// pm_offset_deviation bounds how far a point at `offset` along the heading strays from its chord over a
// PM step, on top of the centre's pm_chord_deviation: random steps that keep their velocity away from
// 0, the heading turning by `turn` = the angle between v0 and v1.
TEST(PmModel, OffsetPointStaysNearItsChord) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0), uoff(-3.0, 3.0);
  int checked = 0;
  double tightest = 0.0;  // the largest deviation seen over its bound
  for (int i = 0; i < 3000; ++i) {
    const Vec2 v0{u(rng) * 4, u(rng) * 4}, a{u(rng), u(rng)};
    const Vec2 v1 = v0 + a;
    if (norm(v0) < 1e-3 || norm(v1) < 1e-3 || (cross(v0, v1) == 0.0 && dot(v0, v1) < 0.0)) continue;
    // v(s) = v0 + a s must not pass through 0 (then no bound holds): its distance from 0 stays > 0.
    const double s_min = std::clamp(-dot(v0, a) / std::max(dot(a, a), 1e-300), 0.0, 1.0);
    if (norm(v0 + a * s_min) < 1e-3) continue;
    const double offset = uoff(rng);
    const Vec2 p0{u(rng), u(rng)};
    const Vec2 p1 = pm_position_after(p0, v0, a);
    const auto heading = [](Vec2 v) { return v / norm(v); };
    const double turn = std::acos(std::clamp(dot(heading(v0), heading(v1)), -1.0, 1.0));
    const Vec2 q0 = p0 + heading(v0) * offset, q1 = p1 + heading(v1) * offset;
    const double bound = pm_chord_deviation(norm(a)) + pm_offset_deviation(offset, turn);
    for (int k = 0; k <= 200; ++k) {
      const double s = k / 200.0;
      const Vec2 q = p0 + v0 * s + a * (0.5 * s * s) + heading(v0 + a * s) * offset;
      const double dev = norm(q - (q0 + (q1 - q0) * s));
      ASSERT_LE(dev, bound + 1e-12) << "step " << i << " s " << s << " turn " << turn;
      tightest = std::max(tightest, bound > 0 ? dev / bound : 0.0);
    }
    ++checked;
  }
  EXPECT_GT(checked, 2500);
  EXPECT_GT(tightest, 0.5);  // the bound is not vacuous
  EXPECT_DOUBLE_EQ(pm_offset_deviation(2.0, std::numbers::pi), 4.0);
  EXPECT_DOUBLE_EQ(pm_offset_deviation(-1.5, 0.0), 0.0);
}

// The initial velocity [m/s] along the initial orientation, times dt [map units per step].
TEST(VehicleTypes, InitialVelocityVector) {
  PlanningProblem p;
  Vec2 v = initial_velocity_vector(p, 0.1);
  EXPECT_EQ(v.x, 0.0);
  EXPECT_EQ(v.y, 0.0);
  p.initial_velocity = 10.0;  // no orientation: along +x
  v = initial_velocity_vector(p, 0.1);
  EXPECT_DOUBLE_EQ(v.x, 1.0);
  EXPECT_EQ(v.y, 0.0);
  p.initial_orientation = std::numbers::pi / 2;
  v = initial_velocity_vector(p, 0.1);
  EXPECT_NEAR(v.x, 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(v.y, 1.0);
  p.initial_velocity = 8.0;
  p.initial_orientation = -3.0 * std::numbers::pi / 4;
  v = initial_velocity_vector(p, 0.5);
  EXPECT_NEAR(v.x, -4.0 / std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(v.y, -4.0 / std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(norm(v), 4.0, 1e-14);
  EXPECT_NEAR(pm_orientation(v), -3.0 * std::numbers::pi / 4, 1e-14);
  p.initial_velocity.reset();  // an orientation without a velocity: at rest
  v = initial_velocity_vector(p, 0.1);
  EXPECT_EQ(norm(v), 0.0);
  EXPECT_EQ(pm_orientation({0.0, 0.0}), 0.0);
  EXPECT_DOUBLE_EQ(pm_orientation({0.0, -2.0}), -std::numbers::pi / 2);
}

}  // namespace
}  // namespace mortonplan
