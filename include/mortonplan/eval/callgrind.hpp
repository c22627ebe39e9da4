#pragma once
// valgrind's callgrind as the counter of `mortonplan profile` (docs/hardware.md): the command line
// of one cache-simulating pass and the reader of its output file. Pure functions, thread-safe.
//
// Counting starts switched off (--collect-atstart=no) and flips on each entry to and exit from a
// function matching one of the pass's toggle patterns (callgrind's --toggle-collect: wildcards *
// and ? on demangled names): with run_planner as the first pattern, only its instructions count,
// and inside a second matching function (the CAM's emulation, a "free" function) counting is off
// again. The toggled functions must therefore not call one another.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "mortonplan/eval/cycle_model.hpp"

namespace mortonplan {

/// Event totals of one callgrind output file.
struct CallgrindCounts {
  std::uint64_t ir = 0, dr = 0, dw = 0;           ///< instructions, data reads, data writes
  std::uint64_t i1mr = 0, d1mr = 0, d1mw = 0;     ///< L1 misses
  std::uint64_t llimr = 0, lldmr = 0, lldmw = 0;  ///< last-level misses
  std::uint64_t scope_ir = 0;                     ///< instructions inside functions named scope*
  std::uint64_t l1_misses() const { return i1mr + d1mr + d1mw; }
  std::uint64_t ll_misses() const { return llimr + lldmr + lldmw; }
};

/// One callgrind pass with cache simulation.
struct CallgrindPass {
  std::string valgrind = "valgrind";  ///< the binary (searched in PATH)
  CacheGeometry l1i, l1d;
  CacheGeometry last_level;          ///< valgrind's LL: the L2 or the L3 of the modelled machine
  std::vector<std::string> toggles;  ///< --toggle-collect patterns (see above)
  std::filesystem::path out_file;    ///< --callgrind-out-file
};

/// valgrind's argv for the pass, up to (not including) the program and its arguments. The output
/// is written uncompressed (--compress-strings=no --compress-pos=no), as parse_callgrind needs.
std::vector<std::string> callgrind_argv(const CallgrindPass& pass);

/// True when the demangled function `name` lies in `scope`, a prefix of qualified names such as
/// "mortonplan::memo_policy::": the name starts with it, or the scope follows a space outside any
/// brackets, as in a function template's name, which the demangler begins with its return type
/// ("std::optional<unsigned int> mortonplan::memo_policy::CamMemo::nearest<...>(...)"). A type in
/// a template argument or a parameter list does not count. False for an empty scope.
bool in_callgrind_scope(std::string_view name, std::string_view scope);

/// Reads a callgrind output file written with --compress-strings=no --compress-pos=no. scope_ir
/// counts the instructions executed inside any function in `scope` (in_callgrind_scope: its own
/// and those of everything it calls, counted once). Throws InputError naming the file when it is
/// missing or malformed.
CallgrindCounts parse_callgrind(const std::filesystem::path& file, std::string_view scope = "");

}  // namespace mortonplan
