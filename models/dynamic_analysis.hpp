// The 4-DOF torsional model (MODEL.md §5): motor, pinion, gear, load.
#pragma once

#include <vector>

#include "models/geometry.hpp"

namespace gearopt {

// Natural frequencies (Hz) of the undamped 4-DOF system with the mean mesh stiffness, ascending;
// the rigid-body mode (0 Hz) is left out.
std::vector<double> naturalFrequencies(const GearSystem& system, const MeshGeometry& geometry,
                                       double meanMeshStiffness);

}  // namespace gearopt
