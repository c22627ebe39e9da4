#pragma once
// CommonRoad XML reader for format versions 2020a and 2018b (docs/commonroad.md describes the
// mapping of every element, what is tolerated and how uncertain values are made conservative).
//
// Errors: throws InputError with one line "FILE:LINE: <element path>: <what was expected>", e.g.
//   "s.xml:120: dynamicObstacle[id=438]/trajectory/state[3]/time: expected time 4 (one step after the previous state)"
// Thread safety: the functions are reentrant (no shared state).

#include <cstdint>
#include <filesystem>
#include <string_view>

#include "mortonplan/core/files.hpp"
#include "mortonplan/core/scenario.hpp"

namespace mortonplan {

/// Reads a CommonRoad file. Throws InputError on an unreadable/malformed file, unknown
/// commonRoadVersion, a missing required field, a non-numeric/NaN/infinite value, or time steps
/// that do not increase by one; a file over `max_bytes` or holding a NUL byte is refused before it
/// is parsed (core/files.hpp). Scenario::source_file is set to `file`.
Scenario read_commonroad(const std::filesystem::path& file, std::uint64_t max_bytes = kDefaultMaxInputBytes);
/// Same, from text in memory; `name` is used in error messages in place of the file name and
/// stored in Scenario::source_file.
Scenario read_commonroad_string(std::string_view xml, std::string_view name);
/// Reads a scenario file (read_commonroad), first refusing what is not a file: InputError "FILE: no
/// such file" / "FILE: is a directory, expected a scenario file". Scenario::source_file is `file`.
Scenario load_scenario_file(const std::string& file, std::uint64_t max_bytes = kDefaultMaxInputBytes);

}  // namespace mortonplan
