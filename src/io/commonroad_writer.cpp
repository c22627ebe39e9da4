// CommonRoad 2020a writer. See docs/commonroad.md ("What the writer emits").

#include "mortonplan/io/commonroad_writer.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <fstream>
#include <limits>
#include <pugixml.hpp>
#include <sstream>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "commonroad_vocabulary.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/core/files.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/io/detail/decimal.hpp"
#include "mortonplan/io/detail/xml_text.hpp"

namespace mortonplan {
namespace {

class Writer {
 public:
  explicit Writer(const Scenario& s) : s_(s) {
    for (const Lanelet& l : s.lanelets) lanelets_.emplace(l.id, &l);
    // A 2018b <speedLimit> has no 2020a element: it is written as a virtual speed-limit sign (274)
    // with an id above every id of the scenario, referenced by its lanelet.
    std::int64_t largest = 0;
    auto above = [&](std::int64_t id) { largest = std::max(largest, id); };
    for (const Lanelet& l : s.lanelets) above(l.id);
    for (const TrafficSign& t : s.traffic_signs) above(t.id);
    for (const TrafficLight& t : s.traffic_lights) above(t.id);
    for (const Obstacle& o : s.obstacles) above(o.id);
    for (const PlanningProblem& p : s.problems) above(p.id);
    for (const Lanelet& l : s.lanelets) {
      if (!l.speed_limit) continue;
      if (largest == std::numeric_limits<std::int64_t>::max())
        throw InputError("write_commonroad: lanelet[id=" + std::to_string(l.id) +
                         "]/speedLimit: no id is left above the scenario's largest for the sign that carries it");
      limit_signs_.push_back({++largest, &l});
    }
  }

  std::string write() {
    pugi::xml_node decl = doc_.append_child(pugi::node_declaration);
    decl.append_attribute("version") = "1.0";
    decl.append_attribute("encoding") = "UTF-8";
    stack_ = {doc_};
    open(0, "commonRoad");
    attr("commonRoadVersion", "2020a");
    attr("benchmarkID", s_.info.benchmark_id);
    attr("date", valid_date(s_.info.date) ? s_.info.date : std::string("1970-01-01"));
    attr("author", s_.info.author);
    attr("affiliation", s_.info.affiliation);
    attr("source", s_.info.source);
    attr("timeStepSize", num(s_.dt, "timeStepSize"));
    // The scenario carries no location; -999 / 999 is CommonRoad's "unknown" convention.
    open(1, "location");
    integer_element(2, "geoNameId", -999);
    integer_element(2, "gpsLatitude", 999);
    integer_element(2, "gpsLongitude", 999);
    write_tags();
    for (const Lanelet& l : s_.lanelets) write_lanelet(l);
    for (const TrafficSign& t : s_.traffic_signs) write_sign(t);
    for (const LimitSign& t : limit_signs_) {
      TrafficSign sign;
      sign.id = t.id;
      sign.elements.push_back({"274", {num(*t.lanelet->speed_limit, "speedLimit")}});
      sign.is_virtual = true;
      write_sign(sign);
    }
    for (const TrafficLight& t : s_.traffic_lights) write_light(t);
    // Schema order: staticObstacle*, dynamicObstacle*, environmentObstacle*.
    for (const Obstacle& o : s_.obstacles)
      if (o.motion == ObstacleMotion::Static && !is_environment(o)) write_static(o);
    for (const Obstacle& o : s_.obstacles)
      if (o.motion != ObstacleMotion::Static) write_dynamic(o);
    for (const Obstacle& o : s_.obstacles)
      if (o.motion == ObstacleMotion::Static && is_environment(o)) write_environment(o);
    for (const PlanningProblem& p : s_.problems) write_problem(p);
    std::ostringstream os;
    doc_.save(os, "  ", pugi::format_indent, pugi::encoding_utf8);
    return std::move(os).str();
  }

 private:
  static bool valid_date(const std::string& d) {
    if (d.size() != 10 || d[4] != '-' || d[7] != '-') return false;
    for (std::size_t i : {0, 1, 2, 3, 5, 6, 8, 9})
      if (d[i] < '0' || d[i] > '9') return false;
    return true;
  }
  static bool is_environment(const Obstacle& o) {
    return detail::among(detail::kEnvironmentTypes, o.type) && o.static_pose == Pose{};
  }

  static long long whole_step(double t, std::string_view what) {
    if (!std::isfinite(t) || t != std::floor(t) || std::abs(t) > 9e15)
      throw InputError("write_commonroad: " + std::string(what) + ": expected a whole time step, found " +
                       detail::shown_decimal(t));
    return static_cast<long long>(t);
  }

  // ---- emitter (pugixml): `level` is the element's depth below the document; opening or writing
  // at a level closes whatever deeper elements were still open.

  pugi::xml_node& at(int level) {
    assert(level >= 0 && std::size_t(level) < stack_.size());
    stack_.resize(std::size_t(level) + 1);
    return stack_.back();
  }
  /// A child element of the element open at level - 1, now open at `level`.
  pugi::xml_node open(int level, std::string_view tag) {
    pugi::xml_node n = at(level).append_child(std::string(tag).c_str());
    stack_.push_back(n);
    return n;
  }
  void open_with_id(int level, std::string_view tag, std::int64_t id) {
    open(level, tag).append_attribute("id") = static_cast<long long>(id);
  }
  void close(int level, std::string_view tag) {
    assert(std::size_t(level) + 1 < stack_.size() && tag == stack_[std::size_t(level) + 1].name());
    (void)tag;
    at(level);
  }
  /// An attribute of the element opened last.
  void attr(std::string_view name, std::string_view value) {
    stack_.back().append_attribute(std::string(name).c_str()) = std::string(value).c_str();
  }
  std::string num(double v, std::string_view what) {
    if (!std::isfinite(v))
      throw InputError("write_commonroad: " + ctx_ + std::string(what) + ": cannot write a non-finite number");
    return detail::format_decimal(v);
  }
  void text_element(int level, std::string_view tag, std::string_view v) {
    at(level).append_child(std::string(tag).c_str()).text().set(std::string(v).c_str());
  }
  void element(int level, std::string_view tag, double v, std::string_view what) {
    text_element(level, tag, num(v, what));
  }
  void integer_element(int level, std::string_view tag, long long v) { text_element(level, tag, std::to_string(v)); }
  void ref(int level, std::string_view tag, std::int64_t id) {
    at(level).append_child(std::string(tag).c_str()).append_attribute("ref") = static_cast<long long>(id);
  }

  // ---- elements --------------------------------------------------------------------------------

  void write_tags() {
    std::vector<std::string_view> seen;
    open(1, "scenarioTags");
    for (const std::string_view tag : split_tokens(s_.info.tags, " \t\n\r,")) {
      if (!detail::among(detail::kTags, tag) || std::find(seen.begin(), seen.end(), tag) != seen.end()) continue;
      seen.push_back(tag);
      open(2, tag);
    }
    close(1, "scenarioTags");
  }

  void point(int level, Vec2 p, std::string_view tag = "point") {
    open(level, tag);
    element(level + 1, "x", p.x, "point x");
    element(level + 1, "y", p.y, "point y");
    close(level, tag);
  }

  void write_lanelet(const Lanelet& l) {
    ctx_ = "lanelet[id=" + std::to_string(l.id) + "]/";
    open_with_id(1, "lanelet", l.id);
    open(2, "leftBound");
    for (Vec2 p : l.left_bound) point(3, p);
    close(2, "leftBound");
    open(2, "rightBound");
    for (Vec2 p : l.right_bound) point(3, p);
    close(2, "rightBound");
    for (std::int64_t id : l.predecessors) ref(2, "predecessor", id);
    for (std::int64_t id : l.successors) ref(2, "successor", id);
    for (const auto& [tag, adjacent] :
         {std::pair{"adjacentLeft", &l.adjacent_left}, {"adjacentRight", &l.adjacent_right}}) {
      if (!*adjacent) continue;
      ref(2, tag, (*adjacent)->id);
      stack_.back().last_child().append_attribute("drivingDir") = (*adjacent)->same_direction ? "same" : "opposite";
    }
    if (l.stop_line) {
      open(2, "stopLine");
      for (Vec2 p : l.stop_line->points) point(3, p);
      text_element(3, "lineMarking", l.stop_line->line_marking.empty() ? "unknown" : l.stop_line->line_marking);
      for (std::int64_t id : l.stop_line->traffic_sign_refs) ref(3, "trafficSignRef", id);
      for (std::int64_t id : l.stop_line->traffic_light_refs) ref(3, "trafficLightRef", id);
      close(2, "stopLine");
    }
    text_element(2, "laneletType", "unknown");
    for (std::int64_t id : l.traffic_sign_refs) ref(2, "trafficSignRef", id);
    for (const LimitSign& t : limit_signs_)
      if (t.lanelet == &l) ref(2, "trafficSignRef", t.id);
    for (std::int64_t id : l.traffic_light_refs) ref(2, "trafficLightRef", id);
    close(1, "lanelet");
  }

  void write_sign(const TrafficSign& t) {
    ctx_ = "trafficSign[id=" + std::to_string(t.id) + "]/";
    open_with_id(1, "trafficSign", t.id);
    for (const TrafficSignElement& e : t.elements) {
      open(2, "trafficSignElement");
      text_element(3, "trafficSignID", e.sign_id);
      for (const std::string& v : e.additional_values) text_element(3, "additionalValue", v);
      close(2, "trafficSignElement");
    }
    if (t.position) {
      open(2, "position");
      point(3, *t.position);
      close(2, "position");
    }
    if (t.is_virtual) text_element(2, "virtual", "true");
    close(1, "trafficSign");
  }

  void write_light(const TrafficLight& t) {
    ctx_ = "trafficLight[id=" + std::to_string(t.id) + "]/";
    open_with_id(1, "trafficLight", t.id);
    open(2, "cycle");
    for (const LightPhase& p : t.cycle) {
      open(3, "cycleElement");
      integer_element(4, "duration", p.duration);
      text_element(4, "color", light_color_name(p.color));
      close(3, "cycleElement");
    }
    if (t.time_offset != 0) integer_element(3, "timeOffset", t.time_offset);
    close(2, "cycle");
    if (t.position) {
      open(2, "position");
      point(3, *t.position);
      close(2, "position");
    }
    if (!t.direction.empty()) text_element(2, "direction", t.direction);
    if (!t.active) text_element(2, "active", "false");
    close(1, "trafficLight");
  }

  void shape(int level, const Shape& sh) {
    if (const auto* r = std::get_if<Rectangle>(&sh)) {
      open(level, "rectangle");
      element(level + 1, "length", r->length, "rectangle length");
      element(level + 1, "width", r->width, "rectangle width");
      element(level + 1, "orientation", r->orientation, "rectangle orientation");
      point(level + 1, r->center, "center");
      close(level, "rectangle");
    } else if (const auto* c = std::get_if<Circle>(&sh)) {
      open(level, "circle");
      element(level + 1, "radius", c->radius, "circle radius");
      point(level + 1, c->center, "center");
      close(level, "circle");
    } else {
      open(level, "polygon");
      for (Vec2 p : std::get<Polygon>(sh).vertices) point(level + 1, p);
      close(level, "polygon");
    }
  }
  void shape_set(int level, const ShapeSet& set) {
    open(level, "shape");
    for (const Shape& sh : set) shape(level + 1, sh);
    close(level, "shape");
  }

  void exact(int level, std::string_view tag, double v) {
    open(level, tag);
    element(level + 1, "exact", v, tag);
    close(level, tag);
  }
  void exact_int(int level, std::string_view tag, long long v) {
    open(level, tag);
    integer_element(level + 1, "exact", v);
    close(level, tag);
  }
  void interval(int level, std::string_view tag, Interval v) {
    open(level, tag);
    element(level + 1, "intervalStart", v.lo, tag);
    element(level + 1, "intervalEnd", v.hi, tag);
    close(level, tag);
  }

  /// <initialState> or trajectory <state>: point position, exact orientation and time.
  void state(int level, std::string_view tag, const Pose& pose, long long time) {
    open(level, tag);
    open(level + 1, "position");
    point(level + 2, pose.position);
    close(level + 1, "position");
    exact(level + 1, "orientation", pose.orientation);
    exact_int(level + 1, "time", time);
    close(level, tag);
  }

  void obstacle_head(std::string_view tag, const Obstacle& o, std::string_view type) {
    ctx_ = std::string(tag) + "[id=" + std::to_string(o.id) + "]/";
    open_with_id(1, tag, o.id);
    text_element(2, "type", type);
  }

  void write_static(const Obstacle& o) {
    obstacle_head("staticObstacle", o,
                  detail::among(detail::kStaticTypes, o.type) ? std::string_view(o.type) : "unknown");
    shape_set(2, o.shape);
    state(2, "initialState", o.static_pose, 0);
    close(1, "staticObstacle");
  }

  void write_environment(const Obstacle& o) {
    obstacle_head("environmentObstacle", o, o.type);
    shape_set(2, o.shape);
    close(1, "environmentObstacle");
  }

  void write_dynamic(const Obstacle& o) {
    obstacle_head("dynamicObstacle", o,
                  detail::among(detail::kDynamicTypes, o.type) ? std::string_view(o.type) : "unknown");
    if (o.motion == ObstacleMotion::Trajectory) {
      if (o.poses.empty())
        throw InputError("write_commonroad: dynamicObstacle[id=" + std::to_string(o.id) + "]: trajectory has no poses");
      shape_set(2, o.shape);
      state(2, "initialState", o.poses.front(), o.first_step);
      if (o.poses.size() > 1) {
        open(2, "trajectory");
        for (std::size_t i = 1; i < o.poses.size(); ++i)
          state(3, "state", o.poses[i], o.first_step + static_cast<long long>(i));
        close(2, "trajectory");
      }
    } else {
      if (o.occupancies.empty())
        throw InputError("write_commonroad: dynamicObstacle[id=" + std::to_string(o.id) + "]: occupancy set is empty");
      // The first step's set is written as the body shape at the identity pose, so it reads back
      // identically; later steps are <occupancy> elements.
      shape_set(2, o.occupancies.front());
      state(2, "initialState", Pose{}, o.first_step);
      if (o.occupancies.size() > 1) {
        open(2, "occupancySet");
        for (std::size_t i = 1; i < o.occupancies.size(); ++i) {
          open(3, "occupancy");
          shape_set(4, o.occupancies[i]);
          exact_int(4, "time", o.first_step + static_cast<long long>(i));
          close(3, "occupancy");
        }
        close(2, "occupancySet");
      }
    }
    close(1, "dynamicObstacle");
  }

  /// Number of trailing `position` shapes that are the polygons of g.lanelet_ids (as the reader
  /// appends them); 0 when they do not match.
  std::size_t lanelet_tail(const GoalState& g) const {
    const std::size_t k = g.lanelet_ids.size();
    if (k == 0 || g.position.size() < k) return 0;
    for (std::size_t i = 0; i < k; ++i) {
      const auto it = lanelets_.find(g.lanelet_ids[i]);
      if (it == lanelets_.end()) return 0;
      const auto* poly = std::get_if<Polygon>(&g.position[g.position.size() - k + i]);
      if (poly == nullptr || !(*poly == it->second->polygon())) return 0;
    }
    return k;
  }

  void goal(const GoalState& g, const std::vector<const Shape*>* shapes, const std::vector<std::int64_t>* refs,
            std::int64_t problem_id) {
    open(2, "goalState");
    const std::string what = "planningProblem[id=" + std::to_string(problem_id) + "]/goalState/time";
    open(3, "time");
    integer_element(4, "intervalStart", whole_step(g.time.lo, what));
    integer_element(4, "intervalEnd", whole_step(g.time.hi, what));
    close(3, "time");
    if ((shapes != nullptr && !shapes->empty()) || (refs != nullptr && !refs->empty())) {
      open(3, "position");
      if (shapes != nullptr)
        for (const Shape* sh : *shapes) {
          if (is_point(*sh))
            point(4, std::get<Circle>(*sh).center);  // a goal point reads back as point_region
          else
            shape(4, *sh);
        }
      if (refs != nullptr)
        for (std::int64_t id : *refs) ref(4, "lanelet", id);
      close(3, "position");
    }
    if (g.orientation) interval(3, "orientation", *g.orientation);
    if (g.velocity) interval(3, "velocity", *g.velocity);
    close(2, "goalState");
  }

  void write_problem(const PlanningProblem& p) {
    ctx_ = "planningProblem[id=" + std::to_string(p.id) + "]/";
    open_with_id(1, "planningProblem", p.id);
    open(2, "initialState");
    open(3, "position");
    point(4, p.initial.xy());
    close(3, "position");
    // The schema requires velocity, orientation, yawRate and slipAngle; absent values are written as 0.
    exact(3, "velocity", p.initial_velocity.value_or(0.0));
    exact(3, "orientation", p.initial_orientation.value_or(0.0));
    exact(3, "yawRate", 0.0);
    exact(3, "slipAngle", 0.0);
    exact_int(3, "time", whole_step(p.initial.t, "planningProblem[id=" + std::to_string(p.id) + "]/initialState/time"));
    close(2, "initialState");
    for (const GoalState& g : p.goals) {
      // A schema <position> holds one kind of element: several kinds become alternative goal states
      // with the same time / velocity / orientation (the same set of accepted end states).
      const std::size_t tail = lanelet_tail(g);
      // A <point> is a choice of its own and stands alone, so each goal point is a goal state.
      std::vector<const Shape*> rects, circles, polys, points;
      std::vector<std::int64_t> refs = tail ? g.lanelet_ids : std::vector<std::int64_t>{};
      for (std::size_t i = 0; i + tail < g.position.size(); ++i) {
        const Shape& sh = g.position[i];
        (is_point(sh)                            ? points
         : std::holds_alternative<Rectangle>(sh) ? rects
         : std::holds_alternative<Circle>(sh)    ? circles
                                                 : polys)
            .push_back(&sh);
      }
      if (tail == 0 && !g.lanelet_ids.empty()) refs = g.lanelet_ids;  // ids without stored polygons
      const int kinds = !rects.empty() + !circles.empty() + !polys.empty() + !refs.empty() + int(points.size());
      if (kinds <= 1) {
        std::vector<const Shape*> all;
        for (auto* v : {&rects, &circles, &polys, &points}) all.insert(all.end(), v->begin(), v->end());
        goal(g, &all, &refs, p.id);
      } else {
        for (auto* v : {&rects, &circles, &polys})
          if (!v->empty()) goal(g, v, nullptr, p.id);
        for (const Shape* pt : points) {
          const std::vector<const Shape*> one{pt};
          goal(g, &one, nullptr, p.id);
        }
        if (!refs.empty()) goal(g, nullptr, &refs, p.id);
      }
    }
    close(1, "planningProblem");
  }

  const Scenario& s_;
  pugi::xml_document doc_;
  std::vector<pugi::xml_node> stack_;  ///< stack_[k] is the element open at level k - 1 (stack_[0]: the document)
  std::string ctx_;                    ///< "dynamicObstacle[id=11]/" etc., for error messages
  std::unordered_map<std::int64_t, const Lanelet*> lanelets_;
  struct LimitSign {
    std::int64_t id;
    const Lanelet* lanelet;
  };
  std::vector<LimitSign> limit_signs_;  ///< the signs that carry 2018b speed limits
};

}  // namespace

std::string write_commonroad_string(const Scenario& scenario) {
  std::string text = Writer(scenario).write();
  // A text of the scenario's (an id, a name, a tag) that XML cannot hold would make a document no
  // reader accepts: refused here instead.
  if (const auto fault = detail::xml_text_fault(text))
    throw InputError(
        "write_commonroad: line " +
        std::to_string(1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(fault->offset), '\n')) +
        " of the document: " + fault->what + ": a text of the scenario (a name, id or tag) that XML cannot hold");
  return text;
}

void write_commonroad(const Scenario& scenario, const std::filesystem::path& file) {
  write_output_file(file, write_commonroad_string(scenario), "");
}

}  // namespace mortonplan
