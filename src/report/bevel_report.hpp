// What a bevel model's static solution writes (docs/bevel.md): the `slices[]` array of the static
// JSON, one object per Tredgold slice, heel first, in SI. The one place it is made; the `static`
// command adds it once the command layer (issue 21) wires bevel models.
#pragma once

#include <nlohmann/json.hpp>

#include "models/bevel_mesh.hpp"

namespace gearopt::report {

// Per slice: cone_distance_m, virtual_teeth (z/cos δ of the pinion, and gear_virtual_teeth),
// equivalent_teeth (the whole teeth of its spur pair), module_m (Tredgold's m_e R/R_e),
// face_width_m, tip_diameter_m and root_diameter_m (of the pinion's equivalent spur gear, from its
// geometry; gear_… for the gear), mean_mesh_stiffness_N_per_m (its part of the mesh stiffness at
// the reference radius), load_share (its mean share of the torque), ste_ptp_m (along its own line
// of action, sampled at the mesh positions), max_line_load_N_per_m.
nlohmann::ordered_json bevelSlicesJson(const BevelMesh& mesh, const BevelStaticResult& result);

}  // namespace gearopt::report
