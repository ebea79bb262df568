// The DANST test cases as the application reads them (configs/gears/), for physics tests and
// benchmarks.
#pragma once

#include <string>

#include "models/gear_system.hpp"
#include "src/io/model_loader.hpp"

namespace gearopt::testing {

inline GearSystem loadCase(const std::string& file) {
  return io::loadModel(std::string(GEAROPT_SOURCE_DIR) + "/configs/gears/" + file).system;
}

}  // namespace gearopt::testing
