// MotionValidator's point-mass step (check_pm_step, pm_step_fault) against a dense-sampling oracle of
// the true curved motion, and its refusals (acceleration, not a step, inconsistent positions).
//
// Units: positions in map units, t in time steps, velocities in map units per step, accelerations in
// map units per step^2; messages in m/s and m/s^2 (the scenario's dt converts).

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "mortonplan/collision/motion_validator.hpp"
#include "mortonplan/core/vehicle.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "support/oracle.hpp"

namespace mortonplan {
namespace {

Lanelet box_lanelet(std::int64_t id, double x0, double y0, double x1, double y1) {
  Lanelet l;
  l.id = id;
  l.right_bound = {{x0, y0}, {x1, y0}};
  l.left_bound = {{x0, y1}, {x1, y1}};
  return l;
}

Obstacle moving_box(std::int64_t id, Vec2 p, Vec2 v, double orientation, double spin, int steps, double length,
                    double width) {
  Obstacle o;
  o.id = id;
  o.motion = ObstacleMotion::Trajectory;
  o.shape = {Rectangle{length, width, {0, 0}, 0.0}};
  for (int k = 0; k <= steps; ++k) o.poses.push_back({p + v * k, orientation + spin * k});
  return o;
}

/// A scene for the oracle: the scenario, the constraints it is checked under, where random steps start.
struct Scene {
  std::string name;
  Scenario sc;
  Constraints c;
  Aabb2 region;
  double t_max = 0.0;
};

/// Two lanes [0, 80] x [0, 8], dt 0.1 s, vehicle type 1 with road keeping: two cars along the lanes
/// (one each way), a static disc between the lanes, a triangle drifting across and turning.
Scene highway() {
  Scene s;
  s.name = "highway";
  s.sc.dt = 0.1;
  s.sc.lanelets = {box_lanelet(1, 0, 0, 80, 4), box_lanelet(2, 0, 4, 80, 8)};
  s.sc.obstacles.push_back(moving_box(11, {20, 2}, {1.0, 0}, 0.0, 0.0, 40, 4.5, 1.8));
  s.sc.obstacles.push_back(moving_box(12, {70, 6}, {-1.5, 0}, std::numbers::pi, 0.0, 40, 4.2, 1.7));
  Obstacle disc;
  disc.id = 13;
  disc.motion = ObstacleMotion::Static;
  disc.shape = {Circle{0.8, {0, 0}}};
  disc.static_pose = {{50, 4}, 0.0};
  s.sc.obstacles.push_back(disc);
  Obstacle tri;
  tri.id = 14;
  tri.motion = ObstacleMotion::Trajectory;
  tri.shape = {Polygon{{{-1.0, -0.8}, {1.2, 0.0}, {-1.0, 0.8}}}};
  tri.first_step = 5;
  for (int k = 0; k <= 30; ++k) tri.poses.push_back({{30.0 + 0.3 * k, 8.0 - 0.25 * k}, 0.05 * k});
  s.sc.obstacles.push_back(tri);
  s.c = with_vehicle_type({}, *vehicle_type(1), s.sc.dt);
  s.c.road_keeping = true;
  s.region = Aabb2{{0, 0}, {80, 8}};
  s.t_max = 40;
  return s;
}

/// An open map with bounds, dt 0.5 s (a_max 2.875 per step^2: visibly curved steps), vehicle type 2
/// with a clearance of 0.3: random obstacles of every kind (rotating, occupancy sets, static).
Scene open_map() {
  Scene s;
  s.name = "open";
  std::mt19937_64 g(23);
  test::SceneOptions opt;
  opt.extent = 40.0;
  opt.horizon = 20;
  opt.min_obstacles = opt.max_obstacles = 8;
  s.sc = test::random_scene(g, opt);
  s.sc.dt = 0.5;
  s.sc.bounds = Aabb2{{-5, -5}, {45, 45}};
  s.c = with_vehicle_type({}, *vehicle_type(2), s.sc.dt);
  s.c.clearance = 0.3;
  s.region = Aabb2{{-5, -5}, {45, 45}};
  s.t_max = 20;
  return s;
}

/// The synthetic benchmark's map (100 x 100, dt 1 s, 10 moving boxes), vehicle type 3 on its lanelet:
/// a_max 11.5 per step^2, steps up to 41.7 long.
Scene synthetic() {
  Scene s;
  s.name = "synthetic";
  SyntheticConfig cfg;
  cfg.time_steps = 20;
  cfg.obstacles = 10;
  cfg.seed = 4;
  s.sc = generate_synthetic(cfg);
  s.c = with_vehicle_type({}, *vehicle_type(3), s.sc.dt);
  s.c.road_keeping = true;
  s.region = Aabb2{{0, 0}, {100, 100}};
  s.t_max = 20;
  return s;
}

/// The position, velocity and heading of a PM step at s in [0, 1] (a = vb - va; the heading of the
/// velocity, `rest` [rad] where it is 0).
struct Sample {
  StateXYT at;
  Vec2 v;
  double heading;
};
Sample sample_step(const StateXYT& a, Vec2 va, Vec2 acc, double rest, double s) {
  const Vec2 p = a.xy() + va * s + acc * (0.5 * s * s), v = va + acc * s;
  return {{p.x, p.y, a.t + s}, v, norm(v) > 0.0 ? std::atan2(v.y, v.x) : rest};
}

// The oracle's own plane geometry (nothing from the collision area): distances between the body's
// rectangle and an obstacle's shapes, exact for polygons, rectangles and circles.
double segment_point_distance(Vec2 a, Vec2 b, Vec2 p) {
  const Vec2 ab = b - a;
  const double l2 = dot(ab, ab);
  const double s = l2 > 0.0 ? std::clamp(dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
  return norm(p - (a + ab * s));
}
bool segments_cross(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a), d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 && d4 != 0;
}
bool inside_polygon(const std::vector<Vec2>& poly, Vec2 p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    if ((poly[i].y > p.y) != (poly[j].y > p.y) &&
        p.x < poly[j].x + (poly[i].x - poly[j].x) * (p.y - poly[j].y) / (poly[i].y - poly[j].y))
      in = !in;
  return in;
}
double polygon_point_distance(const std::vector<Vec2>& poly, Vec2 p) {
  if (inside_polygon(poly, p)) return 0.0;
  double d = 1e300;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    d = std::min(d, segment_point_distance(poly[j], poly[i], p));
  return d;
}
double polygon_distance(const std::vector<Vec2>& p, const std::vector<Vec2>& q) {
  for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++)
    for (std::size_t k = 0, l = q.size() - 1; k < q.size(); l = k++)
      if (segments_cross(p[j], p[i], q[l], q[k])) return 0.0;
  double d = 1e300;
  for (const Vec2 v : p) d = std::min(d, polygon_point_distance(q, v));
  for (const Vec2 v : q) d = std::min(d, polygon_point_distance(p, v));
  return d;
}
std::vector<Vec2> rectangle_corners(Vec2 c, double heading, double length, double width) {
  const Vec2 u{std::cos(heading), std::sin(heading)}, n{-u.y, u.x};
  const Vec2 l = u * (0.5 * length), w = n * (0.5 * width);
  return {c + l + w, c - l + w, c - l - w, c + l - w};
}
double shape_distance(const std::vector<Vec2>& body, const Shape& s) {
  if (const auto* c = std::get_if<Circle>(&s))
    return std::max(0.0, polygon_point_distance(body, c->center) - c->radius);
  if (const auto* r = std::get_if<Rectangle>(&s))
    return polygon_distance(body, rectangle_corners(r->center, r->orientation, r->length, r->width));
  return polygon_distance(body, std::get<Polygon>(s).vertices);
}
/// The distance from the vehicle's rectangle at (p, heading) to the obstacles that exist at t, or
/// some value above `beyond` when it is larger than that (an obstacle whose pose is far is skipped).
double body_distance(const Scenario& sc, const Constraints& c, Vec2 p, double heading, double t, double beyond) {
  const std::vector<Vec2> body = rectangle_corners(p, heading, c.vehicle_length, c.vehicle_width);
  const double reach = 0.5 * std::hypot(c.vehicle_length, c.vehicle_width) + beyond;
  double d = 1e300;
  for (const Obstacle& o : sc.obstacles) {
    if (o.motion != ObstacleMotion::OccupancySet) {
      const auto pose = o.pose_at(t);
      if (!pose || norm(pose->position - p) > reach + max_distance_from(o.shape, {0, 0})) continue;
    }
    for (const Shape& s : o.footprint_at(t)) d = std::min(d, shape_distance(body, s));
  }
  return d;
}

/// What the oracle finds on the true curved motion at `samples` + 1 instants: the body (the
/// vehicle's rectangle along the velocity, the rest heading while at rest) within clearance + `grow`
/// of an obstacle; the speed above max_speed; the centre outside the bounds or the road; the
/// rectangle off the road.
struct OracleFinding {
  bool collision = false, speed = false, off_road = false, out_of_bounds = false;
  bool any() const { return collision || speed || off_road || out_of_bounds; }
};
OracleFinding oracle_step(const Scene& scene, const MotionValidator& plain, const StateXYT& a, Vec2 va, Vec2 vb,
                          double rest, int samples = 200, double grow = 0.0) {
  OracleFinding f;
  const Constraints& c = scene.c;
  const Vec2 acc = vb - va;
  double heading = rest;
  for (int i = 0; i <= samples; ++i) {
    const Sample x = sample_step(a, va, acc, heading, double(i) / samples);
    heading = x.heading;  // the rest heading while at rest: the last heading moved in
    if (!f.collision &&
        body_distance(scene.sc, c, x.at.xy(), x.heading, x.at.t, c.clearance + grow + 1.0) <= c.clearance + grow)
      f.collision = true;
    if (grow > 0.0) continue;
    if (c.max_speed > 0.0 && norm(x.v) > c.max_speed + 1e-9) f.speed = true;
    if (const auto v = plain.check_state(x.at)) {  // the centre: bounds and road
      if (v->kind == ViolationKind::OutOfBounds) f.out_of_bounds = true;
      if (v->kind == ViolationKind::OffRoad) f.off_road = true;
    }
    if (c.road_keeping &&
        !plain.drivable_area().contains_rectangle(x.at.xy(), x.heading, c.vehicle_length, c.vehicle_width))
      f.off_road = true;
  }
  return f;
}

/// The validator the oracle asks about the centre (bounds, road): the same constraints without the
/// vehicle model and without a body.
MotionValidator plain_validator(const Scene& scene) {
  Constraints c = without_vehicle(scene.c);
  c.clearance = 0.0;
  return MotionValidator(scene.sc, c, CollisionBackend::Brute);
}

std::optional<ViolationKind> kind_of(const std::optional<Violation>& v) {
  return v ? std::optional(v->kind) : std::nullopt;
}

const char* kind_name(std::optional<ViolationKind> k) {
  if (!k) return "none";
  static constexpr std::array<const char*, 13> names{
      "TimeNotIncreasing", "Speed",      "OutOfBounds",    "OffRoad", "WrongWay",     "SpeedLimit", "RedLight",
      "Collision",         "NotAtStart", "GoalNotReached", "Empty",   "Acceleration", "NotAStep"};
  return names[static_cast<std::size_t>(*k)];
}

/// A random PM step in the scene: a start in its region at a time in [0, t_max] (a multiple of 1/4), a
/// speed up to 1.05 max_speed, an input up to 1.05 max_accel (a few at rest, a few along the velocity),
/// the end from the exact formulas.
struct Step {
  StateXYT a, b;
  Vec2 va, vb;
  double rest;
};
Step random_step(std::mt19937_64& g, const Scene& s) {
  const Constraints& c = s.c;
  Step st;
  st.a = {test::uni(g, s.region.lo.x, s.region.hi.x), test::uni(g, s.region.lo.y, s.region.hi.y),
          test::uni(g, 0.0, s.t_max)};
  // On the step grid, or a quarter step off it (times whose + 1 is exact).
  st.a.t = std::round(st.a.t * 4.0) / 4.0;
  if (test::uni_int(g, 0, 1)) st.a.t = std::round(st.a.t);
  const int mode = test::uni_int(g, 0, 9);
  const double speed = mode == 0 ? 0.0 : c.max_speed * test::uni(g, 0.0, 1.05);
  const double dir = test::uni(g, -std::numbers::pi, std::numbers::pi);
  st.va = {speed * std::cos(dir), speed * std::sin(dir)};
  const double amag = c.max_accel * test::uni(g, 0.0, 1.05);
  const double adir = mode == 1 ? dir : test::uni(g, -std::numbers::pi, std::numbers::pi);
  const Vec2 acc{amag * std::cos(adir), amag * std::sin(adir)};
  st.vb = st.va + acc;
  const Vec2 pb = pm_position_after(st.a.xy(), st.va, acc);
  st.b = {pb.x, pb.y, st.a.t + 1.0};
  st.rest = mode == 0 ? test::uni(g, -std::numbers::pi, std::numbers::pi) : dir;
  return st;
}

struct Tally {
  int steps = 0, accepted = 0, collision = 0, conservative = 0, unexplained = 0, refused_by_split = 0, split_free = 0,
      bounds_bulge = 0;
  std::array<int, 13> kinds{};
};

// On three hand-made scenes, thousands of random PM steps: the message-free kind equals the full
// check's, the broad phase does not change it, and a step the validator accepts is free on the true
// curved motion at 200 instants (body, speed, bounds, road). Counts how often a Collision refusal
// is conservative (the oracle sees no contact).
TEST(PmStep, AcceptedStepsAreFreeOnTheCurvedMotion) {
  for (const Scene& scene : {highway(), open_map(), synthetic()}) {
    SCOPED_TRACE(scene.name);
    const MotionValidator v(scene.sc, scene.c);
    const MotionValidator brute(scene.sc, scene.c, CollisionBackend::Brute);
    const MotionValidator plain = plain_validator(scene);
    const double margin = pm_chord_deviation(scene.c.max_accel) +
                          pm_offset_deviation(scene.c.vehicle_length / 2.0, MotionValidator::kPmHeadingCap);
    // How far the validator's discs may reach beyond the rectangle: each disc's centre lies in it,
    // so its radius; and twice the sweep margin (the chord's disc against the curve's).
    const double grow = scene.c.radius + 2.0 * margin + 1e-6;
    std::mt19937_64 g(101);
    Tally t;
    for (int i = 0; i < 3000; ++i) {
      const Step st = random_step(g, scene);
      const auto fast = v.pm_step_fault(st.a, st.va, st.b, st.vb, st.rest);
      const auto full = v.check_pm_step(st.a, st.va, st.b, st.vb, st.rest);
      ASSERT_EQ(fast, kind_of(full)) << "step " << i << ": " << kind_name(fast) << " vs " << kind_name(kind_of(full));
      ASSERT_EQ(brute.pm_step_fault(st.a, st.va, st.b, st.vb, st.rest), fast) << "step " << i;
      const auto kin = v.pm_kinematic_fault(st.a, st.va, st.b, st.vb, st.rest);
      if (fast != ViolationKind::Collision)
        ASSERT_EQ(kin, fast) << "step " << i;
      else
        ASSERT_FALSE(kin) << "step " << i;
      ++t.steps;
      if (fast) ++t.kinds[static_cast<std::size_t>(*fast)];
      // The refusals of the dynamics match the step's own numbers.
      const double accel = norm(st.vb - st.va), fastest = std::max(norm(st.va), norm(st.vb));
      if (fast == ViolationKind::Acceleration) {
        EXPECT_GT(accel, scene.c.max_accel) << "step " << i;
      }
      if (accel <= scene.c.max_accel) {
        EXPECT_NE(fast, ViolationKind::Acceleration) << "step " << i;
      }
      if (fast == ViolationKind::Speed) {
        EXPECT_GT(fastest, scene.c.max_speed) << "step " << i;
      }
      if (accel <= scene.c.max_accel && fastest <= scene.c.max_speed) {
        EXPECT_NE(fast, ViolationKind::Speed) << "step " << i;
      }
      if (!fast) {
        ++t.accepted;
        const OracleFinding f = oracle_step(scene, plain, st.a, st.va, st.vb, st.rest);
        EXPECT_FALSE(f.collision) << "step " << i << ": accepted, but the body touches an obstacle";
        EXPECT_FALSE(f.speed) << "step " << i;
        // The centre outside the bounds on the curve while the chord is inside: the known gap of
        // PmStep.CurvedStepStaysInTheBounds, counted here instead of failing.
        if (f.out_of_bounds) ++t.bounds_bulge;
        EXPECT_FALSE(f.off_road) << "step " << i;
      } else if (*fast == ViolationKind::Collision) {
        if (!full->obstacle_id) {  // no obstacle: a turn the sweep bound cannot cover (see below)
          ++t.refused_by_split;
          if (!oracle_step(scene, plain, st.a, st.va, st.vb, st.rest).collision) ++t.split_free;
          continue;
        }
        ++t.collision;
        const bool known = std::any_of(scene.sc.obstacles.begin(), scene.sc.obstacles.end(),
                                       [&](const Obstacle& o) { return o.id == *full->obstacle_id; });
        EXPECT_TRUE(known) << "step " << i << ": " << full->detail;
        if (!oracle_step(scene, plain, st.a, st.va, st.vb, st.rest).collision) {
          ++t.conservative;
          // Explained by the sweep margin m: the chords' discs of radius R + m are within m of the
          // curve's at every instant, so a disc of R + 2 m on the curve touches too.
          if (!oracle_step(scene, plain, st.a, st.va, st.vb, st.rest, 200, grow).collision) ++t.unexplained;
        }
      }
    }
    std::printf(
        "[ pm step ] %-9s %d steps: %d accepted, %d collision refusals, %d of them conservative (%.1f%%, "
        "%d beyond the sweep margin %.3g); acceleration %d, speed %d, off road %d, out of bounds %d; "
        "refused as turning too fast %d (%d of them free on the oracle); accepted but leaving the bounds %d\n",
        scene.name.c_str(), t.steps, t.accepted, t.collision, t.conservative,
        t.collision ? 100.0 * t.conservative / t.collision : 0.0, t.unexplained, margin,
        t.kinds[static_cast<std::size_t>(ViolationKind::Acceleration)],
        t.kinds[static_cast<std::size_t>(ViolationKind::Speed)],
        t.kinds[static_cast<std::size_t>(ViolationKind::OffRoad)],
        t.kinds[static_cast<std::size_t>(ViolationKind::OutOfBounds)], t.refused_by_split, t.split_free,
        t.bounds_bulge);
    // Every outcome is exercised; conservative refusals are rare.
    EXPECT_GT(t.accepted, 300);
    EXPECT_GT(t.collision, 50);
    EXPECT_GT(t.kinds[static_cast<std::size_t>(ViolationKind::Acceleration)], 20);
    EXPECT_GT(t.kinds[static_cast<std::size_t>(ViolationKind::Speed)], 20);
    // A conservative refusal comes from the sweep margin (the disc grown by a_max / 8 and by the
    // turn bound of the end discs) and, on rotating obstacles, from the collision world's own bound.
    EXPECT_LE(t.conservative * 3, t.collision) << "a third of the collision refusals are conservative";
    if (scene.name != "open") {  // no rotating obstacle there
      EXPECT_EQ(t.unexplained, 0);
    }
  }
}

TEST(PmStep, AccelerationRefusedWithItsMessage) {
  const Scene s = highway();
  const MotionValidator v(s.sc, s.c);
  // dt 0.1: a velocity change of 0.2 per step is 20 m/s^2; type 1's a_max is 11.5 m/s^2.
  const StateXYT a{10, 2, 3};
  const Vec2 va{1.0, 0.0}, vb{1.2, 0.0};
  const StateXYT b{a.x + 1.1, a.y, 4};
  const auto r = v.check_pm_step(a, va, b, vb, 0.0);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, ViolationKind::Acceleration);
  EXPECT_EQ(r->detail, "needs |a| = 20 m/s^2 > 11.5");
  EXPECT_EQ(r->t, 3.0);
  EXPECT_EQ(v.pm_step_fault(a, va, b, vb, 0.0), ViolationKind::Acceleration);
  // Exactly a_max (a velocity change of 0.115) is allowed; 11.6 m/s^2 is not.
  const Vec2 at_max{1.115, 0.0};
  EXPECT_NE(v.pm_step_fault(a, va, {a.x + 1.0575, a.y, 4}, at_max, 0.0), ViolationKind::Acceleration);
  const auto over = v.check_pm_step(a, va, {a.x + 1.058, a.y, 4}, {1.116, 0.0}, 0.0);
  ASSERT_TRUE(over);
  EXPECT_EQ(over->kind, ViolationKind::Acceleration);
  EXPECT_EQ(over->detail, "needs |a| = 11.6 m/s^2 > 11.5");
  // In two dimensions: |(0.09, 0.09)| = 0.1273 per step^2 = 12.73 m/s^2.
  const Vec2 vc{1.09, 0.09};
  const auto diag = v.check_pm_step(a, va, {a.x + 1.045, a.y + 0.045, 4}, vc, 0.0);
  ASSERT_TRUE(diag);
  EXPECT_EQ(diag->kind, ViolationKind::Acceleration);
  EXPECT_EQ(diag->detail.rfind("needs |a| = 12.7279 m/s^2 > 11.5", 0), 0u) << diag->detail;
}

TEST(PmStep, StatesNotOneStepApart) {
  const Scene s = highway();
  const MotionValidator v(s.sc, s.c);
  const StateXYT a{10, 2, 3};
  const Vec2 va{1.0, 0.0};
  for (const double dt : {2.0, 0.5, 1.0 + 1e-6, 3.0}) {
    const StateXYT b{a.x + dt, a.y, a.t + dt};  // the same velocity: consistent but not one step
    const auto r = v.check_pm_step(a, va, b, va, 0.0);
    ASSERT_TRUE(r) << dt;
    EXPECT_EQ(r->kind, ViolationKind::NotAStep) << dt;
    EXPECT_EQ(r->detail.rfind("states not one time step apart (t=3 -> ", 0), 0u) << r->detail;
    EXPECT_EQ(v.pm_step_fault(a, va, b, va, 0.0), ViolationKind::NotAStep) << dt;
  }
  // Time standing still or going back is TimeNotIncreasing.
  for (const double dt : {0.0, -1.0}) {
    const StateXYT b{a.x, a.y, a.t + dt};
    EXPECT_EQ(v.pm_step_fault(a, va, b, va, 0.0), ViolationKind::TimeNotIncreasing) << dt;
    EXPECT_EQ(kind_of(v.check_pm_step(a, va, b, va, 0.0)), ViolationKind::TimeNotIncreasing) << dt;
  }
  const auto r = v.check_pm_step(a, va, {a.x + 2, a.y, a.t + 2}, va, 0.0);
  EXPECT_EQ(r->detail, "states not one time step apart (t=3 -> 5)");
}

// b = a + (va + vb) / 2 within kPmStepTolerance; else no constant input joins them.
TEST(PmStep, InconsistentPositionsAreNotAStep) {
  const Scene s = highway();
  const MotionValidator v(s.sc, s.c);
  const double tol = MotionValidator::kPmStepTolerance;
  std::mt19937_64 g(7);
  int refused = 0;
  for (int i = 0; i < 2000; ++i) {
    Step st = random_step(g, s);
    const double ang = test::uni(g, 0, 2 * std::numbers::pi);
    const double off = i % 2 ? tol * test::uni(g, 1.5, 1e6) : tol * test::uni(g, 0.0, 0.5);
    st.b.x += off * std::cos(ang);
    st.b.y += off * std::sin(ang);
    const auto fast = v.pm_step_fault(st.a, st.va, st.b, st.vb, st.rest);
    const auto full = v.check_pm_step(st.a, st.va, st.b, st.vb, st.rest);
    ASSERT_EQ(fast, kind_of(full)) << i;
    if (i % 2) {
      ASSERT_EQ(fast, ViolationKind::NotAStep) << i << " off " << off;
      EXPECT_EQ(full->detail.rfind("no constant acceleration joins the states: the position is ", 0), 0u)
          << full->detail;
      ++refused;
    } else {
      EXPECT_NE(fast, ViolationKind::NotAStep) << i << " off " << off;
    }
  }
  EXPECT_EQ(refused, 1000);
  // By hand: 0.5 off the midpoint rule.
  const auto r = v.check_pm_step({10, 2, 3}, {1, 0}, {11.5, 2, 4}, {1, 0}, 0.0);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, ViolationKind::NotAStep);
  EXPECT_EQ(r->detail, "no constant acceleration joins the states: the position is 0.5 from a + (va + vb) dt / 2");
}

/// An empty map [0, 10] x [0, 10] as Scenario::bounds, no lanelets, dt 0.5 s (a_max 2.875 per
/// step^2), vehicle type 1 without road keeping.
Scene empty_box() {
  Scene s;
  s.name = "empty";
  s.sc.dt = 0.5;
  s.sc.bounds = Aabb2{{0, 0}, {10, 10}};
  s.c = with_vehicle_type({}, *vehicle_type(1), s.sc.dt);
  s.region = *s.sc.bounds;
  s.t_max = 10;
  return s;
}

// The centre stays inside Scenario::bounds at every instant (Constraints::keep_in_bounds): a step
// whose chord lies inside but whose curve bulges out is refused. From (2, 9.97) with v = (2, 0.2) and
// a = (0, -0.4): y(s) = 9.97 + 0.2 s - 0.2 s^2 peaks at 10.02 (s = 1/2); the ends and the chord lie
// at y = 9.97.
TEST(PmStep, CurvedStepStaysInTheBounds) {
  const Scene s = empty_box();
  const MotionValidator v(s.sc, s.c);
  const StateXYT a{2, 9.97, 0}, b{4, 9.97, 1};
  const Vec2 va{2, 0.2}, vb{2, -0.2};
  ASSERT_FALSE(v.pm_step_fault(a, va, b, vb, 0.0) == ViolationKind::NotAStep);
  EXPECT_EQ(v.pm_step_fault(a, va, b, vb, 0.0), ViolationKind::OutOfBounds);
  const auto r = v.check_pm_step(a, va, b, vb, 0.0);
  EXPECT_EQ(kind_of(r), ViolationKind::OutOfBounds) << (r ? r->detail : "accepted");
}

// States one time step apart at a time off the step grid: b.t computed as a.t + 1.
TEST(PmStep, OneStepApartOffTheGrid) {
  const Scene s = empty_box();
  const MotionValidator v(s.sc, s.c);
  for (const double t : {31.548934045420527, 7.993576807085723, 7.088450357543308}) {
    ASSERT_NE((t + 1.0) - t, 1.0) << t;  // where the difference rounds
    const StateXYT a{5, 5, t}, b{6, 5, t + 1.0};
    EXPECT_EQ(v.pm_step_fault(a, {1, 0}, b, {1, 0}, 0.0), std::nullopt) << t;
  }
}

// A vehicle at rest in an empty map that accelerates across its rest heading collides with nothing:
// the step is refused (the turn bound cannot cover a heading that jumps at v = 0), but as a Collision
// "with obstacle 0", an obstacle the scenario does not have.
TEST(PmStep, TurningFromRestIsNoCollision) {
  const Scene s = empty_box();
  const MotionValidator v(s.sc, s.c);
  const StateXYT a{5, 5, 0}, b{5, 5.5, 1};  // from rest, heading 0, a = (0, 1): north
  const auto r = v.check_pm_step(a, {0, 0}, b, {0, 1}, 0.0);
  EXPECT_FALSE(r && r->kind == ViolationKind::Collision) << r->detail;
  EXPECT_FALSE(r && r->obstacle_id == 0) << r->detail;
  // Stopping and reversing within one step (v passes through 0): the three discs are symmetric.
  const auto back = v.check_pm_step(a, {0.5, 0}, {5, 5, 1}, {-0.5, 0}, 0.0);
  EXPECT_FALSE(back && back->kind == ViolationKind::Collision) << back->detail;
}

}  // namespace
}  // namespace mortonplan
