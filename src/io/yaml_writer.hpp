// Writing a model tree as a YAML model (`gearopt convert`).
#pragma once

#include <string>
#include <string_view>

#include "src/io/model_tree.hpp"

namespace gearopt::io {

// The tree as a YAML model in its source units: every key it holds, in schema order, numbers in
// their shortest exact form (so loading the text gives the same GearSystem), each value with a
// comment giving its unit and, for legacy input, the DANST-PC name and line it came from.
// `header` lines are written first as comments. The tree should have passed buildGearSystem;
// values that do not parse are written as they are.
std::string writeYamlModel(const ModelTree& tree, std::string_view header);

}  // namespace gearopt::io
