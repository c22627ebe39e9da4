#pragma once
// The paper's synthetic benchmark (Luo & Suh): a square map of edge l, T steps, N moving boxes.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "mortonplan/core/scenario.hpp"

namespace mortonplan {

struct SyntheticConfig {
  double map_size = 100.0;   ///< l [map units]
  int time_steps = 10;       ///< T [time steps]
  int obstacles = 5;         ///< N
  std::uint64_t seed = 1;
};

/// Deterministic for a config. Obstacles: axis-aligned rectangles with sides uniform in
/// [l/20, l/10], centres uniform in the map at t = 0 and at t = T, linear in between; none covers
/// the start (0, 0) at t = 0 or the goal centre (l, l) at t = T. Start (0, 0) at t = 0, goal a circle
/// of radius 1 at (l, l) for t in [0, T]. Bounds [0, l]^2, written as one square lanelet.
Scenario generate_synthetic(const SyntheticConfig& config);
/// "synthetic_l100_T10_N5_s1"
std::string synthetic_name(const SyntheticConfig& config);
/// The paper's 12 configurations: l in {100, 200} x T in {10, 100} x N in {5, 10, 20}, seed unset.
std::vector<SyntheticConfig> paper_suite_configs();

}  // namespace mortonplan
