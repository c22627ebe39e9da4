#include "mortonplan/eval/plot_data.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mortonplan {
namespace {

nlohmann::json points_json(const std::vector<Vec2>& pts, Aabb2& box) {
  nlohmann::json a = nlohmann::json::array();
  for (Vec2 p : pts) {
    a.push_back({p.x, p.y});
    box.expand(p);
  }
  return a;
}

nlohmann::json shapes_json(const ShapeSet& shapes, Aabb2& box) {
  nlohmann::json a = nlohmann::json::array();
  for (const Shape& s : shapes) a.push_back(points_json(outline(s), box));
  return a;
}

}  // namespace

std::vector<Vec2> outline(const Shape& shape, int circle_segments) {
  struct Visitor {
    int n;
    std::vector<Vec2> operator()(const Rectangle& r) const { return corners(r); }
    std::vector<Vec2> operator()(const Circle& c) const {
      std::vector<Vec2> v;
      const int k = std::max(n, 3);
      for (int i = 0; i < k; ++i) {
        const double a = 2.0 * std::numbers::pi * i / k;
        v.push_back(c.center + Vec2{std::cos(a), std::sin(a)} * c.radius);
      }
      return v;
    }
    std::vector<Vec2> operator()(const Polygon& p) const { return p.vertices; }
  };
  return std::visit(Visitor{circle_segments}, shape);
}

nlohmann::json make_plot_data(const Scenario& scenario, std::optional<std::size_t> problem,
                              std::span<const StateXYT> path, double radius, const std::string& title, int max_frames) {
  Aabb2 box;
  nlohmann::json j;
  j["title"] = title;
  j["radius"] = radius;

  nlohmann::json lanelets = nlohmann::json::array();
  for (const Lanelet& l : scenario.lanelets) lanelets.push_back(points_json(l.polygon().vertices, box));
  j["lanelets"] = std::move(lanelets);
  if (scenario.bounds && !scenario.bounds->empty()) {
    box.expand(*scenario.bounds);
    j["explicit_bounds"] = {scenario.bounds->lo.x, scenario.bounds->lo.y, scenario.bounds->hi.x, scenario.bounds->hi.y};
  }

  // Horizon [steps].
  double t_first = 0.0, t_last = scenario.last_obstacle_step();
  const PlanningProblem* pp = problem && *problem < scenario.problems.size() ? &scenario.problems[*problem] : nullptr;
  if (pp) {
    t_first = pp->initial.t;
    t_last = std::max(t_first, pp->latest_goal_time());
  }
  if (!path.empty()) {
    t_first = std::min(t_first, path.front().t);
    t_last = std::max(t_last, path.back().t);
  }
  const int k0 = static_cast<int>(std::floor(t_first));
  const int k1 = std::max(k0, static_cast<int>(std::ceil(t_last)));
  const int frames = std::max(1, max_frames);
  const int stride = std::max(1, (k1 - k0 + frames) / frames);  // ceil((k1-k0+1)/frames)
  j["t_range"] = {k0, k1};
  j["frame_stride"] = stride;

  nlohmann::json statics = nlohmann::json::array();
  nlohmann::json dynamic = nlohmann::json::array();
  for (const Obstacle& o : scenario.obstacles) {
    if (o.motion == ObstacleMotion::Static) {
      nlohmann::json polys = shapes_json(o.footprint_at(0.0), box);
      for (auto& p : polys) statics.push_back(std::move(p));
      continue;
    }
    for (int k = k0; k <= k1; k += stride) {
      if (!o.exists_at(k)) continue;
      const ShapeSet fp = o.footprint_at(k);
      if (fp.empty()) continue;
      dynamic.push_back({{"id", o.id}, {"t", k}, {"polygons", shapes_json(fp, box)}});
    }
  }
  j["static_obstacles"] = std::move(statics);
  j["obstacles"] = std::move(dynamic);

  nlohmann::json goals = nlohmann::json::array();
  if (pp) {
    j["start"] = {pp->initial.x, pp->initial.y, pp->initial.t};
    box.expand(pp->initial.xy());
    for (const GoalState& g : pp->goals) {
      // Goal points have no outline to fill: they are listed apart and drawn as markers.
      ShapeSet regions;
      std::vector<Vec2> points;
      for (const Shape& s : g.position) {
        if (is_point(s))
          points.push_back(center_of(s));
        else
          regions.push_back(s);
      }
      goals.push_back({{"polygons", shapes_json(regions, box)},
                       {"points", points_json(points, box)},
                       {"time", {g.time.lo, g.time.hi}},
                       {"anywhere", !g.has_position()}});
    }
  } else {
    j["start"] = nullptr;
  }
  j["goals"] = std::move(goals);

  nlohmann::json p = nlohmann::json::array();
  for (const StateXYT& s : path) {
    p.push_back({s.x, s.y, s.t});
    box.expand(s.xy());
  }
  j["path"] = std::move(p);
  if (box.empty()) box.expand(Vec2{0, 0});
  j["bounds"] = {box.lo.x, box.lo.y, box.hi.x, box.hi.y};
  return j;
}

}  // namespace mortonplan
