#pragma once
// The paper's synthetic benchmark (Luo & Suh): a square map of edge l, T steps, N moving boxes.
// Definition in docs/commonroad.md ("Synthetic benchmark"). Thread safety: reentrant.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "mortonplan/core/scenario.hpp"

namespace mortonplan {

struct SyntheticConfig {
  double map_size = 100.0;  ///< l [map units]
  int time_steps = 10;      ///< T [time steps]
  int obstacles = 5;        ///< N
  std::uint64_t seed = 1;
};

/// Deterministic for a config, identical on every platform (std::mt19937_64 with our own mapping
/// to [0, 1)). Obstacles (type "car", ids 3 .. N+2): axis-aligned rectangles (orientation 0) with
/// length and width uniform in [l/20, l/10], centres uniform in [0, l]^2 at t = 0 and at t = T, the
/// pose at every integer step 0..T linearly interpolated; an obstacle that covers the start (0, 0)
/// at t = 0 or the goal centre (l, l) at t = T is redrawn. Planning problem id 1: start (0, 0) at
/// t = 0 (velocity and orientation 0), goal a circle of radius 1 at (l, l) for t in [0, T].
/// Bounds [0, l]^2 as one square lanelet (id 2; right bound (0,0)->(l,0), left bound (0,l)->(l,l));
/// Scenario::bounds is left unset. dt = 1 s.
/// Throws InputError when l is not a positive finite number, T < 1 or N < 0.
Scenario generate_synthetic(const SyntheticConfig& config);
/// CommonRoad-style benchmark id, used as Scenario::info.benchmark_id: "ZAM_Synthetic-l100_T10_N5_s1".
std::string synthetic_name(const SyntheticConfig& config);
/// The configuration key used in summaries, without the seed: "l100_T10_N5".
std::string synthetic_config_key(const SyntheticConfig& config);
/// The paper's 12 configurations: l in {100, 200} x T in {10, 100} x N in {5, 10, 20} (in that
/// nesting order, N fastest), seed left at its default.
std::vector<SyntheticConfig> paper_suite_configs();

}  // namespace mortonplan
