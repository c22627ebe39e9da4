// CommonRoad reader: values, shapes, positions, obstacle states, obstacles and planning problems
// (commonroad_reader_impl.hpp; docs/commonroad.md for the element mapping).

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>
#include <optional>
#include <pugixml.hpp>
#include <span>
#include <sstream>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "commonroad_reader_impl.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/core/files.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/io/detail/decimal.hpp"
#include "mortonplan/io/detail/xml_input.hpp"
#include "mortonplan/io/detail/xml_text.hpp"

namespace mortonplan::detail {

double CommonRoadReader::positive_attribute(pugi::xml_node n, const char* name) const {
  const std::string text = required_attribute(n, name);
  const auto v = detail::parse_decimal(text);
  range_fault(n, std::string(name) + "=", v.fault, text, false);
  if (!v || v.value <= 0.0) fail(n, std::string(name) + "=" + quoted(text) + ": expected a positive finite number");
  return v.value;
}

std::int64_t CommonRoadReader::id_of(pugi::xml_node n) const {
  const std::string text = required_attribute(n, "id");
  const auto v = detail::parse_integer_text(text);
  range_fault(n, "id=", v.fault, text, true);
  if (!v || v.value <= 0) fail(n, "id=" + quoted(text) + ": expected a positive integer");
  return v.value;
}

std::int64_t CommonRoadReader::ref_of(pugi::xml_node n) const {
  const std::string text = required_attribute(n, "ref");
  const auto v = detail::parse_integer_text(text);
  range_fault(n, "ref=", v.fault, text, true);
  if (!v) fail(n, "ref=" + quoted(text) + ": expected an integer");
  return v.value;
}

double CommonRoadReader::positive_child(pugi::xml_node n, const char* name) const {
  const pugi::xml_node c = required_child(n, name, "a positive number");
  const double v = number(c);
  if (!(v > 0.0)) fail(c, "expected a positive number, found " + quoted(c.text().get()));
  return v;
}

Value CommonRoadReader::value(pugi::xml_node n, bool integral) const {
  auto get = [&](pugi::xml_node c) { return integral ? static_cast<double>(integer(c)) : number(c); };
  if (const pugi::xml_node e = n.child("exact")) {
    const double v = get(e);
    return {v, v, true};
  }
  const pugi::xml_node a = n.child("intervalStart");
  const pugi::xml_node b = n.child("intervalEnd");
  if (!a && !b) fail(n, "expected <exact> or <intervalStart> and <intervalEnd>");
  if (!a) fail_missing(n, "intervalStart", integral ? "an integer" : "a number");
  if (!b) fail_missing(n, "intervalEnd", integral ? "an integer" : "a number");
  Value v{get(a), get(b), false};
  if (v.lo > v.hi) fail(n, "interval start " + std::string(a.text().get()) + " > end " + b.text().get());
  return v;
}

long long CommonRoadReader::exact_time(pugi::xml_node state, std::string_view why) const {
  const pugi::xml_node t = required_child(state, "time", "<time><exact>step</exact></time>");
  const Value v = value(t, true);
  if (!v.exact) fail(t, "expected an exact time (<exact>); " + std::string(why));
  // The step as the integer it was written as: through the double, a step near 2^63 rounds up past
  // what a long long holds (found by fuzz_plan under UBSan).
  const long long step = integer(t.child("exact"));
  if (step < 0) fail(t.child("exact"), "expected a time step >= 0");
  return step;
}

std::vector<Vec2> CommonRoadReader::points(pugi::xml_node n) const {
  std::vector<Vec2> pts;
  for (const pugi::xml_node p : n.children("point")) pts.push_back(point(p));
  return pts;
}

Rectangle CommonRoadReader::rectangle(pugi::xml_node n) const {
  Rectangle r;
  r.length = positive_child(n, "length");
  r.width = positive_child(n, "width");
  if (const pugi::xml_node o = n.child("orientation")) r.orientation = number(o);
  if (const pugi::xml_node c = n.child("center")) r.center = point(c);
  return r;
}

Circle CommonRoadReader::circle(pugi::xml_node n) const {
  Circle c;
  c.radius = positive_child(n, "radius");
  if (const pugi::xml_node ce = n.child("center")) c.center = point(ce);
  return c;
}

Polygon CommonRoadReader::polygon(pugi::xml_node n) const {
  Polygon p{points(n)};
  // An explicitly closed ring (last point == first) is stored open: every trailing copy of the first
  // point goes, so a ring closed twice reads as the ring closed once (and writes back the same).
  while (p.vertices.size() > 1 && p.vertices.front() == p.vertices.back()) p.vertices.pop_back();
  if (p.vertices.size() < 3)
    fail(n, "expected a polygon of at least 3 distinct <point>s, found " + std::to_string(p.vertices.size()));
  return p;
}

std::optional<Shape> CommonRoadReader::shape_element(pugi::xml_node c) const {
  const std::string_view tag = c.name();
  if (tag == "rectangle") return rectangle(c);
  if (tag == "circle") return circle(c);
  if (tag == "polygon") return polygon(c);
  return std::nullopt;
}

ShapeSet CommonRoadReader::shape_set(pugi::xml_node n) const {
  ShapeSet out;
  for (const pugi::xml_node c : n.children()) {
    if (c.type() != pugi::node_element) continue;
    auto s = shape_element(c);
    if (!s) fail(c, "unexpected element; expected <rectangle>, <circle> or <polygon>");
    out.push_back(std::move(*s));
  }
  if (out.empty()) fail(n, "expected at least one <rectangle>, <circle> or <polygon>");
  return out;
}

Polygon CommonRoadReader::lanelet_polygon(pugi::xml_node ref_node) const {
  const std::int64_t ref = ref_of(ref_node);
  const auto it = lanelet_index_.find(ref);
  if (it == lanelet_index_.end()) fail(ref_node, "ref=" + std::to_string(ref) + ": no lanelet with that id");
  return (*lanelets_)[it->second].polygon();
}

Position CommonRoadReader::position(pugi::xml_node n) const {
  Position p;
  if (const pugi::xml_node pt = n.child("point")) {
    p.point = point(pt);
    return p;
  }
  p.exact = false;
  for (const pugi::xml_node c : n.children()) {
    if (c.type() != pugi::node_element) continue;
    if (std::strcmp(c.name(), "lanelet") == 0) {
      p.region.push_back(lanelet_polygon(c));
    } else if (auto s = shape_element(c)) {
      p.region.push_back(std::move(*s));
    } else {
      fail(c, "unexpected element; expected <point>, <rectangle>, <circle>, <polygon> or <lanelet>");
    }
  }
  if (p.region.empty()) fail(n, "expected <point>, <rectangle>, <circle>, <polygon> or <lanelet>");
  return p;
}

StateRead CommonRoadReader::state(pugi::xml_node n, bool initial) const {
  StateRead s;
  const Position p = position(required_child(n, "position", "<position> with a <point> or a region"));
  if (p.exact) {
    s.pose.position = p.point;
  } else {
    const Vec2 c = bounds(p.region).center();
    s.pose.position = c;
    s.extra_radius = max_distance_from(p.region, c);
    s.uncertain = true;
  }
  const pugi::xml_node o = required_child(n, "orientation", "<orientation> with <exact> or an interval");
  const Value ov = value(o, false);
  s.pose.orientation = ov.mid();
  if (!ov.exact) s.uncertain = true;
  s.time = exact_time(
      n, initial ? "an initial state happens at one step" : "time intervals are only supported in occupancy sets");
  return s;
}

ShapeSet CommonRoadReader::conservative_body(const ShapeSet& shape, double extra) {
  return {Circle{max_distance_from(shape, Vec2{}) + extra, Vec2{}}};
}

Obstacle CommonRoadReader::read_obstacle(pugi::xml_node n, ObstacleMotion motion) const {
  Obstacle o;
  o.id = id_of(n);
  o.type = text_of(required_child(n, "type", "an obstacle type"));
  o.shape = shape_set(required_child(n, "shape", "<shape> with a <rectangle>, <circle> or <polygon>"));
  const pugi::xml_node init_node = required_child(n, "initialState");
  const StateRead init = state(init_node, true);
  bool uncertain = init.uncertain;
  double extra = init.extra_radius;

  if (motion == ObstacleMotion::Static) {
    o.motion = ObstacleMotion::Static;
    o.static_pose = init.pose;
    if (uncertain) o.shape = conservative_body(o.shape, extra);
    return o;
  }
  if (init.time > std::numeric_limits<int>::max() / 2) fail(init_node.child("time"), "time step too large");
  o.first_step = static_cast<int>(init.time);

  if (const pugi::xml_node occ = n.child("occupancySet")) {
    o.motion = ObstacleMotion::OccupancySet;
    const ShapeSet body = uncertain ? conservative_body(o.shape, extra) : o.shape;
    o.occupancies.push_back(transformed(body, init.pose));
    long long last = init.time;
    for (const pugi::xml_node c : occ.children("occupancy")) {
      ShapeSet set = shape_set(required_child(c, "shape", "<shape> with a <rectangle>, <circle> or <polygon>"));
      const pugi::xml_node t = required_child(c, "time", "<time> with <exact> or an interval");
      const Value tv = value(t, true);
      if (tv.lo != static_cast<double>(last + 1))
        fail(t, "expected time " + std::to_string(last + 1) + " (one step after the previous occupancy), found " +
                    std::to_string(static_cast<long long>(tv.lo)));
      // An interval [a, b] occupies its shape at every step a..b (conservative). The length is
      // checked before the copies are made: a long interval is refused at once, not after
      // gigabytes of copies.
      if (tv.hi - tv.lo + 1.0 + static_cast<double>(o.occupancies.size()) > 10'000'000.0)
        fail(t, "occupancy set too long");
      for (long long k = static_cast<long long>(tv.lo); k <= static_cast<long long>(tv.hi); ++k) {
        o.occupancies.push_back(set);
      }
      last = static_cast<long long>(tv.hi);
    }
    if (o.occupancies.size() == 1) fail(occ, "expected at least one <occupancy>");
    o.shape.clear();
    return o;
  }

  o.motion = ObstacleMotion::Trajectory;
  o.poses.push_back(init.pose);
  if (const pugi::xml_node traj = n.child("trajectory")) {
    long long last = init.time;
    bool any = false;
    for (const pugi::xml_node c : traj.children("state")) {
      const StateRead st = state(c, false);
      if (st.time != last + 1)
        fail(c.child("time"), "expected time " + std::to_string(last + 1) +
                                  " (one step after the previous state), found " + std::to_string(st.time));
      last = st.time;
      o.poses.push_back(st.pose);
      uncertain = uncertain || st.uncertain;
      extra = std::max(extra, st.extra_radius);
      any = true;
    }
    if (!any) fail(traj, "expected at least one <state>");
  }
  if (uncertain) o.shape = conservative_body(o.shape, extra);
  return o;
}

Obstacle CommonRoadReader::read_environment_obstacle(pugi::xml_node n) const {
  Obstacle o;
  o.id = id_of(n);
  o.type = text_of(required_child(n, "type", "an obstacle type"));
  o.shape = shape_set(required_child(n, "shape", "<shape> with a <rectangle>, <circle> or <polygon>"));
  o.motion = ObstacleMotion::Static;
  return o;
}

std::optional<double> CommonRoadReader::exact_optional(pugi::xml_node parent, const char* name) const {
  const pugi::xml_node c = parent.child(name);
  if (!c) return std::nullopt;
  const Value v = value(c, false);
  if (!v.exact) fail(c, "expected an exact value (<exact>): planning-problem initial states must be exact");
  return v.lo;
}

GoalState CommonRoadReader::read_goal(pugi::xml_node n) const {
  GoalState g;
  const pugi::xml_node t = required_child(n, "time", "<time> with <intervalStart>/<intervalEnd> or <exact>");
  const Value tv = value(t, true);
  g.time = {tv.lo, tv.hi};
  if (const pugi::xml_node p = n.child("position")) {
    std::vector<pugi::xml_node> refs;
    const auto elements = std::count_if(p.children().begin(), p.children().end(),
                                        [](pugi::xml_node c) { return c.type() == pugi::node_element; });
    for (const pugi::xml_node c : p.children()) {
      if (c.type() != pugi::node_element) continue;
      if (std::strcmp(c.name(), "lanelet") == 0) {
        refs.push_back(c);
      } else if (std::strcmp(c.name(), "point") == 0) {
        // A goal point (the schema's state <position> choice, which goalState's positionInterval
        // lacks; commonroad-io writes one for a goal given as a point): the region of zero area
        // {point}, alone, as in the schema's choice.
        if (elements != 1) fail(c, "a goal <point> must be the only element of its <position>");
        g.position.push_back(point_region(point(c)));
      } else if (auto s = shape_element(c)) {
        g.position.push_back(std::move(*s));
      } else {
        fail(c, "unexpected element; expected <point>, <rectangle>, <circle>, <polygon> or <lanelet>");
      }
    }
    for (const pugi::xml_node r : refs) {
      g.position.push_back(lanelet_polygon(r));
      g.lanelet_ids.push_back(ref_of(r));
    }
    if (g.position.empty()) fail(p, "expected <point>, <rectangle>, <circle>, <polygon> or <lanelet>");
  }
  if (const pugi::xml_node v = n.child("velocity")) {
    const Value vv = value(v, false);
    g.velocity = Interval{vv.lo, vv.hi};
  }
  if (const pugi::xml_node o = n.child("orientation")) {
    const Value ov = value(o, false);
    g.orientation = Interval{ov.lo, ov.hi};
  }
  return g;
}

PlanningProblem CommonRoadReader::read_problem(pugi::xml_node n) const {
  PlanningProblem p;
  p.id = id_of(n);
  const pugi::xml_node init = required_child(n, "initialState");
  const pugi::xml_node pos = required_child(init, "position", "<position><point>...</point></position>");
  const pugi::xml_node pt = pos.child("point");
  if (!pt) fail(pos, "expected an exact <point>: planning-problem initial states must be exact");
  const Vec2 xy = point(pt);
  const long long t = exact_time(init, "planning-problem initial states must be exact");
  p.initial = {xy.x, xy.y, static_cast<double>(t)};
  p.initial_velocity = exact_optional(init, "velocity");
  p.initial_orientation = exact_optional(init, "orientation");
  for (const pugi::xml_node g : n.children("goalState")) p.goals.push_back(read_goal(g));
  if (p.goals.empty()) fail_missing(n, "goalState", "at least one <goalState>");
  return p;
}

}  // namespace mortonplan::detail
