#pragma once
// CommonRoad XML reader for format versions 2020a and 2018b.
// Errors: throws InputError with one line "FILE:LINE: <element path>: <what was expected>".

#include <filesystem>
#include <string_view>

#include "mortonplan/core/scenario.hpp"

namespace mortonplan {

/// Reads a CommonRoad file. Throws InputError on an unreadable/malformed file, unknown
/// commonRoadVersion, a missing required field, a non-numeric/NaN/infinite value, or time steps
/// that do not increase by one.
Scenario read_commonroad(const std::filesystem::path& file);
/// Same, from text in memory; `name` is used in error messages in place of the file name.
Scenario read_commonroad_string(std::string_view xml, std::string_view name);

}  // namespace mortonplan
