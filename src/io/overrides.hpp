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
//
// A key may also be given in SI with the JSON documents' unit suffix, as the results name it
// (`modification.pinion.amount_m`, `pinion.youngs_modulus_Pa`, `operating.torque_Nm`,
// `pinion.inertia_kg_m2`, `drive.input_shaft_stiffness_Nm_per_rad`, `cutter.module_m`,
// `operating.lubricant_viscosity_Pa_s`): its value is converted into the model's unit and set on
// the key itself, so a relief a search returned in metres can be fed back as it is. A suffix that
// does not match the key's quantity is an unknown key.
void applyOverride(ModelTree& tree, std::string_view assignment);

void applyOverrides(ModelTree& tree, const std::vector<std::string>& assignments);

}  // namespace gearopt::io
