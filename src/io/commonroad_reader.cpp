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

#include "mortonplan/core/error.hpp"
#include "mortonplan/core/files.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/io/detail/decimal.hpp"
#include "mortonplan/io/detail/xml_input.hpp"
#include "mortonplan/io/detail/xml_text.hpp"

namespace mortonplan {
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

enum class Version { V2020a, V2018b };

/// A value read from <exact> or <intervalStart>/<intervalEnd>.
struct Value {
  double lo = 0.0;
  double hi = 0.0;
  bool exact = true;
  double mid() const { return exact ? lo : 0.5 * (lo + hi); }
};

/// A state position: an exact point, or a region (union of world-frame shapes).
struct Position {
  bool exact = true;
  Vec2 point;
  ShapeSet region;
};

/// The parts of an obstacle state the planner uses.
struct StateRead {
  Pose pose;
  double extra_radius = 0.0;  ///< > 0 or uncertain: the pose may be anywhere within this distance
  bool uncertain = false;
  long long time = 0;
};

class Reader : detail::XmlInput {
 public:
  Reader(std::string_view xml, std::string_view name) : XmlInput(xml, name) {}

  Scenario read() {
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

 private:
  // ---- the version label against the content -----------------------------------------------------

  /// The reader reads each version's own elements and skips the other's (an unknown element is
  /// tolerated), so a label that disagrees with the content would read a scenario without its
  /// obstacles and plan through them. The elements of one version only: 2018b's obstacles are
  /// <obstacle> (with a <role>) and its speed limits a lanelet's <speedLimit>; 2020a has typed
  /// obstacles, traffic signs and lights, intersections, a <location>, <scenarioTags> and lanelets'
  /// stop lines and sign and light references. A file holding one of the other version's elements is
  /// refused, naming the label and the element.
  void check_content_version(pugi::xml_node root) const {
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

  // ---- primitive values ------------------------------------------------------------------------

  double positive_attribute(pugi::xml_node n, const char* name) const {
    const std::string text = required_attribute(n, name);
    const auto v = detail::parse_decimal(text);
    range_fault(n, std::string(name) + "=", v.fault, text, false);
    if (!v || v.value <= 0.0) fail(n, std::string(name) + "=" + quoted(text) + ": expected a positive finite number");
    return v.value;
  }

  std::int64_t id_of(pugi::xml_node n) const {
    const std::string text = required_attribute(n, "id");
    const auto v = detail::parse_integer_text(text);
    range_fault(n, "id=", v.fault, text, true);
    if (!v || v.value <= 0) fail(n, "id=" + quoted(text) + ": expected a positive integer");
    return v.value;
  }

  /// The schema's key: the id of every element directly under the root (lanelets, traffic signs and
  /// lights, intersections, obstacles, planning problems) and of every intersection's incoming is a
  /// positive integer, unique among all of them, whether or not this reader uses the element.
  void check_ids(pugi::xml_node root) const {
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

  std::int64_t ref_of(pugi::xml_node n) const {
    const std::string text = required_attribute(n, "ref");
    const auto v = detail::parse_integer_text(text);
    range_fault(n, "ref=", v.fault, text, true);
    if (!v) fail(n, "ref=" + quoted(text) + ": expected an integer");
    return v.value;
  }

  double number_child(pugi::xml_node n, const char* name) const { return number(required_child(n, name, "a number")); }
  double positive_child(pugi::xml_node n, const char* name) const {
    const pugi::xml_node c = required_child(n, name, "a positive number");
    const double v = number(c);
    if (!(v > 0.0)) fail(c, "expected a positive number, found " + quoted(c.text().get()));
    return v;
  }
  /// <exact>v</exact> or <intervalStart>a</intervalStart><intervalEnd>b</intervalEnd> (a <= b).
  Value value(pugi::xml_node n, bool integral) const {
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

  /// An exact integer time step >= 0 (<exact>); intervals are rejected with `why`.
  long long exact_time(pugi::xml_node state, std::string_view why) const {
    const pugi::xml_node t = required_child(state, "time", "<time><exact>step</exact></time>");
    const Value v = value(t, true);
    if (!v.exact) fail(t, "expected an exact time (<exact>); " + std::string(why));
    // The step as the integer it was written as: through the double, a step near 2^63 rounds up past
    // what a long long holds (found by fuzz_plan under UBSan).
    const long long step = integer(t.child("exact"));
    if (step < 0) fail(t.child("exact"), "expected a time step >= 0");
    return step;
  }

  Vec2 point(pugi::xml_node n) const { return {number_child(n, "x"), number_child(n, "y")}; }

  /// Points of a polyline/polygon; `what` names the element kind for messages.
  std::vector<Vec2> points(pugi::xml_node n) const {
    std::vector<Vec2> pts;
    for (const pugi::xml_node p : n.children("point")) pts.push_back(point(p));
    return pts;
  }

  // ---- shapes ----------------------------------------------------------------------------------

  Rectangle rectangle(pugi::xml_node n) const {
    Rectangle r;
    r.length = positive_child(n, "length");
    r.width = positive_child(n, "width");
    if (const pugi::xml_node o = n.child("orientation")) r.orientation = number(o);
    if (const pugi::xml_node c = n.child("center")) r.center = point(c);
    return r;
  }
  Circle circle(pugi::xml_node n) const {
    Circle c;
    c.radius = positive_child(n, "radius");
    if (const pugi::xml_node ce = n.child("center")) c.center = point(ce);
    return c;
  }
  Polygon polygon(pugi::xml_node n) const {
    Polygon p{points(n)};
    // An explicitly closed ring (last point == first) is stored open: every trailing copy of the first
    // point goes, so a ring closed twice reads as the ring closed once (and writes back the same).
    while (p.vertices.size() > 1 && p.vertices.front() == p.vertices.back()) p.vertices.pop_back();
    if (p.vertices.size() < 3)
      fail(n, "expected a polygon of at least 3 distinct <point>s, found " + std::to_string(p.vertices.size()));
    return p;
  }
  /// A rectangle/circle/polygon element, or nullopt for other element names.
  std::optional<Shape> shape_element(pugi::xml_node c) const {
    const std::string_view tag = c.name();
    if (tag == "rectangle") return rectangle(c);
    if (tag == "circle") return circle(c);
    if (tag == "polygon") return polygon(c);
    return std::nullopt;
  }
  /// <shape>: union of its rectangle/circle/polygon children (at least one).
  ShapeSet shape_set(pugi::xml_node n) const {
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

  Polygon lanelet_polygon(pugi::xml_node ref_node) const {
    const std::int64_t ref = ref_of(ref_node);
    const auto it = lanelet_index_.find(ref);
    if (it == lanelet_index_.end()) fail(ref_node, "ref=" + std::to_string(ref) + ": no lanelet with that id");
    return (*lanelets_)[it->second].polygon();
  }

  /// A state <position>: <point>, or shapes / lanelet refs (a region).
  Position position(pugi::xml_node n) const {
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

  // ---- lanelets --------------------------------------------------------------------------------

  Lanelet read_lanelet(pugi::xml_node n) const {
    Lanelet l;
    l.id = id_of(n);
    const pugi::xml_node left = required_child(n, "leftBound", "<leftBound> with at least 2 <point>s");
    const pugi::xml_node right = required_child(n, "rightBound", "<rightBound> with at least 2 <point>s");
    l.left_bound = points(left);
    l.right_bound = points(right);
    if (l.left_bound.size() < 2)
      fail(left, "expected at least 2 <point>s, found " + std::to_string(l.left_bound.size()));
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

  /// <adjacentLeft ref="..." drivingDir="same|opposite"/>, or nullopt when absent.
  std::optional<AdjacentLanelet> adjacent(pugi::xml_node n, const char* name) const {
    const pugi::xml_node c = at_most_one(n, name);
    if (!c) return std::nullopt;
    AdjacentLanelet a;
    a.id = ref_of(c);
    const std::string dir = required_attribute(c, "drivingDir");
    if (dir != "same" && dir != "opposite") fail(c, "drivingDir=" + quoted(dir) + ": expected same or opposite");
    a.same_direction = dir == "same";
    return a;
  }

  /// Without surrounding blanks (XML's whitespace: space, tab, CR, LF).
  static std::string trimmed(std::string_view t) {
    const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
    while (!t.empty() && blank(t.front())) t.remove_prefix(1);
    while (!t.empty() && blank(t.back())) t.remove_suffix(1);
    return std::string(t);
  }

  /// xs:boolean: true, false, 1 or 0 (surrounding blanks allowed).
  bool boolean(pugi::xml_node n) const {
    const std::string t = trimmed(n.text().get());
    if (t == "true" || t == "1") return true;
    if (t == "false" || t == "0") return false;
    fail(n, "expected true or false, found " + quoted(n.text().get()));
  }

  // ---- traffic signs and lights (2020a) --------------------------------------------------------

  TrafficSign read_traffic_sign(pugi::xml_node n) const {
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

  TrafficLight read_traffic_light(pugi::xml_node n) const {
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
        fail(d, quoted(light.direction) +
                    ": expected right, straight, left, leftStraight, straightRight, leftRight or all");
    }
    if (const pugi::xml_node a = at_most_one(n, "active")) light.active = boolean(a);
    return light;
  }

  /// Every trafficSignRef / trafficLightRef of a lanelet or its stop line names a sign / light.
  void check_traffic_refs(pugi::xml_node root, const Scenario& s) const {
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

  void check_lanelet_refs(pugi::xml_node n) const {
    for (const pugi::xml_node c : n.children()) {
      const std::string_view tag = c.name();
      if (tag != "predecessor" && tag != "successor" && tag != "adjacentLeft" && tag != "adjacentRight") continue;
      const std::int64_t ref = ref_of(c);
      if (!lanelet_index_.contains(ref)) fail(c, "ref=" + std::to_string(ref) + ": no lanelet with that id");
    }
  }

  // ---- obstacles -------------------------------------------------------------------------------

  /// Reads one obstacle state (initialState or trajectory state) as a pose; uncertain values
  /// become the region centre / interval midpoint plus an extra radius.
  StateRead state(pugi::xml_node n, bool initial) const {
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

  /// Body shape covering every placement when some state is uncertain: a circle at the body
  /// origin of radius (max distance of the shape from its origin) + (largest region radius).
  static ShapeSet conservative_body(const ShapeSet& shape, double extra) {
    return {Circle{max_distance_from(shape, Vec2{}) + extra, Vec2{}}};
  }

  Obstacle read_obstacle(pugi::xml_node n, ObstacleMotion motion) const {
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

  /// 2020a environmentObstacle (building, pillar, ...): a static obstacle with its shape in the world frame.
  Obstacle read_environment_obstacle(pugi::xml_node n) const {
    Obstacle o;
    o.id = id_of(n);
    o.type = text_of(required_child(n, "type", "an obstacle type"));
    o.shape = shape_set(required_child(n, "shape", "<shape> with a <rectangle>, <circle> or <polygon>"));
    o.motion = ObstacleMotion::Static;
    return o;
  }

  // ---- planning problems -----------------------------------------------------------------------

  std::optional<double> exact_optional(pugi::xml_node parent, const char* name) const {
    const pugi::xml_node c = parent.child(name);
    if (!c) return std::nullopt;
    const Value v = value(c, false);
    if (!v.exact) fail(c, "expected an exact value (<exact>): planning-problem initial states must be exact");
    return v.lo;
  }

  GoalState read_goal(pugi::xml_node n) const {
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

  PlanningProblem read_problem(pugi::xml_node n) const {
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

  Version version_ = Version::V2020a;
  std::unordered_map<std::int64_t, std::size_t> lanelet_index_;
  const std::vector<Lanelet>* lanelets_ = nullptr;
};

}  // namespace

Scenario read_commonroad_string(std::string_view xml, std::string_view name) { return Reader(xml, name).read(); }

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

// ---- detail::XmlInput: shared with the solution reader (io/detail/xml_input.hpp) -----------------

namespace detail {

std::string read_text_file(const std::filesystem::path& file, std::string_view expected, std::uint64_t max_bytes) {
  return read_input_file(file, expected, shown_path(file) + ":0: file: ", max_bytes);
}

pugi::xml_node XmlInput::load(const char* root_name) {
  // What XML forbids and pugixml reads anyway (invalid UTF-8, entities, a late declaration).
  if (const auto fault = xml_text_fault(xml_))
    fail_at(static_cast<std::ptrdiff_t>(fault->offset), "document", "malformed XML: " + fault->what);
  const unsigned options = pugi::parse_default & ~pugi::parse_eol;  // keep offsets exact
  const pugi::xml_parse_result res = doc_.load_buffer(xml_.data(), xml_.size(), options, pugi::encoding_utf8);
  if (!res) fail_at(res.offset, "document", std::string("malformed XML: ") + res.description());
  // pugixml is lenient about content outside the root element; XML is not.
  int elements = 0;
  for (const pugi::xml_node n : doc_.children()) {
    if (n.type() == pugi::node_element && ++elements > 1)
      fail_at(n.offset_debug(), "document", "malformed XML: more than one root element");
    if (n.type() == pugi::node_pcdata || n.type() == pugi::node_cdata)
      fail_at(n.offset_debug(), "document", "malformed XML: text outside the root element");
  }
  const pugi::xml_node root = doc_.document_element();
  if (root) check_prolog_and_tail(root.offset_debug());
  if (!root || std::strcmp(root.name(), root_name) != 0)
    fail_at(root ? root.offset_debug() : 0, root ? root.name() : "document",
            "expected the root element <" + std::string(root_name) + ">");
  root_ = root;
  return root;
}

// pugixml silently drops text outside the root element; XML forbids it.
void XmlInput::check_prolog_and_tail(std::ptrdiff_t root_offset) const {
  const std::string_view x = xml_;
  std::size_t i = x.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
  const std::size_t root_lt = root_offset > 0 ? static_cast<std::size_t>(root_offset - 1) : 0;
  auto skip_to = [&](std::string_view end) {
    const std::size_t e = x.find(end, i);
    i = e == std::string_view::npos ? root_lt : e + end.size();
  };
  while (i < root_lt) {
    const char c = x[i];
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      ++i;
    } else if (x.substr(i, 2) == "<?") {
      skip_to("?>");
    } else if (x.substr(i, 4) == "<!--") {
      skip_to("-->");
    } else if (x.substr(i, 9) == "<!DOCTYPE") {
      const std::size_t gt = x.find('>', i), lb = x.find('[', i);
      skip_to(lb != std::string_view::npos && lb < gt ? "]>" : ">");
    } else {
      fail_at(static_cast<std::ptrdiff_t>(i), "document", "malformed XML: text outside the root element");
    }
  }
  const std::size_t end = trim_right(x, kXmlWhitespace).size();
  if (end == 0 || x[end - 1] != '>')
    fail_at(static_cast<std::ptrdiff_t>(end), "document", "malformed XML: text outside the root element");
}

int XmlInput::line_at(std::ptrdiff_t offset) const {
  if (offset < 0) return 0;
  const auto end = xml_.begin() + std::min<std::ptrdiff_t>(offset, static_cast<std::ptrdiff_t>(xml_.size()));
  return 1 + static_cast<int>(std::count(xml_.begin(), end, '\n'));
}

std::string XmlInput::path_of(pugi::xml_node n) const {
  std::vector<std::string> parts;
  for (; n && n != root_ && n.type() == pugi::node_element; n = n.parent()) {
    std::string p = n.name();
    if (const pugi::xml_attribute id = n.attribute("id")) {
      p += "[id=" + std::string(id.value()) + "]";
    } else {
      int index = 1, count = 0;
      for (pugi::xml_node s = n.previous_sibling(n.name()); s; s = s.previous_sibling(n.name())) ++index;
      for (pugi::xml_node s = n.parent().child(n.name()); s; s = s.next_sibling(n.name())) ++count;
      if (count > 1) p += "[" + std::to_string(index) + "]";
    }
    parts.push_back(std::move(p));
  }
  if (parts.empty()) return root_ ? root_.name() : "document";
  // Reversed in place, not through std::views::reverse: clang before 16 cannot instantiate
  // libstdc++ 12's views over a container (ref_view), and the asan preset builds with clang-15.
  std::reverse(parts.begin(), parts.end());
  return join(parts, "/");
}

void XmlInput::fail_at(std::ptrdiff_t offset, std::string_view path, std::string_view what) const {
  std::string msg =
      std::string(name_) + ":" + std::to_string(line_at(offset)) + ": " + std::string(path) + ": " + std::string(what);
  std::replace(msg.begin(), msg.end(), '\n', ' ');
  throw InputError(msg);
}

void XmlInput::fail(pugi::xml_node n, std::string_view what) const { fail_at(n.offset_debug(), path_of(n), what); }

void XmlInput::fail_missing(pugi::xml_node n, std::string_view child, std::string_view expected) const {
  const std::string path = n == root_ ? std::string(child) : path_of(n) + "/" + std::string(child);
  fail_at(n.offset_debug(), path, "missing; expected " + std::string(expected));
}

std::string XmlInput::quoted(std::string_view s) {
  constexpr std::size_t max_len = 40;
  std::string q(1, '"');
  q.append(s.substr(0, max_len));
  q.append(s.size() > max_len ? "...\"" : "\"");
  std::replace(q.begin(), q.end(), '\n', ' ');
  return q;
}

pugi::xml_node XmlInput::required_child(pugi::xml_node n, const char* name, std::string_view expected) const {
  const pugi::xml_node c = n.child(name);
  if (!c) fail_missing(n, name, expected.empty() ? "<" + std::string(name) + ">" : std::string(expected));
  return c;
}

std::string XmlInput::required_attribute(pugi::xml_node n, const char* name) const {
  const pugi::xml_attribute a = n.attribute(name);
  if (!a) fail(n, "missing attribute " + std::string(name));
  return a.value();
}

pugi::xml_node XmlInput::at_most_one(pugi::xml_node n, const char* name) const {
  const pugi::xml_node c = n.child(name);
  if (c && c.next_sibling(name))
    fail(c.next_sibling(name), std::string("a second <") + name + ">: at most one is allowed");
  return c;
}

void XmlInput::range_fault(pugi::xml_node n, const std::string& prefix, NumberFault fault, std::string_view text,
                           bool integer) const {
  if (fault != NumberFault::OutOfRange && fault != NumberFault::Underflow) return;
  fail(n, prefix + number_range_reason(fault, quoted(trim(text, kXmlWhitespace)), integer));
}

double XmlInput::number(pugi::xml_node n) const {
  const char* text = n.text().get();
  const auto v = parse_decimal(text);
  range_fault(n, "", v.fault, text, false);
  if (!v) fail(n, "expected a finite number, found " + quoted(text));
  return v.value;
}

long long XmlInput::integer(pugi::xml_node n) const {
  const char* text = n.text().get();
  const auto v = parse_integer_text(text);
  range_fault(n, "", v.fault, text, true);
  if (!v) fail(n, "expected an integer, found " + quoted(text));
  return v.value;
}

}  // namespace detail
}  // namespace mortonplan
