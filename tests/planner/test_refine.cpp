#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "mortonplan/collision/path_validator.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/refine.hpp"
#include "support/plan.hpp"

namespace mortonplan {
namespace {

Constraints road_constraints(double radius = 0.0, double max_speed = 0.0) {
  Constraints c;
  c.road_keeping = true;  // the synthetic map bounds are its one lanelet
  c.radius = radius;
  c.max_speed = max_speed;
  return c;
}

PlanResult plan_rrt(const Scenario& s, const Constraints& c, std::uint64_t seed) {
  return test::plan(s, "rrt", seed, c, {{"max-iterations", "20000"}});
}

bool strictly_increasing_t(const Path& p) {
  for (std::size_t i = 1; i < p.size(); ++i)
    if (!(p[i].t > p[i - 1].t)) return false;
  return true;
}

bool same_path(const Path& a, const Path& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin());
}

/// Densifies a polyline: each segment split into `pieces` equal parts (times interpolated too).
Path densify(const Path& p, int pieces) {
  Path out{p.front()};
  for (std::size_t i = 1; i < p.size(); ++i)
    for (int k = 1; k <= pieces; ++k) out.push_back(lerp(p[i - 1], p[i], double(k) / pieces));
  out.back() = p.back();
  return out;
}

// The core contract on real planner output: >= 200 (scenario, seed, constraints) runs.
TEST(Refine, RrtPathsStayValidAndGetShorter) {
  int refined = 0;
  double ratio_sum = 0.0;
  for (std::uint64_t s = 1; s <= 110; ++s) {
    const double l = s % 2 ? 30.0 : 50.0;
    const int steps = s % 3 ? 20 : 40;
    const SyntheticConfig cfg{l, steps, int(2 + s % 9), s};
    const Scenario scenario = generate_synthetic(cfg);
    // Vary the vehicle radius and a (feasible) speed limit.
    const double radius = s % 4 == 0 ? 0.5 : 0.0;
    const double max_speed = s % 5 == 0 ? 3.0 * l / steps : 0.0;
    const Constraints c = road_constraints(radius, max_speed);
    const MotionValidator validator(scenario, c);
    for (std::uint64_t seed : {1ull, 2ull}) {
      const PlanResult r = plan_rrt(scenario, c, seed);
      if (r.status != PlanStatus::Solved) continue;
      const std::string what = synthetic_name(cfg) + " seed " + std::to_string(seed);
      ASSERT_TRUE(validate_path(validator, scenario.problems[0], r.path).valid) << what;
      RefineOptions opt;
      opt.seed = seed;
      RefineStats st;
      const Path p = refine_path(validator, r.path, opt, &st);
      ++refined;
      const ValidationReport rep = validate_path(validator, scenario.problems[0], p);
      EXPECT_TRUE(rep.valid) << what << ": " << rep.reason;
      ASSERT_GE(p.size(), 2u) << what;
      EXPECT_EQ(p.front(), r.path.front()) << what;
      EXPECT_EQ(p.back(), r.path.back()) << what;
      EXPECT_TRUE(strictly_increasing_t(p)) << what;
      EXPECT_LE(length_xy(p), length_xy(r.path)) << what;
      EXPECT_LE(length_xyt(p, opt.time_weight), length_xyt(r.path, opt.time_weight)) << what;
      EXPECT_EQ(st.length_xy_before, length_xy(r.path));
      EXPECT_EQ(st.length_xy_after, length_xy(p));
      EXPECT_EQ(st.waypoints_after, p.size());
      EXPECT_GT(st.checks, 0u);
      ratio_sum += length_xy(p) / length_xy(r.path);
      // Idempotence: refining again never makes it worse, and stays valid.
      const Path p2 = refine_path(validator, p, opt);
      EXPECT_LE(length_xy(p2), length_xy(p)) << what;
      EXPECT_TRUE(validate_path(validator, scenario.problems[0], p2).valid) << what;
      // Determinism for a seed.
      EXPECT_TRUE(same_path(refine_path(validator, r.path, opt), p)) << what;
    }
  }
  EXPECT_GE(refined, 200);
  // RRT paths wander: refinement must remove a real share of their length on average.
  EXPECT_LT(ratio_sum / refined, 0.9);
}

Scenario empty_square(double l, int steps) { return generate_synthetic({l, steps, 0, 1}); }

TEST(Refine, DetourInFreeSpaceBecomesStraight) {
  const Scenario s = empty_square(100.0, 10);
  const MotionValidator v(s, road_constraints());
  const Path detour{{0, 0, 0}, {80, 10, 2}, {60, 90, 5}, {20, 95, 7}, {100, 100, 10}};
  ASSERT_TRUE(validate_path(v, s.problems[0], detour).valid);
  for (const Path& in : {detour, densify(detour, 25)}) {
    RefineStats st;
    const Path p = refine_path(v, in, {}, &st);
    ASSERT_EQ(p.size(), 2u);
    EXPECT_EQ(p.front(), in.front());
    EXPECT_EQ(p.back(), in.back());
    EXPECT_NEAR(length_xy(p), 100.0 * std::sqrt(2.0), 1e-9);
    EXPECT_GE(st.shortcuts, 1u);
  }
}

TEST(Refine, KeepArrivalKeepsTheLastMovingMotion) {
  const Scenario s = empty_square(100.0, 10);
  const MotionValidator v(s, road_constraints());
  RefineOptions keep;
  keep.keep_arrival = true;
  // The detour straightens up to the start of the last motion, which stays (and so its speed and
  // heading): 0 -> 3 becomes one motion, 3 -> 4 is kept.
  const Path detour{{0, 0, 0}, {80, 10, 2}, {60, 90, 5}, {20, 95, 7}, {100, 100, 10}};
  Path p = refine_path(v, detour, keep);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0], detour[0]);
  EXPECT_EQ(p[1], detour[3]);
  EXPECT_EQ(p[2], detour[4]);
  // Waiting at the end: the last moving motion (3 -> 4) and the wait after it are kept.
  Path stop = detour;
  stop.push_back({100, 100, 12});
  p = refine_path(v, stop, keep);
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[1], stop[3]);
  EXPECT_EQ(p[2], stop[4]);
  EXPECT_EQ(p[3], stop[5]);
  // A path of one motion, or of one waypoint, is returned as it is.
  EXPECT_TRUE(same_path(refine_path(v, Path{detour[0], detour[1]}, keep), Path{detour[0], detour[1]}));
  EXPECT_TRUE(same_path(refine_path(v, Path{detour[0]}, keep), Path{detour[0]}));
}

TEST(Refine, BendsAroundAStaticObstacleAndStaysValid) {
  Scenario s = empty_square(100.0, 10);
  Obstacle box;
  box.id = 100;
  box.type = "parkedVehicle";
  box.motion = ObstacleMotion::Static;
  box.shape = {Rectangle{40.0, 40.0, {0.0, 0.0}, 0.0}};  // occupies [30, 70]^2
  box.static_pose = {{50.0, 50.0}, 0.0};
  s.obstacles.push_back(box);
  for (double radius : {0.0, 1.0}) {
    const MotionValidator v(s, road_constraints(radius));
    const Path in = densify({{0, 0, 0}, {80, 20, 3}, {100, 100, 10}}, 40);
    ASSERT_TRUE(validate_path(v, s.problems[0], in).valid);
    const Path straight{in.front(), in.back()};
    ASSERT_FALSE(validate_path(v, s.problems[0], straight).valid);
    const Path p = refine_path(v, in, {});
    const ValidationReport rep = validate_path(v, s.problems[0], p);
    EXPECT_TRUE(rep.valid) << rep.reason;
    EXPECT_GE(p.size(), 3u);
    // The shortest way around for a point goes via the corner (70, 30); a disc needs at least that,
    // and going via (70 + r, 30 - r) is feasible for it. The input is 164.9 long.
    EXPECT_GE(length_xy(p), 2.0 * std::hypot(70.0, 30.0) * (1 - 1e-9));
    EXPECT_LE(length_xy(p), 2.0 * std::hypot(70.0 + radius, 30.0 - radius) * 1.02) << "radius " << radius;
    EXPECT_TRUE(strictly_increasing_t(p));
  }
}

TEST(Refine, ShortPathsAreUnchanged) {
  const Scenario s = empty_square(10.0, 10);
  const MotionValidator v(s, road_constraints());
  const Path cases[] = {{}, {{0, 0, 0}}, {{0, 0, 0}, {10, 10, 10}}, {{0, 0, 0}, {50, 50, 0}}};
  for (const Path& in : cases) {
    RefineStats st;
    const Path p = refine_path(v, in, {}, &st);
    EXPECT_TRUE(same_path(p, in));
    EXPECT_EQ(st.checks, 0u);
    EXPECT_EQ(st.shortcuts, 0u);
  }
}

// Collinear waypoints with uneven timing: the (x, y, w*t) objective straightens the time profile too.
TEST(Refine, UnevenTimingOnAStraightLineIsSmoothed) {
  const Scenario s = empty_square(100.0, 10);
  const MotionValidator v(s, road_constraints());
  const Path in{{0, 0, 0}, {10, 10, 8}, {90, 90, 9}, {100, 100, 10}};
  const Path p = refine_path(v, in, {});
  ASSERT_EQ(p.size(), 2u);
  EXPECT_LT(length_xyt(p, 1.0), length_xyt(in, 1.0));
  EXPECT_NEAR(length_xy(p), length_xy(in), 1e-9);
}

// With a speed limit: a shortcut between kept times is never faster than the fastest motion it
// replaces (triangle inequality), so refinement keeps the limit; checked at the validator's tolerance.
TEST(Refine, RespectsTheSpeedLimit) {
  Scenario s = empty_square(100.0, 100);
  s.problems[0].goals.clear();  // any end is a goal
  const MotionValidator v(s, road_constraints(0.0, 2.0));
  // (0,0) -> (20,0) at t=10 (speed 2), wait until t=90, then -> (20,20) at t=100 (speed 2).
  const Path in = densify({{0, 0, 0}, {20, 0, 10}, {20, 0, 90}, {20, 20, 100}}, 10);
  const ValidationReport rin = validate_path(v, s.problems[0], in);
  ASSERT_TRUE(rin.valid) << rin.reason;
  const Path p = refine_path(v, in, {});
  EXPECT_TRUE(validate_path(v, s.problems[0], p).valid);
  EXPECT_LE(length_xy(p), length_xy(in));
  EXPECT_LT(length_xyt(p, 1.0), length_xyt(in, 1.0));
  for (std::size_t i = 1; i < p.size(); ++i)
    EXPECT_LE(norm(p[i].xy() - p[i - 1].xy()), 2.0 * (p[i].t - p[i - 1].t) + 1e-9);
}

// Vertex-only mode keeps a subsequence of the input's waypoints.
TEST(Refine, VertexOnlyModeKeepsASubsequence) {
  const Scenario scenario = generate_synthetic({50.0, 20, 6, 3});
  const Constraints c = road_constraints();
  const MotionValidator v(scenario, c);
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const PlanResult r = plan_rrt(scenario, c, seed);
    if (r.status != PlanStatus::Solved) continue;
    RefineOptions opt;
    opt.interior_steps = 0;
    opt.seed = seed;
    const Path p = refine_path(v, r.path, opt);
    EXPECT_TRUE(validate_path(v, scenario.problems[0], p).valid);
    std::size_t k = 0;
    for (const StateXYT& q : p) {
      while (k < r.path.size() && !(r.path[k] == q)) ++k;
      ASSERT_LT(k, r.path.size()) << "waypoint not from the input, seed " << seed;
    }
  }
}

// An invalid input: refinement introduces no new bad motion (every motion of the result is a
// motion of the input or one the validator accepts).
TEST(Refine, NeverAddsAnInvalidMotion) {
  const Scenario scenario = generate_synthetic({50.0, 20, 10, 5});
  const Constraints c = road_constraints();
  const MotionValidator v(scenario, c);
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 100; ++trial) {
    Path in{{0, 0, 0}};
    for (int i = 1; i <= 30; ++i)
      in.push_back({double(rng() % 5000) / 100.0, double(rng() % 5000) / 100.0, double(i) * 20.0 / 30.0});
    RefineOptions opt;
    opt.seed = std::uint64_t(trial);
    const Path p = refine_path(v, in, opt);
    EXPECT_EQ(p.front(), in.front());
    EXPECT_EQ(p.back(), in.back());
    for (std::size_t i = 1; i < p.size(); ++i) {
      if (!v.check_motion(p[i - 1], p[i])) continue;
      bool from_input = false;
      for (std::size_t k = 1; k < in.size(); ++k) from_input |= in[k - 1] == p[i - 1] && in[k] == p[i];
      EXPECT_TRUE(from_input) << "trial " << trial << " motion " << i;
    }
  }
}

}  // namespace
}  // namespace mortonplan
