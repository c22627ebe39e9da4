#pragma once
// The CommonRoad reader's class (internal to src/io): the scenario as read() builds it
// (commonroad_reader.cpp: the document, its checks, lanelets and traffic elements;
// commonroad_read_objects.cpp: values, shapes, states, obstacles and planning problems).

#include <cstdint>
#include <optional>
#include <pugixml.hpp>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "mortonplan/core/scenario.hpp"
#include "mortonplan/io/detail/xml_input.hpp"

namespace mortonplan::detail {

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

class CommonRoadReader : XmlInput {
 public:
  CommonRoadReader(std::string_view xml, std::string_view name) : XmlInput(xml, name) {}

  Scenario read();

 private:
  // ---- the version label against the content -----------------------------------------------------

  /// The reader reads each version's own elements and skips the other's (an unknown element is
  /// tolerated), so a label that disagrees with the content would read a scenario without its
  /// obstacles and plan through them. The elements of one version only: 2018b's obstacles are
  /// <obstacle> (with a <role>) and its speed limits a lanelet's <speedLimit>; 2020a has typed
  /// obstacles, traffic signs and lights, intersections, a <location>, <scenarioTags> and lanelets'
  /// stop lines and sign and light references. A file holding one of the other version's elements is
  /// refused, naming the label and the element.
  void check_content_version(pugi::xml_node root) const;

  // ---- primitive values ------------------------------------------------------------------------

  double positive_attribute(pugi::xml_node n, const char* name) const;

  std::int64_t id_of(pugi::xml_node n) const;

  /// The schema's key: the id of every element directly under the root (lanelets, traffic signs and
  /// lights, intersections, obstacles, planning problems) and of every intersection's incoming is a
  /// positive integer, unique among all of them, whether or not this reader uses the element.
  void check_ids(pugi::xml_node root) const;

  std::int64_t ref_of(pugi::xml_node n) const;

  double number_child(pugi::xml_node n, const char* name) const { return number(required_child(n, name, "a number")); }
  double positive_child(pugi::xml_node n, const char* name) const;
  /// <exact>v</exact> or <intervalStart>a</intervalStart><intervalEnd>b</intervalEnd> (a <= b).
  Value value(pugi::xml_node n, bool integral) const;

  /// An exact integer time step >= 0 (<exact>); intervals are rejected with `why`.
  long long exact_time(pugi::xml_node state, std::string_view why) const;

  Vec2 point(pugi::xml_node n) const { return {number_child(n, "x"), number_child(n, "y")}; }

  /// Points of a polyline/polygon; `what` names the element kind for messages.
  std::vector<Vec2> points(pugi::xml_node n) const;

  // ---- shapes ----------------------------------------------------------------------------------

  Rectangle rectangle(pugi::xml_node n) const;
  Circle circle(pugi::xml_node n) const;
  Polygon polygon(pugi::xml_node n) const;
  /// A rectangle/circle/polygon element, or nullopt for other element names.
  std::optional<Shape> shape_element(pugi::xml_node c) const;
  /// <shape>: union of its rectangle/circle/polygon children (at least one).
  ShapeSet shape_set(pugi::xml_node n) const;

  Polygon lanelet_polygon(pugi::xml_node ref_node) const;

  /// A state <position>: <point>, or shapes / lanelet refs (a region).
  Position position(pugi::xml_node n) const;

  // ---- lanelets --------------------------------------------------------------------------------

  Lanelet read_lanelet(pugi::xml_node n) const;

  /// <adjacentLeft ref="..." drivingDir="same|opposite"/>, or nullopt when absent.
  std::optional<AdjacentLanelet> adjacent(pugi::xml_node n, const char* name) const;

  /// Without surrounding blanks (XML's whitespace: space, tab, CR, LF).
  static std::string trimmed(std::string_view t);

  /// xs:boolean: true, false, 1 or 0 (surrounding blanks allowed).
  bool boolean(pugi::xml_node n) const;

  // ---- traffic signs and lights (2020a) --------------------------------------------------------

  TrafficSign read_traffic_sign(pugi::xml_node n) const;

  TrafficLight read_traffic_light(pugi::xml_node n) const;

  /// Every trafficSignRef / trafficLightRef of a lanelet or its stop line names a sign / light.
  void check_traffic_refs(pugi::xml_node root, const Scenario& s) const;

  void check_lanelet_refs(pugi::xml_node n) const;

  // ---- obstacles -------------------------------------------------------------------------------

  /// Reads one obstacle state (initialState or trajectory state) as a pose; uncertain values
  /// become the region centre / interval midpoint plus an extra radius.
  StateRead state(pugi::xml_node n, bool initial) const;

  /// Body shape covering every placement when some state is uncertain: a circle at the body
  /// origin of radius (max distance of the shape from its origin) + (largest region radius).
  static ShapeSet conservative_body(const ShapeSet& shape, double extra);

  Obstacle read_obstacle(pugi::xml_node n, ObstacleMotion motion) const;

  /// 2020a environmentObstacle (building, pillar, ...): a static obstacle with its shape in the world frame.
  Obstacle read_environment_obstacle(pugi::xml_node n) const;

  // ---- planning problems -----------------------------------------------------------------------

  std::optional<double> exact_optional(pugi::xml_node parent, const char* name) const;

  GoalState read_goal(pugi::xml_node n) const;

  PlanningProblem read_problem(pugi::xml_node n) const;

  Version version_ = Version::V2020a;
  std::unordered_map<std::int64_t, std::size_t> lanelet_index_;
  const std::vector<Lanelet>* lanelets_ = nullptr;
};

}  // namespace mortonplan::detail
