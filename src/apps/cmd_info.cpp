// `mortonplan info`.
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/io/synthetic.hpp"

namespace mortonplan::cli {
namespace {

std::string interval(const Interval& i) {
  std::ostringstream os;
  os << "[" << i.lo << ", " << i.hi << "]";
  return os.str();
}

std::string shape_text(const Shape& s) {
  std::ostringstream os;
  if (const auto* r = std::get_if<Rectangle>(&s))
    os << "rectangle " << r->length << "x" << r->width << " at (" << r->center.x << ", " << r->center.y
       << ") orientation " << r->orientation;
  else if (is_point(s))
    os << "point (" << center_of(s).x << ", " << center_of(s).y << ")";
  else if (const auto* c = std::get_if<Circle>(&s))
    os << "circle r=" << c->radius << " at (" << c->center.x << ", " << c->center.y << ")";
  else if (const auto* p = std::get_if<Polygon>(&s)) {
    const Aabb2 b = bounds(s);
    os << "polygon of " << p->vertices.size() << " vertices in [" << b.lo.x << ", " << b.hi.x << "] x [" << b.lo.y
       << ", " << b.hi.y << "]";
  }
  return os.str();
}

const char* motion_name(ObstacleMotion m) {
  switch (m) {
    case ObstacleMotion::Static:
      return "static";
    case ObstacleMotion::Trajectory:
      return "trajectory";
    case ObstacleMotion::OccupancySet:
      return "occupancy set";
  }
  return "?";
}

class InfoCommand : public Command {
 public:
  void add_to(CLI::App& app) override {
    sub = app.add_subcommand("info", "describe a CommonRoad scenario");
    sub->add_option("scenario", scenario_, "CommonRoad XML file")->required();
    limit_.add_to(*sub);
  }

  int run() override {
    const Scenario s = load_scenario(scenario_, limit_.bytes());
    std::ostringstream os;
    os << "file           " << scenario_ << "\n";
    os << "benchmark id   " << s.info.benchmark_id << "\n";
    os << "version        " << s.info.version << "\n";
    os << "dt             " << s.dt << " s per step\n";
    if (!s.info.author.empty()) os << "author         " << s.info.author << "\n";
    if (!s.info.tags.empty()) os << "tags           " << s.info.tags << "\n";
    os << "lanelets       " << s.lanelets.size() << "\n";
    if (!s.traffic_signs.empty() || !s.traffic_lights.empty()) {
      std::size_t limits = 0, stop_lines = 0;
      for (const TrafficSign& t : s.traffic_signs)
        for (const TrafficSignElement& e : t.elements) limits += is_speed_limit_sign(e.sign_id);
      for (const Lanelet& l : s.lanelets) stop_lines += l.stop_line.has_value();
      os << "traffic        " << s.traffic_signs.size() << " signs (" << limits << " speed limits), "
         << s.traffic_lights.size() << " lights, " << stop_lines << " stop lines\n";
    }
    {
      // The traffic rules `plan` applies by default (docs/semantics.md, "Traffic rules").
      const std::string rules = traffic_rules_text(default_constraints(s));
      os << "traffic rules  " << (rules.empty() ? std::string("none") : rules)
         << (is_synthetic(s) ? " (synthetic: its lanelet is the map)" : "") << "\n";
    }
    std::map<std::string, int> by_motion, by_type;
    int first = 0, last = 0;
    bool any_dynamic = false;
    for (const Obstacle& o : s.obstacles) {
      ++by_motion[motion_name(o.motion)];
      ++by_type[o.type.empty() ? "(none)" : o.type];
      if (o.motion != ObstacleMotion::Static) {
        first = any_dynamic ? std::min(first, o.first_step) : o.first_step;
        last = any_dynamic ? std::max(last, o.last_step()) : o.last_step();
        any_dynamic = true;
      }
    }
    os << "obstacles      " << s.obstacles.size();
    std::string sep = " (";
    for (const auto& [k, n] : by_motion) {
      os << sep << n << " " << k;
      sep = ", ";
    }
    os << (s.obstacles.empty() ? "" : ")") << "\n";
    if (!by_type.empty()) {
      os << "  by type     ";
      for (const auto& [k, n] : by_type) os << " " << k << "=" << n;
      os << "\n";
    }
    if (any_dynamic)
      os << "time range     steps " << first << " .. " << last << " (" << first * s.dt << " s .. " << last * s.dt
         << " s)\n";
    else
      os << "time range     (no dynamic obstacles)\n";
    const Aabb2 lb = s.lanelet_bounds();
    if (!lb.empty())
      os << "bounds         lanelets [" << lb.lo.x << ", " << lb.hi.x << "] x [" << lb.lo.y << ", " << lb.hi.y << "]\n";
    if (s.bounds)
      os << "bounds         explicit [" << s.bounds->lo.x << ", " << s.bounds->hi.x << "] x [" << s.bounds->lo.y << ", "
         << s.bounds->hi.y << "]\n";
    if (lb.empty() && !s.bounds) os << "bounds         none\n";
    os << "planning problems " << s.problems.size() << "\n";
    for (const PlanningProblem& p : s.problems) {
      os << "  problem " << p.id << ": initial (" << p.initial.x << ", " << p.initial.y << ") t=" << p.initial.t;
      if (p.initial_velocity) os << " v=" << *p.initial_velocity << " m/s";
      if (p.initial_orientation) os << " orientation=" << *p.initial_orientation << " rad";
      os << "\n";
      for (std::size_t g = 0; g < p.goals.size(); ++g) {
        const GoalState& goal = p.goals[g];
        os << "    goal " << g << ": time " << interval(goal.time) << " [steps]";
        if (goal.velocity) os << ", velocity " << interval(*goal.velocity) << " m/s";
        if (goal.orientation) os << ", orientation " << interval(*goal.orientation) << " rad";
        os << "\n";
        if (!goal.lanelet_ids.empty()) {
          os << "      lanelets";
          for (auto id : goal.lanelet_ids) os << " " << id;
          os << "\n";
        }
        if (!goal.has_position()) os << "      position anywhere\n";
        for (const Shape& sh : goal.position) os << "      " << shape_text(sh) << "\n";
      }
    }
    std::cout << os.str();
    return 0;
  }

 private:
  std::string scenario_;
  InputLimitFlag limit_;
};

}  // namespace

std::unique_ptr<Command> make_info_command() { return std::make_unique<InfoCommand>(); }

}  // namespace mortonplan::cli
