#include "mortonplan/service/result_json.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "mortonplan/core/error.hpp"
#include "mortonplan/core/files.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/search_params.hpp"
#include "mortonplan/service/run_config.hpp"

namespace mortonplan {
namespace {

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what) {
  throw InputError(file.string() + ": " + one_line(what));
}

}  // namespace

std::string json_text(const nlohmann::json& doc) {
  return doc.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

namespace {

nlohmann::json read_json_file(const std::filesystem::path& file, std::uint64_t max_bytes) {
  const std::string text = read_input_file(file, "a result JSON file", shown_path(file) + ": ", max_bytes);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    fail(file, std::string("malformed JSON: ") + e.what());
  }
}

Path parse_path(const nlohmann::json& doc, const std::filesystem::path& file) {
  if (!doc.is_object()) fail(file, "expected a JSON object at the top level");
  auto it = doc.find("path");
  if (it == doc.end()) fail(file, "missing \"path\"");
  if (!it->is_array()) fail(file, "\"path\": expected an array of [x, y, t] waypoints");
  Path path;
  path.reserve(it->size());
  for (std::size_t i = 0; i < it->size(); ++i) {
    const nlohmann::json& w = (*it)[i];
    bool ok = w.is_array() && w.size() == 3;
    if (ok)
      for (const auto& v : w) ok = ok && v.is_number() && std::isfinite(v.get<double>());
    if (!ok)
      fail(file, "path[" + std::to_string(i) + "]: expected [x, y, t] with three finite numbers, got " + w.dump());
    path.push_back({w[0].get<double>(), w[1].get<double>(), w[2].get<double>()});
  }
  return path;
}

/// The "velocity" array ([vx, vy] per path state), or empty when absent.
std::vector<Vec2> parse_velocity(const nlohmann::json& doc, std::size_t states, const std::filesystem::path& file) {
  std::vector<Vec2> out;
  auto it = doc.find("velocity");
  if (it == doc.end() || it->is_null()) return out;
  if (!it->is_array() || it->size() != states)
    fail(file, "\"velocity\": expected an array of [vx, vy], one per path state (" + std::to_string(states) + ")");
  out.reserve(states);
  for (std::size_t i = 0; i < it->size(); ++i) {
    const nlohmann::json& w = (*it)[i];
    bool ok = w.is_array() && w.size() == 2;
    if (ok)
      for (const auto& v : w) ok = ok && v.is_number() && std::isfinite(v.get<double>());
    if (!ok)
      fail(file, "velocity[" + std::to_string(i) + "]: expected [vx, vy] with two finite numbers, got " + w.dump());
    out.push_back({w[0].get<double>(), w[1].get<double>()});
  }
  return out;
}

double finite_nonneg(const nlohmann::json& c, const char* key, const std::filesystem::path& file) {
  const nlohmann::json& v = c.at(key);
  if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0)
    fail(file, std::string("constraints.") + key + ": expected a finite number >= 0, got " + v.dump());
  return v.get<double>();
}

bool boolean(const nlohmann::json& c, const char* key, const std::filesystem::path& file) {
  const nlohmann::json& v = c.at(key);
  if (!v.is_boolean()) fail(file, std::string("constraints.") + key + ": expected true or false, got " + v.dump());
  return v.get<bool>();
}

}  // namespace

nlohmann::json result_to_json(const PlanResult& result, const std::string& scenario, const std::string& planner,
                              std::uint64_t seed, double time_weight) {
  nlohmann::json j;
  j["scenario"] = scenario;
  j["planner"] = planner;
  j["seed"] = seed;
  j["status"] = result.status == PlanStatus::Solved ? "solved" : "failed";
  nlohmann::json path = nlohmann::json::array();
  for (const StateXYT& s : result.path) path.push_back({s.x, s.y, s.t});
  j["path"] = std::move(path);
  if (!result.velocity.empty()) {  // the point-mass model: [vx, vy] per state [map units per time step]
    nlohmann::json velocity = nlohmann::json::array();
    for (const Vec2& v : result.velocity) velocity.push_back({v.x, v.y});
    j["velocity"] = std::move(velocity);
  }
  j["length_xy"] = length_xy(result.path);
  j["length_xyt"] = length_xyt(result.path, time_weight);
  j["time_ms"] = result.time_ms;
  j["iterations"] = result.iterations;
  j["tree_nodes"] = result.tree_nodes;
  j["stats"] = result.stats.to_json();
  if (!result.progress.empty()) {  // anytime planners: [time_ms, cost, length_xy] per improvement
    nlohmann::json progress = nlohmann::json::array();
    for (const CostPoint& p : result.progress) progress.push_back({p.time_ms, p.cost, p.length_xy});
    j["progress"] = std::move(progress);
  }
  j["message"] = result.message;
  return j;
}

Path read_result_path(const std::filesystem::path& file, std::uint64_t max_bytes) {
  return parse_path(read_json_file(file, max_bytes), file);
}

nlohmann::json constraints_to_json(const Constraints& c, double dt) {
  nlohmann::json j = nlohmann::json::object();
  for (const ConstraintField& f : kConstraintFields) {
    if (f.number)
      j[std::string(f.key)] = c.*f.number;
    else
      j[std::string(f.key)] = c.*f.flag;
  }
  j["max_speed_mps"] = dt > 0 ? c.max_speed / dt : 0.0;
  j["vehicle_type"] = c.vehicle_type;
  j["max_accel_mps2"] = dt > 0 ? c.max_accel / (dt * dt) : 0.0;
  return j;
}

nlohmann::json params_to_json(const ParamSet& params) {
  nlohmann::json j = nlohmann::json::object();
  for (const ParamSpec& s : params.specs()) {
    switch (s.kind) {
      case ParamKind::Real:
        j[s.name] = params.real(s.name);
        break;
      case ParamKind::Integer:
        j[s.name] = params.integer(s.name);
        break;
      case ParamKind::Bool:
        j[s.name] = params.boolean(s.name);
        break;
      case ParamKind::Choice:
        j[s.name] = params.text(s.name);
        break;
    }
  }
  return j;
}

RunRecord run_record(const PlanRequest& request, std::string_view planner, std::string scenario_name) {
  const Scenario& s = *request.scenario;
  RunRecord rec;
  rec.scenario = std::move(scenario_name);
  rec.benchmark_id = s.info.benchmark_id;
  rec.planner = std::string(planner);
  rec.seed = request.seed;
  rec.planning_problem = s.problems[request.problem_index].id;
  rec.dt = s.dt;
  rec.constraints = request.constraints;
  rec.params = request.params;
  return rec;
}

nlohmann::json run_to_json(const PlanResult& result, const RunRecord& record) {
  nlohmann::json j =
      result_to_json(result, record.scenario, record.planner, record.seed, time_weight_of(record.params));
  j["benchmark_id"] = record.benchmark_id;
  j["planning_problem"] = record.planning_problem;
  j["constraints"] = constraints_to_json(record.constraints, record.dt);
  j["params"] = params_to_json(record.params);
  return j;
}

ResultFile read_result_file(const std::filesystem::path& file, std::uint64_t max_bytes) {
  return read_result_json(read_json_file(file, max_bytes), file);
}

ResultFile read_result_json(const nlohmann::json& doc, const std::filesystem::path& file) {
  if (!doc.is_object()) fail(file, "expected a JSON object");
  ResultFile r;
  r.path = parse_path(doc, file);
  r.velocity = parse_velocity(doc, r.path.size(), file);
  if (auto it = doc.find("status"); it != doc.end()) {
    if (!it->is_string()) fail(file, "\"status\": expected a string");
    r.status = it->get<std::string>();
  }
  if (auto it = doc.find("benchmark_id"); it != doc.end() && !it->is_null()) {
    if (!it->is_string()) fail(file, "\"benchmark_id\": expected a string, got " + it->dump());
    r.benchmark_id = it->get<std::string>();
  }
  if (auto it = doc.find("planning_problem"); it != doc.end() && !it->is_null()) {
    if (!it->is_number_integer()) fail(file, "\"planning_problem\": expected an integer id, got " + it->dump());
    r.planning_problem = it->get<std::int64_t>();
  }
  if (auto it = doc.find("constraints"); it != doc.end() && !it->is_null()) {
    if (!it->is_object()) fail(file, "\"constraints\": expected an object");
    Constraints c;
    for (const ConstraintField& f : kConstraintFields) {
      const std::string key(f.key);
      if (!it->contains(key)) continue;  // absent: the default
      if (f.flag) {
        c.*f.flag = boolean(*it, key.c_str(), file);
        continue;
      }
      c.*f.number = finite_nonneg(*it, key.c_str(), file);
      if (c.*f.number > f.max)
        fail(file, "constraints." + key + ": expected " + std::string(f.range) + ", got " + (*it)[key].dump());
    }
    if (auto vt = it->find("vehicle_type"); vt != it->end()) {
      if (!vt->is_number_integer() || vt->get<long long>() < 0 || vt->get<long long>() > 3)
        fail(file, "constraints.vehicle_type: expected a vehicle type 0 (none) to 3, got " + vt->dump());
      c.vehicle_type = static_cast<int>(vt->get<long long>());
    }
    if (c.point_mass != (c.vehicle_type != 0))
      fail(file, "constraints: point_mass " + std::string(c.point_mass ? "true" : "false") + " with vehicle_type " +
                     std::to_string(c.vehicle_type) + " (a point-mass vehicle has a type 1 to 3, none has 0)");
    r.constraints = c;
  }
  return r;
}

}  // namespace mortonplan
