// CommonRoad solution files. See docs/commonroad.md ("Solution files").

#include "mortonplan/io/commonroad_solution.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <ctime>
#include <fstream>
#include <pugixml.hpp>
#include <sstream>
#include <tuple>
#include <utility>

#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/io/detail/decimal.hpp"
#include "mortonplan/io/detail/xml_input.hpp"
#include "mortonplan/io/detail/xml_text.hpp"

namespace mortonplan {
namespace {

/// xs:int, the schema's type of a state's time.
constexpr long long kMaxStep = 2147483647;
/// Bounds the memory of a resampled path (10^7 states are about 400 MB of XML).
constexpr long long kMaxStates = 10'000'000;

constexpr const char* kTrajectoryKinds[] = {"pmTrajectory", "ksTrajectory", "stTrajectory", "mbTrajectory"};
constexpr const char* kStateKinds[] = {"pmState", "ksState", "stState", "mbState"};

[[noreturn]] void refuse(const std::string& what) { throw InputError("solution: " + what); }

std::string shown(double v) { return detail::shown_decimal(v); }

/// "2024-05-01T12:00:00" (xs:dateTime, UTC).
std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

class SolutionReader : detail::XmlInput {
 public:
  using XmlInput::XmlInput;

  SolutionFile read() {
    const pugi::xml_node root = load("CommonRoadSolution");
    SolutionFile f;
    read_benchmark_id(root, f);
    f.date = root.attribute("date").value();
    std::vector<pugi::xml_node> nodes;
    for (const pugi::xml_node n : root.children()) {
      if (n.type() != pugi::node_element) continue;
      const std::string_view tag = n.name();
      if (tag == "pmInputVector" || tag == "inputVector")
        fail(n,
             "input vectors are not read (they carry no positions); expected a trajectory: pmTrajectory, "
             "ksTrajectory, stTrajectory or mbTrajectory");
      int kind = -1;
      for (int k = 0; k < 4; ++k)
        if (tag == kTrajectoryKinds[k]) kind = k;
      if (kind < 0) continue;
      SolutionTrajectory t = read_trajectory(n, kind);
      for (std::size_t i = 0; i < f.trajectories.size(); ++i)
        if (f.trajectories[i].planning_problem == t.planning_problem)
          fail(n, "a second trajectory for planning problem " + std::to_string(t.planning_problem) + " (the first is " +
                      path_of(nodes[i]) + "); expected one per planning problem");
      nodes.push_back(n);
      f.trajectories.push_back(std::move(t));
    }
    if (f.trajectories.empty())
      fail_missing(root, "pmTrajectory",
                   "at least one trajectory (pmTrajectory, ksTrajectory, stTrajectory or mbTrajectory)");
    return f;
  }

 private:
  void read_benchmark_id(pugi::xml_node root, SolutionFile& f) const {
    f.benchmark_attribute = required_attribute(root, "benchmark_id");
    const std::string_view whole = trim(f.benchmark_attribute, kXmlWhitespace);
    std::vector<std::string> fields;
    std::size_t from = 0;
    for (std::size_t colon; (colon = whole.find(':', from)) != std::string_view::npos; from = colon + 1)
      fields.emplace_back(trim(whole.substr(from, colon - from), kXmlWhitespace));
    fields.emplace_back(trim(whole.substr(from), kXmlWhitespace));
    bool ok = fields.size() == 1 || fields.size() == 4;
    for (const std::string& s : fields) ok = ok && !s.empty();
    if (!ok)
      fail(root, "benchmark_id=" + quoted(f.benchmark_attribute) +
                     ": expected VEHICLE:COST:SCENARIO:VERSION (e.g. PM1:JB1:USA_US101-20_1_T-1:2020a) or a scenario's "
                     "benchmark id");
    if (fields.size() == 1) {
      f.benchmark_id = fields[0];
      return;
    }
    f.vehicle = fields[0];
    f.cost_function = fields[1];
    f.benchmark_id = fields[2];
    f.version = fields[3];
  }

  /// The single child `name` of a state, required.
  pugi::xml_node field(pugi::xml_node state, const char* name) const {
    at_most_one(state, name);
    return required_child(state, name, name == std::string_view("time") ? "an integer time step" : "a number");
  }

  SolutionTrajectory read_trajectory(pugi::xml_node n, int kind) const {
    SolutionTrajectory t;
    t.kind = kTrajectoryKinds[kind];
    const std::string pp = required_attribute(n, "planningProblem");
    const auto id = detail::parse_integer_text(pp);
    range_fault(n, "planningProblem=", id.fault, pp, true);
    if (!id) fail(n, "planningProblem=" + quoted(pp) + ": expected an integer (a planning problem id)");
    t.planning_problem = id.value;
    const char* state_tag = kStateKinds[kind];
    const bool pm = kind == 0;
    long long previous = 0;
    for (const pugi::xml_node s : n.children()) {
      if (s.type() != pugi::node_element) continue;
      if (std::strcmp(s.name(), state_tag) != 0)
        fail(s, std::string("unexpected element; expected <") + state_tag + ">");
      const double x = number(field(s, "x"));
      const double y = number(field(s, "y"));
      Vec2 v;
      if (pm) v = {number(field(s, "xVelocity")), number(field(s, "yVelocity"))};
      const pugi::xml_node tn = field(s, "time");
      const long long step = integer(tn);
      if (step < 0 || step > kMaxStep)
        fail(tn, "expected a time step in [0, 2147483647] (xs:int), found " + quoted(text_of(tn)));
      if (!t.path.empty() && step != previous + 1)
        fail(tn, "expected time " + std::to_string(previous + 1) + " (one step after the previous state), found " +
                     std::to_string(step));
      previous = step;
      t.path.push_back({x, y, static_cast<double>(step)});
      if (pm) t.velocity.push_back(v);
    }
    if (t.path.empty()) fail(n, std::string("expected at least one <") + state_tag + ">");
    return t;
  }
};

}  // namespace

std::vector<SolutionState> solution_states(const Path& path, double dt) {
  if (!(std::isfinite(dt) && dt > 0.0)) refuse("dt " + shown(dt) + ": expected a positive finite number");
  if (path.empty()) refuse("the path is empty; expected at least one waypoint");
  for (std::size_t i = 0; i < path.size(); ++i) {
    const StateXYT& w = path[i];
    if (!std::isfinite(w.x) || !std::isfinite(w.y) || !std::isfinite(w.t))
      refuse("waypoint " + std::to_string(i) + ": expected finite x, y and t");
    if (i > 0 && !(w.t > path[i - 1].t))
      refuse("waypoint " + std::to_string(i) + ": t=" + shown(w.t) + " does not follow t=" + shown(path[i - 1].t) +
             " (times must strictly increase)");
  }
  const double t0 = path.front().t, t_end = path.back().t;
  if (t0 != std::floor(t0)) refuse("the path starts at t=" + shown(t0) + ", not at a whole time step");
  const double last = std::ceil(t_end);
  if (t0 < 0.0 || last > static_cast<double>(kMaxStep))
    refuse("the path's steps " + shown(t0) + ".." + shown(last) + " leave xs:int's [0, 2147483647]");
  const long long first = static_cast<long long>(t0), end = static_cast<long long>(last);
  if (end - first + 1 > kMaxStates)
    refuse("the path spans " + std::to_string(end - first + 1) + " time steps; at most 10000000 states are written");

  const auto velocity = [&](std::size_t i) {  // of the segment path[i] -> path[i + 1] [map units per s]
    const StateXYT &a = path[i], &b = path[i + 1];
    const double per_step = dt * (b.t - a.t);
    return std::pair{(b.x - a.x) / per_step, (b.y - a.y) / per_step};
  };
  std::vector<SolutionState> out;
  out.reserve(static_cast<std::size_t>(end - first + 1));
  std::size_t i = 0;  // path[i].t <= k < path[i + 1].t while k < t_end
  for (long long k = first; k <= end; ++k) {
    const double t = static_cast<double>(k);
    SolutionState s;
    s.step = k;
    while (i + 1 < path.size() && path[i + 1].t <= t) ++i;
    if (i + 1 == path.size()) {  // k >= t_end: the last state
      s.x = path.back().x;
      s.y = path.back().y;
      if (t == t_end && path.size() > 1) std::tie(s.vx, s.vy) = velocity(path.size() - 2);
    } else {
      const StateXYT &a = path[i], &b = path[i + 1];
      if (t == a.t) {
        s.x = a.x;
        s.y = a.y;
      } else {
        const double f = (t - a.t) / (b.t - a.t);
        s.x = a.x + (b.x - a.x) * f;
        s.y = a.y + (b.y - a.y) * f;
      }
      std::tie(s.vx, s.vy) = velocity(i);
    }
    // Finite waypoints can still give a velocity (or an interpolated position) beyond a double's range,
    // e.g. x from -1e308 to 1e308 in one step.
    if (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.vx) || !std::isfinite(s.vy))
      refuse("the state at step " + std::to_string(k) + " (between waypoints " + std::to_string(i) + " and " +
             std::to_string(std::min(i + 1, path.size() - 1)) +
             ") has a position or velocity beyond the range of a double");
    out.push_back(s);
  }
  return out;
}

std::vector<SolutionState> solution_states(const Path& path, std::span<const Vec2> velocity, double dt) {
  if (velocity.empty()) return solution_states(path, dt);
  if (!(std::isfinite(dt) && dt > 0.0)) refuse("dt " + shown(dt) + ": expected a positive finite number");
  if (velocity.size() != path.size())
    refuse(std::to_string(velocity.size()) + " velocities for " + std::to_string(path.size()) + " states");
  if (path.size() > static_cast<std::size_t>(kMaxStates)) refuse("more than 10000000 states");
  std::vector<SolutionState> out;
  out.reserve(path.size());
  for (std::size_t i = 0; i < path.size(); ++i) {
    const StateXYT& w = path[i];
    if (!std::isfinite(w.x) || !std::isfinite(w.y) || !std::isfinite(velocity[i].x) || !std::isfinite(velocity[i].y))
      refuse("state " + std::to_string(i) + ": expected finite x, y and velocity");
    if (w.t != std::floor(w.t) || w.t < 0.0 || w.t > static_cast<double>(kMaxStep) ||
        (i > 0 && w.t != path[i - 1].t + 1.0))
      refuse("state " + std::to_string(i) + ": t=" + shown(w.t) +
             " (a point-mass trajectory has a state at every whole time step in xs:int's range)");
    SolutionState st;
    st.step = static_cast<std::int64_t>(w.t);
    st.x = w.x;
    st.y = w.y;
    st.vx = velocity[i].x / dt;
    st.vy = velocity[i].y / dt;
    if (!std::isfinite(st.vx) || !std::isfinite(st.vy))
      refuse("state " + std::to_string(i) + ": its velocity is beyond the range of a double");
    out.push_back(st);
  }
  return out;
}

Path solution_path(const std::vector<SolutionState>& states) {
  Path p;
  p.reserve(states.size());
  for (const SolutionState& s : states) p.push_back({s.x, s.y, static_cast<double>(s.step)});
  return p;
}

std::string write_solution_string(const Scenario& scenario, std::size_t problem_index, const Path& path,
                                  std::span<const Vec2> velocity, int vehicle_type) {
  if (problem_index >= scenario.problems.size())
    throw InputError("write_solution: planning problem index " + std::to_string(problem_index) +
                     " is out of range (the scenario has " + std::to_string(scenario.problems.size()) + ")");
  const std::string& id = scenario.info.benchmark_id;
  if (id.empty()) throw InputError("write_solution: the scenario has no benchmark id");
  if (id.find(':') != std::string::npos)
    throw InputError("write_solution: benchmark id '" + id + "' holds ':', which separates the solution's fields");
  if (trim(id, kXmlWhitespace) != id)
    throw InputError("write_solution: benchmark id '" + id + "' has surrounding white space, which a reader drops");
  if (const auto fault = detail::xml_string_fault(id))
    throw InputError("write_solution: the benchmark id holds " + *fault + ": XML cannot hold it");
  if (vehicle_type < 1 || vehicle_type > 3)
    throw InputError("write_solution: vehicle type " + std::to_string(vehicle_type) + " (expected 1, 2 or 3)");
  const std::vector<SolutionState> states = solution_states(path, velocity, scenario.dt);
  const std::string version = scenario.info.version.empty() ? std::string("2020a") : scenario.info.version;
  if (const auto fault = detail::xml_string_fault(version))
    throw InputError("write_solution: the scenario's version holds " + *fault + ": XML cannot hold it");

  pugi::xml_document doc;
  pugi::xml_node decl = doc.append_child(pugi::node_declaration);
  decl.append_attribute("version") = "1.0";
  decl.append_attribute("encoding") = "UTF-8";
  pugi::xml_node root = doc.append_child("CommonRoadSolution");
  const std::string benchmark =
      "PM" + std::to_string(vehicle_type) + ":" + std::string(kSolutionCostId) + ":" + id + ":" + version;
  root.append_attribute("benchmark_id") = benchmark.c_str();
  root.append_attribute("date") = utc_now().c_str();
  pugi::xml_node traj = root.append_child("pmTrajectory");
  traj.append_attribute("planningProblem") = static_cast<long long>(scenario.problems[problem_index].id);
  const auto element = [](pugi::xml_node parent, const char* tag, double v) {
    parent.append_child(tag).text().set(detail::format_decimal(v).c_str());
  };
  for (const SolutionState& s : states) {
    pugi::xml_node st = traj.append_child("pmState");
    element(st, "x", s.x);
    element(st, "y", s.y);
    element(st, "xVelocity", s.vx);
    element(st, "yVelocity", s.vy);
    st.append_child("time").text().set(static_cast<long long>(s.step));
  }
  std::ostringstream os;
  doc.save(os, "  ", pugi::format_indent, pugi::encoding_utf8);
  return std::move(os).str();
}

void write_solution(const Scenario& scenario, std::size_t problem_index, const Path& path,
                    const std::filesystem::path& file, std::span<const Vec2> velocity, int vehicle_type) {
  write_output_file(file, write_solution_string(scenario, problem_index, path, velocity, vehicle_type), "");
}

const SolutionTrajectory* SolutionFile::find(std::int64_t id) const {
  for (const SolutionTrajectory& t : trajectories)
    if (t.planning_problem == id) return &t;
  return nullptr;
}

SolutionFile read_solution_string(std::string_view xml, std::string_view name) {
  return SolutionReader(xml, name).read();
}

SolutionFile read_solution(const std::filesystem::path& file, std::uint64_t max_bytes) {
  const std::string text = detail::read_text_file(file, "a CommonRoad solution file", max_bytes);
  return read_solution_string(text, shown_path(file));
}

bool looks_like_xml(std::string_view text) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  text = trim(text, kXmlWhitespace);
  return !text.empty() && text.front() == '<';
}

bool file_looks_like_xml(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return false;
  std::ifstream in(file, std::ios::binary);
  std::string head(3, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(std::max<std::streamsize>(0, in.gcount())));
  if (head == "\xEF\xBB\xBF") head.clear();
  for (char c; head.find_first_not_of(kXmlWhitespace) == std::string::npos && in.get(c);) head.push_back(c);
  return looks_like_xml(head);
}

}  // namespace mortonplan
