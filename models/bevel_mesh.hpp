// A straight bevel pair solved on its Tredgold slices (MODEL.md §9): each slice's equivalent spur
// pair, the slices' shared tables (models/slices.hpp) and the static solution in the bevel's own
// terms. Pure physics, no I/O.
//
// The equivalent spur pair of a slice (docs/modelling-choices.md, "Bevel slices"):
//   - its teeth are the virtual numbers z_v = z/cos δ rounded to the nearest integer z′ (the spur
//     model cuts whole teeth); the module is stretched to m′ = m (z_v1 + z_v2)/(z′1 + z′2), so the
//     virtual centre distance, and for a ratio 1 both virtual pitch circles, stay Tredgold's;
//   - its tooth proportions (addendum, clearance, tool edge radius, profile shift) are the bevel's
//     in lengths of the slice's module m, i.e. scaled by m/m′ in modules of m′: the tip and root
//     circles are Tredgold's m (z_v ± …) whenever z′ m′ = z_v m (every slice of a ratio-1 pair);
//   - its face width is the slice's, its backlash the heel's normal backlash scaled to the slice.
// All slices share the bevel pinion's rotation θ; the virtual pinions turn by θ_v = θ cos δ₁ (the
// back cone's development keeps the pitch-line arc, R sin δ θ = R tan δ θ_v), the same angle for
// every slice, which is what the slice core solves for. The bevel pinion torque T is carried as
// T/cos δ₁ on the virtual pinion: the tangential load T/(R sin δ₁) at each slice's pitch circle.
#pragma once

#include <memory>
#include <vector>

#include "models/bevel.hpp"
#include "models/gear_system.hpp"
#include "models/modification.hpp"
#include "models/slices.hpp"

namespace gearopt {

// The equivalent spur pair of `slice` of the bevel model `system` (system.bevel active), with the
// whole face's elasticity choice (sliceSystem) and its share of the virtual pinion torque. Its
// `bevel` is inactive: the single-mesh machinery accepts it.
GearSystem bevelSliceSystem(const GearSystem& system, const BevelGeometry& geometry, const TredgoldSlice& slice);

struct BevelMesh {
  BevelGeometry geometry;
  std::vector<GearSystem> sliceSystems;   // heel first
  SlicedMesh mesh;                        // R_ref: the heel slice's virtual pinion base radius
  double torqueFactor = 1.0;              // virtual pinion torque per bevel pinion torque, 1/cos δ₁
};

// Each slice's torque (its system's: a share of T/cos δ₁) over the bevel's `torque`, the one the
// slices were built at.
std::vector<double> bevelTorqueShares(const BevelMesh& mesh, double torque);

// The slices of `system` (bevel active), their tables from `cache` (equal slices built once).
// Throws ModelError for a pair or a slice that cannot be built.
BevelMesh buildBevelMesh(const GearSystem& system, SliceTableCache& cache);

// The model's profile modification on every slice, each resolved on its own tables (roll-angle
// and percentage starts follow the slice's geometry; amounts are lengths, the same on every
// slice), at the slice's share of the virtual torque (conventional relief = its deflection).
std::vector<Modification> bevelModifications(const GearSystem& system, const BevelMesh& mesh);

struct BevelStaticResult {
  double torque = 0.0;                 // bevel pinion torque T, N·m
  SlicedStaticResult sliced;           // on the equivalent spur pairs at T/cos δ₁
  std::vector<double> angularSte;      // of the bevel pinion, θ = θ_v/cos δ₁, rad
  double angularStePtp = 0.0;          // rad
};

// The static solution of the bevel pair at pinion torque `torque` (N·m), one modification per
// slice (bevelModifications).
BevelStaticResult solveBevelStatic(const BevelMesh& mesh, const std::vector<Modification>& modifications,
                                   double torque);

// The slices' designs for `modifications` (one per slice, no lead separation): they point into it.
std::vector<SliceDesign> bevelSliceDesigns(const std::vector<Modification>& modifications);

// The same solution for `designs` (bevelSliceDesigns) into `result` on `scratch`, both reused
// between calls (an interactive redraw): no allocation once they have held a solution of this
// mesh, and bit for bit the call above's result whatever `result` held before.
void solveBevelStatic(const BevelMesh& mesh, const std::vector<SliceDesign>& designs, double torque,
                      StaticScratch& scratch, BevelStaticResult& result);

// The bevel model's drive in the slices' rotation, for the dynamic model (models/sliced_dynamics.hpp):
// the heel slice's equivalent spur pair with the inertias seen from the virtual gears,
// J_v = J/cos² δ (θ_v = θ cos δ keeps the kinetic energy), motor and input shaft on the pinion
// side by cos² δ₁, load and output shaft by cos² δ₂; damping, drive model and solution settings
// the model's.
GearSystem bevelDriveSystem(const GearSystem& system, const BevelMesh& mesh);

// The virtual pinions' speed for bevel pinion speed `rpm`: the one whose mesh frequency
// z′₁ n_v/60 is the bevel's z₁ n/60 (the virtual teeth are rounded to z′₁, so this is
// rpm z₁/z′₁ ≈ rpm cos δ₁).
double bevelSliceRpm(const GearSystem& system, const BevelMesh& mesh, double rpm);

// The optimiser's call: PTP of the linear STE at R_ref, allocation-free with a reused scratch.
double bevelTransmissionErrorPtp(const BevelMesh& mesh, const std::vector<SliceDesign>& designs, double torque,
                                 StaticScratch& scratch, bool* converged = nullptr);

}  // namespace gearopt
