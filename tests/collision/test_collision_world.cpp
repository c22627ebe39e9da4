// CollisionWorld against a dense-sampling oracle, brute force, and hand-built grazing cases.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>
#include <string>

#include "mortonplan/collision/collision_world.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/io/commonroad_reader.hpp"
#include "support/oracle.hpp"

namespace mortonplan {
namespace {

using test::obstacle_distance;
using test::oracle_first_collision;
using test::random_motion;
using test::random_scene;
using test::SceneOptions;

const Obstacle& by_id(const Scenario& sc, std::int64_t id) {
  for (const Obstacle& o : sc.obstacles)
    if (o.id == id) return o;
  throw std::runtime_error("no obstacle " + std::to_string(id));
}

/// The reported hit is a real contact: the obstacle exists at t and the disc at the motion's
/// position at t is within r + 1e-6 of it.
void expect_real_contact(const Scenario& sc, const StateXYT& a, const StateXYT& b, double r, const CollisionHit& h) {
  ASSERT_GE(h.t, a.t - 1e-12);
  ASSERT_LE(h.t, b.t + 1e-12);
  const Obstacle& o = by_id(sc, h.obstacle_id);
  if (b.t > a.t) {
    const Vec2 p = lerp(a.xy(), b.xy(), std::clamp((h.t - a.t) / (b.t - a.t), 0.0, 1.0));
    EXPECT_LE(obstacle_distance(o, p, std::clamp(h.t, a.t, b.t)), r + 1e-6)
        << "obstacle " << h.obstacle_id << " t=" << h.t;
  } else {
    // sweep at one instant: some point of the segment touches
    double d = 1e300;
    for (int i = 0; i <= 20000; ++i) d = std::min(d, obstacle_distance(o, lerp(a.xy(), b.xy(), i / 20000.0), a.t));
    EXPECT_LE(d, r + 1e-3) << "obstacle " << h.obstacle_id;
  }
}

/// The same scene under every backend (collision=bvh | fcl | brute).
struct Worlds {
  Worlds(const Scenario& sc, double r)
      : bvh(sc, r, CollisionBackend::Bvh), fcl(sc, r, CollisionBackend::Fcl), brute(sc, r, CollisionBackend::Brute) {}
  CollisionWorld bvh, fcl, brute;
};

std::string motion_text(const StateXYT& a, const StateXYT& b) {
  std::ostringstream os;
  os.precision(17);
  os << "(" << a.x << "," << a.y << "," << a.t << ")->(" << b.x << "," << b.y << "," << b.t << ")";
  return os.str();
}

/// Every backend gives the same answer to check_state, check_motion and earliest_contact (same id
/// and t), and the same as the brute-force reference methods. Returns the bvh answers.
std::pair<std::optional<CollisionHit>, std::optional<CollisionHit>> expect_backends_agree(const Worlds& w,
                                                                                          const StateXYT& a,
                                                                                          const StateXYT& b) {
  const auto hit = w.bvh.check_motion(a, b);
  const auto early = w.bvh.earliest_contact(a, b);
  const auto ref = w.bvh.earliest_contact_brute_force(a, b);
  EXPECT_EQ(hit.has_value(), ref.has_value()) << "bvh " << motion_text(a, b);
  for (const CollisionWorld* o : {&w.fcl, &w.brute}) {
    const char* name = o == &w.fcl ? "fcl" : "brute";
    EXPECT_EQ(o->check_motion(a, b).has_value(), hit.has_value()) << name << " " << motion_text(a, b);
    const auto e = o->earliest_contact(a, b);
    EXPECT_EQ(e.has_value(), early.has_value()) << name << " " << motion_text(a, b);
    if (e && early) {
      EXPECT_EQ(e->obstacle_id, early->obstacle_id) << name << " " << motion_text(a, b);
      EXPECT_EQ(e->t, early->t) << name << " " << motion_text(a, b);
    }
    EXPECT_EQ(o->check_state(a).has_value(), w.bvh.check_state(a).has_value()) << name << " state a";
  }
  if (early && ref) {
    EXPECT_EQ(early->obstacle_id, ref->obstacle_id);
    EXPECT_EQ(early->t, ref->t);
  }
  EXPECT_EQ(w.bvh.check_state(a).has_value(), w.bvh.check_state_brute_force(a).has_value());
  return {hit, early};
}

/// The differential driver: random scenes and motions, every backend against the dense-sampling
/// oracle (never a false free; exact earliest contact for translating shapes when check_earliest)
/// and against each other (expect_backends_agree).
void run_oracle_suite(SceneOptions opt, std::uint64_t seed, int scenes, int motions_per_scene, bool check_earliest) {
  opt.extent = 12.0;
  opt.max_obstacles = std::max(opt.min_obstacles, 6);
  std::mt19937_64 g(seed);
  int oracle_hits = 0, checker_hits = 0, missed = 0;
  for (int s = 0; s < scenes; ++s) {
    const Scenario sc = random_scene(g, opt);
    const double r = test::uni_int(g, 0, 2) == 0 ? 0.0 : test::uni(g, 0.05, 1.5);
    const Worlds worlds(sc, r);
    for (int m = 0; m < motions_per_scene; ++m) {
      const auto [a, b] = random_motion(g, opt, 6.0);
      const auto oracle = oracle_first_collision(sc, a, b, r);
      const auto [hit, early] = expect_backends_agree(worlds, a, b);
      oracle_hits += oracle.has_value();
      checker_hits += hit.has_value();
      if (oracle && !hit) {
        ++missed;
        ADD_FAILURE() << "false free: scene " << s << " motion " << motion_text(a, b) << " r=" << r
                      << " oracle t=" << *oracle;
      }
      if (hit) expect_real_contact(sc, a, b, r, *hit);
      if (const auto h = worlds.fcl.check_motion(a, b)) expect_real_contact(sc, a, b, r, *h);
      ASSERT_EQ(early.has_value(), hit.has_value());
      if (early) {
        expect_real_contact(sc, a, b, r, *early);
        if (check_earliest && oracle) {
          EXPECT_LE(early->t, *oracle + 1e-9);
        }
      }
    }
  }
  EXPECT_EQ(missed, 0);
  // The suite must exercise both outcomes substantially.
  EXPECT_GT(oracle_hits, scenes * motions_per_scene / 10);
  EXPECT_LT(checker_hits, scenes * motions_per_scene * 9 / 10);
  EXPECT_GE(checker_hits, oracle_hits);
}

TEST(CollisionWorldOracle, TranslatingStaticAndOccupancyAreExact) {
  SceneOptions opt;
  opt.rotating = false;
  run_oracle_suite(opt, 11, 300, 10, /*check_earliest=*/true);
}

// Runs of equal occupancy sets are one piece each (with a piece over every change of set): exact
// against the oracle, which reads the obstacle step by step.
TEST(CollisionWorldOracle, OccupancyRunsAreExact) {
  SceneOptions opt;
  opt.rotating = false;
  opt.occupancy_runs = true;
  opt.horizon = 24;
  opt.min_obstacles = 2;
  run_oracle_suite(opt, 14, 300, 10, /*check_earliest=*/true);
}

TEST(CollisionWorldOccupancy, AnIntervalOfAMillionStepsIsOnePiece) {
  Scenario sc;
  Obstacle o;
  o.id = 1;
  o.motion = ObstacleMotion::OccupancySet;
  o.first_step = 1;
  o.occupancies.assign(1000000, ShapeSet{Circle{1.0, {5, 5}}});
  o.occupancies.push_back({Circle{1.0, {9, 5}}});
  sc.obstacles.push_back(o);
  const CollisionWorld world(sc, 0.0, CollisionBackend::Bvh);
  EXPECT_EQ(world.piece_count(), 2u);  // [1, 1000000] and the change [1000000, 1000001]
  EXPECT_TRUE(world.check_state({5, 5, 500000.5}).has_value());
  EXPECT_FALSE(world.check_state({9, 5, 500000.5}).has_value());
  EXPECT_TRUE(world.check_state({9, 5, 1000000.5}).has_value());  // the union of both steps' sets
  EXPECT_FALSE(world.check_state({5, 5, 0.5}).has_value());       // before it exists
}

TEST(CollisionWorldOracle, RotatingNeverFalseFree) {
  SceneOptions opt;
  opt.occupancy = false;
  opt.statics = false;
  opt.min_obstacles = 3;
  run_oracle_suite(opt, 12, 300, 10, /*check_earliest=*/false);
}

TEST(CollisionWorldOracle, MixedScenes) {
  SceneOptions opt;
  run_oracle_suite(opt, 13, 300, 10, /*check_earliest=*/false);
}

TEST(CollisionWorldOracle, CheckStateIsExact) {
  SceneOptions opt;
  opt.extent = 10.0;
  std::mt19937_64 g(21);
  int hits = 0, n = 0;
  for (int s = 0; s < 200; ++s) {
    const Scenario sc = random_scene(g, opt);
    const double r = test::uni_int(g, 0, 2) == 0 ? 0.0 : test::uni(g, 0.05, 1.5);
    const Worlds worlds(sc, r);
    for (int m = 0; m < 50; ++m, ++n) {
      StateXYT st{test::uni(g, 0, opt.extent), test::uni(g, 0, opt.extent), test::uni(g, -1, 12)};
      if (m % 3 == 0) st.t = std::round(st.t);  // integer steps: occupancy unions of three steps
      double d = 1e300;
      for (const Obstacle& o : sc.obstacles) d = std::min(d, obstacle_distance(o, st.xy(), st.t));
      const auto hit = worlds.bvh.check_state(st);
      hits += hit.has_value();
      for (const CollisionWorld* world : {&worlds.bvh, &worlds.fcl, &worlds.brute}) {
        const bool h = world->check_state(st).has_value();
        if (d <= r) {
          EXPECT_TRUE(h) << "false free at state, d=" << d << " r=" << r;
        }
        if (d > r + 1e-7) {
          EXPECT_FALSE(h) << "false hit at state, d=" << d << " r=" << r;
        }
        EXPECT_EQ(h, world->check_state_brute_force(st).has_value());
        // A state is a zero-length motion at one instant.
        EXPECT_EQ(h, world->check_motion(st, st).has_value());
      }
    }
  }
  EXPECT_GT(hits, n / 20);
}

TEST(CollisionWorldBroadPhase, AgreesWithBruteForce) {
  SceneOptions opt;
  opt.min_obstacles = 50;
  opt.max_obstacles = 200;
  opt.extent = 100.0;
  opt.horizon = 40;
  std::mt19937_64 g(31);
  int hits = 0, n = 0;
  for (int s = 0; s < 10; ++s) {
    const Scenario sc = random_scene(g, opt);
    const double r = test::uni(g, 0.0, 1.0);
    const Worlds worlds(sc, r);
    const CollisionWorld& world = worlds.bvh;
    EXPECT_GT(world.piece_count(), sc.obstacles.size());
    for (int m = 0; m < 500; ++m, ++n) {
      const auto [a, b] = random_motion(g, opt, 5.0);
      expect_backends_agree(worlds, a, b);
      const auto fast = world.earliest_contact(a, b);
      const auto slow = world.earliest_contact_brute_force(a, b);
      ASSERT_EQ(fast.has_value(), slow.has_value());
      ASSERT_EQ(world.check_motion(a, b).has_value(), slow.has_value());
      if (fast) {
        EXPECT_EQ(fast->obstacle_id, slow->obstacle_id);
        EXPECT_EQ(fast->t, slow->t);
      }
      hits += fast.has_value();
      EXPECT_EQ(world.check_state(a).has_value(), world.check_state_brute_force(a).has_value());
    }
  }
  EXPECT_GT(hits, n / 20);
  EXPECT_LT(hits, n * 9 / 10);
}

/// A point on the boundary of `shape` (world frame) and the outward unit normal there.
std::pair<Vec2, Vec2> boundary_point(std::mt19937_64& g, const Shape& shape) {
  if (const auto* c = std::get_if<Circle>(&shape)) {
    const double ang = test::uni(g, 0, 6.3);
    const Vec2 n{std::cos(ang), std::sin(ang)};
    return {c->center + n * c->radius, n};
  }
  const std::vector<Vec2> v = std::holds_alternative<Rectangle>(shape) ? corners(std::get<Rectangle>(shape))
                                                                       : std::get<Polygon>(shape).vertices;
  const std::size_t k = static_cast<std::size_t>(test::uni_int(g, 0, int(v.size()) - 1));
  const Vec2 a = v[k], b = v[(k + 1) % v.size()];
  // An edge point (its midpoint or a random one) or a vertex.
  const int mode = test::uni_int(g, 0, 2);
  const Vec2 p = mode == 0 ? a : lerp(a, b, mode == 1 ? 0.5 : test::uni(g, 0.0, 1.0));
  Vec2 n = b - a;
  n = Vec2{n.y, -n.x} * (1.0 / std::max(norm(n), 1e-300));
  if (distance(shape, p + n * 1e-3) < distance(shape, p - n * 1e-3)) n = n * -1.0;
  return {p, n};
}

// Touching counts as contact (distance <= r + 1e-9), and every backend decides it the same way:
// states, standing motions, motions that end on the contact and instant sweeps along the tangent,
// placed at r + delta from an obstacle's boundary for delta around 0 and around the 1e-9 tolerance.
TEST(CollisionWorldBackends, AgreeOnTouchingAndGrazingContacts) {
  SceneOptions opt;
  opt.extent = 12.0;
  opt.max_obstacles = 6;
  std::mt19937_64 g(41);
  const double deltas[] = {-1e-9, -1e-12, 0.0, 1e-12, 5e-10, 1e-9 - 1e-12, 1e-9, 1e-9 + 1e-12, 2e-9, 1e-7, 1e-3};
  int n = 0, hits = 0, touching_hits = 0, touching = 0;
  for (int s = 0; s < 300; ++s) {
    const Scenario sc = random_scene(g, opt);
    const double r = test::uni_int(g, 0, 2) == 0 ? 0.0 : test::uni(g, 0.05, 1.5);
    const Worlds worlds(sc, r);
    for (int m = 0; m < 10; ++m) {
      const Obstacle& o = sc.obstacles[static_cast<std::size_t>(test::uni_int(g, 0, int(sc.obstacles.size()) - 1))];
      double t = test::uni(g, -1.0, opt.horizon + 1.0);
      if (o.motion != ObstacleMotion::Static) {
        const double first = double(o.first_step);
        const double last =
            first + double(std::max<std::size_t>(o.poses.size(), o.occupancies.size())) - 1.0;  // existence
        t = test::uni_int(g, 0, 1) ? std::round(test::uni(g, first, last)) : test::uni(g, first, last);
      }
      const ShapeSet fp = o.footprint_at(t);
      if (fp.empty()) continue;
      const auto [p, nrm] = boundary_point(g, fp[static_cast<std::size_t>(test::uni_int(g, 0, int(fp.size()) - 1))]);
      for (const double delta : deltas) {
        const Vec2 q = p + nrm * (r + delta);
        const StateXYT st{q.x, q.y, t};
        double d = 1e300;
        for (const Obstacle& other : sc.obstacles) d = std::min(d, obstacle_distance(other, q, t));
        const Vec2 tangent{-nrm.y, nrm.x};
        const Vec2 off = q + nrm * 0.7;
        const std::pair<StateXYT, StateXYT> motions[] = {
            {st, st},
            {st, {q.x, q.y, t + 0.25}},
            {{off.x, off.y, t - 0.5}, st},
            {{q.x - tangent.x, q.y - tangent.y, t}, {q.x + tangent.x, q.y + tangent.y, t}},
        };
        for (const auto& [a, b] : motions) {
          const auto [hit, early] = expect_backends_agree(worlds, a, b);
          ++n;
          hits += hit.has_value();
        }
        const bool h = worlds.bvh.check_state(st).has_value();
        if (d <= r + 1e-9 - 1e-12) {
          EXPECT_TRUE(h) << "false free at a touching state, d - r = " << d - r;
        }
        if (d > r + 1e-7) {
          EXPECT_FALSE(h) << "false hit, d - r = " << d - r;
        }
        if (std::abs(d - r) <= 1e-9) {
          ++touching;
          touching_hits += h;
        }
      }
    }
  }
  EXPECT_GT(n, 10000);
  EXPECT_GT(hits, n / 5);
  EXPECT_LT(hits, n * 9 / 10);
  EXPECT_GT(touching, 1000);
  EXPECT_GT(touching_hits, touching / 2);
  RecordProperty("queries", n);
  RecordProperty("touching", touching);
}

// Every shared CommonRoad scenario (skipped when the data is absent): random states and motions
// inside the scenario's bounds, the three backends against each other and the sampling oracle.
TEST(CollisionWorldBackends, AgreeOnSharedCommonRoadScenarios) {
  const std::filesystem::path dir = std::filesystem::path(MORTONPLAN_SHARED_DATA) / "commonroad/scenarios";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "shared data absent";
  int files = 0, hits = 0, n = 0;
  std::mt19937_64 g(43);
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (e.path().extension() != ".xml") continue;
    const Scenario sc = read_commonroad(e.path());
    if (sc.obstacles.empty()) continue;
    ++files;
    const double r = test::uni_int(g, 0, 1) ? 0.0 : test::uni(g, 0.5, 2.0);
    const Worlds worlds(sc, r);
    const Aabb2 box = sc.bounds ? *sc.bounds : sc.lanelet_bounds();
    const double t_end = double(sc.last_obstacle_step()) + 1.0;
    for (int m = 0; m < 300; ++m, ++n) {
      const StateXYT a{test::uni(g, box.lo.x, box.hi.x), test::uni(g, box.lo.y, box.hi.y), test::uni(g, -1.0, t_end)};
      const double ang = test::uni(g, 0, 6.3), len = test::uni(g, 0, 8.0);
      StateXYT b{a.x + len * std::cos(ang), a.y + len * std::sin(ang), a.t + test::uni(g, 0.0, 2.0)};
      if (m % 10 == 0) b.t = a.t;
      const auto [hit, early] = expect_backends_agree(worlds, a, b);
      hits += hit.has_value();
      const auto oracle = oracle_first_collision(sc, a, b, r, 100);
      if (oracle) {
        EXPECT_TRUE(hit) << e.path().filename() << " false free " << motion_text(a, b);
      }
      if (early) expect_real_contact(sc, a, b, r, *early);
    }
  }
  EXPECT_GT(files, 0);
  EXPECT_GT(hits, 0);
  RecordProperty("motions", n);
  RecordProperty("hits", hits);
}

// ---- hand-built cases -------------------------------------------------------------------------

Obstacle moving_box(std::int64_t id, double length, double width, Pose p0, Pose p1, int first = 0) {
  Obstacle o;
  o.id = id;
  o.motion = ObstacleMotion::Trajectory;
  o.shape = {Rectangle{length, width, {0, 0}, 0.0}};
  o.first_step = first;
  o.poses = {p0, p1};
  return o;
}

TEST(CollisionWorldGrazing, FastThinObstacleBetweenSteps) {
  // A 0.01-long box crossing 1000 map units in one step passes a standing vehicle in ~1e-5 steps;
  // a 2000-sample oracle misses it, the exact check must not.
  Scenario sc;
  sc.obstacles.push_back(moving_box(7, 0.01, 1.0, {{-500.0, 0.0}, 0.0}, {{500.0, 0.0}, 0.0}));
  const StateXYT a{0.3, 0.5 + 0.2 - 1e-7, 0.0}, b{0.3, 0.5 + 0.2 - 1e-7, 1.0};
  const CollisionWorld world(sc, 0.2);
  EXPECT_FALSE(oracle_first_collision(sc, a, b, 0.2).has_value());  // the coarse sampler misses it
  const auto hit = world.check_motion(a, b);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->obstacle_id, 7);
  // The box centre is at x = 0.3 at t = 0.5003; contact starts about 0.005 / 1000 earlier.
  EXPECT_NEAR(hit->t, 0.5003 - 0.005 / 1000, 1e-5);
  expect_real_contact(sc, a, b, 0.2, *hit);
  // Just outside the reach: free.
  const StateXYT c{0.3, 0.5 + 0.2 + 1e-6, 0.0}, d{0.3, 0.5 + 0.2 + 1e-6, 1.0};
  EXPECT_FALSE(world.check_motion(c, d));
}

TEST(CollisionWorldGrazing, CornerGrazeOfMovingVehicle) {
  // A point vehicle and a unit box at the origin both moving; the vehicle passes the corner
  // (0.5, 0.5) at distance 1e-8 (inside) / 1e-6 (outside) at t = 2.5.
  Scenario sc;
  sc.obstacles.push_back(moving_box(3, 1.0, 1.0, {{0.0, 0.0}, 0.0}, {{1.0, 0.0}, 0.0}, 2));  // t in [2, 3]
  // Obstacle corner at time t: (0.5 + (t - 2), 0.5), i.e. (1.0, 0.5) at t = 2.5.
  for (const double off : {-1e-8, 1e-6}) {
    const CollisionWorld world(sc, 0.0);
    // Build the motion so that its relative path is the line x + y = k + (offset) in the obstacle frame
    // (relative velocity (1, -1)): vehicle velocity (2, -1), passes (1.0 + off', 0.5 + off') at t = 2.5.
    const Vec2 pass{1.0 + off / std::sqrt(2.0), 0.5 + off / std::sqrt(2.0)};
    const StateXYT p0{pass.x - 1.0, pass.y + 0.5, 2.0}, p1{pass.x + 1.0, pass.y - 0.5, 3.0};
    const auto hit = world.check_motion(p0, p1);
    EXPECT_EQ(hit.has_value(), off < 0) << "offset " << off;
    if (hit) {
      EXPECT_NEAR(hit->t, 2.5, 1e-6);
    }
  }
}

TEST(CollisionWorldExistence, AppearingAndDisappearing) {
  Scenario sc;
  sc.obstacles.push_back(moving_box(1, 2.0, 2.0, {{0.0, 0.0}, 0.0}, {{0.0, 0.0}, 0.0}, 5));  // exists t in [5, 6]
  Obstacle single;
  single.id = 2;
  single.motion = ObstacleMotion::Trajectory;
  single.shape = {Circle{1.0, {0, 0}}};
  single.first_step = 8;
  single.poses = {{{10.0, 0.0}, 0.0}};  // exists only at t = 8
  sc.obstacles.push_back(single);
  const CollisionWorld world(sc, 0.0);
  EXPECT_FALSE(world.check_state({0, 0, 4.999}));
  EXPECT_TRUE(world.check_state({0, 0, 5.0}));
  EXPECT_TRUE(world.check_state({0, 0, 6.0}));
  EXPECT_FALSE(world.check_state({0, 0, 6.001}));
  EXPECT_FALSE(world.check_motion({0, 0, 0.0}, {0, 0, 4.99}));
  const auto h = world.check_motion({0, 0, 0.0}, {0, 0, 10.0});
  ASSERT_TRUE(h);
  EXPECT_EQ(h->obstacle_id, 1);
  EXPECT_DOUBLE_EQ(h->t, 5.0);
  EXPECT_TRUE(world.check_state({10, 0, 8.0}));
  EXPECT_FALSE(world.check_state({10, 0, 7.9999}));
  EXPECT_FALSE(world.check_motion({10, 0, 8.0001}, {10, 0, 9.0}));
  const auto h2 = world.check_motion({10, 0, 7.0}, {10, 0, 9.0});
  ASSERT_TRUE(h2);
  EXPECT_EQ(h2->obstacle_id, 2);
  EXPECT_DOUBLE_EQ(h2->t, 8.0);
  // Instant sweep through the disc at t = 8.
  EXPECT_TRUE(world.check_motion({5, 0, 8.0}, {15, 0, 8.0}));
  EXPECT_FALSE(world.check_motion({5, 0, 8.5}, {15, 0, 8.5}));
}

TEST(CollisionWorldOccupancy, UnionOfNeighbouringSteps) {
  Scenario sc;
  Obstacle o;
  o.id = 9;
  o.motion = ObstacleMotion::OccupancySet;
  o.first_step = 0;
  o.occupancies = {{Circle{0.5, {0, 0}}}, {Circle{0.5, {10, 0}}}, {Circle{0.5, {20, 0}}}};
  sc.obstacles.push_back(o);
  const CollisionWorld world(sc, 0.0);
  EXPECT_TRUE(world.check_state({0, 0, 0.7}));    // step-0 set during [0, 1]
  EXPECT_TRUE(world.check_state({10, 0, 0.2}));   // step-1 set during [0, 1]
  EXPECT_FALSE(world.check_state({20, 0, 0.9}));  // step-2 set only during [1, 2]
  EXPECT_TRUE(world.check_state({20, 0, 1.0}));   // at t = 1: union of steps 0, 1, 2
  EXPECT_TRUE(world.check_state({0, 0, 1.0}));
  EXPECT_FALSE(world.check_state({0, 0, 1.01}));
  EXPECT_FALSE(world.check_state({5, 0, 0.5}));  // no interpolation between sets
  EXPECT_FALSE(world.check_state({20, 0, 2.01}));
  const auto h = world.check_motion({20, 3, 0.0}, {20, -3, 2.0});  // crosses y = 0 at t = 1
  ASSERT_TRUE(h);
  EXPECT_DOUBLE_EQ(h->t, 1.0);  // the step-2 circle appears at t = 1 with the vehicle inside it
  const auto h0 = world.check_motion({0, 3, 0.0}, {0, -3, 2.0});  // step-0 circle during [0, 1]
  ASSERT_TRUE(h0);
  EXPECT_NEAR(h0->t, 2.5 / 3.0, 1e-9);
}

TEST(CollisionWorldRotation, SpinningBarSweepsItsCircle) {
  // A 4 x 0.1 bar spinning half a turn per step around the origin; a vehicle standing at
  // distance 1.9 from the centre is hit at some instant in every step, one at 2.05 never.
  Scenario sc;
  Obstacle o = moving_box(4, 4.0, 0.1, {{0.0, 0.0}, 0.0}, {{0.0, 0.0}, 3.0});
  o.poses.push_back({{0.0, 0.0}, 6.0});
  sc.obstacles.push_back(o);
  const CollisionWorld world(sc, 0.0);
  const double ang = 1.234;
  const Vec2 in{1.9 * std::cos(ang), 1.9 * std::sin(ang)}, out{2.05 * std::cos(ang), 2.05 * std::sin(ang)};
  const auto h = world.check_motion({in.x, in.y, 0.0}, {in.x, in.y, 1.0});
  ASSERT_TRUE(h);
  expect_real_contact(sc, {in.x, in.y, 0.0}, {in.x, in.y, 1.0}, 0.0, *h);
  EXPECT_FALSE(world.check_motion({out.x, out.y, 0.0}, {out.x, out.y, 2.0}));
}

TEST(CollisionWorld, RejectsBadRadiusAndHandlesEmptyScenes) {
  Scenario sc;
  EXPECT_THROW(CollisionWorld(sc, -1.0), InputError);
  EXPECT_THROW(CollisionWorld(sc, std::nan("")), InputError);
  const CollisionWorld world(sc, 1.0);
  EXPECT_EQ(world.piece_count(), 0u);
  EXPECT_FALSE(world.check_state({0, 0, 0}));
  EXPECT_FALSE(world.check_motion({0, 0, 0}, {1, 1, 1}));
  EXPECT_DOUBLE_EQ(world.radius(), 1.0);
}

TEST(CollisionWorld, StaticObstacleAnyTime) {
  Scenario sc;
  Obstacle o;
  o.id = 5;
  o.shape = {Rectangle{2.0, 1.0, {1.0, 0.0}, 0.0}};
  o.static_pose = {{10.0, 10.0}, std::numbers::pi / 2};  // occupies x in [9.5, 10.5], y in [10, 12]
  sc.obstacles.push_back(o);
  const CollisionWorld world(sc, 0.5);
  EXPECT_TRUE(world.check_state({10.0, 12.4, -1e6}));
  EXPECT_TRUE(world.check_state({11.0, 11.0, 1e6}));
  EXPECT_FALSE(world.check_state({11.01, 11.0, 3.0}));
  const auto h = world.check_motion({20.0, 11.0, 0.0}, {0.0, 11.0, 10.0});  // reaches x = 11 at t = 4.5
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->t, 4.5, 1e-9);
}

}  // namespace
}  // namespace mortonplan
