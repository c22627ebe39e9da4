#pragma once
// The cycle model of `mortonplan profile` (docs/hardware.md): the modelled machine (the paper's
// gem5 set-up by default) and the cycles of a run from its instruction and miss counts:
//
//   cycles = Ir                                   one cycle per instruction (2 GHz in-order CPU)
//          + (I1 + D1 misses)  * l2_latency       an L1 miss is answered by L2
//          + L2 misses         * l3_latency       an L2 miss goes on to L3
//          + L3 misses         * memory_latency   an L3 miss goes to DDR3-1600 memory
//          + CAM instructions  * cam latency      (the hardware store only; from the run's stats)
//
// Pure functions, thread-safe.

#include <cstdint>
#include <string>
#include <string_view>

namespace mortonplan {

struct CacheGeometry {
  std::uint64_t bytes = 0;
  unsigned ways = 0;
  unsigned line = 64;  ///< [bytes]
  /// valgrind's "--X1=bytes,ways,line" value.
  std::string valgrind_arg() const;
};

/// The modelled machine (defaults: the paper's gem5 configuration, issue 4).
struct MachineModel {
  double clock_ghz = 2.0;
  CacheGeometry l1i{32 * 1024, 4, 64};
  CacheGeometry l1d{32 * 1024, 8, 64};
  CacheGeometry l2{256 * 1024, 8, 64};
  CacheGeometry l3{8 * 1024 * 1024, 16, 64};
  unsigned l2_latency = 20;       ///< [cycles] added per L1 miss
  unsigned l3_latency = 20;       ///< [cycles] added per L2 miss
  unsigned memory_latency = 100;  ///< [cycles] added per L3 miss: DDR3-1600, ~50 ns at 2 GHz
};

/// Parses "BYTES,WAYS,LINE" (valgrind's cache syntax; size / (ways x line) a power of two, line a
/// power of two in 16..4096, 1..1024 ways); throws InputError "<flag>: ...".
CacheGeometry parse_cache_geometry(std::string_view text, std::string_view flag);

/// A run's modelled cycles, term by term.
struct CycleBreakdown {
  std::uint64_t instructions = 0, l2_access = 0, l3_access = 0, memory = 0, cam = 0;
  std::uint64_t total() const { return instructions + l2_access + l3_access + memory + cam; }
};

/// The cycle model above. cam_cycles: the CAM's charged cycles (0 for software runs).
CycleBreakdown model_cycles(const MachineModel& m, std::uint64_t ir, std::uint64_t l1_misses, std::uint64_t l2_misses,
                            std::uint64_t l3_misses, std::uint64_t cam_cycles);

}  // namespace mortonplan
