#include "models/bevel_mesh.hpp"

#include <cmath>

#include "models/static_analysis.hpp"

namespace gearopt {

GearSystem bevelSliceSystem(const GearSystem& system, const BevelGeometry& g, const TredgoldSlice& slice) {
  // The whole face's elasticity choice and the slice's share of the torque, as for any slice.
  GearSystem whole = bevelEquivalentSpur(system, g, slice.module, system.bevel.faceWidth, slice.backlash);
  return sliceSystem(whole, slice.faceWidth);
}

std::vector<double> bevelTorqueShares(const BevelMesh& mesh, double torque) {
  std::vector<double> shares;
  for (const GearSystem& slice : mesh.sliceSystems) shares.push_back(slice.torque / torque);
  return shares;
}

BevelMesh buildBevelMesh(const GearSystem& system, SliceTableCache& cache) {
  BevelMesh m;
  m.geometry = tredgoldSlices(system.bevel);
  m.torqueFactor = 1.0 / std::cos(m.geometry.pinionPitchAngle);
  std::vector<std::shared_ptr<const MeshTables>> tables;
  for (const TredgoldSlice& slice : m.geometry.slices) {
    m.sliceSystems.push_back(bevelSliceSystem(system, m.geometry, slice));
    // Checked below at the bevel's torque, not by each slice at its own.
    GearSystem built = m.sliceSystems.back();
    built.allowImplausible = true;
    tables.push_back(cache.tables(built));
  }
  if (!system.allowImplausible) {
    const std::vector<double> shares = bevelTorqueShares(m, system.torque);
    const std::size_t j = tightestSlice(tables, shares, system.torque);
    checkLoadPlausible(*tables[j], system.torque, "operating.torque", shares[j]);
  }
  m.mesh = buildSlicedMesh(std::move(tables));
  return m;
}

std::vector<Modification> bevelModifications(const GearSystem& system, const BevelMesh& mesh) {
  std::vector<Modification> mods;
  for (std::size_t j = 0; j < mesh.sliceSystems.size(); ++j) {
    GearSystem s = mesh.sliceSystems[j];
    s.modification = system.modification;
    mods.push_back(resolveModification(s, *mesh.mesh.slices[j], s.torque));
  }
  return mods;
}

std::vector<SliceDesign> bevelSliceDesigns(const std::vector<Modification>& modifications) {
  std::vector<SliceDesign> designs;
  designs.reserve(modifications.size());
  for (const Modification& m : modifications) designs.push_back({&m, {}});
  return designs;
}

BevelStaticResult solveBevelStatic(const BevelMesh& mesh, const std::vector<Modification>& modifications,
                                   double torque) {
  StaticScratch scratch;
  BevelStaticResult r;
  solveBevelStatic(mesh, bevelSliceDesigns(modifications), torque, scratch, r);
  return r;
}

void solveBevelStatic(const BevelMesh& mesh, const std::vector<SliceDesign>& designs, double torque,
                      StaticScratch& scratch, BevelStaticResult& r) {
  r.torque = torque;
  solveSlicedStatic(mesh.mesh, designs, torque * mesh.torqueFactor, scratch, r.sliced);
  // θ = θ_v / cos δ₁ = θ_v · torqueFactor.
  r.angularSte.resize(r.sliced.angularSte.size());
  for (std::size_t k = 0; k < r.angularSte.size(); ++k) r.angularSte[k] = r.sliced.angularSte[k] * mesh.torqueFactor;
  r.angularStePtp = r.sliced.angularStePtp * mesh.torqueFactor;
}

GearSystem bevelDriveSystem(const GearSystem& system, const BevelMesh& mesh) {
  GearSystem d = mesh.sliceSystems.front();
  const double c1 = std::cos(mesh.geometry.pinionPitchAngle), c2 = std::cos(mesh.geometry.gearPitchAngle);
  d.pinion.inertia = system.pinion.inertia / (c1 * c1);
  d.gear.inertia = system.gear.inertia / (c2 * c2);
  d.motorInertia = system.motorInertia / (c1 * c1);
  d.inputShaftStiffness = system.inputShaftStiffness / (c1 * c1);
  d.loadInertia = system.loadInertia / (c2 * c2);
  d.outputShaftStiffness = system.outputShaftStiffness / (c2 * c2);
  return d;
}

double bevelSliceRpm(const GearSystem& system, const BevelMesh& mesh, double rpm) {
  return rpm * system.bevel.pinionTeeth / mesh.sliceSystems.front().pinion.teeth;
}

double bevelTransmissionErrorPtp(const BevelMesh& mesh, const std::vector<SliceDesign>& designs, double torque,
                                 StaticScratch& scratch, bool* converged) {
  return slicedTransmissionErrorPtp(mesh.mesh, designs, torque * mesh.torqueFactor, scratch, converged);
}

}  // namespace gearopt
