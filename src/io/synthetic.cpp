#include "mortonplan/io/synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <regex>
#include <utility>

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
constexpr double kPi = 3.14159265358979323846;
const Vec2 kStart{0.0, 0.0};

/// True when a footprint covers the start (0, 0) at t = 0 or the goal centre (l, l) at t = T.
bool covers_start_or_goal(const Obstacle& o, double l, int T) {
  return contains(o.footprint_at(0.0), kStart) || contains(o.footprint_at(T), Vec2{l, l});
}

/// The paper's moving box (draw order: length, width, p0.x, p0.y, pT.x, pT.y; redrawn while it covers
/// the start at t = 0 or the goal centre at t = T).
Obstacle paper_box(std::mt19937_64& rng, double l, int T, std::int64_t id) {
  const Vec2 goal{l, l};
  Rectangle body;
  Vec2 p0, p1;
  for (;;) {
    body.length = uniform(rng, l / 20.0, l / 10.0);
    body.width = uniform(rng, l / 20.0, l / 10.0);
    p0 = {uniform(rng, 0.0, l), uniform(rng, 0.0, l)};
    p1 = {uniform(rng, 0.0, l), uniform(rng, 0.0, l)};
    const bool covers_start = contains(transformed(Shape{body}, Pose{p0, 0.0}), kStart);
    const bool covers_goal = contains(transformed(Shape{body}, Pose{p1, 0.0}), goal);
    if (!covers_start && !covers_goal) break;
  }
  Obstacle o;
  o.id = id;
  o.type = "car";
  o.motion = ObstacleMotion::Trajectory;
  o.shape = {body};
  o.first_step = 0;
  o.poses.reserve(static_cast<std::size_t>(T) + 1);
  for (int k = 0; k <= T; ++k) {
    const double f = static_cast<double>(k) / T;  // exactly 0 at k = 0 and 1 at k = T
    o.poses.push_back(Pose{p0 * (1.0 - f) + p1 * f, 0.0});
  }
  return o;
}

/// A simple star-shaped polygon around the origin: 5-7 vertices at increasing angles, radii in
/// [r/2, r] (not convex in general).
Polygon star_polygon(std::mt19937_64& rng, double r) {
  const int n = 5 + static_cast<int>(uniform01(rng) * 3.0);
  Polygon poly;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * kPi * (i + uniform(rng, 0.1, 0.9)) / n;
    const double rad = uniform(rng, r / 2.0, r);
    poly.vertices.push_back({rad * std::cos(a), rad * std::sin(a)});
  }
  return poly;
}

/// One obstacle of the Mixed style, redrawn while it covers the start at t = 0 or the goal at t = T.
Obstacle mixed_obstacle(std::mt19937_64& rng, double l, int T, std::int64_t id) {
  for (;;) {
    const int kind = static_cast<int>(uniform01(rng) * 6.0);
    const double a = uniform(rng, l / 20.0, l / 10.0), b = uniform(rng, l / 20.0, l / 10.0);
    const Vec2 p0{uniform(rng, 0.0, l), uniform(rng, 0.0, l)}, p1{uniform(rng, 0.0, l), uniform(rng, 0.0, l)};
    const double th0 = uniform(rng, -kPi, kPi), th1 = uniform(rng, -kPi, kPi);
    // A third of the moving obstacles leave early (CommonRoad 2020a starts every obstacle at step 0).
    int last = T;
    if (uniform01(rng) < 1.0 / 3.0) last = 1 + static_cast<int>(uniform01(rng) * T);
    last = std::min(last, T);
    auto pose = [&](int k) {
      const double f = static_cast<double>(k) / T;
      return Pose{p0 * (1.0 - f) + p1 * f, th0 * (1.0 - f) + th1 * f};
    };
    Obstacle o;
    o.id = id;
    o.type = "car";
    o.motion = ObstacleMotion::Trajectory;
    switch (kind) {
      case 0:
        o.shape = {Rectangle{a, b, {}, 0.0}};
        break;
      case 1:
        o.shape = {Circle{a / 2.0, {}}};
        break;
      case 2:
        o.shape = {star_polygon(rng, a)};
        break;
      case 3:
        o.shape = {Rectangle{a, b, {}, 0.0}, Circle{b / 2.0, {a / 2.0, 0.0}}};
        break;
      case 4:
        o.type = "parkedVehicle";
        o.motion = ObstacleMotion::Static;
        o.shape = {Rectangle{a, b, {}, 0.0}, star_polygon(rng, b)};
        o.static_pose = pose(0);
        break;
      default:  // an occupancy set: the rotating rectangle's footprint per step
        o.motion = ObstacleMotion::OccupancySet;
        for (int k = 0; k <= last; ++k)
          o.occupancies.push_back({transformed(Shape{Rectangle{a, b, {}, 0.0}}, pose(k))});
        break;
    }
    if (o.motion == ObstacleMotion::Trajectory)
      for (int k = 0; k <= last; ++k) o.poses.push_back(pose(k));
    if (!covers_start_or_goal(o, l, T)) return o;
  }
}

/// A static wall of thickness l/100 across the map at x, from y = -l/100 to y = l + l/100 (beyond the
/// map's closed edges, which a point may follow), with an opening of width `gap` centred at y (two
/// rectangles).
void add_wall(Scenario& s, std::int64_t& next_id, double x, double y, double gap, double l) {
  const double lo = y - gap / 2.0, hi = y + gap / 2.0;
  for (auto [from, to] : {std::pair{-l / 100.0, lo}, std::pair{hi, l + l / 100.0}}) {
    Obstacle o;
    o.id = next_id++;
    o.type = "constructionZone";
    o.motion = ObstacleMotion::Static;
    o.shape = {Rectangle{l / 100.0, to - from, {}, 0.0}};
    o.static_pose = Pose{{x, (from + to) / 2.0}, 0.0};
    s.obstacles.push_back(std::move(o));
  }
}

}  // namespace

std::string synthetic_config_key(const SyntheticConfig& c) {
  std::string key;
  if (c.style != SyntheticStyle::Paper) key = std::string(choice_name(kSyntheticStyleChoices, c.style)) + "-";
  key += "l";
  key += detail::format_decimal(c.map_size);
  key += "_T";
  key += std::to_string(c.time_steps);
  key += "_N";
  key += std::to_string(c.obstacles);
  if (c.gap != 0.0) key += "_g" + detail::format_decimal(c.gap);
  if (c.window != 0) key += "_w" + std::to_string(c.window);
  if (c.exact_time_goal) key += "_exact";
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
  const bool walled = c.style == SyntheticStyle::Gate || c.style == SyntheticStyle::Corridor;
  if (c.gap != 0.0 && !walled) throw InputError("synthetic: gap: only for the gate and corridor styles");
  if (c.window != 0 && c.style != SyntheticStyle::Gate) throw InputError("synthetic: window: only for the gate style");
  const double gap = c.gap != 0.0 ? c.gap : (c.style == SyntheticStyle::Gate ? l / 20.0 : l / 50.0);
  if (walled && !(std::isfinite(gap) && gap > 0.0 && gap < l / 2.0))
    throw InputError("synthetic: gap: expected a width in (0, l/2) [map units], got " + detail::shown_decimal(gap));
  const int window = c.window != 0 ? c.window : std::max(1, T / 10);
  if (c.style == SyntheticStyle::Gate && (T < 3 || window < 1 || window > T - 2))
    throw InputError("synthetic: window: the gate style needs T >= 3 and a window of 1..T-2 steps, got " +
                     std::to_string(window) + " for T = " + std::to_string(T));

  Scenario s;
  s.info.benchmark_id = synthetic_name(c);
  s.info.version = "2020a";
  s.info.author = kSyntheticAuthor;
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

  std::mt19937_64 rng(c.seed);
  for (int i = 0; i < c.obstacles; ++i) {
    const std::int64_t id = kFirstObstacleId + i;
    s.obstacles.push_back(c.style == SyntheticStyle::Mixed ? mixed_obstacle(rng, l, T, id) : paper_box(rng, l, T, id));
  }
  std::int64_t next_id = kFirstObstacleId + c.obstacles;
  if (c.style == SyntheticStyle::Gate) {
    const double y = uniform(rng, l / 4.0, 3.0 * l / 4.0);
    add_wall(s, next_id, l / 2.0, y, gap, l);
    // CommonRoad 2020a starts every obstacle at step 0, so the door is two obstacles that exist from
    // t = 0: one fills the gap and leaves after step `open`; the other waits on the wall above the gap
    // and slides into it during [open + window - 1, open + window], staying until T.
    const int open = 1 + static_cast<int>(uniform01(rng) * (T - 1 - window));
    // The doors overlap the wall by l/1000 at each end, so that no crack of rounding width is left.
    const double overlap = l / 1000.0;
    const Rectangle door{l / 100.0, gap + 2.0 * overlap, {}, 0.0};
    for (int d = 0; d < 2; ++d) {
      Obstacle o;
      o.id = next_id++;
      o.type = "unknown";
      o.motion = ObstacleMotion::Trajectory;
      o.shape = {door};
      for (int k = 0; k <= (d == 0 ? open : T); ++k)
        o.poses.push_back(Pose{{l / 2.0, d == 0 || k >= open + window ? y : y + gap + 2.0 * overlap}, 0.0});
      s.obstacles.push_back(std::move(o));
    }
  } else if (c.style == SyntheticStyle::Corridor) {
    for (double x : {l / 3.0, 2.0 * l / 3.0}) add_wall(s, next_id, x, uniform(rng, l / 4.0, 3.0 * l / 4.0), gap, l);
  }

  PlanningProblem p;
  p.id = kProblemId;
  p.initial = {0.0, 0.0, 0.0};
  p.initial_velocity = 0.0;
  p.initial_orientation = 0.0;
  GoalState g;
  g.position = {Circle{1.0, {l, l}}};
  g.time = {c.exact_time_goal ? static_cast<double>(T) : 0.0, static_cast<double>(T)};
  p.goals.push_back(g);
  s.problems.push_back(p);
  return s;
}

std::string config_key(const std::string& benchmark_id, const std::string& fallback) {
  // "ZAM_Synthetic-l100_T10_N5_s3" (synthetic_name) and "synthetic_l100_T10_N5_s3".
  static const std::regex synthetic(R"((?:^|[-_])(l[0-9.]+_T[0-9]+_N[0-9]+)_s[0-9]+$)", std::regex::icase);
  std::smatch m;
  if (std::regex_search(benchmark_id, m, synthetic)) return m[1].str();
  return benchmark_id.empty() ? fallback : benchmark_id;
}

}  // namespace mortonplan
