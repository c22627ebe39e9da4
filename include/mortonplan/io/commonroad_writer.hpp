#pragma once
// CommonRoad 2020a writer; output validates against commonroad-io's XML_commonRoad_XSD.xsd for
// every scenario the schema can express (docs/commonroad.md lists the exceptions, e.g. obstacles
// whose first step is not 0). Numbers are written in the shortest fixed notation that reads back
// as the identical double, so read_commonroad_string(write_commonroad_string(s)) == s for
// scenarios produced by the reader and the synthetic generator.
// Thread safety: reentrant.

#include <filesystem>
#include <string>

#include "mortonplan/core/scenario.hpp"

namespace mortonplan {

/// Throws InputError when a value cannot be written (NaN/inf, a goal or initial time that is not
/// a whole time step).
std::string write_commonroad_string(const Scenario& scenario);
/// Written whole or not at all (OutputFile, core/files.hpp: an existing file survives a failed
/// write). Throws InputError "cannot write FILE (<reason>)" when it cannot be written (or as above).
void write_commonroad(const Scenario& scenario, const std::filesystem::path& file);

}  // namespace mortonplan
