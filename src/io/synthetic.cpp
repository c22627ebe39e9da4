#include "mortonplan/io/synthetic.hpp"

#include <cmath>
#include <random>

#include "mortonplan/core/error.hpp"
#include "mortonplan/io/detail/decimal.hpp"

namespace mortonplan {
namespace {

/// Uniform in [0, 1) from the top 53 bits: identical on every platform, unlike
/// std::uniform_real_distribution whose algorithm is implementation-defined.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
double uniform(std::mt19937_64& rng, double lo, double hi) { return lo + (hi - lo) * uniform01(rng); }

constexpr std::int64_t kProblemId = 1;
constexpr std::int64_t kLaneletId = 2;
constexpr std::int64_t kFirstObstacleId = 3;

}  // namespace

std::string synthetic_config_key(const SyntheticConfig& c) {
  std::string key = "l";
  key += detail::format_decimal(c.map_size);
  key += "_T";
  key += std::to_string(c.time_steps);
  key += "_N";
  key += std::to_string(c.obstacles);
  return key;
}

std::string synthetic_name(const SyntheticConfig& c) {
  return "ZAM_Synthetic-" + synthetic_config_key(c) + "_s" + std::to_string(c.seed);
}

std::vector<SyntheticConfig> paper_suite_configs() {
  std::vector<SyntheticConfig> out;
  for (double l : {100.0, 200.0})
    for (int t : {10, 100})
      for (int n : {5, 10, 20}) {
        SyntheticConfig c;
        c.map_size = l;
        c.time_steps = t;
        c.obstacles = n;
        out.push_back(c);
      }
  return out;
}

Scenario generate_synthetic(const SyntheticConfig& c) {
  if (!std::isfinite(c.map_size) || !(c.map_size > 0.0))
    throw InputError("synthetic: map size l: expected a positive finite number");
  if (c.time_steps < 1) throw InputError("synthetic: time steps T: expected an integer >= 1");
  if (c.obstacles < 0) throw InputError("synthetic: obstacles N: expected an integer >= 0");
  const double l = c.map_size;
  const int T = c.time_steps;

  Scenario s;
  s.info.benchmark_id = synthetic_name(c);
  s.info.version = "2020a";
  s.info.author = "mortonplan synthetic generator";
  s.info.affiliation = "mortonplan";
  s.info.source = "Synthetic benchmark after Luo and Suh (generated)";
  s.info.date = "2024-01-01";
  s.info.tags = "simulated";
  s.dt = 1.0;

  Lanelet lane;
  lane.id = kLaneletId;
  lane.right_bound = {{0.0, 0.0}, {l, 0.0}};
  lane.left_bound = {{0.0, l}, {l, l}};
  s.lanelets.push_back(lane);

  const Vec2 start{0.0, 0.0};
  const Vec2 goal{l, l};
  std::mt19937_64 rng(c.seed);
  for (int i = 0; i < c.obstacles; ++i) {
    Rectangle body;
    Vec2 p0, p1;
    for (;;) {
      body.length = uniform(rng, l / 20.0, l / 10.0);
      body.width = uniform(rng, l / 20.0, l / 10.0);
      p0 = {uniform(rng, 0.0, l), uniform(rng, 0.0, l)};
      p1 = {uniform(rng, 0.0, l), uniform(rng, 0.0, l)};
      const bool covers_start = contains(transformed(Shape{body}, Pose{p0, 0.0}), start);
      const bool covers_goal = contains(transformed(Shape{body}, Pose{p1, 0.0}), goal);
      if (!covers_start && !covers_goal) break;
    }
    Obstacle o;
    o.id = kFirstObstacleId + i;
    o.type = "car";
    o.motion = ObstacleMotion::Trajectory;
    o.shape = {body};
    o.first_step = 0;
    o.poses.reserve(static_cast<std::size_t>(T) + 1);
    for (int k = 0; k <= T; ++k) {
      const double f = static_cast<double>(k) / T;  // exactly 0 at k = 0 and 1 at k = T
      o.poses.push_back(Pose{p0 * (1.0 - f) + p1 * f, 0.0});
    }
    s.obstacles.push_back(std::move(o));
  }

  PlanningProblem p;
  p.id = kProblemId;
  p.initial = {start.x, start.y, 0.0};
  p.initial_velocity = 0.0;
  p.initial_orientation = 0.0;
  GoalState g;
  g.position = {Circle{1.0, goal}};
  g.time = {0.0, static_cast<double>(T)};
  p.goals.push_back(g);
  s.problems.push_back(p);
  return s;
}

}  // namespace mortonplan
