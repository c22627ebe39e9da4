#include "mortonplan/eval/cycle_model.hpp"

#include <optional>
#include <vector>

#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"

namespace mortonplan {
namespace {

bool power_of_two(std::uint64_t v) { return v != 0 && (v & (v - 1)) == 0; }

std::uint64_t parse_u64(std::string_view text, std::string_view flag, std::string_view what) {
  if (text.empty()) throw InputError(std::string(flag) + ": empty " + std::string(what));
  const std::optional<std::uint64_t> v = parse_unsigned(text);
  if (!v)
    throw InputError(std::string(flag) + ": " + std::string(what) + " '" + std::string(text) +
                     "' is not a non-negative integer");
  return *v;
}

}  // namespace

std::string CacheGeometry::valgrind_arg() const {
  return std::to_string(bytes) + "," + std::to_string(ways) + "," + std::to_string(line);
}

CacheGeometry parse_cache_geometry(std::string_view text, std::string_view flag) {
  const std::vector<std::string_view> parts = split(text, ',');
  if (parts.size() != 3)
    throw InputError(std::string(flag) + ": expected BYTES,WAYS,LINE (e.g. 262144,8,64), got '" + std::string(text) +
                     "'");
  CacheGeometry g;
  g.bytes = parse_u64(parts[0], flag, "size");
  const std::uint64_t ways = parse_u64(parts[1], flag, "associativity");
  const std::uint64_t line = parse_u64(parts[2], flag, "line size");
  if (ways == 0 || ways > 1024) throw InputError(std::string(flag) + ": associativity must be 1..1024");
  if (line < 16 || line > 4096 || !power_of_two(line))
    throw InputError(std::string(flag) + ": line size must be a power of two in 16..4096");
  if (g.bytes == 0 || g.bytes % (ways * line) != 0 || !power_of_two(g.bytes / (ways * line)))
    throw InputError(std::string(flag) + ": size / (associativity x line) must be a power of two (valgrind's rule)");
  g.ways = unsigned(ways);
  g.line = unsigned(line);
  return g;
}

CycleBreakdown model_cycles(const MachineModel& m, std::uint64_t ir, std::uint64_t l1_misses, std::uint64_t l2_misses,
                            std::uint64_t l3_misses, std::uint64_t cam_cycles) {
  return {ir, l1_misses * m.l2_latency, l2_misses * m.l3_latency, l3_misses * m.memory_latency, cam_cycles};
}

}  // namespace mortonplan
