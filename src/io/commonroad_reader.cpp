// CommonRoad 2020a / 2018b reader. See docs/commonroad.md for the element mapping.

#include "mortonplan/io/commonroad_reader.hpp"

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

namespace mortonplan {
namespace detail {
namespace {

/// Where a lanelet's left and right bounds cross: segment `left` of the left bound (points left,
/// left + 1) and segment `right` of the right bound properly cross at `at` (their interiors meet
/// at one point). Touching (a shared end point, as where a lane begins or ends in a point) is not
/// crossing.
struct BoundsCrossing {
  std::size_t left, right;
  Vec2 at;
};

double orient(Vec2 a, Vec2 b, Vec2 c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }

/// Sort and sweep along the bounds' longer axis: O((n + m) log(n + m)) plus the pairs whose
/// extents overlap along it, instead of every pair.
std::optional<BoundsCrossing> bounds_cross(const std::vector<Vec2>& l, const std::vector<Vec2>& r) {
  Aabb2 box;
  for (Vec2 p : l) box.expand(p);
  for (Vec2 p : r) box.expand(p);
  const bool along_x = box.hi.x - box.lo.x >= box.hi.y - box.lo.y;
  const auto key = [&](Vec2 p) { return along_x ? p.x : p.y; };
  struct Seg {
    double lo, hi;
    bool right;
    std::size_t i;
  };
  std::vector<Seg> segs;
  for (std::size_t i = 0; i + 1 < l.size(); ++i)
    segs.push_back({std::min(key(l[i]), key(l[i + 1])), std::max(key(l[i]), key(l[i + 1])), false, i});
  for (std::size_t i = 0; i + 1 < r.size(); ++i)
    segs.push_back({std::min(key(r[i]), key(r[i + 1])), std::max(key(r[i]), key(r[i + 1])), true, i});
  std::sort(segs.begin(), segs.end(), [](const Seg& a, const Seg& b) { return a.lo < b.lo; });
  std::vector<Seg> active[2];
  for (const Seg& s : segs) {
    std::vector<Seg>& other = active[s.right ? 0 : 1];
    std::erase_if(other, [&](const Seg& o) { return o.hi < s.lo; });
    const Vec2 a = s.right ? r[s.i] : l[s.i], b = s.right ? r[s.i + 1] : l[s.i + 1];
    for (const Seg& o : other) {
      const Vec2 c = o.right ? r[o.i] : l[o.i], d = o.right ? r[o.i + 1] : l[o.i + 1];
      const double d1 = orient(a, b, c), d2 = orient(a, b, d), d3 = orient(c, d, a), d4 = orient(c, d, b);
      if (((d1 < 0 && d2 > 0) || (d1 > 0 && d2 < 0)) && ((d3 < 0 && d4 > 0) || (d3 > 0 && d4 < 0))) {
        const double f = d3 / (d3 - d4);
        const Vec2 at{a.x + (b.x - a.x) * f, a.y + (b.y - a.y) * f};
        return s.right ? BoundsCrossing{o.i, s.i, at} : BoundsCrossing{s.i, o.i, at};
      }
    }
    active[s.right ? 1 : 0].push_back(s);
  }
  return std::nullopt;
}

}  // namespace

Scenario CommonRoadReader::read() {
  const pugi::xml_node root = load("commonRoad");

  Scenario s;
  s.source_file = std::string(name_);
  const pugi::xml_attribute ver = root.attribute("commonRoadVersion");
  if (!ver) fail(root, "missing attribute commonRoadVersion (expected 2020a or 2018b)");
  const std::string_view v = ver.value();
  if (v == "2020a") {
    version_ = Version::V2020a;
  } else if (v == "2018b") {
    version_ = Version::V2018b;
  } else {
    fail(root, "commonRoadVersion=\"" + std::string(v) + "\": expected 2020a or 2018b");
  }
  check_content_version(root);
  s.info.version = std::string(v);
  // Without surrounding white space, as the solution reader reads a solution's scenario id: a
  // solution written for it then names it the same way.
  s.info.benchmark_id = trim(required_attribute(root, "benchmarkID"), kXmlWhitespace);
  s.info.author = root.attribute("author").value();
  s.info.affiliation = root.attribute("affiliation").value();
  s.info.source = root.attribute("source").value();
  s.info.date = root.attribute("date").value();
  s.dt = positive_attribute(root, "timeStepSize");
  if (version_ == Version::V2018b) {
    s.info.tags = root.attribute("tags").value();
  } else if (const pugi::xml_node tags = root.child("scenarioTags")) {
    for (const pugi::xml_node t : tags.children()) {
      if (t.type() != pugi::node_element) continue;
      if (!s.info.tags.empty()) s.info.tags += ' ';
      s.info.tags += t.name();
    }
  }

  check_ids(root);
  // Lanelets first: obstacles and goals refer to them.
  for (const pugi::xml_node n : root.children("lanelet")) s.lanelets.push_back(read_lanelet(n));
  for (std::size_t i = 0; i < s.lanelets.size(); ++i) lanelet_index_.emplace(s.lanelets[i].id, i);
  lanelets_ = &s.lanelets;
  for (const pugi::xml_node n : root.children("lanelet")) check_lanelet_refs(n);
  if (version_ == Version::V2020a) {
    for (const pugi::xml_node n : root.children("trafficSign")) s.traffic_signs.push_back(read_traffic_sign(n));
    for (const pugi::xml_node n : root.children("trafficLight")) s.traffic_lights.push_back(read_traffic_light(n));
    check_traffic_refs(root, s);
  }

  for (const pugi::xml_node n : root.children()) {
    const std::string_view tag = n.name();
    if (version_ == Version::V2020a) {
      if (tag == "staticObstacle") {
        s.obstacles.push_back(read_obstacle(n, ObstacleMotion::Static));
      } else if (tag == "dynamicObstacle") {
        s.obstacles.push_back(read_obstacle(n, ObstacleMotion::Trajectory));
      } else if (tag == "environmentObstacle") {
        s.obstacles.push_back(read_environment_obstacle(n));
      }
    } else if (tag == "obstacle") {
      const std::string role = text_of(required_child(n, "role"));
      if (role == "static") {
        s.obstacles.push_back(read_obstacle(n, ObstacleMotion::Static));
      } else if (role == "dynamic") {
        s.obstacles.push_back(read_obstacle(n, ObstacleMotion::Trajectory));
      } else {
        fail(n.child("role"), "role \"" + role + "\": expected static or dynamic");
      }
    }
  }
  for (const pugi::xml_node n : root.children("planningProblem")) s.problems.push_back(read_problem(n));
  return s;
}

void CommonRoadReader::check_content_version(pugi::xml_node root) const {
  static constexpr std::string_view only_2018b[] = {"obstacle", "geoTransformation"};
  static constexpr std::string_view only_2020a[] = {"staticObstacle",  "dynamicObstacle", "environmentObstacle",
                                                    "phantomObstacle", "trafficSign",     "trafficLight",
                                                    "intersection",    "location",        "scenarioTags"};
  static constexpr std::string_view lanelet_2018b[] = {"speedLimit"};
  static constexpr std::string_view lanelet_2020a[] = {"stopLine",    "trafficSignRef", "trafficLightRef",
                                                       "laneletType", "userOneWay",     "userBidirectional"};
  const bool labelled_2020a = version_ == Version::V2020a;
  const auto foreign = [&](pugi::xml_node n, std::span<const std::string_view> names) {
    for (const pugi::xml_node c : n.children()) {
      if (c.type() != pugi::node_element) continue;
      if (std::find(names.begin(), names.end(), std::string_view(c.name())) != names.end())
        fail(c, std::string("a CommonRoad ") + (labelled_2020a ? "2018b" : "2020a") +
                    " element in a file labelled commonRoadVersion=\"" + (labelled_2020a ? "2020a" : "2018b") +
                    "\": the label does not match the content (fix the label or the content)");
    }
  };
  foreign(root, labelled_2020a ? std::span<const std::string_view>(only_2018b)
                               : std::span<const std::string_view>(only_2020a));
  for (const pugi::xml_node l : root.children("lanelet"))
    foreign(l, labelled_2020a ? std::span<const std::string_view>(lanelet_2018b)
                              : std::span<const std::string_view>(lanelet_2020a));
}

void CommonRoadReader::check_ids(pugi::xml_node root) const {
  std::unordered_map<std::int64_t, pugi::xml_node> first;
  auto check = [&](pugi::xml_node n) {
    if (!n.attribute("id")) return;
    const std::int64_t id = id_of(n);
    const auto [it, fresh] = first.emplace(id, n);
    if (!fresh)
      fail(n, "id " + std::to_string(id) + " is already the id of " + path_of(it->second) + " (ids must be unique)");
  };
  for (const pugi::xml_node n : root.children()) {
    if (n.type() != pugi::node_element) continue;
    check(n);
    if (std::strcmp(n.name(), "intersection") == 0)
      for (const pugi::xml_node in : n.children("incoming")) check(in);
  }
}

Lanelet CommonRoadReader::read_lanelet(pugi::xml_node n) const {
  Lanelet l;
  l.id = id_of(n);
  const pugi::xml_node left = required_child(n, "leftBound", "<leftBound> with at least 2 <point>s");
  const pugi::xml_node right = required_child(n, "rightBound", "<rightBound> with at least 2 <point>s");
  l.left_bound = points(left);
  l.right_bound = points(right);
  if (l.left_bound.size() < 2) fail(left, "expected at least 2 <point>s, found " + std::to_string(l.left_bound.size()));
  if (l.right_bound.size() < 2)
    fail(right, "expected at least 2 <point>s, found " + std::to_string(l.right_bound.size()));
  if (const auto c = bounds_cross(l.left_bound, l.right_bound)) {
    char at[96];
    std::snprintf(at, sizeof at, "(%.9g, %.9g)", c->at.x, c->at.y);
    fail(left, "crosses <rightBound> (its segment " + std::to_string(c->left) + " and the right bound's segment " +
                   std::to_string(c->right) + " cross at " + at + "): not a lanelet");
  }
  for (const pugi::xml_node p : n.children("predecessor")) l.predecessors.push_back(ref_of(p));
  for (const pugi::xml_node p : n.children("successor")) l.successors.push_back(ref_of(p));
  l.adjacent_left = adjacent(n, "adjacentLeft");
  l.adjacent_right = adjacent(n, "adjacentRight");
  if (version_ == Version::V2018b) {
    if (const pugi::xml_node v = at_most_one(n, "speedLimit")) {
      l.speed_limit = number(v);
      if (!(*l.speed_limit > 0.0)) fail(v, "expected a positive speed limit [m/s], found " + quoted(text_of(v)));
    }
    return l;
  }
  if (const pugi::xml_node sl = at_most_one(n, "stopLine")) {
    StopLine line;
    line.points = points(sl);
    if (line.points.size() != 0 && line.points.size() != 2)
      fail(sl, "expected 0 or 2 <point>s (the line's ends), found " + std::to_string(line.points.size()));
    if (line.points.size() == 2 && line.points[0] == line.points[1])
      fail(sl, "its two <point>s are the same point: not a line");
    line.line_marking = sl.child("lineMarking") ? text_of(sl.child("lineMarking")) : "unknown";
    for (const pugi::xml_node r : sl.children("trafficSignRef")) line.traffic_sign_refs.push_back(ref_of(r));
    for (const pugi::xml_node r : sl.children("trafficLightRef")) line.traffic_light_refs.push_back(ref_of(r));
    l.stop_line = std::move(line);
  }
  for (const pugi::xml_node r : n.children("trafficSignRef")) l.traffic_sign_refs.push_back(ref_of(r));
  for (const pugi::xml_node r : n.children("trafficLightRef")) l.traffic_light_refs.push_back(ref_of(r));
  return l;
}

std::optional<AdjacentLanelet> CommonRoadReader::adjacent(pugi::xml_node n, const char* name) const {
  const pugi::xml_node c = at_most_one(n, name);
  if (!c) return std::nullopt;
  AdjacentLanelet a;
  a.id = ref_of(c);
  const std::string dir = required_attribute(c, "drivingDir");
  if (dir != "same" && dir != "opposite") fail(c, "drivingDir=" + quoted(dir) + ": expected same or opposite");
  a.same_direction = dir == "same";
  return a;
}

std::string CommonRoadReader::trimmed(std::string_view t) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!t.empty() && blank(t.front())) t.remove_prefix(1);
  while (!t.empty() && blank(t.back())) t.remove_suffix(1);
  return std::string(t);
}

bool CommonRoadReader::boolean(pugi::xml_node n) const {
  const std::string t = trimmed(n.text().get());
  if (t == "true" || t == "1") return true;
  if (t == "false" || t == "0") return false;
  fail(n, "expected true or false, found " + quoted(n.text().get()));
}

TrafficSign CommonRoadReader::read_traffic_sign(pugi::xml_node n) const {
  TrafficSign sign;
  sign.id = id_of(n);
  for (const pugi::xml_node e : n.children("trafficSignElement")) {
    TrafficSignElement el;
    const pugi::xml_node id = required_child(e, "trafficSignID", "a sign id (e.g. 274)");
    el.sign_id = trimmed(text_of(id));
    if (el.sign_id.empty()) fail(id, "expected a sign id (e.g. 274), found nothing");
    for (const pugi::xml_node v : e.children("additionalValue")) el.additional_values.push_back(text_of(v));
    if (is_speed_limit_sign(el.sign_id)) {
      const pugi::xml_node v = e.child("additionalValue");
      if (!v) fail_missing(e, "additionalValue", "the speed limit [m/s] of sign " + el.sign_id);
      if (!(number(v) > 0.0)) fail(v, "expected a positive speed limit [m/s], found " + quoted(text_of(v)));
    }
    sign.elements.push_back(std::move(el));
  }
  if (sign.elements.empty()) fail_missing(n, "trafficSignElement", "at least one <trafficSignElement>");
  if (const pugi::xml_node pos = at_most_one(n, "position")) sign.position = point(required_child(pos, "point"));
  for (const pugi::xml_node v : n.children("virtual")) sign.is_virtual = sign.is_virtual || boolean(v);
  return sign;
}

TrafficLight CommonRoadReader::read_traffic_light(pugi::xml_node n) const {
  TrafficLight light;
  light.id = id_of(n);
  const pugi::xml_node cycle = required_child(n, "cycle", "<cycle> with <cycleElement>s");
  // Durations are bounded so that the cycle's length and any step's place in it stay exact.
  constexpr long long kMaxDuration = 1'000'000'000'000LL;  // [time steps]
  for (const pugi::xml_node e : cycle.children("cycleElement")) {
    LightPhase phase;
    const pugi::xml_node d = required_child(e, "duration", "a positive integer [time steps]");
    phase.duration = integer(d);
    if (phase.duration < 1 || phase.duration > kMaxDuration)
      fail(d, "expected a duration in [1, 10^12] time steps, found " + quoted(text_of(d)));
    const pugi::xml_node c = required_child(e, "color", "red, redYellow, green, yellow or inactive");
    const auto color = parse_light_color(text_of(c));
    if (!color) fail(c, quoted(text_of(c)) + ": expected red, redYellow, green, yellow or inactive");
    phase.color = *color;
    light.cycle.push_back(phase);
  }
  if (light.cycle.empty()) fail_missing(cycle, "cycleElement", "at least one <cycleElement>");
  if (light.cycle.size() > 1'000'000) fail(cycle, "more than 10^6 <cycleElement>s");
  // The schema puts <timeOffset> in <cycle>; some writers put it beside it.
  pugi::xml_node offset = at_most_one(cycle, "timeOffset");
  if (!offset) offset = at_most_one(n, "timeOffset");
  if (offset) {
    light.time_offset = integer(offset);
    if (light.time_offset < 0 || light.time_offset > kMaxDuration)
      fail(offset, "expected a time offset in [0, 10^12] time steps, found " + quoted(text_of(offset)));
  }
  if (const pugi::xml_node pos = at_most_one(n, "position")) light.position = point(required_child(pos, "point"));
  if (const pugi::xml_node d = at_most_one(n, "direction")) {
    static constexpr std::string_view kDirections[] = {"right",         "straight",  "left", "leftStraight",
                                                       "straightRight", "leftRight", "all"};
    light.direction = text_of(d);
    if (std::find(std::begin(kDirections), std::end(kDirections), light.direction) == std::end(kDirections))
      fail(d,
           quoted(light.direction) + ": expected right, straight, left, leftStraight, straightRight, leftRight or all");
  }
  if (const pugi::xml_node a = at_most_one(n, "active")) light.active = boolean(a);
  return light;
}

void CommonRoadReader::check_traffic_refs(pugi::xml_node root, const Scenario& s) const {
  std::unordered_set<std::int64_t> signs, lights;
  for (const TrafficSign& t : s.traffic_signs) signs.insert(t.id);
  for (const TrafficLight& t : s.traffic_lights) lights.insert(t.id);
  auto check = [&](pugi::xml_node parent) {
    for (const pugi::xml_node r : parent.children("trafficSignRef"))
      if (!signs.contains(ref_of(r)))
        fail(r, "ref=" + std::string(r.attribute("ref").value()) + ": no traffic sign with that id");
    for (const pugi::xml_node r : parent.children("trafficLightRef"))
      if (!lights.contains(ref_of(r)))
        fail(r, "ref=" + std::string(r.attribute("ref").value()) + ": no traffic light with that id");
  };
  for (const pugi::xml_node n : root.children("lanelet")) {
    check(n);
    if (const pugi::xml_node sl = n.child("stopLine")) check(sl);
  }
}

void CommonRoadReader::check_lanelet_refs(pugi::xml_node n) const {
  for (const pugi::xml_node c : n.children()) {
    const std::string_view tag = c.name();
    if (tag != "predecessor" && tag != "successor" && tag != "adjacentLeft" && tag != "adjacentRight") continue;
    const std::int64_t ref = ref_of(c);
    if (!lanelet_index_.contains(ref)) fail(c, "ref=" + std::to_string(ref) + ": no lanelet with that id");
  }
}

}  // namespace detail

Scenario read_commonroad_string(std::string_view xml, std::string_view name) {
  return detail::CommonRoadReader(xml, name).read();
}

Scenario load_scenario_file(const std::string& file, std::uint64_t max_bytes) {
  std::error_code ec;
  // A NUL byte ends the name the system sees: "/tmp/a\0b.xml" would be looked up, and named, as "/tmp/a".
  if (file.find('\0') != std::string::npos) throw InputError(shown_path(file) + ": the file name holds a NUL byte");
  if (!std::filesystem::exists(file, ec)) throw InputError(file + ": no such file");
  if (std::filesystem::is_directory(file, ec)) throw InputError(file + ": is a directory, expected a scenario file");
  Scenario s = read_commonroad(file, max_bytes);
  if (s.source_file.empty()) s.source_file = file;
  return s;
}

Scenario read_commonroad(const std::filesystem::path& file, std::uint64_t max_bytes) {
  const std::string text = detail::read_text_file(file, "a CommonRoad XML file", max_bytes);
  return read_commonroad_string(text, shown_path(file));
}

}  // namespace mortonplan
