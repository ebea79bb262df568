// The helical face in the torsional dynamic model (models/helical_dynamics.hpp): β = 0 is the spur
// dynamics, a mesh of constant stiffness responds statically at any speed, the response converges
// in the number of slices, the slices' loads are the mesh force that drives the gears, and a mesh
// too large for the dynamic model is refused naming mesh.slices.
#include "models/helical_dynamics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "models/continuation.hpp"
#include "tests/figures.hpp"
#include "tests/models/cases.hpp"
#include "tests/models/slice_cases.hpp"

namespace gearopt {
namespace {

using testing::recordFigure;

using testing::relative;
using testing::unmodified;

struct Helical {
  HelicalFace face;
  SlicedDynamicWorkspace w;
};

Helical build(const GearSystem& s, int slices) {
  Helical h{buildHelicalFace(s, slices), {}};
  const HelicalFaceDesign design = helicalFaceDesign(s, h.face, resolveModelProfile(h.face, s.torque));
  h.w = buildHelicalDynamicWorkspace(s, h.face, design, s.torque);
  return h;
}

// --- β = 0: today's spur dynamics ---------------------------------------------------------------------

void expectSpurFaceIsTheSpurDynamically(const GearSystem& s, int N, double ratio) {
  SCOPED_TRACE(s.name + ", N = " + std::to_string(N) + ", ω_m/ω_n = " + std::to_string(ratio));
  const DynamicWorkspace spur = buildDynamicWorkspace(s, s.torque);
  const Helical h = build(s, N);
  const double rpm = rpmAtFrequencyRatio(spur.drive, ratio);
  const DynamicResult a = solveDynamic(spur.drive, spur.mesh, rpm);
  const HelicalDynamicResult b = solveHelicalDynamic(h.face, h.w, rpm);
  ASSERT_TRUE(a.settled && b.dynamic.settled);
  // The static inputs agree to 1e-12 (HelicalStatic.SpurFaceWithAnyNumberOfSlicesIsTheSpur); each
  // orbit is found to the shooting tolerance, 1e-7 of the static deflection, so the outputs agree
  // to a few 1e-7 of their size: 1e-6.
  constexpr double tol = 1e-6;
  for (std::size_t i = 0; i < a.naturalFrequencies.size(); ++i) {
    EXPECT_LE(relative(b.dynamic.naturalFrequencies[i], a.naturalFrequencies[i]), 1e-12);  // k̄ to 1e-12
  }
  EXPECT_LE(relative(b.dynamic.dtePtp, a.dtePtp), tol);
  EXPECT_LE(relative(b.dynamic.dteRms, a.dteRms), tol);
  EXPECT_LE(relative(b.dynamic.dynamicFactor, a.dynamicFactor), tol);
  EXPECT_LE(relative(b.dynamic.dynamicMeshTorqueFactor, a.dynamicMeshTorqueFactor), tol);
  EXPECT_LE(relative(b.dynamic.meshEfficiency, a.meshEfficiency), tol);  // friction on every slice
  // A uniform face: every slice carries 1/N of the spur's load at every position, and the dynamic
  // line-load peak is the spur's largest total load over the face width.
  const auto M = static_cast<std::size_t>(a.positions);
  ASSERT_EQ(b.sliceDynamicLoad.size(), static_cast<std::size_t>(N) * M);
  double peak = 0.0, staticPeak = 0.0;
  for (std::size_t k = 0; k < M; ++k) {
    peak = std::max(peak, a.totalDynamicLoad[k] / s.faceWidth);
    staticPeak = std::max(staticPeak, a.totalStaticLoad[k] / s.faceWidth);
    for (std::size_t j = 0; j < static_cast<std::size_t>(N); ++j) {
      EXPECT_NEAR(b.sliceDynamicLoad[j * M + k] * N, a.totalDynamicLoad[k], tol * a.maxDynamicLoad) << j << " " << k;
    }
  }
  EXPECT_LE(relative(b.peakDynamicLineLoad, peak), tol);
  EXPECT_LE(relative(b.peakStaticLineLoad, staticPeak), 1e-12);  // the static solution's, to round-off
  EXPECT_LE(relative(b.lineLoadDynamicFactor, peak / staticPeak), tol);
}

TEST(HelicalDynamics, SpurFaceIsTheSpurDynamically) {
  // TEST-1 (4-DOF drive, its relief, friction) at the gear-pair resonance and below it; the SI
  // 27/35 pair (HELICAL-1's spur sibling, unmodified) between them.
  const GearSystem test1 = testing::loadCase("TEST-1.IN");
  for (const int N : {1, 3}) {
    for (const double ratio : {0.6, 1.0}) expectSpurFaceIsTheSpurDynamically(test1, N, ratio);
    expectSpurFaceIsTheSpurDynamically(testing::loadCase("SI-27-35.yaml"), N, 0.8);
  }
}

// --- Constant mesh stiffness: the static response at any speed ----------------------------------------

TEST(HelicalDynamics, ConstantStiffnessMeshRespondsStatically) {
  // HELICAL-1's face cut to one axial pitch (ε_β = 1) with the same stiffness per unit length of
  // contact line everywhere (the ideal mesh of HelicalStatic.IdealMeshStiffnessFollowsTheContactLineClosedForm):
  // the contact-line length is constant, so is the mesh stiffness but for the slices' discrete
  // ripple (≤ 2/(N ε_α)), and nothing excites the gears: the dynamic pair loads are the static
  // ones. Gear-pair drive, friction off (the static balance has none).
  GearSystem s = unmodified(testing::loadCase("HELICAL-1.yaml"));
  s.contactExtension = false;
  s.meshPositions = 120;
  s.driveModel = DriveModel::GearPair;
  s.faceWidth = 3.14159265358979323846 * s.module / std::sin(s.face.helix.angle);
  double previous = 1.0;
  for (const int N : {48, 192}) {
    const HelicalFace face = buildHelicalFace(s, N);
    const Modification none;
    const std::vector<SliceDesign> designs(face.layout.size(), SliceDesign{&none, {}});
    SlicedDynamicWorkspace w =
        buildSlicedDynamicWorkspace(transverseSection(s), testing::idealMesh(face), designs, s.torque, "mesh.slices");
    w.drive.friction = false;
    const auto& k = w.modified.meshStiffness;
    const double ripple = (*std::max_element(k.begin(), k.end()) - *std::min_element(k.begin(), k.end())) /
                          w.modified.meanMeshStiffness;
    double worst = 0.0;
    for (const double ratio : {0.5, 1.0, 1.5}) {
      SCOPED_TRACE("N = " + std::to_string(N) + ", ω_m/ω_n = " + std::to_string(ratio));
      const DynamicResult r = solveDynamic(w.drive, w.mesh, rpmAtFrequencyRatio(w.drive, ratio));
      ASSERT_TRUE(r.settled);
      double deviation = 0.0;
      for (std::size_t i = 0; i < r.dynamicLoad.size(); ++i) {
        deviation = std::max(deviation, std::abs(r.dynamicLoad[i] - r.staticLoad[i]));
      }
      deviation /= r.maxStaticLoad;
      // What is left is the response to the stiffness ripple: at most the ripple times the
      // resonant amplification 1/(2ζ) of the gear-pair mode (ζ the mesh damping ratio).
      EXPECT_LE(deviation, ripple / (2.0 * s.meshDampingRatio));
      worst = std::max(worst, deviation);
    }
    recordFigure("ripple_N" + std::to_string(N), ripple);
    recordFigure("deviation_N" + std::to_string(N), worst);
    EXPECT_LT(worst, previous);  // tending to the static loads as the ripple vanishes
    previous = worst;
  }
}

// --- Convergence in N ---------------------------------------------------------------------------------

TEST(HelicalDynamics, ConvergesInTheNumberOfSlices) {
  // HELICAL-1 as given (4-DOF drive, friction), below the resonance (where harmonic 2 meets the
  // gear-pair mode) and at it: 24, 48 (the default) and 96 slices.
  const GearSystem s = testing::loadCase("HELICAL-1.yaml");
  for (const double ratio : {0.5, 1.0}) {
    SCOPED_TRACE("ω_m/ω_n = " + std::to_string(ratio));
    std::vector<HelicalDynamicResult> r;
    for (const int N : {24, 48, 96}) {
      const Helical h = build(s, N);
      r.push_back(solveHelicalDynamic(h.face, h.w, rpmAtFrequencyRatio(h.w.drive, ratio)));
      ASSERT_TRUE(r.back().dynamic.settled);
      const std::string tag = "ratio" + std::to_string(static_cast<int>(10 * ratio)) + "_N" + std::to_string(N);
      recordFigure(tag + "_dynamic_factor", r.back().dynamic.dynamicFactor);
      recordFigure(tag + "_dte_rms_um", r.back().dynamic.dteRms * 1e6);
      recordFigure(tag + "_peak_line_load_N_per_mm", r.back().peakDynamicLineLoad * 1e-3);
      recordFigure(tag + "_line_load_factor", r.back().lineLoadDynamicFactor);
    }
    const HelicalDynamicResult &n24 = r[0], &n48 = r[1], &n96 = r[2];
    // The STE at 48 slices is within 0.9 % of 96's (HelicalStatic.ConvergesInTheNumberOfSlices) and
    // the response follows its excitation: measured 48 against 96 ≤ 0.05 % (dynamic factor), 0.25 %
    // (RMS DTE), 0.1 % (line-load peak and factor; docs/helical.md, the slices' normal-section
    // compliance); the tolerances leave room for the speed, which moves with the mean stiffness (0.03 %).
    EXPECT_LE(relative(n48.dynamic.dynamicFactor, n96.dynamic.dynamicFactor), 0.005);
    EXPECT_LE(relative(n48.dynamic.dteRms, n96.dynamic.dteRms), 0.01);
    EXPECT_LE(relative(n48.peakDynamicLineLoad, n96.peakDynamicLineLoad), 0.005);
    EXPECT_LE(relative(n48.lineLoadDynamicFactor, n96.lineLoadDynamicFactor), 0.005);
    // And the coarser face is further off: RMS DTE converging from 24 slices (0.8 % off) on.
    EXPECT_GT(relative(n24.dynamic.dteRms, n96.dynamic.dteRms), relative(n48.dynamic.dteRms, n96.dynamic.dteRms));
  }
}

// --- The slices' loads are the mesh force ---------------------------------------------------------------

TEST(HelicalDynamics, SliceLoadsAreTheMeshForceAtEveryStep) {
  // HELICAL-1 on the gear-pair drive, friction off, at the resonance (no back contact): at every
  // integrator step of the orbit the pinion obeys J₁ q̈₁ = T_M − R_b1 Σ_j Σ_p λ′_jp W_jp, the
  // slices' pair loads summed slice by slice; and at every position of the reported period the
  // result's slice loads add up to its total mesh load.
  GearSystem s = testing::loadCase("HELICAL-1.yaml");
  s.driveModel = DriveModel::GearPair;
  Helical h = build(s, kDefaultFaceSlices);
  h.w.drive.friction = false;
  const double rpm = rpmAtFrequencyRatio(h.w.drive, 1.0);
  const HelicalDynamicResult r = solveHelicalDynamic(h.face, h.w, rpm);
  ASSERT_TRUE(r.dynamic.settled);
  ASSERT_FALSE(r.dynamic.backContact);
  const auto M = static_cast<std::size_t>(r.positions), N = static_cast<std::size_t>(r.slices);
  for (std::size_t k = 0; k < M; ++k) {
    double sum = 0.0;
    for (std::size_t j = 0; j < N; ++j) sum += r.sliceDynamicLoad[j * M + k];
    EXPECT_NEAR(sum, r.dynamic.totalDynamicLoad[k], 1e-12 * r.dynamic.totalDynamicLoad[k]) << k;  // sums reordered
  }
  const MeshExcitation x = buildExcitation(h.w.mesh, r.dynamic.stepsPerPeriod);
  const TorsionalIntegrator integ(h.w.drive, x, rpm);
  PeriodTrace trace;
  trace.resize(x.steps, x.pairs);
  TorsionalState y = r.dynamic.end.start;
  integ.period(y, r.dynamic.end.loadTorque, &trace);
  const double rb1 = h.w.drive.baseRadiusPinion, T = h.w.drive.motorTorque;
  const int P = h.w.mesh.slicePairs;
  double worst = 0.0;
  for (int n = 0; n <= x.steps; ++n) {
    const MeshSample& smp = trace.sample[static_cast<std::size_t>(n)];
    double torque = 0.0;
    for (std::size_t j = 0; j < N; ++j) {
      double slice = 0.0;  // Σ_p λ′ W of slice j
      for (int p = 0; p < P; ++p) {
        const std::size_t pair = j * static_cast<std::size_t>(P) + static_cast<std::size_t>(p);
        slice += x.lambda[static_cast<std::size_t>(2 * n) * static_cast<std::size_t>(x.pairs) + pair] * smp.load[pair];
      }
      torque += rb1 * slice;
    }
    const double inertial = T - h.w.drive.inertia[1] * trace.acceleration[static_cast<std::size_t>(n)][1];
    worst = std::max(worst, std::abs(torque - inertial) / T);
  }
  // Round-off of sums over 240 pairs and of J₁ q̈₁ against T: 1e-12 of the torque.
  EXPECT_LE(worst, 1e-12);
}

// --- Input errors ----------------------------------------------------------------------------------------

TEST(HelicalDynamics, TooManyPairsNameTheModelsSliceKey) {
  // A spur face through the helical path (identical slices share one table: cheap) with more pairs
  // than the dynamic model takes: refused naming mesh.slices, the key the model gave.
  GearSystem s = testing::loadCase("SI-27-35.yaml");
  const HelicalFace face = buildHelicalFace(s, 1);
  const int pairsPerSlice = face.mesh.slices.front()->pairs;
  const int slices = kMaxDynamicPairs / pairsPerSlice + 1;
  const HelicalFace many = buildHelicalFace(s, slices);
  const HelicalFaceDesign design = helicalFaceDesign(s, many, resolveModelProfile(many, s.torque));
  try {
    (void)buildHelicalDynamicWorkspace(s, many, design, s.torque);
    FAIL() << "no error for " << slices << " slices";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.field(), "mesh.slices");
  }
}

}  // namespace
}  // namespace gearopt
