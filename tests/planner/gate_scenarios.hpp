#pragma once
// Test support: "gate" scenarios, the narrow-time-window set of the memo robustness tests. A
// square map [0, l]^2 (one square lanelet, as the synthetic generator's) is cut across by a wall
// at y = l/2 with one gap; the gap is closed by a door, except during a short window of time
// steps. Start (0, 0) at t = 0, goal a circle of radius 1 at (l, l) for t in [0, T], dt = 1 s.
//
// The wall is two static rectangles; the door is two trajectory obstacles at rest in the gap, one
// existing for t in [0, open_from], the other for t in [open_from + open_steps, T]
// (docs/semantics.md: a trajectory obstacle occupies nothing outside [first_step, last_step]).
// So the gap is free exactly for t in (open_from, open_from + open_steps) [time steps]. Every
// path must cross the line y = l/2 inside the gap during that window.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "mortonplan/core/scenario.hpp"

namespace mortonplan::test {

struct GateConfig {
  double map_size = 200.0;  ///< l [map units]
  int time_steps = 100;     ///< T [time steps]
  double gap_x = 100.0;     ///< centre of the gap along x [map units]
  double gap_width = 10.0;  ///< [map units]
  double wall = 2.0;        ///< wall thickness along y [map units]
  int open_from = 40;       ///< the door leaves after this step [time steps]
  int open_steps = 3;       ///< ... and is back this many steps later [time steps]
};

inline std::string gate_name(const GateConfig& g) {
  return "ZAM_Gate-l" + std::to_string(int(g.map_size)) + "_T" + std::to_string(g.time_steps) + "_x" +
         std::to_string(int(g.gap_x)) + "_open" + std::to_string(g.open_from) + "+" + std::to_string(g.open_steps);
}

inline Scenario make_gate_scenario(const GateConfig& g) {
  const double l = g.map_size;
  const int T = g.time_steps;
  Scenario s;
  s.info.benchmark_id = gate_name(g);
  s.info.version = "2020a";
  s.info.author = "mortonplan tests";
  s.info.affiliation = "mortonplan";
  s.info.source = "gate scenario (tests/planner/gate_scenarios.hpp)";
  s.info.date = "2024-01-01";
  s.info.tags = "simulated";
  s.dt = 1.0;

  Lanelet lane;
  lane.id = 2;
  lane.right_bound = {{0.0, 0.0}, {l, 0.0}};
  lane.left_bound = {{0.0, l}, {l, l}};
  s.lanelets.push_back(lane);

  // The wall reaches a little past the map so that no path slips around its ends.
  const double y = l / 2.0, margin = 1.0;
  const double gap_lo = g.gap_x - g.gap_width / 2.0, gap_hi = g.gap_x + g.gap_width / 2.0;
  auto wall_piece = [&](std::int64_t id, double x_lo, double x_hi) {
    Obstacle o;
    o.id = id;
    o.type = "building";
    o.motion = ObstacleMotion::Static;
    o.shape = {Rectangle{x_hi - x_lo, g.wall, {}, 0.0}};
    o.static_pose = Pose{{(x_lo + x_hi) / 2.0, y}, 0.0};
    return o;
  };
  s.obstacles.push_back(wall_piece(3, -margin, gap_lo));
  s.obstacles.push_back(wall_piece(4, gap_hi, l + margin));
  // The door slightly overlaps the wall so that there is no crack at the gap's sides.
  auto door = [&](std::int64_t id, int first, int last) {
    Obstacle o;
    o.id = id;
    o.type = "unknown";
    o.motion = ObstacleMotion::Trajectory;
    o.shape = {Rectangle{g.gap_width + 0.5, g.wall, {}, 0.0}};
    o.first_step = first;
    o.poses.assign(static_cast<std::size_t>(last - first + 1), Pose{{g.gap_x, y}, 0.0});
    return o;
  };
  s.obstacles.push_back(door(5, 0, g.open_from));
  s.obstacles.push_back(door(6, g.open_from + g.open_steps, T));

  PlanningProblem p;
  p.id = 1;
  p.initial = {0.0, 0.0, 0.0};
  p.initial_velocity = 0.0;
  p.initial_orientation = 0.0;
  GoalState goal;
  goal.position = {Circle{1.0, {l, l}}};
  goal.time = {0.0, static_cast<double>(T)};
  p.goals.push_back(goal);
  s.problems.push_back(p);
  return s;
}

/// The narrow-window set: `count` gates drawn from `seed` (std::mt19937_64, its raw outputs mapped
/// by modulo, so the set is the same on every platform): l = `map_size`, or l in {100, 200} when it
/// is 0; T = l / 2, the gap's centre in [l/5, 4l/5], its width l/20, the wall l/100 thick, the
/// window 1 to 4 steps opening between T/5 and T/2.
inline std::vector<GateConfig> narrow_window_set(int count, std::uint64_t seed, double map_size = 0.0) {
  std::mt19937_64 rng(seed);
  std::vector<GateConfig> out;
  for (int i = 0; i < count; ++i) {
    GateConfig g;
    g.map_size = rng() % 2 ? 200.0 : 100.0;
    if (map_size > 0.0) g.map_size = map_size;
    g.time_steps = int(g.map_size / 2);
    g.gap_x = g.map_size / 5 + double(rng() % 61) / 100.0 * g.map_size;
    g.gap_width = g.map_size / 20;
    g.wall = g.map_size / 100;
    g.open_steps = 1 + int(rng() % 4);
    g.open_from = g.time_steps / 5 + int(rng() % std::uint64_t(g.time_steps / 2 - g.time_steps / 5));
    out.push_back(g);
  }
  return out;
}

}  // namespace mortonplan::test
