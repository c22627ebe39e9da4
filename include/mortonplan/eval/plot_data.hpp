#pragma once
// The JSON that tools/plot.py draws (schema in docs/cli.md, "plot data").

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>

#include "mortonplan/core/scenario.hpp"
#include "mortonplan/core/shape.hpp"

namespace mortonplan {

/// Polygon outline of a shape: rectangle corners, circle as a `circle_segments`-gon, polygon vertices.
std::vector<Vec2> outline(const Shape& shape, int circle_segments = 32);

/// Plot data: "title", "bounds" [xmin, ymin, xmax, ymax], "lanelets" (polygons), "static_obstacles"
/// (polygons), "obstacles" [{"id", "t", "polygons"}] with the footprints of dynamic obstacles at integer
/// steps over the planning horizon [floor(t0), ceil(max(latest goal time, path end))] (at most
/// `max_frames` steps, evenly strided), "start" [x, y, t], "goals" [{"polygons", "time": [lo, hi],
/// "anywhere"}], "path" [[x, y, t], ...], "radius", "t_range" [t_first, t_last].
/// problem: index into scenario.problems, or nullopt (no start/goals; horizon from the obstacles).
nlohmann::json make_plot_data(const Scenario& scenario, std::optional<std::size_t> problem,
                              std::span<const StateXYT> path, double radius, const std::string& title,
                              int max_frames = 100);

}  // namespace mortonplan
