// The 4-DOF dynamic model: closed-form linear response, energy conservation of the integrator,
// low-speed and step-refinement limits, friction losses, resonance, contact loss, spectra.
#include "models/dynamic_analysis.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "models/friction.hpp"
#include "tests/figures.hpp"
#include "tests/models/cases.hpp"

namespace gearopt {
namespace {

constexpr double kPi = std::numbers::pi;

DynamicWorkspace testCase1(double torqueScale = 1.0) {
  const GearSystem s = testing::loadCase("TEST-1.IN");
  return buildDynamicWorkspace(s, s.torque * torqueScale);
}

// The pairs every closed-form check runs on: TEST-1 (28/28, R_b1 = R_b2, where a swap of the two
// gears' radii or roles is invisible), TEST-3 (25/31, contact ratio 2.2), a 23/41 pair and the
// same pair driven from the 41-tooth gear (tests/models/cases.hpp).
struct PairCase {
  std::string name;
  std::string tag;  // for the recorded figures
  GearSystem system;
};
std::vector<PairCase> pairCases() {
  return {{"TEST-1", "TEST-1", testing::loadCase("TEST-1.IN")},
          {"TEST-3", "TEST-3", testing::loadCase("TEST-3.IN")},
          {"23/41", "pair_23_41", testing::pair23x41()},
          {"41/23", "pair_41_23", testing::swapRoles(testing::pair23x41())}};
}

// What the closed forms take from the model, never from the dynamic model under test: base
// radii from the geometry, inertias and shaft stiffnesses from the model.
struct Chain {
  double rb1, rb2;
  std::array<double, 4> J;
  double k1, k2;
  explicit Chain(const DynamicWorkspace& w, const GearSystem& s)
      : rb1(w.tables.geometry.pinion.baseRadius),
        rb2(w.tables.geometry.gear.baseRadius),
        J{s.motorInertia, s.pinion.inertia, s.gear.inertia, s.loadInertia},
        k1(s.inputShaftStiffness),
        k2(s.outputShaftStiffness) {}
};

// The gear-pair mode of the drive train (the one the mesh holds most of the strain energy of).
const DriveMode& gearPairMode(const DriveTrain& d) {
  for (const DriveMode& m : d.modes) {
    if (m.kind == ModeKind::GearPair) return m;
  }
  ADD_FAILURE() << "no gear-pair mode";
  return d.modes.back();
}

// The rpm at which the mesh frequency is `hz` for the pinion's teeth (60 f/N₁).
double rpmForMeshFrequency(const GearSystem& s, double hz) { return 60.0 * hz / s.pinion.teeth; }

// One pair of constant stiffness k along the line of action, separation e(u) = e0 sin 2πu.
MeshExcitation harmonicExcitation(int steps, double k, double e0, double s) {
  MeshExcitation x;
  x.steps = steps;
  x.pairs = 1;
  const int n = 2 * steps + 1;
  for (int i = 0; i < n; ++i) {
    const double u = static_cast<double>(i) / (2.0 * steps);
    x.stiffness.push_back(k);
    x.separation.push_back(e0 * std::sin(2 * kPi * u));
    x.separationRate.push_back(2 * kPi * e0 * std::cos(2 * kPi * u));
    x.lambda.push_back(1.0);
    x.lambdaRate.push_back(0.0);
    x.s.push_back(s);
    x.coastStiffness.push_back(0.0);
  }
  return x;
}

// Static equilibrium of the drive train with one constant mesh spring k under motor torque T:
// W = T/R_b1 compresses the mesh by W/k (pinion side), the shafts twist by T and W R_b2.
TorsionalState constantMeshEquilibrium(const Chain& c, double T, double k) {
  TorsionalState y;
  const double W = T / c.rb1;
  y.q[2] = 0.0;
  y.q[1] = W / k / c.rb1;
  y.q[0] = y.q[1] + T / c.k1;
  y.q[3] = -W * c.rb2 / c.k2;
  return y;
}

// Mesh damping c_m = 2ψ√(k J₁J₂/(R_b1²J₂ + R_b2²J₁)) (MODEL.md §5), from the chain.
double meshDampingOf(const Chain& c, double psi, double k) {
  return 2.0 * psi * std::sqrt(k * c.J[1] * c.J[2] / (c.rb1 * c.rb1 * c.J[2] + c.rb2 * c.rb2 * c.J[1]));
}

// Amplitude of the steady mesh-load oscillation of the linear 4-DOF system under e0 sin ωt,
// from the complex frequency response (K − ω²M + iωC) Q = g (k + iωc) E, g = (0, R_b1, −R_b2, 0),
// with the modal shaft damping matrix `shaftDamping` (its own test: the free decay below).
double linearLoadAmplitude(const Chain& ch, const std::array<double, 16>& shaftDamping, double k, double c,
                           double e0, double omega) {
  using C = std::complex<double>;
  Eigen::Matrix4cd A = Eigen::Matrix4cd::Zero();
  const Eigen::Vector4d g(0.0, ch.rb1, -ch.rb2, 0.0);
  Eigen::Matrix4d K = Eigen::Matrix4d::Zero(), D = Eigen::Matrix4d::Zero();
  K(0, 0) = ch.k1, K(0, 1) = K(1, 0) = -ch.k1, K(1, 1) = ch.k1;
  K(2, 2) = ch.k2, K(2, 3) = K(3, 2) = -ch.k2, K(3, 3) = ch.k2;
  for (int r = 0; r < 4; ++r) {
    for (int col = 0; col < 4; ++col) D(r, col) = shaftDamping[static_cast<std::size_t>(4 * r + col)];
  }
  K += k * g * g.transpose();
  D += c * g * g.transpose();
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) A(i, j) = C(K(i, j), omega * D(i, j));
    A(i, i) -= omega * omega * ch.J[static_cast<std::size_t>(i)];
  }
  const C spring(k, omega * c);
  const Eigen::Vector4cd rhs = g.cast<C>() * spring * e0;
  const Eigen::Vector4cd Q = A.partialPivLu().solve(rhs);
  return std::abs(spring * (g.cast<C>().dot(Q) - e0));
}

// Below, within 5 % of, and above the gear-pair mode; the same mesh-frequency ratios on every
// pair, so that the two roles of the 23/41 pair can be compared point for point.
TEST(DynamicAnalysis, LinearMeshMatchesClosedFormFrequencyResponse) {
  std::map<std::string, std::vector<double>> amplitudes;
  double worst = 0.0, pairStiffness = 0.0;
  for (const PairCase& pc : pairCases()) {
    DynamicWorkspace w = buildDynamicWorkspace(pc.system, pc.system.torque);
    // The 41/23 pair runs with the 23/41 pair's mean mesh stiffness (its own differs by the
    // sampling of the other role, 3.5e-3 with contact extension), so that the two are one system.
    if (pc.name == "23/41") pairStiffness = w.mesh.meanMeshStiffness;
    if (pc.name == "41/23") w.drive = buildDriveTrain(pc.system, w.tables.geometry, pairStiffness, pc.system.torque);
    DriveTrain& d = w.drive;
    d.friction = false;
    const Chain ch(w, pc.system);
    const double k = pc.name == "41/23" ? pairStiffness : w.mesh.meanMeshStiffness;
    const double T = pc.system.torque;
    // k e0 ≈ 1 % of the preload W: contact is never lost.
    const double e0 = 0.01 * T / ch.rb1 / k;
    const double c = meshDampingOf(ch, pc.system.meshDampingRatio, k);
    EXPECT_NEAR(d.meshDamping, c, 1e-12 * c) << pc.name;
    for (double ratio : {0.5, 0.97, 1.6}) {
      const double fm = ratio * gearPairMode(d).frequency;
      const int steps = 480;
      const MeshExcitation x = harmonicExcitation(steps, k, e0, 0.5 * w.tables.geometry.lineOfActionLength);
      const TorsionalIntegrator integ(d, x, rpmForMeshFrequency(pc.system, fm));
      const SteadyState p = findSteadyState(integ, constantMeshEquilibrium(ch, T, k), T / ch.rb1 / k);
      ASSERT_EQ(p.response, ResponseType::Periodic) << pc.name << " " << ratio;
      PeriodTrace trace;
      trace.resize(steps, x.pairs);
      TorsionalState y = p.start;
      integ.period(y, p.loadTorque, &trace);
      double lo = 1e300, hi = -1e300;
      for (int i = 0; i < steps; ++i) {
        lo = std::min(lo, trace.sample[static_cast<std::size_t>(i)].load[0]);
        hi = std::max(hi, trace.sample[static_cast<std::size_t>(i)].load[0]);
      }
      ASSERT_GT(lo, 0.0) << "contact must not be lost in the linear check";
      const double expected = linearLoadAmplitude(ch, d.shaftDamping, k, c, e0, 2 * kPi * fm);
      // Sampling the extremes at 480 steps per period misses at most 1 − cos(π/480) = 2.1e-5 of
      // the amplitude; the fourth-order step adds less. 1e-4: 5× that budget.
      EXPECT_NEAR(0.5 * (hi - lo), expected, 1e-4 * expected) << pc.name << " f_m / f_n = " << ratio;
      worst = std::max(worst, std::abs(0.5 * (hi - lo) / expected - 1.0));
      amplitudes[pc.name].push_back(0.5 * (hi - lo) / e0);
    }
  }
  // The 23/41 pair driven from either gear is one linear system relabelled: the same load
  // amplitude at the same mesh frequency (both integrations within their 1e-4 of one closed form;
  // the ratios f_m/f_n are taken of each role's own gear-pair mode, equal to 1e-9).
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(amplitudes["41/23"][i], amplitudes["23/41"][i], 2e-4 * amplitudes["23/41"][i]) << i;
  }
  testing::recordFigure("worst_relative_error", worst);
}

TEST(DynamicAnalysis, UndampedFreeVibrationConservesEnergy) {
  for (const PairCase& pc : pairCases()) {
    DynamicWorkspace w = buildDynamicWorkspace(pc.system, pc.system.torque);
    DriveTrain& d = w.drive;
    d.damping = false;
    d.shaftDamping.fill(0.0);
    d.meshDamping = 0.0;
    const Chain ch(w, pc.system);
    const double k = w.mesh.meanMeshStiffness;
    const double highest = d.naturalFrequencies.back();
    // A mesh period of 10 periods of the highest mode, 256 steps per mode period, 10 mesh periods.
    const int steps = 2560;
    const MeshExcitation x = harmonicExcitation(steps, k, 0.0, 0.5 * w.tables.geometry.lineOfActionLength);
    const TorsionalIntegrator integ(d, x, rpmForMeshFrequency(pc.system, highest / 10.0));
    const TorsionalState eq = constantMeshEquilibrium(ch, pc.system.torque, k);
    TorsionalState y = eq;
    // Rates with no rigid-body momentum (J_M v_M + J₁v₁ + (J₂v₂ + J_L v_L) R_b1/R_b2 = 0), so the
    // vibration alone carries the energy.
    const double r = ch.rb1 / ch.rb2;
    const auto& J = ch.J;
    y.v = {3.0, -2.0, 1.5, 0.0};
    y.v[3] = -(J[0] * y.v[0] + J[1] * y.v[1] + r * J[2] * y.v[2]) / (r * J[3]);
    auto energy = [&](const TorsionalState& st) {
      const double t1 = (st.q[0] - st.q[1]) - (eq.q[0] - eq.q[1]);
      const double t2 = (st.q[2] - st.q[3]) - (eq.q[2] - eq.q[3]);
      const double m = ch.rb1 * (st.q[1] - eq.q[1]) - ch.rb2 * (st.q[2] - eq.q[2]);
      double kinetic = 0.0;
      for (std::size_t i = 0; i < 4; ++i) kinetic += 0.5 * J[i] * st.v[i] * st.v[i];
      return kinetic + 0.5 * ch.k1 * t1 * t1 + 0.5 * ch.k2 * t2 * t2 + 0.5 * k * m * m;
    };
    const double e0 = energy(y);
    for (int period = 0; period < 10; ++period) integ.period(y, pc.system.torque * ch.rb2 / ch.rb1);
    // Over 100 periods of the highest mode (fourth-order steps of 1/256 of it) the energy drifts by
    // up to 4.5e-8 (23/41); 2.5e-7, 5 × that (the issue asked for 1e-6).
    EXPECT_NEAR(energy(y), e0, 2.5e-7 * e0) << pc.name;
    testing::recordFigure(pc.tag + "_drift", std::abs(energy(y) / e0 - 1.0));
  }
}

// The rpm at which the mesh frequency is 1/`divisor` of the lowest natural frequency: slow for
// every mode, so the motion is quasi-static apart from the mesh damper's force, which grows with
// the speed (the mesh approach changes at the rate of the STE).
double quasiStaticRpm(const GearSystem& s, const DriveTrain& d, double divisor) {
  return rpmForMeshFrequency(s, d.naturalFrequencies.front() / divisor);
}

// Quasi-statically the mesh carries W = T/R_b1 shared as in the static solution: DF → 1 as the
// speed falls. DF − 1 is the mesh damper's force c ẋ, first order in the speed, so the limit is
// taken by Richardson's step from f_m = f₁/40 and f₁/80: 2 DF(f₁/80) − DF(f₁/40) → 1 (measured
// within 9.2e-5 on the four pairs; 5e-4).
TEST(DynamicAnalysis, LowSpeedDynamicLoadIsTheStaticLoad) {
  for (const PairCase& pc : pairCases()) {
    DynamicWorkspace w = buildDynamicWorkspace(pc.system, pc.system.torque);
    w.drive.friction = false;
    const DynamicResult r40 = solveDynamic(w.drive, w.mesh, quasiStaticRpm(pc.system, w.drive, 40.0));
    const DynamicResult r80 = solveDynamic(w.drive, w.mesh, quasiStaticRpm(pc.system, w.drive, 80.0));
    ASSERT_TRUE(r40.converged && r80.converged) << pc.name;
    const double W = pc.system.torque / w.tables.geometry.pinion.baseRadius;
    EXPECT_NEAR(r80.transmittedLoad, W, 1e-12 * W) << pc.name;
    const double limit = 2.0 * r80.dynamicFactor - r40.dynamicFactor;
    EXPECT_NEAR(limit, 1.0, 5e-4) << pc.name << ": DF " << r40.dynamicFactor << ", " << r80.dynamicFactor;
    EXPECT_GT(r40.dynamicFactor, r80.dynamicFactor) << pc.name;  // the damper's share falls with the speed
    EXPECT_NEAR(r80.dtePtp, r80.stePtp, 0.05 * r80.stePtp) << pc.name;  // quasi-static: DTE follows STE
    testing::recordFigure(pc.tag + "_df_f1_80", r80.dynamicFactor);
    testing::recordFigure(pc.tag + "_limit_error", std::abs(limit - 1.0));
  }
}

// Friction at low speed. The motor torque T and the load torque T_L are constant; the friction
// torques, μW ρ₁ on the pinion and μW ρ₂ on the gear (ρ₁ = s, ρ₂ = C sin φ′ − s), change over the
// mesh cycle, and the drive as one rigid body (shafts and mesh quasi-static) accelerates with
// their imbalance. With J_p = J_M + J₁, J_g = J₂ + J_L, r = R_b1/R_b2 and a = J_g r²/J_p, the pinion
// W(R_b1 − μρ₁) = T − J_p θ̈ and the gear W(R_b2 − μρ₂) = T_L + J_g r θ̈ in approach give
//   W = T (η̄ + a)/[(1 + a) R_b1 − μ (r ρ₂ + a ρ₁)],  T_L r = η̄ T,
// η̄ the mean mesh efficiency, 1 − η̄ = mean over the cycle of Σ μ W_j |ρ₁ − r ρ₂|/T (the static
// pair loads W_j; Buckingham's μ at the sliding speed ω₁|ρ₁ − r ρ₂|, blended over ±1 % of the
// rolling speed as the model does). The single-pair load is largest where this is, somewhere on
// the approach side of the single-contact zone (at the pitch point if a > r, else where single
// contact starts): DF = max W/(T/R_b1). Without the acceleration (a → ∞) this is the textbook
// W/(1 − μ tan φ′) at the pitch point, which TEST-1 misses by 14 % of the friction's share.
// f_m = f₁/80; the mesh damper's share, DF − 1 without friction at the same speed (2.6e-4 to
// 7.8e-4), is taken out. Measured within 2e-4 of the closed form on TEST-1, 23/41 and 41/23
// (TEST-3 has no single contact); 1e-3, 6 % of friction's share.
TEST(DynamicAnalysis, LowSpeedFrictionRaisesTheLoadByItsMoment) {
  for (const PairCase& pc : pairCases()) {
    if (pc.name == "TEST-3") continue;
    const GearSystem& s = pc.system;
    DynamicWorkspace w = buildDynamicWorkspace(s, s.torque);
    const MeshGeometry& g = w.tables.geometry;
    const Chain ch(w, s);
    const double r = ch.rb1 / ch.rb2, L = g.lineOfActionLength;
    const double a = (ch.J[2] + ch.J[3]) * r * r / (ch.J[0] + ch.J[1]);
    const double rpm = quasiStaticRpm(s, w.drive, 80.0), w1 = rpm * 2 * kPi / 60;
    const auto mu = [&](double s1) {
      const double vs = w1 * (s1 - r * (L - s1)), vt = w1 * (s1 + r * (L - s1));
      return buckinghamFriction(vs) * std::abs(smoothedSign(vs, vt));
    };
    double loss = 0.0;
    const StaticResult& st = w.modified;
    for (int k = 0; k < st.positions; ++k) {
      for (int p = 0; p < st.pairs; ++p) {
        const std::size_t i = w.tables.at(p, k);
        const double s1 = w.tables.s[i];
        if (st.pairLoad[i] > 0.0) loss += mu(s1) * st.pairLoad[i] * std::abs(s1 - r * (L - s1)) / st.positions;
      }
    }
    const double eta = 1.0 - loss / s.torque;
    const double pitch = ch.rb1 * std::tan(g.operatingPressureAngle), single = g.sEnd - g.basePitch;
    ASSERT_LT(single, pitch) << pc.name << ": the pitch point must lie in single contact";
    double expected = 0.0;
    for (int i = 0; i <= 4000; ++i) {
      const double s1 = single + (pitch - single) * i / 4000.0;
      expected = std::max(expected, (eta + a) / ((1.0 + a) - mu(s1) * (r * (L - s1) + a * s1) / ch.rb1));
    }
    const DynamicResult withFriction = solveDynamic(w.drive, w.mesh, rpm);
    w.drive.friction = false;
    const DynamicResult without = solveDynamic(w.drive, w.mesh, rpm);
    ASSERT_TRUE(withFriction.converged && without.converged) << pc.name;
    const double friction = withFriction.dynamicFactor - (without.dynamicFactor - 1.0);
    EXPECT_NEAR(friction, expected, 1e-3) << pc.name << " (a " << a << ", r " << r << ", η̄ " << eta << ")";
    EXPECT_NEAR(eta, withFriction.meshEfficiency, 5e-4) << pc.name;  // the model's own mean efficiency
    testing::recordFigure(pc.tag + "_df", friction);
    testing::recordFigure(pc.tag + "_closed_form", expected);
    testing::recordFigure(pc.tag + "_textbook", 1.0 / (1.0 - 0.05 * std::tan(g.operatingPressureAngle)));
  }
}

TEST(DynamicAnalysis, HalvingTheTimeStepKeepsTheDynamicFactor) {
  DynamicWorkspace w = testCase1();
  const DynamicResult coarse = solveDynamic(w.drive, w.mesh, 6000.0);
  DynamicOptions fine;
  fine.stepsPerPeriod = 2 * coarse.stepsPerPeriod;
  const DynamicResult halved = solveDynamic(w.drive, w.mesh, 6000.0, fine);
  ASSERT_TRUE(coarse.converged && halved.converged);
  EXPECT_NEAR(halved.dynamicFactor, coarse.dynamicFactor, 0.005 * coarse.dynamicFactor);  // the 0.5 %
}

TEST(DynamicAnalysis, ShootingAgreesWithPlainIntegration) {
  for (double torqueScale : {1.0, 0.1}) {  // full contact, and contact loss near resonance
    DynamicWorkspace w = testCase1(torqueScale);
    const double rpm = torqueScale == 1.0 ? 6000.0 : 8500.0;
    DynamicOptions integrate;
    integrate.shooting = false;
    const DynamicResult a = solveDynamic(w.drive, w.mesh, rpm);
    const DynamicResult b = solveDynamic(w.drive, w.mesh, rpm, integrate);
    ASSERT_TRUE(a.converged && b.converged);
    EXPECT_EQ(a.method, SteadyStateMethod::Shooting);
    EXPECT_EQ(b.method, SteadyStateMethod::Integration);
    // Both converge to the same orbit (tolerance 1e-7 of the static deflection): measured DF within
    // 1.6e-6 and PTP DTE within 2.4e-6 of each other (light load); 5 × that.
    EXPECT_NEAR(a.dynamicFactor, b.dynamicFactor, 8e-6 * b.dynamicFactor);
    EXPECT_NEAR(a.dtePtp, b.dtePtp, 1.2e-5 * b.dtePtp);
    const std::string at = torqueScale == 1.0 ? "full" : "light";
    testing::recordFigure(at + "_df_difference", std::abs(a.dynamicFactor / b.dynamicFactor - 1.0));
    testing::recordFigure(at + "_dte_difference", std::abs(a.dtePtp / b.dtePtp - 1.0));
    EXPECT_LT(a.periodsToSteadyState, b.periodsToSteadyState);
  }
}

TEST(DynamicAnalysis, OnlyAttractingPeriodicMotionsAreSteadyStates) {
  // With damping the periodic motion attracts: every Floquet multiplier but the rigid-body one
  // inside the unit circle, the slowest close to e^(−ζωT) of the lightly damped shaft mode.
  const DynamicWorkspace w = testCase1();
  const DynamicResult damped = solveDynamic(w.drive, w.mesh, 6000.0);
  ASSERT_TRUE(damped.converged);
  EXPECT_GT(damped.floquetMultiplier, 0.9);
  EXPECT_LT(damped.floquetMultiplier, 1.0);
  // Without mesh and shaft damping Newton still finds a periodic motion, but nothing draws the
  // system to it: there is no steady state to report.
  GearSystem s = testing::loadCase("TEST-1.IN");
  s.meshDampingRatio = 0.0;
  s.shaftDampingRatio = 0.0;
  s.maxPeriods = 400;
  const DynamicWorkspace free = buildDynamicWorkspace(s, s.torque);
  EXPECT_FALSE(solveDynamic(free.drive, free.mesh, 6000.0).converged);
}

// The mesh efficiency is the power balance: 1 − η = the mean friction power over the input power
// T ω₁, the friction torques' power −(T_f1 ω₁ + T_f2 ω₂) (ω₂ = ω₁ R_b1/R_b2 from the geometry)
// averaged over the reported cycle's positions (the rectangle rule on a cycle whose friction
// torque jumps at the pitch point: measured within 1.5 % of 1 − η; 7.5 %). Friction power is never
// positive where every loaded pair slides clearly (|V_s| > 5 % of V_t at nominal speeds: nearer the
// pitch point the vibration's own speeds decide the direction).
TEST(DynamicAnalysis, MeshEfficiencyFromFriction) {
  for (const PairCase& pc : pairCases()) {
    DynamicWorkspace w = buildDynamicWorkspace(pc.system, pc.system.torque);
    const DynamicResult r = solveDynamic(w.drive, w.mesh, 6000.0);
    ASSERT_TRUE(r.converged) << pc.name;
    EXPECT_GT(r.meshEfficiency, 0.97) << pc.name;  // the band for lubricated spur gears
    EXPECT_LT(r.meshEfficiency, 0.999) << pc.name;
    const MeshGeometry& g = w.tables.geometry;
    const double w1 = 6000.0 * 2 * kPi / 60, ratio = g.pinion.baseRadius / g.gear.baseRadius, w2 = w1 * ratio;
    double loss = 0.0;
    for (int k = 0; k < r.positions; ++k) {
      const std::size_t kk = static_cast<std::size_t>(k);
      const double power = r.frictionTorquePinion[kk] * w1 + r.frictionTorqueGear[kk] * w2;
      loss -= power / r.positions;
      bool clear = true;
      for (int p = 0; p < r.pairs; ++p) {
        const std::size_t i = static_cast<std::size_t>(p * r.positions + k);
        if (r.dynamicLoad[i] <= 0.0) continue;
        const double s1 = w.mesh.s[i], vs = w1 * s1 - w2 * (g.lineOfActionLength - s1);
        const double vt = w1 * s1 + w2 * (g.lineOfActionLength - s1);
        clear = clear && std::abs(vs) > 0.05 * vt;
      }
      if (clear) {
        EXPECT_LE(power, 1e-9) << pc.name << " position " << k;
      }
    }
    const double input = pc.system.torque * w1;
    EXPECT_NEAR(loss / input, 1.0 - r.meshEfficiency, 0.075 * (1.0 - r.meshEfficiency)) << pc.name;
    testing::recordFigure(pc.tag + "_efficiency", r.meshEfficiency);
    testing::recordFigure(pc.tag + "_balance_error", std::abs(loss / input / (1.0 - r.meshEfficiency) - 1.0));
    w.drive.friction = false;
    const DynamicResult frictionless = solveDynamic(w.drive, w.mesh, 6000.0);
    EXPECT_NEAR(frictionless.meshEfficiency, 1.0, 1e-12) << pc.name;  // rounding only
  }
}

// The dynamic factor peaks at the gear-pair resonance (mesh frequency = the mode of the mean mesh
// stiffness), found by the refined survey of ±20 % of it in 2.5 % steps. Where the teeth stay in
// contact the peak sits at the resonance within what the varying mesh stiffness moves it: TEST-1
// (relieved) −0.27 %, TEST-3 (contact ratio 2.2, three pairs' stiffness varying) −2.8 %; 5 ×
// each. The unrelieved 23/41 pair loses contact there and, as a clearance oscillator softens,
// peaks below the resonance (−11.6 %, −11.2 % driven from the 41-tooth gear): it must lean below,
// with contact loss at its peak, by less than 20 %.
TEST(DynamicAnalysis, DynamicFactorPeaksAtTheGearPairResonance) {
  const std::map<std::string, double> tolerance = {{"TEST-1", 0.014}, {"TEST-3", 0.14}};
  for (const PairCase& pc : pairCases()) {
    DynamicWorkspace w = buildDynamicWorkspace(pc.system, pc.system.torque);
    const double resonance = rpmForMeshFrequency(pc.system, gearPairMode(w.drive).frequency);
    std::vector<double> rpms;
    for (int i = -8; i <= 8; ++i) rpms.push_back(resonance * (1.0 + 0.025 * i));
    const std::vector<DynamicResult> sweep = refinedSweep(w.drive, w.mesh, rpms);
    const auto peak = std::max_element(sweep.begin(), sweep.end(), [](const DynamicResult& a, const DynamicResult& b) {
      return a.dynamicFactor < b.dynamicFactor;
    });
    const double offset = peak->rpm / resonance - 1.0;
    EXPECT_GT(peak->dynamicFactor, 1.1) << pc.name;
    if (const auto t = tolerance.find(pc.name); t != tolerance.end()) {
      for (const DynamicResult& r : sweep) EXPECT_TRUE(r.converged) << pc.name << " " << r.rpm;
      EXPECT_NEAR(offset, 0.0, t->second) << pc.name;
    } else {
      EXPECT_LT(offset, 0.0) << pc.name;
      EXPECT_GT(offset, -0.2) << pc.name;
      EXPECT_TRUE(peak->contactLoss) << pc.name;
    }
    testing::recordFigure(pc.tag + "_peak_offset", offset);
    testing::recordFigure(pc.tag + "_peak_df", peak->dynamicFactor);
    testing::recordFigure(pc.tag + "_resonance_rpm", resonance);
  }
}

TEST(DynamicAnalysis, LightLoadNearResonanceLosesContact) {
  DynamicWorkspace w = testCase1(0.1);
  const DynamicResult r = solveDynamic(w.drive, w.mesh, w.drive.naturalFrequencies.back() * 60.0 / 28.0);
  ASSERT_TRUE(r.converged);
  EXPECT_TRUE(r.contactLoss);
  EXPECT_GT(r.contactLossFraction, 0.0);
  int lostPositions = 0;
  for (int k = 0; k < r.positions; ++k) {
    const std::size_t kk = static_cast<std::size_t>(k);
    // Where every pair is apart (λX < e), no pair carries load.
    bool apart = true;
    for (int p = 0; p < r.pairs; ++p) {
      const std::size_t idx = static_cast<std::size_t>(p * r.positions + k);
      if (w.mesh.stiffness[idx] > 0.0 && w.mesh.lambda[idx] * r.dte[kk] > w.mesh.separation[idx]) apart = false;
    }
    if (apart) {
      ++lostPositions;
      EXPECT_EQ(r.totalDynamicLoad[kk], 0.0) << k;
    }
  }
  EXPECT_GT(lostPositions, 0);
  // At full torque and the same speed the teeth stay in contact.
  DynamicWorkspace full = testCase1();
  EXPECT_FALSE(solveDynamic(full.drive, full.mesh, r.rpm).contactLoss);
}

// The dynamic fillet stress against the static solver's, where the two must agree: at f_m = f₁/80
// (friction off) the motion is quasi-static and every pair carries its static load but for the
// mesh damper's share (DF within 7.8e-4 of 1, LowSpeedDynamicLoadIsTheStaticLoad), so every
// tooth its static stress: each loaded pair and position, and the maxima, within 5 × that of the
// largest static stress (4e-3). Both gears, all pairs. (The maxima are not compared: the dynamic one
// is taken between the positions, where the static one is not.)
TEST(DynamicAnalysis, DynamicStressIsTheStaticStressAtLowSpeed) {
  for (const PairCase& pc : pairCases()) {
    DynamicWorkspace w = buildDynamicWorkspace(pc.system, pc.system.torque);
    w.drive.friction = false;
    const DynamicResult r = solveDynamic(w.drive, w.mesh, quasiStaticRpm(pc.system, w.drive, 80.0));
    ASSERT_TRUE(r.converged) << pc.name;
    const StaticResult& st = w.modified;
    int compared = 0;
    double worst = 0.0;
    for (std::size_t i = 0; i < r.dynamicLoad.size(); ++i) {
      if (st.pairLoad[i] <= 0.0) continue;
      const double p = std::abs(r.dynamicPinionStress[i] - st.pinionStress[i]) / st.maxFilletStress[0];
      const double q = std::abs(r.dynamicGearStress[i] - st.gearStress[i]) / st.maxFilletStress[1];
      EXPECT_LT(p, 4e-3) << pc.name << " " << i;
      EXPECT_LT(q, 4e-3) << pc.name << " " << i;
      worst = std::max({worst, p, q});
      ++compared;
    }
    EXPECT_GT(compared, r.positions) << pc.name;
    testing::recordFigure(pc.tag + "_worst", worst);
  }
}

TEST(DynamicAnalysis, BackContactWhenTheBacklashCloses) {
  // With almost no backlash the light-load vibration near resonance drives the coast flanks
  // together; they push back only while the approach is below −B cos φ′.
  // Unmodified flanks, so the drive-side approach has no relief to take up first.
  GearSystem s = testing::loadCase("TEST-1.IN");
  s.backlash = 1e-8;
  for (auto& m : s.modification) m.type = ModificationType::None;
  const DynamicWorkspace w = buildDynamicWorkspace(s, 0.1 * s.torque);
  const DynamicResult r = solveDynamic(w.drive, w.mesh, 8500.0);

  ASSERT_TRUE(r.converged);
  EXPECT_TRUE(r.backContact);
  for (int k = 0; k < r.positions; ++k) {
    const std::size_t kk = static_cast<std::size_t>(k);
    if (r.coastLoad[kk] > 0.0) {
      EXPECT_LT(r.dte[kk], -w.drive.normalBacklash) << k;
    }
  }
  // The manual's 0.007 in of backlash keeps the coast flanks apart at the same speed.
  s.backlash = testing::loadCase("TEST-1.IN").backlash;
  const DynamicWorkspace normal = buildDynamicWorkspace(s, 0.1 * s.torque);
  EXPECT_FALSE(solveDynamic(normal.drive, normal.mesh, 8500.0).backContact);
}

TEST(DynamicAnalysis, RigidShaftLimitIsReachable) {
  // Stiff shafts lock motor to pinion and gear to load: the mesh mode tends to
  // f = √(k̄ (R_b1²/(J_M + J_1) + R_b2²/(J_2 + J_L)))/2π.
  for (const PairCase& pc : pairCases()) {
    GearSystem s = pc.system;
    s.inputShaftStiffness *= 1e4;
    s.outputShaftStiffness *= 1e4;
    const DynamicWorkspace w = buildDynamicWorkspace(s, s.torque);
    const double k = w.mesh.meanMeshStiffness;
    const Chain ch(w, s);
    const double rigid = std::sqrt(k * (ch.rb1 * ch.rb1 / (s.motorInertia + s.pinion.inertia) +
                                        ch.rb2 * ch.rb2 / (s.gear.inertia + s.loadInertia))) / (2 * kPi);
    ASSERT_EQ(w.drive.naturalFrequencies.size(), 3u);
    // Shafts 1e4 × stiffer leave a residue of 1.1e-3 (TEST-1) to 2.6e-3 (TEST-3): 1 %, 4 × the
    // largest.
    EXPECT_NEAR(w.drive.naturalFrequencies.front(), rigid, 0.01 * rigid) << pc.name;
    testing::recordFigure(pc.tag + "_residue", std::abs(w.drive.naturalFrequencies.front() / rigid - 1.0));
    const DynamicResult r = solveDynamic(w.drive, w.mesh, 2000.0);
    EXPECT_TRUE(r.converged) << pc.name;
    EXPECT_GE(r.stepsPerPeriod, 30.0 * w.drive.naturalFrequencies.back() / r.meshFrequency) << pc.name;
  }
}

TEST(DynamicAnalysis, Test3SurveySettlesAtEverySpeed) {
  const GearSystem s = testing::loadCase("TEST-3.IN");
  const DynamicWorkspace w = buildDynamicWorkspace(s, s.torque);
  std::vector<double> rpms;
  for (double n = 3000; n <= 8000; n += 100) rpms.push_back(n);
  for (const DynamicResult& r : sweepDynamic(w.drive, w.mesh, rpms)) {
    EXPECT_TRUE(r.converged) << r.rpm;
    EXPECT_LT(r.periodicityResidual, r.periodic ? 1e-6 : 1e-3) << r.rpm;  // the acceptance levels
    EXPECT_GT(r.dynamicFactor, 1.0) << r.rpm;
  }
}

TEST(DynamicAnalysis, AmplitudeSpectrumRecoversHarmonics) {
  std::vector<double> x(121);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double u = static_cast<double>(i) / static_cast<double>(x.size());
    x[i] = 0.5 + 2.0 * std::cos(2 * kPi * u) + 0.3 * std::sin(2 * kPi * 7 * u);
  }
  const std::vector<double> a = amplitudeSpectrum(x);
  ASSERT_EQ(a.size(), 61u);
  EXPECT_NEAR(a[0], 0.5, 1e-12);
  EXPECT_NEAR(a[1], 2.0, 1e-12);
  EXPECT_NEAR(a[7], 0.3, 1e-12);
  EXPECT_NEAR(a[3], 0.0, 1e-12);
}

TEST(DynamicAnalysis, StaticTransmissionErrorSpectrumPeaksAtMeshHarmonics) {
  // Over several mesh periods the spectrum resolves fractions of the mesh frequency; the STE
  // repeats every base pitch, so its energy sits at whole harmonics of f_m only.
  DynamicWorkspace w = testCase1();
  const int periods = 4;
  std::vector<double> ste;
  for (int p = 0; p < periods; ++p) ste.insert(ste.end(), w.mesh.ste.begin(), w.mesh.ste.end());
  const std::vector<double> a = amplitudeSpectrum(ste);
  std::size_t peak = 1;
  for (std::size_t h = 1; h < a.size(); ++h) {
    if (a[h] > a[peak]) peak = h;
  }
  EXPECT_EQ(peak % periods, 0u) << "peak at " << peak << "/" << periods << " f_m";
  for (std::size_t h = 1; h < a.size(); ++h) {
    if (h % periods != 0) {
      EXPECT_LT(a[h], 1e-9 * a[peak]);
    }
  }
  const DynamicResult r = solveDynamic(w.drive, w.mesh, 6000.0);
  EXPECT_DOUBLE_EQ(r.harmonicFrequency[1], r.meshFrequency);
  EXPECT_DOUBLE_EQ(r.meshFrequency, 28 * 6000.0 / 60.0);
}

TEST(DynamicAnalysis, UndampedRunIsFlagged) {
  GearSystem s = testing::loadCase("TEST-1.IN");
  s.damping = false;
  s.undampedPeriods = 20;
  const DynamicWorkspace w = buildDynamicWorkspace(s, s.torque);
  EXPECT_EQ(w.drive.meshDamping, 0.0);
  const DynamicResult r = solveDynamic(w.drive, w.mesh, 6000.0);
  EXPECT_TRUE(r.undamped);
  EXPECT_EQ(r.periodsToSteadyState, 20);
  EXPECT_DOUBLE_EQ(r.meshEfficiency, 1.0);  // Idamp 0 removes friction too
}

TEST(DynamicAnalysis, ResonanceSpeedsAndDampingFromTheModel) {
  for (const PairCase& pc : pairCases()) {
    const DynamicWorkspace w = buildDynamicWorkspace(pc.system, pc.system.torque);
    const std::vector<double> rs = resonanceSpeeds(w.tables.geometry, w.drive.naturalFrequencies);
    ASSERT_EQ(rs.size(), 3u);
    for (std::size_t i = 0; i < rs.size(); ++i) {
      // The mesh frequency N₁ n/60 equals the mode's at the resonance speed.
      EXPECT_NEAR(pc.system.pinion.teeth * rs[i] / 60.0, w.drive.naturalFrequencies[i], 1e-9) << pc.name;
    }
    // c_m = 2ψ√(k̄ J₁J₂/(R_b1²J₂ + R_b2²J₁)) with ψ = 0.1.
    const Chain ch(w, pc.system);
    const double cm = meshDampingOf(ch, 0.1, w.mesh.meanMeshStiffness);
    EXPECT_NEAR(w.drive.meshDamping, cm, 1e-12 * cm) << pc.name;
    EXPECT_THROW(solveDynamic(w.drive, w.mesh, 0.0), ModelError);
    EXPECT_THROW(solveDynamic(w.drive, w.mesh, -100.0), ModelError);
  }
}

// Driving the 23/41 pair from the other gear changes nothing the direction of the power does not
// decide: the modes (the chain reversed, one linear system relabelled) to rounding, the mesh
// damping; and the resonance speeds scale with the teeth, n₂ = n₁ N₁/N₂, since the mesh frequency
// is the same.
TEST(DynamicAnalysis, SwappingTheGearsRolesKeepsTheModes) {
  const GearSystem s = testing::pair23x41();
  const GearSystem swapped = testing::swapRoles(s);
  const DynamicWorkspace a = buildDynamicWorkspace(s, s.torque);
  const DynamicWorkspace b = buildDynamicWorkspace(swapped, swapped.torque);
  EXPECT_NEAR(b.mesh.transmittedLoad, a.mesh.transmittedLoad, 1e-12 * a.mesh.transmittedLoad);
  // With one mesh stiffness for both (the static solutions differ where tip corners carry load:
  // StaticAnalysis.SwappingTheGearsRolesKeepsTheMeshAndItsError) the modes agree.
  const double k = a.mesh.meanMeshStiffness;
  const MeshGeometry ga = buildGeometry(s), gb = buildGeometry(swapped);
  const std::vector<DriveMode> ma = driveModes(s, ga, k), mb = driveModes(swapped, gb, k);
  ASSERT_EQ(ma.size(), 3u);
  ASSERT_EQ(mb.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(mb[i].frequency, ma[i].frequency, 1e-9 * ma[i].frequency) << i;
    EXPECT_EQ(mb[i].kind == ModeKind::GearPair, ma[i].kind == ModeKind::GearPair) << i;
    // Shapes reversed: motor ↔ load, pinion ↔ gear; shares input ↔ output shaft.
    EXPECT_NEAR(mb[i].energyShare[1], ma[i].energyShare[1], 1e-9) << i;
    EXPECT_NEAR(mb[i].energyShare[0], ma[i].energyShare[2], 1e-9) << i;
  }
  const double c = meshDampingOf(Chain(a, s), s.meshDampingRatio, k);
  EXPECT_NEAR(meshDampingOf(Chain(b, swapped), swapped.meshDampingRatio, k), c, 1e-12 * c);
  const std::vector<double> ra = resonanceSpeeds(ga, naturalFrequencies(s, ga, k));
  const std::vector<double> rb = resonanceSpeeds(gb, naturalFrequencies(swapped, gb, k));
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(rb[i], ra[i] * 23.0 / 41.0, 1e-9 * ra[i]) << i;
}

TEST(Friction, CoefficientsStayInThePhysicalRange) {
  // Buckingham at 0 and 10 m/s; EHD for 400 lb on 0.25 in at typical speeds.
  EXPECT_NEAR(buckinghamFriction(0.0), 0.05, 1e-15);
  const double v = 10.0 / 0.0254;
  EXPECT_NEAR(buckinghamFriction(10.0), 0.05 * std::exp(-0.125 * v) + 0.002 * std::sqrt(v), 1e-15);
  const double mu = ehdFriction({5.0, 20.0, 1780.0, 0.00635, 0.01});
  EXPECT_GT(mu, 0.01);
  EXPECT_LT(mu, 0.1);
  EXPECT_EQ(smoothedSign(1.0, 10.0), 1.0);
  EXPECT_EQ(smoothedSign(-0.05, 10.0), -0.5);
}

}  // namespace
}  // namespace gearopt

namespace gearopt {
namespace {

// --- Issue 11: every speed delivers, peaks between steps, modes, damping, refinement ----------

// Peaks come from the dense output (quintic Hermite between the steps), so the dynamic factor no
// longer depends on the step: at 4 steps per position within 0.2 % of 16 (the bound;
// sampled at the steps it was 1.0684 against 1.0715 at 6000 rpm).
TEST(DynamicAnalysis, DenseOutputPeaksDoNotDependOnTheStep) {
  const DynamicWorkspace w = testCase1();
  for (const double rpm : {6000.0, 8500.0}) {
    DynamicOptions four, sixteen;
    four.stepsPerPeriod = 4 * w.mesh.positions;
    sixteen.stepsPerPeriod = 16 * w.mesh.positions;
    const DynamicResult a = solveDynamic(w.drive, w.mesh, rpm, four);
    const DynamicResult b = solveDynamic(w.drive, w.mesh, rpm, sixteen);
    ASSERT_TRUE(a.settled && b.settled) << rpm;
    // The figures for docs/validation.md (gtest's XML output), not assertions.
    const std::string at = std::to_string(static_cast<int>(rpm));
    testing::recordFigure("df_4_steps_" + at, a.dynamicFactor);
    testing::recordFigure("df_16_steps_" + at, b.dynamicFactor);
    EXPECT_NEAR(a.dynamicFactor, b.dynamicFactor, 0.002 * b.dynamicFactor) << rpm;
    EXPECT_NEAR(a.maxDynamicFilletStress[1], b.maxDynamicFilletStress[1], 0.002 * b.maxDynamicFilletStress[1]) << rpm;
    EXPECT_NEAR(a.dtePtp, b.dtePtp, 0.002 * b.dtePtp) << rpm;
  }
}

// TEST-1 at 70 lb·in (a tenth of its torque) and 10 800 rpm, above the gear-pair mode's first
// harmonic resonance at light load: the teeth separate every other mesh period and the motion
// settles on a period-2 orbit, whose peak is the peak of a long plain integration (2000 periods
// from the static state, sampled at 16 steps per position, the last 200 periods): 0.5 % (the
// issue's; the sampled peak of the long run converges linearly with the step, 0.54 % low at 8
// steps per position, 0.31 % at 16).
TEST(DynamicAnalysis, PeriodTwoOrbitIsTheLongIntegrationsPeak) {
  const DynamicWorkspace w = testCase1(0.1);
  const double rpm = 10800.0;
  const DynamicResult r = solveDynamic(w.drive, w.mesh, rpm);
  ASSERT_EQ(r.response, ResponseType::Subharmonic) << responseName(r.response, r.orbitPeriods);
  EXPECT_EQ(r.orbitPeriods, 2);
  EXPECT_EQ(responseName(r.response, r.orbitPeriods), "period-2");
  EXPECT_TRUE(r.settled);
  EXPECT_EQ(r.statisticsPeriods, 2);
  EXPECT_LT(r.floquetMultiplier, 1.0);
  EXPECT_GT(r.periodPeakSpread, 0.5);  // the two periods differ: one strikes, the other barely touches
  const int N = 16 * w.mesh.positions;
  const MeshExcitation x = buildExcitation(w.mesh, N);
  const TorsionalIntegrator integ(w.drive, x, rpm);
  TorsionalState y = staticState(w.drive, w.mesh);
  double tl = integ.nominalLoadTorque();
  const double ratio = w.drive.baseRadiusPinion / w.drive.baseRadiusGear;
  PeriodTrace trace;
  trace.resize(N, x.pairs);
  double peak = 0.0;
  for (int p = 0; p < 2000; ++p) {
    tl = integ.nominalLoadTorque() + integ.period(y, tl, &trace) / ratio;
    if (p < 1800) continue;
    for (const MeshSample& s : trace.sample) {
      for (int j = 0; j < x.pairs; ++j) peak = std::max(peak, s.load[static_cast<std::size_t>(j)]);
    }
  }
  testing::recordFigure("orbit_dynamic_factor", r.dynamicFactor);
  testing::recordFigure("orbit_peak_N", r.maxDynamicLoad);
  testing::recordFigure("long_integration_peak_N", peak);
  testing::recordFigure("difference", r.maxDynamicLoad / peak - 1.0);
  EXPECT_NEAR(r.maxDynamicLoad, peak, 0.005 * peak);
}

// The same light load at 4500 rpm: vibro-impact, whole mesh periods without contact, no orbit of
// up to 8 periods. The speed still delivers: the statistics of the stated window, flagged.
TEST(DynamicAnalysis, NoOrbitGivesTheWindowsStatistics) {
  const DynamicWorkspace w = testCase1(0.1);
  const DynamicResult r = solveDynamic(w.drive, w.mesh, 4500.0);
  EXPECT_EQ(r.response, ResponseType::Unsettled);
  EXPECT_FALSE(r.settled);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(r.finite);
  EXPECT_EQ(r.orbitPeriods, 0);
  EXPECT_GE(r.statisticsPeriods, kWindowPeriods);
  EXPECT_GE(r.transientPeriods, kMinTransientPeriods);
  EXPECT_GT(r.windowQuarterSpread, kStationarySpread);  // what makes it unsettled, not steady-non-periodic
  // Order of the per-period statistics: smallest ≤ 99th percentile ≤ largest (= the max load).
  EXPECT_LE(r.periodPeakMin, r.periodPeakP99);
  EXPECT_LE(r.periodPeakP99, r.maxDynamicLoad);
  EXPECT_NEAR(r.periodPeakSpread, (r.maxDynamicLoad - r.periodPeakMin) / r.maxDynamicLoad, 1e-12);
  EXPECT_GT(r.contactLossFraction, 0.0);
  EXPECT_NEAR(r.dynamicFactor, r.maxDynamicLoad / r.maxStaticLoad, 1e-12);
  EXPECT_NEAR(r.dynamicLoadFactor, r.maxDynamicLoad / r.transmittedLoad, 1e-12);
  // The reported mesh cycle is the window's period with the highest peak.
  EXPECT_LE(*std::max_element(r.dynamicLoad.begin(), r.dynamicLoad.end()), r.maxDynamicLoad);
  EXPECT_FALSE(r.next.valid);  // nothing to warm-start a neighbour from
}

// The closed form of the 4-DOF modes: referred to the pinion side the drive is a chain
// J_M –k₁– J₁ –k_m R_b1²– J₂ρ² –k₂ρ²– J_L ρ² (ρ = R_b1/R_b2); Holzer's recursion makes the torque
// left at the free end a polynomial in λ = ω², λ·(cubic), whose roots come from Cardano's
// trigonometric formula, and the recursion itself gives each mode shape.
struct Poly {
  std::array<double, 5> c{};  // c[i] λ^i
  Poly operator*(double k) const {
    Poly p = *this;
    for (double& x : p.c) x *= k;
    return p;
  }
  Poly operator+(const Poly& o) const {
    Poly p = *this;
    for (std::size_t i = 0; i < 5; ++i) p.c[i] += o.c[i];
    return p;
  }
  Poly timesLambda() const {
    Poly p;
    for (std::size_t i = 0; i + 1 < 5; ++i) p.c[i + 1] = c[i];
    return p;
  }
  double at(double l) const {
    double v = 0.0;
    for (std::size_t i = 5; i-- > 0;) v = v * l + c[i];
    return v;
  }
};

TEST(DynamicAnalysis, ModesAreNamedFromTheirClosedFormShapes) {
  for (const PairCase& pc : pairCases()) {
    SCOPED_TRACE(pc.name);
    const GearSystem& s = pc.system;
    const DynamicWorkspace w = buildDynamicWorkspace(s, s.torque);
    const Chain ch(w, s);
    const double rb1 = ch.rb1, rb2 = ch.rb2, rho = rb1 / rb2;
    const double km = w.mesh.meanMeshStiffness;
    const std::array<double, 4> J = {s.motorInertia, s.pinion.inertia, s.gear.inertia * rho * rho,
                                     s.loadInertia * rho * rho};
    const std::array<double, 3> K = {s.inputShaftStiffness, km * rb1 * rb1, s.outputShaftStiffness * rho * rho};
    // Holzer: θ₀ = 1, T_i = Σ_{j ≤ i} λ J_j θ_j, θ_{i+1} = θ_i − T_i/K_i; residual T_3.
    std::array<Poly, 4> theta;
    theta[0].c[0] = 1.0;
    Poly torque;
    for (std::size_t i = 0; i < 4; ++i) {
      torque = torque + theta[i].timesLambda() * J[i];
      if (i < 3) theta[i + 1] = theta[i] + torque * (-1.0 / K[i]);
    }
    // torque = λ (a0 + a1 λ + a2 λ² + a3 λ³): Cardano, three real roots.
    const double a3 = torque.c[4], a2 = torque.c[3] / a3, a1 = torque.c[2] / a3, a0 = torque.c[1] / a3;
    const double p = a1 - a2 * a2 / 3.0, q = 2.0 * a2 * a2 * a2 / 27.0 - a2 * a1 / 3.0 + a0;
    std::vector<double> lambdas;
    for (int k = 0; k < 3; ++k) {
      const double t = 2.0 * std::sqrt(-p / 3.0) *
                       std::cos(std::acos(3.0 * q / (2.0 * p) * std::sqrt(-3.0 / p)) / 3.0 - 2.0 * kPi * k / 3.0);
      lambdas.push_back(t - a2 / 3.0);
    }
    std::sort(lambdas.begin(), lambdas.end());
    ASSERT_EQ(w.drive.modes.size(), 3u);
    std::size_t pairMode = 0;
    for (std::size_t m = 0; m < 3; ++m) {
      const DriveMode& mode = w.drive.modes[m];
      const double f = std::sqrt(lambdas[m]) / (2 * kPi);
      EXPECT_NEAR(mode.frequency, f, 1e-9 * f) << m;
      // Shape back to the gear's own angles (θ₂ = ρ θ₂′), largest component +1.
      std::array<double, 4> shape{};
      for (std::size_t i = 0; i < 4; ++i) shape[i] = theta[i].at(lambdas[m]) * (i >= 2 ? rho : 1.0);
      const double big = *std::max_element(shape.begin(), shape.end(), [](double a, double b) { return std::abs(a) < std::abs(b); });
      for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(mode.shape[i], shape[i] / big, 1e-7) << m << " " << i;
      // Strain energy shares of the shafts and the mesh.
      const double e1 = K[0] * std::pow(shape[0] - shape[1], 2);
      const double em = km * std::pow(rb1 * shape[1] - rb2 * shape[2], 2);
      const double e2 = s.outputShaftStiffness * std::pow(shape[2] - shape[3], 2);
      EXPECT_NEAR(mode.energyShare[0], e1 / (e1 + em + e2), 1e-7) << m;
      EXPECT_NEAR(mode.energyShare[1], em / (e1 + em + e2), 1e-7) << m;
      if (em / (e1 + em + e2) > mode.energyShare[1] - 1e-7 && mode.kind == ModeKind::GearPair) pairMode = m;
      // The mesh harmonic h meets the mode at 60 f/(h N₁) rpm, h = 1 … 4.
      const std::vector<double> speeds = harmonicResonanceSpeeds(w.drive.pinionTeeth, mode.frequency);
      ASSERT_EQ(speeds.size(), 4u);
      for (int h = 1; h <= 4; ++h) {
        EXPECT_NEAR(speeds[static_cast<std::size_t>(h - 1)], 60.0 * f / (h * s.pinion.teeth), 1e-9 * speeds[0]) << m << " " << h;
      }
    }
    // The gear-pair mode is the one with the largest mesh share.
    for (std::size_t m = 0; m < 3; ++m) EXPECT_LE(w.drive.modes[m].energyShare[1], w.drive.modes[pairMode].energyShare[1]);
    if (pc.name == "TEST-1") {
      for (std::size_t m = 0; m < 3; ++m) testing::recordFigure("TEST-1_mode_Hz_" + std::to_string(m), w.drive.modes[m].frequency);
      testing::recordFigure("TEST-1_pair_mesh_share", w.drive.modes[2].energyShare[1]);
      const std::array<ModeKind, 3> kinds = {ModeKind::BothShafts, ModeKind::BothShafts, ModeKind::GearPair};
      for (std::size_t m = 0; m < 3; ++m) EXPECT_EQ(w.drive.modes[m].kind, kinds[m]) << m;
      // TEST-1's two shaft modes twist both shafts alike (motor against load at 181 Hz, the gears
      // against motor and load at 821 Hz); neither is a gear-pair resonance.
      EXPECT_GT(w.drive.modes[0].energyShare[0], 0.4);
      EXPECT_GT(w.drive.modes[0].energyShare[2], 0.4);
      EXPECT_GT(w.drive.modes[2].energyShare[1], 0.9);
    }
  }
}

// operating.shaft_damping_ratio is modal: each shaft mode of the linearised drive (constant mean
// mesh stiffness, mesh damper on) decays at that ratio. Released from its static state displaced
// along one shaft mode, the mode's energy falls as e^(−2ζωt); measured over 20 cycles, ζ within
// 2 % of 0.02 (the rest of the energy leaks to the other modes only through the small
// non-proportional part of the damping).
TEST(DynamicAnalysis, ShaftModesDecayAtTheShaftDampingRatio) {
  for (const PairCase& pc : pairCases()) {
    DynamicWorkspace w = buildDynamicWorkspace(pc.system, pc.system.torque);
    DriveTrain& d = w.drive;
    d.friction = false;
    const Chain ch(w, pc.system);
    const double k = w.mesh.meanMeshStiffness;
    const std::array<double, 4>& J = ch.J;
    int shaftMode = 0;
    for (std::size_t m = 0; m < 3; ++m) {
      const DriveMode& mode = d.modes[m];
      if (mode.kind == ModeKind::GearPair) continue;
      const double omega = 2 * kPi * mode.frequency;
      // A mesh period of a tenth of the mode's period; 480 steps each.
      const MeshExcitation x = harmonicExcitation(480, k, 0.0, 0.5 * w.tables.geometry.lineOfActionLength);
      const TorsionalIntegrator integ(d, x, rpmForMeshFrequency(pc.system, 10.0 * mode.frequency));
      const TorsionalState eq = constantMeshEquilibrium(ch, pc.system.torque, k);
      // Displaced by 1 % of the static mesh deflection along the mode: contact is never lost.
      const double scale = 0.01 * (pc.system.torque / ch.rb1 / k) / ch.rb1;
      TorsionalState y = eq;
      for (std::size_t i = 0; i < 4; ++i) y.q[i] += scale * mode.shape[i];
      double modal = 0.0;
      for (std::size_t i = 0; i < 4; ++i) modal += J[i] * mode.shape[i] * mode.shape[i];
      const auto energy = [&](const TorsionalState& st) {
        double eta = 0.0, rate = 0.0;
        for (std::size_t i = 0; i < 4; ++i) {
          eta += J[i] * mode.shape[i] * (st.q[i] - eq.q[i]);
          rate += J[i] * mode.shape[i] * st.v[i];
        }
        eta /= modal, rate /= modal;
        return 0.5 * (rate * rate + omega * omega * eta * eta);
      };
      const double e0 = energy(y);
      const int periods = 200;  // 20 cycles of the mode
      for (int p = 0; p < periods; ++p) integ.period(y, pc.system.torque * ch.rb2 / ch.rb1);
      const double t = periods * integ.meshPeriod();
      const double zeta = -std::log(energy(y) / e0) / (2.0 * omega * t);
      testing::recordFigure(pc.tag + "_zeta_" + std::to_string(shaftMode), zeta);
      testing::recordFigure(pc.tag + "_mode_Hz_" + std::to_string(shaftMode), mode.frequency);
      // Measured 0.020004 on every shaft mode of the four pairs (the energy leaks to the other modes
      // through the small non-proportional part of the damping): 2e-5, 5 × the 4e-6 seen.
      EXPECT_NEAR(zeta, 0.02, 2e-5) << pc.name << " " << mode.frequency << " Hz";
      // The damped eigenvalues say so too.
      EXPECT_NEAR(mode.dampingRatio, 0.02, 1e-4) << pc.name << " " << mode.frequency << " Hz";
      ++shaftMode;
    }
    EXPECT_EQ(shaftMode, 2) << pc.name;
  }
}

// A survey whose step skips a sharp resonance (TEST-1 with the mesh damping ratio at 0.02: the
// gear-pair resonance sharpens and, with contact loss, leans to lower speed) adds speeds around
// the resonance speed between its speeds and zooms on the highest point; it finds the peak of a
// dense 5 rpm survey within 1 % (the issue's), where the plain 500 rpm survey is 7 % low.
TEST(DynamicAnalysis, RefinementFindsTheResonancePeakBetweenTheSteps) {
  GearSystem s = testing::loadCase("TEST-1.IN");
  s.meshDampingRatio = 0.02;
  const DynamicWorkspace w = buildDynamicWorkspace(s, s.torque);
  std::vector<double> coarse, dense;
  for (double n = 7000; n <= 10000; n += 500) coarse.push_back(n);
  for (double n = 8300; n <= 8600; n += 5) dense.push_back(n);
  const auto highest = [](const std::vector<DynamicResult>& v) {
    return std::max_element(v.begin(), v.end(), [](const DynamicResult& a, const DynamicResult& b) {
      return a.dynamicFactor < b.dynamicFactor;
    });
  };
  const std::vector<DynamicResult> plain = sweepDynamic(w.drive, w.mesh, coarse);
  const std::vector<DynamicResult> refined = refinedSweep(w.drive, w.mesh, coarse);
  const std::vector<DynamicResult> reference = sweepDynamic(w.drive, w.mesh, dense);
  const double peak = highest(reference)->dynamicFactor;
  testing::recordFigure("dense_peak", peak);
  testing::recordFigure("dense_peak_rpm", highest(reference)->rpm);
  testing::recordFigure("plain_peak", highest(plain)->dynamicFactor);
  testing::recordFigure("plain_peak_rpm", highest(plain)->rpm);
  testing::recordFigure("plain_shortfall", 1.0 - highest(plain)->dynamicFactor / peak);
  testing::recordFigure("refined_peak", highest(refined)->dynamicFactor);
  testing::recordFigure("refined_peak_rpm", highest(refined)->rpm);
  testing::recordFigure("refined_speeds", static_cast<double>(refined.size()));
  testing::recordFigure("refined_difference", highest(refined)->dynamicFactor / peak - 1.0);
  EXPECT_LT(highest(plain)->dynamicFactor, 0.95 * peak);
  EXPECT_NEAR(highest(refined)->dynamicFactor, peak, 0.01 * peak);
  EXPECT_TRUE(highest(refined)->refined);
  // The added speeds are marked and the survey stays in ascending speed, the coarse speeds kept.
  int added = 0;
  for (std::size_t i = 0; i < refined.size(); ++i) {
    if (i > 0) {
      EXPECT_LT(refined[i - 1].rpm, refined[i].rpm);
    }
    added += refined[i].refined ? 1 : 0;
  }
  EXPECT_EQ(refined.size() - static_cast<std::size_t>(added), coarse.size());
  // The resonance speed itself (mesh frequency = gear-pair mode) is among them.
  const double resonance = harmonicResonanceSpeeds(w.drive.pinionTeeth, w.drive.modes.back().frequency)[0];
  EXPECT_TRUE(std::any_of(refined.begin(), refined.end(),
                          [&](const DynamicResult& r) { return std::abs(r.rpm - resonance) < 0.06; }));
}

}  // namespace
}  // namespace gearopt
