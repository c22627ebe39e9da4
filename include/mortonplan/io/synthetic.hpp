#pragma once
// The paper's synthetic benchmark (Luo & Suh): a square map of edge l, T steps, N moving boxes.
// Definition in docs/commonroad.md ("Synthetic benchmark"). Thread safety: reentrant.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "mortonplan/core/choice.hpp"
#include "mortonplan/core/scenario.hpp"

namespace mortonplan {

/// What the map holds besides the N moving boxes (docs/commonroad.md, "Synthetic styles"):
///  - Paper: nothing (the paper's setting).
///  - Gate: a wall across the map at x = l/2 with one gap of width `gap`, closed by a door except for
///    `window` time steps (a narrow time window).
///  - Corridor: two walls, at x = l/3 and x = 2l/3, each with one always-open gap of width `gap`.
///  - Mixed: the N obstacles are of every kind the scenario model has (rotating rectangles, circles,
///    polygons, unions, static obstacles, occupancy sets, obstacles that appear late or leave early)
///    instead of axis-aligned boxes.
enum class SyntheticStyle { Paper, Gate, Corridor, Mixed };
inline constexpr std::array<Choice<SyntheticStyle>, 4> kSyntheticStyleChoices{{{"paper", SyntheticStyle::Paper},
                                                                               {"gate", SyntheticStyle::Gate},
                                                                               {"corridor", SyntheticStyle::Corridor},
                                                                               {"mixed", SyntheticStyle::Mixed}}};

struct SyntheticConfig {
  double map_size = 100.0;  ///< l [map units]
  int time_steps = 10;      ///< T [time steps]
  int obstacles = 5;        ///< N
  std::uint64_t seed = 1;
  SyntheticStyle style = SyntheticStyle::Paper;
  double gap = 0.0;              ///< Gate / Corridor: width of the opening [map units]; 0 = the default (l/20, l/50)
  int window = 0;                ///< Gate: time steps the door is open; 0 = the default max(1, T/10)
  bool exact_time_goal = false;  ///< goal time [T, T] instead of [0, T]
};

/// Deterministic for a config, identical on every platform (std::mt19937_64 with our own mapping
/// to [0, 1)). Obstacles (type "car", ids 3 .. N+2): axis-aligned rectangles (orientation 0) with
/// length and width uniform in [l/20, l/10], centres uniform in [0, l]^2 at t = 0 and at t = T, the
/// pose at every integer step 0..T linearly interpolated; an obstacle that covers the start (0, 0)
/// at t = 0 or the goal centre (l, l) at t = T is redrawn. Planning problem id 1: start (0, 0) at
/// t = 0 (velocity and orientation 0), goal a circle of radius 1 at (l, l) for t in [0, T].
/// Bounds [0, l]^2 as one square lanelet (id 2; right bound (0,0)->(l,0), left bound (0,l)->(l,l));
/// Scenario::bounds is left unset. dt = 1 s.
/// The other styles add walls (static obstacles, ids from N+3) and change the obstacles as described at
/// SyntheticStyle; the N boxes are drawn first, with the Paper draws, so that a style keeps the
/// Paper scenario's boxes for the same seed (Mixed excepted).
/// Throws InputError when l is not a positive finite number, T < 1 or N < 0, or a style's gap or
/// window does not fit (Gate needs T >= 3 and 1 <= window <= T - 2; 0 < gap < l/2).
Scenario generate_synthetic(const SyntheticConfig& config);
/// CommonRoad-style benchmark id, used as Scenario::info.benchmark_id: "ZAM_Synthetic-l100_T10_N5_s1".
std::string synthetic_name(const SyntheticConfig& config);

/// The author the generator writes into every scenario (ScenarioInfo::author): what tells a synthetic
/// scenario, whose bounds lanelet is a map and not a road, from a real one.
inline constexpr std::string_view kSyntheticAuthor = "mortonplan synthetic generator";
/// Whether the scenario was made by the generator (its author is kSyntheticAuthor).
inline bool is_synthetic(const Scenario& s) { return s.info.author == kSyntheticAuthor; }
/// The configuration key used in summaries, without the seed: "l100_T10_N5"; other styles add the
/// style in front and what differs from the defaults behind: "gate-l200_T100_N5_w3", "mixed-l100_T10_N5_exact".
std::string synthetic_config_key(const SyntheticConfig& config);
/// The summary group of a scenario, for tables that group runs by configuration: "l100_T10_N5" for a
/// synthetic benchmark id ending in "l100_T10_N5_s3" (synthetic_name's form, and
/// "synthetic_l100_T10_N5_s3"), else the benchmark id itself (or `fallback` when the id is empty).
std::string config_key(const std::string& benchmark_id, const std::string& fallback = "");
/// The paper's 12 configurations: l in {100, 200} x T in {10, 100} x N in {5, 10, 20} (in that
/// nesting order, N fastest), seed left at its default.
std::vector<SyntheticConfig> paper_suite_configs();

}  // namespace mortonplan
