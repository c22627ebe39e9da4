#pragma once
// CommonRoad 2020a writer; output validates against commonroad-io's XML_commonRoad_XSD.xsd.

#include <filesystem>
#include <string>

#include "mortonplan/core/scenario.hpp"

namespace mortonplan {

std::string write_commonroad_string(const Scenario& scenario);
/// Throws InputError when the file cannot be written.
void write_commonroad(const Scenario& scenario, const std::filesystem::path& file);

}  // namespace mortonplan
