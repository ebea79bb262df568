// The torsional dynamics of a helical face (MODEL.md §5, §9): the 4-DOF or the gear-pair-only
// drive (drive.model) with the mesh of the face's N thin transverse slices (models/helical_static.hpp)
// in parallel on the two gears' rotations, each slice's pairs with their own time-varying secant
// stiffness and separation from the sliced static solution (models/sliced_dynamics.hpp). The
// time-varying mesh stiffness and the STE are the slices' together, so the helix's overlap smooths
// the excitation exactly as it smooths the static STE.
//
// Torsional only (docs/helical.md, "Dynamics"): the drive train is the transverse section's, with
// the model's inertias, shafts and damping; the mesh force is the transverse component along the
// transverse line of action. The axial mesh force F_a = F_t tan β and the tilting moment of the
// load's centre moving across the face are not in the model: they act on bearings and shafts
// GearOpt does not model (axial stiffness, bearing tilt), and a torsional drive has no degree of
// freedom they could drive.
//
// Outputs beside the DynamicResult of the whole mesh (DTE, dynamic factors, spectra, ...): the
// dynamic load of each slice at each mesh position of the reported period (the period with the
// highest tooth load), its line load, and the peak dynamic line load over the face and the cycle
// with where it is (face position, roll angle) and its ratio to the static peak.
#pragma once

#include <vector>

#include "models/helical_static.hpp"
#include "models/sliced_dynamics.hpp"

namespace gearopt {

// Everything a helical dynamic run needs, built once per design: the sliced static solutions at
// `torque` (N·m on the pinion), the dynamic mesh of all slices' pairs and the drive train of
// `system`'s transverse section with the face's mean mesh stiffness. Throws ModelError as the
// slice core does (the key mesh.slices).
SlicedDynamicWorkspace buildHelicalDynamicWorkspace(const GearSystem& system, const HelicalFace& face,
                                                    const HelicalFaceDesign& design, double torque);

struct HelicalDynamicResult {
  DynamicResult dynamic;             // of the whole mesh (all slices' pairs: [pair * positions + k])
  int slices = 0;
  int positions = 0;
  std::vector<double> facePosition;  // y_j of each slice, m
  std::vector<double> rollAngle;     // pinion roll of each position at the face centre, rad
  // [slice * positions + k], of the reported period at the mesh positions.
  std::vector<double> sliceDynamicLoad;  // Σ of the slice's pair loads, N
  std::vector<double> sliceStaticLoad;   // the same in the static solution, N
  std::vector<double> dynamicLineLoad;   // sliceDynamicLoad / b_j, N/m
  // The largest dynamic line load over slices and positions, N/m, and where; the static
  // solution's largest (HelicalStaticResult::peakLineLoad) and their ratio, the dynamic factor of
  // the line load.
  double peakDynamicLineLoad = 0.0;
  double peakDynamicLineLoadPosition = 0.0;  // y, m
  double peakDynamicLineLoadRoll = 0.0;      // pinion roll at the face centre, rad
  double peakStaticLineLoad = 0.0;
  double lineLoadDynamicFactor = 0.0;
};

// The steady state at pinion speed `rpm` (see solveDynamic: numerical trouble is in the result).
HelicalDynamicResult solveHelicalDynamic(const HelicalFace& face, const SlicedDynamicWorkspace& workspace, double rpm,
                                         const DynamicOptions& options = {});

// The per-slice view of `dynamic`, a result of solveDynamic on `mesh` (the face's dynamic mesh,
// mesh.slicePairs pairs per slice): what solveHelicalDynamic adds to solveDynamic's result.
HelicalDynamicResult helicalDynamicView(const HelicalFace& face, const DynamicMesh& mesh, DynamicResult dynamic);

}  // namespace gearopt
