// The dynamic model of a sliced mesh (models/sliced_dynamics.hpp): N identical slices are the one
// spur in the dynamic response (4-DOF and gear-pair drives, friction on), and at a speed far below
// the gear-pair mode the bevel pair's slices tend to their static loads.
#include "models/sliced_dynamics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "models/bevel_mesh.hpp"
#include "models/continuation.hpp"
#include "tests/models/cases.hpp"
#include "tests/models/slice_cases.hpp"

namespace gearopt {
namespace {

using testing::relative;

void expectSlicesAreTheSpurDynamically(const GearSystem& s, int N, double rpm) {
  SCOPED_TRACE(s.name + ", N = " + std::to_string(N) + ", " + std::to_string(rpm) + " rpm");
  const DynamicWorkspace spur = buildDynamicWorkspace(s, s.torque);
  SliceTableCache cache;
  std::vector<std::shared_ptr<const MeshTables>> slices;
  for (int j = 0; j < N; ++j) slices.push_back(cache.tables(sliceSystem(s, s.faceWidth / N)));
  const SlicedMesh mesh = buildSlicedMesh(slices);
  const Modification mod = resolveModification(s, *slices[0], s.torque);
  const std::vector<SliceDesign> designs(static_cast<std::size_t>(N), SliceDesign{&mod, {}});
  const SlicedDynamicWorkspace w = buildSlicedDynamicWorkspace(s, mesh, designs, s.torque, "mesh.slices");
  EXPECT_EQ(w.mesh.pairs, N * spur.mesh.pairs);
  // The drive trains agree: the slices' mean stiffness is the spur's to round-off.
  ASSERT_EQ(w.drive.naturalFrequencies.size(), spur.drive.naturalFrequencies.size());
  for (std::size_t i = 0; i < w.drive.naturalFrequencies.size(); ++i) {
    EXPECT_LE(relative(w.drive.naturalFrequencies[i], spur.drive.naturalFrequencies[i]), 1e-12);
  }
  const DynamicResult a = solveDynamic(spur.drive, spur.mesh, rpm);
  const DynamicResult b = solveDynamic(w.drive, w.mesh, rpm);
  ASSERT_TRUE(a.settled && b.settled);
  // The inputs agree to ~1e-12; each orbit is found to the shooting tolerance 1e-7 of the static
  // deflection, so the outputs agree to a few 1e-7 of their size: 1e-6.
  constexpr double tol = 1e-6;
  EXPECT_LE(relative(b.dtePtp, a.dtePtp), tol);
  EXPECT_LE(relative(b.dteRms, a.dteRms), tol);
  EXPECT_LE(relative(b.maxDynamicLoad * N, a.maxDynamicLoad), tol);  // each slice's pair carries 1/N
  EXPECT_LE(relative(b.dynamicFactor, a.dynamicFactor), tol);
  EXPECT_LE(relative(b.dynamicMeshTorqueFactor, a.dynamicMeshTorqueFactor), tol);
  EXPECT_LE(relative(b.meshEfficiency, a.meshEfficiency), tol);  // friction on each slice's pairs
  EXPECT_EQ(b.contactLoss, a.contactLoss);
  ASSERT_EQ(a.dte.size(), b.dte.size());
  for (std::size_t k = 0; k < a.dte.size(); ++k) {
    EXPECT_NEAR(b.dte[k], a.dte[k], tol * a.dtePtp + tol * std::abs(a.dte[k])) << k;
    EXPECT_NEAR(b.totalDynamicLoad[k], a.totalDynamicLoad[k], tol * a.maxDynamicLoad) << k;
  }
}

TEST(SlicedDynamics, IdenticalSlicesAreTheSpur) {
  // TEST-1 (4-DOF drive, relief, friction) near its gear-pair resonance and away from it.
  const GearSystem test1 = testing::loadCase("TEST-1.IN");
  for (const double rpm : {4000.0, 9000.0}) expectSlicesAreTheSpurDynamically(test1, 3, rpm);
  // The gear-pair model, light damping, at the primary resonance where the teeth separate.
  const GearSystem kb = testing::loadCase("KB-50-50-gear-pair.yaml");
  const DynamicWorkspace w = buildDynamicWorkspace(kb, kb.torque);
  for (const int N : {2, 4}) expectSlicesAreTheSpurDynamically(kb, N, rpmAtFrequencyRatio(w.drive, 0.9));
}

TEST(SlicedDynamics, BevelSlicesTendToTheirStaticLoadsAtLowSpeed) {
  // The published bevel pair, gear-pair drive, no friction (friction torques are not in the
  // static balance). As the speed falls the dynamic pair loads, the DTE and the mesh torque tend to
  // the static ones; what remains at a low speed is the ringing of the gear-pair mode after each
  // pair's entry (a step of the mesh stiffness), decaying at the mesh damping ratio — as for one
  // spur mesh (DynamicMeshTorqueFactor.TendsToOneAtLowSpeedAndRisesNearResonance).
  const GearSystem s = testing::loadCase("BEVEL-32-32.yaml");
  SliceTableCache cache;
  const BevelMesh mesh = buildBevelMesh(s, cache);
  const std::vector<Modification> mods = bevelModifications(s, mesh);
  std::vector<SliceDesign> designs;
  for (const Modification& m : mods) designs.push_back({&m, {}});
  const double torque = s.torque * mesh.torqueFactor;
  SlicedDynamicWorkspace w = buildSlicedDynamicWorkspace(bevelDriveSystem(s, mesh), mesh.mesh, designs, torque, "bevel.slices");
  w.drive.friction = false;
  EXPECT_EQ(w.mesh.slicePairs * 3, w.mesh.pairs);
  double previous = 1.0;
  for (const double ratio : {0.01, 0.003, 0.001}) {
    SCOPED_TRACE("ratio " + std::to_string(ratio));
    const DynamicResult r = solveDynamic(w.drive, w.mesh, rpmAtFrequencyRatio(w.drive, ratio));
    ASSERT_TRUE(r.settled);
    EXPECT_FALSE(r.contactLoss);
    double load = 0.0, dte = 0.0, balance = 0.0;
    for (std::size_t i = 0; i < r.dynamicLoad.size(); ++i) load = std::max(load, std::abs(r.dynamicLoad[i] - r.staticLoad[i]));
    for (std::size_t k = 0; k < r.dte.size(); ++k) {
      dte = std::max(dte, std::abs(r.dte[k] - r.ste[k]));
      // Σ λ′ W R_ref: the slices' loads together against the applied virtual torque T/cos δ₁.
      double t = 0.0;
      for (int p = 0; p < w.mesh.pairs; ++p) {
        const std::size_t i = static_cast<std::size_t>(p) * static_cast<std::size_t>(w.mesh.positions) + k;
        t += r.dynamicLoad[i] * w.mesh.lambda[i] * w.drive.baseRadiusPinion;
      }
      balance = std::max(balance, std::abs(t - torque));
    }
    // Each against its own scale: the largest pair load, the static deflection, the torque.
    const double deflection = *std::max_element(r.ste.begin(), r.ste.end());
    const double worst = std::max({load / r.maxStaticLoad, dte / deflection, balance / torque,
                                   r.dynamicMeshTorqueFactor - 1.0});
    EXPECT_LT(worst, previous);  // converging on the static solution
    previous = worst;
  }
  // At ω_m/ω_n = 0.001: within 1 % (the ringing has decayed to that; 1.0052 for KB-50-50's spur
  // at 10 rpm, ratio 0.003).
  EXPECT_LT(previous, 0.01);
  // The bevel pinion speed maps to the slices' so that the mesh frequency is the bevel's.
  EXPECT_NEAR(meshFrequency(mesh.mesh.slices[0]->geometry, bevelSliceRpm(s, mesh, 1000.0)), 32 * 1000.0 / 60.0, 1e-9);
}

}  // namespace
}  // namespace gearopt
