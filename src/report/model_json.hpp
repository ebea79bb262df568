// A validated model as JSON in SI units (`gearopt convert --json`): what GearOpt computes with,
// after unit conversion, for checking a model or feeding other tools.
#pragma once

#include <nlohmann/json.hpp>

#include "models/gear_system.hpp"

namespace gearopt::report {

nlohmann::ordered_json systemJson(const GearSystem& system);

}  // namespace gearopt::report
