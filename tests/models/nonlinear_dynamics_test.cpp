// The nonlinear-dynamics views (MODEL.md §10): the gear-pair-only model and its limit in the 4-DOF
// model, the dynamic mesh-torque factor, continuation sweeps up and down and their jumps, the
// Poincaré section and the phase portrait.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "models/continuation.hpp"
#include "models/dynamic_analysis.hpp"
#include "tests/models/cases.hpp"

namespace gearopt {
namespace {

constexpr double kPi = std::numbers::pi;

std::vector<double> ratioSpeeds(const DriveTrain& d, double from, double to, int points) {
  std::vector<double> rpms;
  for (int i = 0; i < points; ++i) rpms.push_back(rpmAtFrequencyRatio(d, from + (to - from) * i / (points - 1)));
  return rpms;
}

TEST(GearPairModel, OneModeAtTheClosedFormFrequencyWithTheMeshDampingRatio) {
  const GearSystem s = testing::loadCase("KB-50-50-gear-pair.yaml");
  ASSERT_EQ(s.driveModel, DriveModel::GearPair);
  const DynamicWorkspace w = buildDynamicWorkspace(s, s.torque);
  ASSERT_EQ(w.drive.modes.size(), 1u);
  const double k = w.mesh.meanMeshStiffness;
  const double rb1 = w.drive.baseRadiusPinion, rb2 = w.drive.baseRadiusGear;
  const double fn = std::sqrt(k * (rb1 * rb1 / s.pinion.inertia + rb2 * rb2 / s.gear.inertia)) / (2 * kPi);
  EXPECT_NEAR(w.drive.modes[0].frequency, fn, 1e-12 * fn);  // the same formula: round-off
  EXPECT_EQ(w.drive.modes[0].kind, ModeKind::GearPair);
  EXPECT_NEAR(w.drive.modes[0].dampingRatio, s.meshDampingRatio, 1e-12);
  EXPECT_NEAR(gearPairModeFrequency(w.drive), fn, 1e-12 * fn);
  EXPECT_NEAR(frequencyRatioAt(w.drive, rpmAtFrequencyRatio(w.drive, 0.83)), 0.83, 1e-12);
  // The choice of docs/modelling-choices.md: twice the blank's inertia puts the mode inside the
  // tested 500–4000 rpm (mesh frequency 417–3333 Hz).
  EXPECT_GT(fn, 417.0);
  EXPECT_LT(fn, 3333.0);
}

// The gear pair alone is the limit of the 4-DOF model whose motor and load are so heavy that they
// turn at constant speed and whose shafts are so soft that their torque is constant: input torque
// on the pinion, braking torque on the gear. (Rigid shafts would instead lock the pinion to the
// heavy motor: a speed-driven pair, another model.) With the shaft modes at a hundredth of the
// gear-pair mode the shaft torques vary by k_s δθ, some 10⁻⁴ of the mesh's, so the two models
// agree to 0.2 % (the tolerance; the mesh-frequency shift is (k_s/k̄R_b²) ≈ 10⁻⁴).
TEST(GearPairModel, EqualsTheFourDofModelWithSoftShaftsAndHeavyMotorAndLoad) {
  const GearSystem pair = testing::loadCase("KB-50-50-gear-pair.yaml");
  GearSystem drive = pair;
  drive.driveModel = DriveModel::FourDof;
  drive.motorInertia = 1e3 * pair.pinion.inertia;
  drive.loadInertia = 1e3 * pair.gear.inertia;
  const DynamicWorkspace a = buildDynamicWorkspace(pair, pair.torque);
  const double fn = gearPairModeFrequency(a.drive);
  // Shaft modes near 1 % of the gear-pair mode: k_s ≈ (2π f)² J with J the pair's inertia.
  const double ks = std::pow(2 * kPi * 0.01 * fn, 2) * pair.pinion.inertia;
  drive.inputShaftStiffness = ks;
  drive.outputShaftStiffness = ks;
  const DynamicWorkspace b = buildDynamicWorkspace(drive, drive.torque);
  ASSERT_EQ(b.drive.modes.size(), 3u);
  EXPECT_NEAR(gearPairModeFrequency(b.drive), fn, 1e-3 * fn);
  for (const double ratio : {0.3, 0.6, 1.3}) {
    const double rpm = rpmAtFrequencyRatio(a.drive, ratio);
    const DynamicResult ra = solveDynamic(a.drive, a.mesh, rpm);
    const DynamicResult rb = solveDynamic(b.drive, b.mesh, rpm);
    ASSERT_TRUE(ra.settled && rb.settled) << ratio;
    EXPECT_NEAR(ra.maxDynamicLoad, rb.maxDynamicLoad, 2e-3 * rb.maxDynamicLoad) << ratio;
    EXPECT_NEAR(ra.dteRms, rb.dteRms, 2e-3 * rb.dteRms) << ratio;
    EXPECT_NEAR(ra.dtePtp, rb.dtePtp, 2e-3 * rb.dtePtp) << ratio;
    EXPECT_NEAR(ra.dynamicMeshTorqueFactor, rb.dynamicMeshTorqueFactor, 2e-3 * rb.dynamicMeshTorqueFactor) << ratio;
    EXPECT_NEAR(ra.meshEfficiency, rb.meshEfficiency, 1e-4) << ratio;  // friction balances alike
  }
}

// At low speed the mesh carries the static torque: its largest value over the cycle tends to the
// applied torque (no friction: the mean mesh torque over an orbit balances the input exactly, so
// the max is at least T). What is left is the ringing of the gear-pair mode after each step of the
// mesh stiffness, which shrinks as the step (one mesh position) lasts longer against the mode's
// period: at 10 rpm below 1 %. Near resonance the factor rises well above 1.
TEST(DynamicMeshTorqueFactor, TendsToOneAtLowSpeedAndRisesNearResonance) {
  GearSystem s = testing::loadCase("KB-50-50-gear-pair.yaml");
  DynamicWorkspace w = buildDynamicWorkspace(s, s.torque);
  w.drive.friction = false;
  double previous = 0.0;
  for (const double rpm : {10.0, 30.0, 100.0}) {
    const DynamicResult r = solveDynamic(w.drive, w.mesh, rpm);
    ASSERT_TRUE(r.settled) << rpm;
    EXPECT_GE(r.dynamicMeshTorqueFactor, 1.0 - 1e-9) << rpm;  // the max is at least the mean, which is T
    EXPECT_GT(r.dynamicMeshTorqueFactor, previous) << rpm;     // the ringing grows with the speed
    if (rpm == 10.0) {
      EXPECT_LT(r.dynamicMeshTorqueFactor, 1.01);
    }
    previous = r.dynamicMeshTorqueFactor;
  }
  const DynamicResult near = solveDynamic(w.drive, w.mesh, rpmAtFrequencyRatio(w.drive, 0.95));
  EXPECT_GT(near.dynamicMeshTorqueFactor, 1.5);
  // The mesh torque is R_b1 × the total line-of-action load: bounded by the pair loads' sum.
  EXPECT_LE(near.maxDynamicMeshTorque, w.drive.baseRadiusPinion * near.pairs * near.maxDynamicLoad * (1 + 1e-9));
}

// A linear mesh: one spring of constant stiffness k̄ (KB-50-50's mean) that never separates, under
// a harmonic separation e₀ sin 2πu small enough that contact holds at resonance. A linear damped
// system has one steady motion whatever its start: up and down coincide, no jump.
DynamicMesh linearMesh(const DynamicMesh& like, double amplitude) {
  DynamicMesh m = like;
  const int M = m.positions;
  m.pairs = 2;  // pair 1 takes over for the last interval (past position M−1 pair 1 is pair 0)
  const std::size_t n = static_cast<std::size_t>(2 * M);
  m.stiffness.assign(n, 0.0);
  m.separation.assign(n, 0.0);
  m.lambda.assign(n, 1.0);
  m.s.assign(n, like.s[static_cast<std::size_t>(M / 2)]);
  m.staticLoad.assign(n, 0.0);
  m.pinionStressPerLoad.assign(n, 0.0);
  m.gearStressPerLoad.assign(n, 0.0);
  for (int k = 0; k < M; ++k) {
    const std::size_t kk = static_cast<std::size_t>(k);
    m.stiffness[kk] = like.meanMeshStiffness;
    m.separation[kk] = amplitude * std::sin(2 * kPi * k / M);
    m.staticLoad[kk] = like.transmittedLoad;
  }
  const std::size_t last = static_cast<std::size_t>(M + M - 1);
  m.stiffness[last] = like.meanMeshStiffness;
  m.separation[last] = m.separation[static_cast<std::size_t>(M - 1)];
  m.ste.assign(static_cast<std::size_t>(M), like.transmittedLoad / like.meanMeshStiffness);
  m.coastStiffness.assign(static_cast<std::size_t>(M), 0.0);
  return m;
}

TEST(Continuation, LinearMeshGivesTheSameMotionUpAndDown) {
  const GearSystem s = testing::loadCase("KB-50-50-gear-pair.yaml");
  DynamicWorkspace w = buildDynamicWorkspace(s, s.torque);
  w.drive.friction = false;
  const double deflection = w.mesh.transmittedLoad / w.mesh.meanMeshStiffness;
  // ψ = 0.05 amplifies at most 1/(2ψ) = 10 times: 2 % of the deflection stays below 25 % of it.
  const DynamicMesh linear = linearMesh(w.mesh, 0.02 * deflection);
  const std::vector<double> rpms = ratioSpeeds(w.drive, 0.6, 1.4, 17);
  const std::vector<DynamicResult> up = continuationSweep(w.drive, linear, rpms, SweepDirection::Up);
  const std::vector<DynamicResult> down = continuationSweep(w.drive, linear, rpms, SweepDirection::Down);
  ASSERT_EQ(up.size(), rpms.size());
  ASSERT_EQ(down.size(), rpms.size());
  EXPECT_GT(down.front().rpm, down.back().rpm);  // solved downwards
  double largest = 0.0;
  for (std::size_t i = 0; i < rpms.size(); ++i) {
    const DynamicResult& u = up[i];
    const DynamicResult& d = down[rpms.size() - 1 - i];
    ASSERT_EQ(u.rpm, d.rpm);
    ASSERT_TRUE(u.settled && d.settled) << u.rpm;
    EXPECT_FALSE(u.contactLoss);
    // Both orbits to the shooting tolerance 10⁻⁷ of the deflection: 10⁻⁵ of the RMS DTE.
    EXPECT_NEAR(u.dteRms, d.dteRms, 1e-5 * u.dteRms) << u.rpm;
    EXPECT_NEAR(u.maxDynamicLoad, d.maxDynamicLoad, 1e-6 * u.maxDynamicLoad) << u.rpm;
    EXPECT_TRUE(u.warmStarted || i == 0);
    largest = std::max(largest, u.dteRms);
  }
  EXPECT_GT(largest, 3.0 * up.front().dteRms);  // the sweep crosses the resonance
  EXPECT_TRUE(findHysteresis(up, down).empty());
}

// KB-50-50 at light damping (ψ = 0.02): near the primary resonance the teeth separate and the
// mesh softens, so the resonance leans towards lower speeds. Sweeping up, the motion stays small
// (no contact loss) until just below ω_n, where it jumps onto the large, separating motion; sweeping
// down, the large motion persists far below that speed before it drops back. The two differ over
// a band below ω_n, which is reported with both values.
TEST(Continuation, LightlyDampedPairJumpsAroundThePrimaryResonance) {
  GearSystem s = testing::loadCase("KB-50-50-gear-pair.yaml");
  s.meshDampingRatio = 0.02;
  const DynamicWorkspace w = buildDynamicWorkspace(s, s.torque);
  const std::vector<double> rpms = ratioSpeeds(w.drive, 0.55, 1.1, 56);
  const std::vector<DynamicResult> up = continuationSweep(w.drive, w.mesh, rpms, SweepDirection::Up);
  const std::vector<DynamicResult> down = continuationSweep(w.drive, w.mesh, rpms, SweepDirection::Down);
  const std::vector<HysteresisBand> bands = findHysteresis(up, down);
  ASSERT_FALSE(bands.empty());
  const HysteresisBand* widest = &bands.front();
  for (const HysteresisBand& b : bands) {
    if (b.rpm.size() > widest->rpm.size()) widest = &b;
  }
  const double from = frequencyRatioAt(w.drive, widest->fromRpm), to = frequencyRatioAt(w.drive, widest->toRpm);
  RecordProperty("band_from_ratio", std::to_string(from));
  RecordProperty("band_to_ratio", std::to_string(to));
  RecordProperty("largest_difference", std::to_string(widest->largestDifference));
  EXPECT_GT(to, 0.85);  // the up sweep's jump: just below the primary resonance (softening)
  EXPECT_LT(to, 1.0);
  EXPECT_LT(from, to - 0.05);                 // a band, not one odd speed
  EXPECT_GT(widest->largestDifference, 0.5);  // a jump: the branches differ by far more than noise
  for (std::size_t i = 0; i < widest->rpm.size(); ++i) {
    // The large motion is the down sweep's: it separates, the up sweep's does not.
    EXPECT_GT(widest->downDteRms[i], widest->upDteRms[i]) << widest->rpm[i];
    const auto at = [&](const std::vector<DynamicResult>& sweep) {
      return *std::find_if(sweep.begin(), sweep.end(), [&](const DynamicResult& r) { return r.rpm == widest->rpm[i]; });
    };
    EXPECT_TRUE(at(down).contactLoss) << widest->rpm[i];
    EXPECT_FALSE(at(up).contactLoss) << widest->rpm[i];
  }
  // Above the resonance the two sweeps meet again.
  EXPECT_NEAR(up.back().dteRms, down.front().dteRms, 1e-5 * up.back().dteRms);
}

TEST(Poincare, PeriodOfSamples) {
  const std::vector<double> one(10, 1.0), zero(10, 0.0);
  EXPECT_EQ(poincarePeriodOf(one, zero, 1.0, 1.0), 1);
  std::vector<double> three, cloud;
  for (int i = 0; i < 12; ++i) three.push_back(i % 3 == 0 ? 1.0 : i % 3 == 1 ? 2.0 : 5.0);
  for (int i = 0; i < 40; ++i) cloud.push_back(std::sin(1.0 + 2.3 * i * i));
  EXPECT_EQ(poincarePeriodOf(three, std::vector<double>(12, 0.0), 1.0, 1.0), 3);
  EXPECT_EQ(poincarePeriodOf(cloud, std::vector<double>(40, 0.0), 1.0, 1.0), 0);
  EXPECT_EQ(poincarePeriodOf({}, {}, 1.0, 1.0), -1);
  // Fewer than 2k samples cannot show a period k: 3 samples of a period-2 motion are a cloud.
  EXPECT_EQ(poincarePeriodOf({1.0, 2.0, 1.0}, {0.0, 0.0, 0.0}, 1.0, 1.0), 0);
  EXPECT_EQ(poincareResponseName(0), "aperiodic");
  EXPECT_EQ(poincareResponseName(2), "period-2");
}

// TEST-1 at 70 lb·in and 10 800 rpm settles on a period-2 orbit (tests/models/dynamic_analysis_
// test.cpp): a bifurcation diagram through it shows two branches there, and one branch well
// below the gear-pair resonance (8656 rpm), at 6000 rpm, where the light-load motion is period-1.
TEST(Poincare, BifurcationDiagramShowsThePeriodTwoBranches) {
  const GearSystem s = testing::loadCase("TEST-1.IN");
  const DynamicWorkspace w = buildDynamicWorkspace(s, 0.1 * s.torque);
  DynamicOptions o;
  o.poincarePeriods = 32;
  const std::vector<DynamicResult> steps =
      continuationSweep(w.drive, w.mesh, {6000.0, 10800.0}, SweepDirection::Up, o);
  ASSERT_EQ(steps.size(), 2u);
  const double deflection = w.mesh.transmittedLoad / w.mesh.meanMeshStiffness;
  const auto branches = [&](const DynamicResult& r) {
    std::vector<double> v = r.poincareDte;
    std::sort(v.begin(), v.end());
    int count = 1;
    for (std::size_t i = 1; i < v.size(); ++i) count += v[i] - v[i - 1] > 1e-3 * deflection ? 1 : 0;
    return count;
  };
  EXPECT_EQ(steps[0].poincarePeriod, 1) << responseName(steps[0].response, steps[0].orbitPeriods);
  EXPECT_EQ(branches(steps[0]), 1);
  EXPECT_EQ(steps[1].poincarePeriod, 2) << responseName(steps[1].response, steps[1].orbitPeriods);
  EXPECT_EQ(branches(steps[1]), 2);
  EXPECT_EQ(steps[1].poincareDte.size(), 32u);
}

// The phase portrait of a period-1 orbit is a closed curve: M points per period, the Poincaré
// samples are its points at the start of each period, and one period later it is back where it
// started (to the orbit's tolerance).
TEST(Poincare, PortraitOfAnOrbitCloses) {
  const GearSystem s = testing::loadCase("KB-50-50-gear-pair.yaml");
  const DynamicWorkspace w = buildDynamicWorkspace(s, s.torque);
  DynamicOptions o;
  o.poincarePeriods = 3;
  o.portrait = true;
  const DynamicResult r = solveDynamic(w.drive, w.mesh, rpmAtFrequencyRatio(w.drive, 0.5), o);
  ASSERT_TRUE(r.settled);
  const std::size_t M = static_cast<std::size_t>(r.positions);
  ASSERT_EQ(r.portraitDte.size(), 3 * M);
  ASSERT_EQ(r.portraitDteRate.size(), 3 * M);
  const double deflection = w.mesh.transmittedLoad / w.mesh.meanMeshStiffness;
  for (std::size_t p = 0; p < 3; ++p) {
    EXPECT_NEAR(r.portraitDte[p * M], r.poincareDte[p], 1e-12 * deflection);
    EXPECT_NEAR(r.portraitDte[p * M], r.portraitDte[0], 1e-5 * deflection);  // the orbit closes
  }
  EXPECT_EQ(r.poincarePeriod, 1);
  // The DTE's range over the portrait is the result's DTE range (the portrait samples the orbit at
  // the positions, the result refines the extremes between steps: never wider).
  const auto [lo, hi] = std::minmax_element(r.portraitDte.begin(), r.portraitDte.end());
  EXPECT_LE(*hi - *lo, r.dtePtp * (1 + 1e-9));
  EXPECT_GT(*hi - *lo, 0.95 * r.dtePtp);  // 121 positions resolve the orbit's swing to a few %
}

}  // namespace
}  // namespace gearopt
