// --set KEY=VALUE: edits of a loaded model tree, in the model's own units.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "src/io/model_tree.hpp"

namespace gearopt::io {

// Applies one `KEY=VALUE` (the option's argument) to the tree; the value's origin becomes the
// option, so messages read `--set KEY=VALUE: …`. An unknown or unsettable key, or a malformed
// argument, is added to tree.problems. Giving one of two alternatives drops the other:
// start_percent and start_roll_deg; setting mesh.center_distance_extension drops a legacy
// center_distance_code, so the centre distance is standard + the new extension.
void applyOverride(ModelTree& tree, std::string_view assignment);

void applyOverrides(ModelTree& tree, const std::vector<std::string>& assignments);

}  // namespace gearopt::io
