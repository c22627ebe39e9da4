// Collision query cost vs number of obstacles: BVH broad phase vs brute force (every piece), and
// check_motion / check_state per collision backend (bvh, fcl, brute; docs/collision.md).
// Synthetic map of edge 100, T = 100 steps, N moving axis-aligned boxes (sides in [5, 10]) on
// straight lines from a random start to a random end; motions of planar length ~1 map unit and
// duration ~1 step, as RRT steps are. Built in code (no io dependency).

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "mortonplan/collision/collision_world.hpp"
#include "mortonplan/collision/drivable_area.hpp"

namespace {

using namespace mortonplan;

constexpr double kMap = 100.0;
constexpr int kSteps = 100;

Scenario make_map(int n, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> pos(0.0, kMap), side(kMap / 20, kMap / 10);
  Scenario sc;
  for (int i = 0; i < n; ++i) {
    Obstacle o;
    o.id = i;
    o.motion = ObstacleMotion::Trajectory;
    o.shape = {Rectangle{side(g), side(g), {0, 0}, 0.0}};
    const Vec2 a{pos(g), pos(g)}, b{pos(g), pos(g)};
    for (int k = 0; k <= kSteps; ++k) o.poses.push_back({lerp(a, b, double(k) / kSteps), 0.0});
    sc.obstacles.push_back(std::move(o));
  }
  return sc;
}

struct Queries {
  std::vector<StateXYT> from, to;
};

Queries make_queries(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> pos(0.0, kMap), t(0.0, kSteps - 1.0), ang(0.0, 6.283185307179586);
  Queries q;
  for (std::size_t i = 0; i < n; ++i) {
    const StateXYT a{pos(g), pos(g), t(g)};
    const double th = ang(g);
    q.from.push_back(a);
    q.to.push_back({a.x + std::cos(th), a.y + std::sin(th), a.t + 1.0});
  }
  return q;
}

template <class F>
void run(benchmark::State& state, F&& query, CollisionBackend backend = CollisionBackend::Bvh) {
  const int n = static_cast<int>(state.range(0));
  const Scenario sc = make_map(n, 7);
  const CollisionWorld world(sc, 0.5, backend);
  const Queries q = make_queries(4096, 9);
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    const bool hit = query(world, q.from[i], q.to[i]);
    hits += hit;
    benchmark::DoNotOptimize(hit);
    i = (i + 1) & 4095;
  }
  state.counters["pieces"] = static_cast<double>(world.piece_count());
  state.counters["hit_rate"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
}

void BM_PointCheck(benchmark::State& s) {
  run(s, [](const CollisionWorld& w, const StateXYT& a, const StateXYT&) { return w.check_state(a).has_value(); });
}
void BM_PointCheckBruteForce(benchmark::State& s) {
  run(s, [](const CollisionWorld& w, const StateXYT& a, const StateXYT&) {
    return w.check_state_brute_force(a).has_value();
  });
}
void BM_MotionCheck(benchmark::State& s) {
  run(s,
      [](const CollisionWorld& w, const StateXYT& a, const StateXYT& b) { return w.check_motion(a, b).has_value(); });
}
void BM_MotionEarliest(benchmark::State& s) {
  run(s, [](const CollisionWorld& w, const StateXYT& a, const StateXYT& b) {
    return w.earliest_contact(a, b).has_value();
  });
}
void BM_MotionCheckBruteForce(benchmark::State& s) {
  run(s, [](const CollisionWorld& w, const StateXYT& a, const StateXYT& b) {
    return w.earliest_contact_brute_force(a, b).has_value();
  });
}

// The same queries through each backend (the `collision` parameter of every planner).
template <CollisionBackend B>
void BM_MotionCheckBackend(benchmark::State& s) {
  run(
      s, [](const CollisionWorld& w, const StateXYT& a, const StateXYT& b) { return w.check_motion(a, b).has_value(); },
      B);
}
template <CollisionBackend B>
void BM_PointCheckBackend(benchmark::State& s) {
  run(
      s, [](const CollisionWorld& w, const StateXYT& a, const StateXYT&) { return w.check_state(a).has_value(); }, B);
}

template <CollisionBackend B = CollisionBackend::Bvh>
void BM_BuildWorld(benchmark::State& state) {
  const Scenario sc = make_map(static_cast<int>(state.range(0)), 7);
  for (auto _ : state) {
    CollisionWorld w(sc, 0.5, B);
    benchmark::DoNotOptimize(w.piece_count());
  }
}

#define OBSTACLE_COUNTS ->Arg(5)->Arg(10)->Arg(20)->Arg(40)->Arg(80)->Arg(160)->Arg(320)
BENCHMARK(BM_PointCheck) OBSTACLE_COUNTS;
BENCHMARK(BM_PointCheckBruteForce) OBSTACLE_COUNTS;
BENCHMARK(BM_MotionCheck) OBSTACLE_COUNTS;
BENCHMARK(BM_MotionEarliest) OBSTACLE_COUNTS;
BENCHMARK(BM_MotionCheckBruteForce) OBSTACLE_COUNTS;
BENCHMARK(BM_BuildWorld) OBSTACLE_COUNTS->Unit(benchmark::kMillisecond);
#define BACKEND_COUNTS ->Arg(5)->Arg(20)->Arg(80)->Arg(320)
BENCHMARK(BM_MotionCheckBackend<CollisionBackend::Bvh>) BACKEND_COUNTS;
BENCHMARK(BM_MotionCheckBackend<CollisionBackend::Fcl>) BACKEND_COUNTS;
BENCHMARK(BM_MotionCheckBackend<CollisionBackend::Brute>) BACKEND_COUNTS;
BENCHMARK(BM_PointCheckBackend<CollisionBackend::Bvh>) BACKEND_COUNTS;
BENCHMARK(BM_PointCheckBackend<CollisionBackend::Fcl>) BACKEND_COUNTS;
BENCHMARK(BM_PointCheckBackend<CollisionBackend::Brute>) BACKEND_COUNTS;
BENCHMARK(BM_BuildWorld<CollisionBackend::Fcl>) BACKEND_COUNTS->Unit(benchmark::kMillisecond);

// Road keeping on a curved 3-lane road (one lanelet per lane, state.range(0) points per bound, a
// 90-degree arc of radius 60): contains_segment on 1-unit segments around the road, with and
// without the convex pieces (docs/collision.md). About half the segments are accepted.
template <DrivableArea::Pieces P>
void BM_RoadSegment(benchmark::State& state) {
  const int pts = int(state.range(0));
  std::vector<Lanelet> ls;
  for (int lane = 0; lane < 3; ++lane) {
    Lanelet l;
    l.id = lane + 1;
    for (int i = 0; i < pts; ++i) {
      const double ang = 1.5707963 * i / (pts - 1), ri = 60.0 + 3.5 * lane, ro = ri + 3.5;
      l.right_bound.push_back({ri * std::cos(ang), ri * std::sin(ang)});
      l.left_bound.push_back({ro * std::cos(ang), ro * std::sin(ang)});
    }
    ls.push_back(l);
  }
  const DrivableArea area(ls, P);
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> rad(58.0, 73.0), ang(0.0, 1.5707963), dir(0.0, 6.2831853);
  std::vector<std::pair<Vec2, Vec2>> segs;
  for (int i = 0; i < 1024; ++i) {
    const double r = rad(g), a = ang(g), d = dir(g);
    const Vec2 p{r * std::cos(a), r * std::sin(a)};
    segs.push_back({p, p + Vec2{std::cos(d), std::sin(d)}});
  }
  std::size_t i = 0, inside = 0;
  for (auto _ : state) {
    const auto& [a, b] = segs[i++ & 1023];
    const bool in = area.contains_segment(a, b);
    inside += in;
    benchmark::DoNotOptimize(in);
  }
  state.counters["accepted"] = double(inside) / double(state.iterations());
  state.counters["pieces"] = double(area.piece_count());
}
BENCHMARK(BM_RoadSegment<DrivableArea::Pieces::Use>)->Arg(16)->Arg(64)->Arg(256)->Arg(1024);
BENCHMARK(BM_RoadSegment<DrivableArea::Pieces::None>)->Arg(16)->Arg(64)->Arg(256)->Arg(1024);

}  // namespace

BENCHMARK_MAIN();
