#include "mortonplan/eval/ompl_log.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <ctime>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/planner/search_params.hpp"
#include "mortonplan/service/run_config.hpp"
#include "mortonplan/version.hpp"

namespace mortonplan {
namespace {

// The values of OMPL's "status ENUM" (ompl::base::PlannerStatus::StatusType) that our runs take.
constexpr int kStatusTimeout = 4;  // no solution within the limits
constexpr int kStatusExact = 6;    // exact solution
constexpr int kStatusCrash = 7;    // the planner threw

// The enum line of the log: the status descriptions in StatusType order, as OMPL 2.0.2 writes them
// (it has no text of its own for ABORT and INFEASIBLE), so that a database mixing our logs with
// OMPL's holds one consistent "status" enum whichever log is read first.
constexpr const char* kStatusEnum =
    "status|Unknown status|Invalid start|Invalid goal|Unrecognized goal type|Timeout|Approximate solution|"
    "Exact solution|Crash|Unknown status|Unknown status";

// The script keeps the first two tokens' meaning ("<library> version <version>") for the database.
constexpr const char* kLibrary = "mortonplan";

// OMPL names a geometric planner's configuration "geometric_<name>"; its tools drop the prefix for
// display.
constexpr const char* kPlannerPrefix = "geometric_";

/// Blanks (which end the script's one-token fields) replaced by '_'.
std::string one_token(std::string s) {
  for (char& c : s)
    if (std::isspace(static_cast<unsigned char>(c))) c = '_';
  return s;
}

std::string real(double v) { return format_shortest(v); }

/// A property: "name TYPE" as the log declares it; the script makes the SQL column name from the
/// name with blanks turned into '_'.
struct Property {
  std::string name;
  std::string type;  ///< REAL, INTEGER, BOOLEAN or ENUM
  std::string key() const { return name + " " + type; }
};

// The fixed properties of every run (declared for every planner, empty where a run has no value).
const std::vector<Property>& fixed_properties() {
  static const std::vector<Property> props{{"time", "REAL"},
                                           {"solved", "BOOLEAN"},
                                           {"status", "ENUM"},
                                           {"seed", "INTEGER"},
                                           {"iterations", "INTEGER"},
                                           {"graph states", "INTEGER"},
                                           {"solution length", "REAL"},
                                           {"solution segments", "INTEGER"},
                                           {"correct solution", "BOOLEAN"},
                                           {"length_xy", "REAL"},
                                           {"length_xyt", "REAL"}};
  return props;
}

/// SQL column names the script creates itself or that the fixed properties take.
const std::set<std::string>& reserved_columns() {
  static const std::set<std::string> names = [] {
    std::set<std::string> s{"id", "experimentid", "plannerid"};
    for (const Property& p : fixed_properties()) {
      std::string col = p.name;
      std::replace(col.begin(), col.end(), ' ', '_');
      s.insert(col);
    }
    return s;
  }();
  return names;
}

/// A stats counter name becomes an SQL column unquoted, so it must be a plain identifier.
void check_stat_name(const std::string& name) {
  const bool plain =
      !name.empty() && std::islower(static_cast<unsigned char>(name[0])) &&
      std::all_of(name.begin(), name.end(), [](char c) {
        return std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) || c == '_';
      });
  if (!plain) throw std::logic_error("ompl log: stats counter '" + name + "' is not a plain lower-case identifier");
  if (reserved_columns().count(name))
    throw std::logic_error("ompl log: stats counter '" + name + "' clashes with a fixed property");
}

/// One run's values by property name (the type is kept per planner).
struct RunValues {
  std::map<std::string, std::string> value;  ///< name -> text ("" = no value)
};

/// Per planner: the union of the runs' properties, name -> type.
using PropertyTypes = std::map<std::string, std::string>;

void note_type(PropertyTypes& types, const std::string& name, const std::string& type) {
  auto [it, inserted] = types.emplace(name, type);
  // A counter that is a real number in one run and an integer in another is a real.
  if (!inserted && it->second != type) it->second = "REAL";
}

RunValues run_values(const BenchRow& row, PropertyTypes& types) {
  RunValues v;
  const PlanResult& r = row.result;
  const bool solved = !row.error && r.status == PlanStatus::Solved;
  v.value["seed"] = std::to_string(row.record.seed);
  v.value["solved"] = solved ? "1" : "0";
  v.value["status"] = std::to_string(row.error ? kStatusCrash : solved ? kStatusExact : kStatusTimeout);
  if (!row.error) {
    v.value["time"] = real(r.time_ms / 1000.0);
    v.value["iterations"] = std::to_string(r.iterations);
    v.value["graph states"] = std::to_string(r.tree_nodes);
  }
  if (solved) {
    const double lxy = length_xy(r.path);
    v.value["solution length"] = real(lxy);
    v.value["length_xy"] = real(lxy);
    v.value["length_xyt"] = real(length_xyt(r.path, time_weight_of(row.record.params)));
    v.value["solution segments"] = std::to_string(r.path.empty() ? 0 : r.path.size() - 1);
    v.value["correct solution"] = row.valid ? "1" : "0";
  }
  for (const Property& p : fixed_properties()) types.emplace(p.name, p.type);
  if (row.error) return v;  // the result was reset: no counters
  const nlohmann::json stats = r.stats.to_json();
  for (const auto& [name, value] : stats.items()) {
    check_stat_name(name);
    if (value.is_number_integer()) {
      note_type(types, name, "INTEGER");
      v.value[name] = value.dump();
    } else if (value.is_number_float()) {
      note_type(types, name, "REAL");
      v.value[name] = real(value.get<double>());
    } else if (value.is_boolean()) {
      note_type(types, name, "BOOLEAN");
      v.value[name] = value.get<bool>() ? "1" : "0";
    } else if (value.is_null()) {
      note_type(types, name, "REAL");  // PlannerStats writes null only for a non-finite real
      v.value[name] = "";
    } else {
      throw std::logic_error("ompl log: stats counter '" + name + "' is not a number");
    }
  }
  return v;
}

/// The experiment's description: what OMPL fills with its SimpleSetup print-out.
std::string setup_text(const BenchRow& first, const std::vector<std::string>& planners, std::size_t runs) {
  std::ostringstream os;
  os << "mortonplan bench\n";
  os << "scenario: " << first.record.scenario << "\n";
  os << "benchmark id: " << first.record.benchmark_id << "\n";
  os << "planning problem: " << first.record.planning_problem << "\n";
  os << "dt: " << real(first.record.dt) << " s per time step\n";
  os << "constraints: " << constraints_to_json(first.record.constraints, first.record.dt).dump() << "\n";
  os << "planners: " << join(planners, ", ") << "\n";
  os << "seeds: 1.." << runs << " (each run's seed is its \"seed\" property)\n";
  return os.str();
}

}  // namespace

OmplLogHeader current_ompl_log_header() {
  OmplLogHeader h;
  char host[256] = {};
  if (::gethostname(host, sizeof host - 1) == 0) h.hostname = host;
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  char date[64] = {};
  if (::localtime_r(&now, &local) != nullptr && std::strftime(date, sizeof date, "%F %T", &local) > 0) h.date = date;
  return h;
}

std::filesystem::path ompl_log_file(const std::filesystem::path& file, const std::string& scenario) {
  const std::string stem = one_token(std::filesystem::path(scenario).stem().string());
  const std::string ext = file.has_extension() ? file.extension().string() : std::string(".log");
  std::filesystem::path out = file;
  out.replace_filename(file.stem().string() + "." + stem + ext);
  return out;
}

std::vector<std::filesystem::path> ompl_log_files(const std::filesystem::path& file,
                                                  std::span<const std::string> scenarios) {
  std::vector<std::filesystem::path> out;
  std::map<std::filesystem::path, std::string> seen;
  for (const std::string& s : scenarios) {
    const std::filesystem::path f = ompl_log_file(file, s);
    auto [it, inserted] = seen.emplace(f, s);
    if (!inserted && it->second != s)
      throw InputError("--ompl-log: scenarios " + it->second + " and " + s + " would both be written to " + f.string() +
                       " (their file names have the same stem)");
    out.push_back(f);
  }
  return out;
}

std::vector<std::span<const BenchRow>> rows_by_scenario(std::span<const BenchRow> rows) {
  std::vector<std::span<const BenchRow>> out;
  std::size_t begin = 0;
  for (std::size_t i = 1; i <= rows.size(); ++i) {
    if (i == rows.size() || rows[i].record.scenario != rows[begin].record.scenario) {
      out.push_back(rows.subspan(begin, i - begin));
      begin = i;
    }
  }
  return out;
}

void write_ompl_log(std::ostream& out, std::span<const BenchRow> rows, const OmplLogHeader& header) {
  if (rows.empty()) throw std::logic_error("write_ompl_log: no rows");
  const BenchRow& first = rows.front();
  // Planners in row order (run_bench's rows: request order within a scenario).
  std::vector<std::string> planners;
  for (const BenchRow& r : rows) {
    if (r.record.scenario != first.record.scenario)
      throw std::logic_error("write_ompl_log: rows of more than one scenario");
    if (std::find(planners.begin(), planners.end(), r.record.planner) == planners.end())
      planners.push_back(r.record.planner);
  }
  std::size_t runs_per_planner = 0;
  double time_limit_s = 0.0, total_s = 0.0;
  for (const BenchRow& r : rows) {
    if (r.record.planner == planners.front()) ++runs_per_planner;
    time_limit_s = std::max(time_limit_s, CommonParams::from(r.record.params).time_limit_s);
    if (!r.error) total_s += r.result.time_ms / 1000.0;
  }

  out << kLibrary << " version " << kVersion << "\n";
  out << "Experiment " << one_token(std::filesystem::path(first.record.scenario).stem().string()) << "\n";
  out << "0 experiment properties\n";
  out << "Running on " << (header.hostname.empty() ? std::string("UNKNOWN") : one_token(header.hostname)) << "\n";
  out << "Starting at " << header.date << "\n";
  out << "<<<|\n" << setup_text(first, planners, runs_per_planner) << "|>>>\n";
  out << "1 is the random seed\n";
  out << real(time_limit_s) << " seconds per run\n";
  out << "0 MB per run\n";
  out << runs_per_planner << " runs per planner\n";
  out << real(total_s) << " seconds spent to collect the data\n";
  out << "1 enum type\n" << kStatusEnum << "\n";
  out << planners.size() << " planners\n";

  for (const std::string& planner : planners) {
    PropertyTypes types;
    std::vector<RunValues> runs;
    const ParamSet* params = nullptr;
    for (const BenchRow& r : rows) {
      if (r.record.planner != planner) continue;
      runs.push_back(run_values(r, types));
      if (!params) params = &r.record.params;
    }
    out << kPlannerPrefix << planner << "\n";
    // The planner's parameters: the same for every scenario, so one configuration per planner across logs.
    out << params->values().size() << " common properties\n";
    for (const auto& [name, value] : params->values()) out << name << " = " << value << "\n";
    std::vector<Property> props;
    for (const auto& [name, type] : types) props.push_back({name, type});
    std::sort(props.begin(), props.end(), [](const Property& a, const Property& b) { return a.key() < b.key(); });
    out << props.size() << " properties for each run\n";
    for (const Property& p : props) out << p.key() << "\n";
    out << runs.size() << " runs\n";
    for (const RunValues& run : runs) {
      for (const Property& p : props) {
        auto it = run.value.find(p.name);
        if (it != run.value.end()) out << it->second;
        out << "; ";
      }
      out << "\n";
    }
    out << ".\n";  // no progress properties
  }
}

std::string ompl_log_text(std::span<const BenchRow> rows, const OmplLogHeader& header) {
  std::ostringstream os;
  write_ompl_log(os, rows, header);
  return os.str();
}

}  // namespace mortonplan
