// Hertzian contact stress and the ISO 6336-2/-3 safety factors against a hand ISO 6336
// calculation (method B) of the 50:50 spur pair configs/gears/KB-50-50.yaml, and the limits the
// contact stress must meet.
#include "models/safety_factors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "models/contact_stress.hpp"
#include "models/static_analysis.hpp"
#include "tests/models/cases.hpp"

namespace gearopt {
namespace {

constexpr double kPi = std::numbers::pi;

double involute(double a) { return std::tan(a) - a; }

// ISO 6336-3:2006 method B for an external spur gear cut by a rack (clause 6.2): Y_F and Y_S at
// the outer point of single tooth contact, written out from the standard's equations (no
// protuberance, no helix). `contactRatio` ε_α of the pair.
struct IsoRoot {
  double formFactor = 0.0;  // Y_F
  double stressCorrection = 0.0;  // Y_S
};
IsoRoot isoRootFactors(double m, int z, double alpha, double x, double hfP, double rhoFP, double da,
                       double contactRatio) {
  const double E = kPi / 4.0 * m - hfP * std::tan(alpha) - (1.0 - std::sin(alpha)) * rhoFP / std::cos(alpha);
  const double G = rhoFP / m - hfP / m + x;
  const double H = 2.0 / z * (kPi / 2.0 - E / m) - kPi / 3.0;
  double theta = kPi / 6.0;
  for (int i = 0; i < 100; ++i) theta = 2.0 * G / z * std::tan(theta) - H;
  const double sFn = m * (z * std::sin(kPi / 3.0 - theta) + std::sqrt(3.0) * (G / std::cos(theta) - rhoFP / m));
  const double rhoF =
      m * (rhoFP / m + 2.0 * G * G / (std::cos(theta) * (z * std::cos(theta) * std::cos(theta) - 2.0 * G)));
  const double d = m * z;
  const double db = d * std::cos(alpha);
  const double roll = std::sqrt(da * da / 4.0 - db * db / 4.0) - kPi * d * std::cos(alpha) / z * (contactRatio - 1.0);
  const double de = 2.0 * std::sqrt(roll * roll + db * db / 4.0);
  const double alphaEn = std::acos(db / de);
  const double gammaE = (0.5 * kPi + 2.0 * std::tan(alpha) * x) / z + involute(alpha) - involute(alphaEn);
  const double alphaFen = alphaEn - gammaE;
  const double hFe = 0.5 * m *
                     ((std::cos(gammaE) - std::sin(gammaE) * std::tan(alphaFen)) * de / m -
                      z * std::cos(kPi / 3.0 - theta) - G / std::cos(theta) + rhoFP / m);
  IsoRoot r;
  r.formFactor = 6.0 * hFe / m * std::cos(alphaFen) / ((sFn / m) * (sFn / m) * std::cos(alpha));
  const double L = sFn / hFe;
  const double qs = sFn / (2.0 * rhoF);
  r.stressCorrection = (1.2 + 0.13 * L) * std::pow(qs, 1.0 / (1.21 + 2.3 / L));
  return r;
}

struct Pair {
  GearSystem system;
  MeshGeometry geometry;
  MeshTables tables;
  StaticResult result;
};

// The unmodified KB-50-50 pair without contact extension (ISO's path of contact), finely sampled
// so that the single-pair points B and D lie within 0.004 mm of a mesh position.
Pair kbPair() {
  Pair p;
  p.system = testing::loadCase("KB-50-50.yaml");
  p.system.contactExtension = false;
  p.system.meshPositions = 2000;
  p.system.pinion.material = {"", 500e6, 1500e6};
  p.system.gear.material = {"", 500e6, 1500e6};
  p.geometry = buildGeometry(p.system);
  p.tables = buildMeshTables(p.system, p.geometry);
  p.result = solveStatic(p.tables, Modification{}, p.system.torque);
  return p;
}

TEST(ContactStress, HertzClosedForm) {
  // Two steel cylinders of 20 and 30 mm radius, 1000 N over 10 mm: E* = E/(2(1 − ν²)) for equal
  // materials; p0 = √(P′E*/(πR)) (Johnson eq. 4.45).
  const double E = 206e9, nu = 0.3;
  const double estar = E / (2.0 * (1.0 - nu * nu));
  const double R = 1.0 / (1.0 / 0.02 + 1.0 / 0.03);
  const double expected = std::sqrt(1000.0 / 0.01 * estar / (kPi * R));
  EXPECT_NEAR(hertzContactStress(1000.0, 0.01, estar, 0.02, 0.03) / expected, 1.0, 1e-14);
  // σ ∝ √W: four times the load, twice the stress.
  EXPECT_NEAR(hertzContactStress(4000.0, 0.01, estar, 0.02, 0.03) / expected, 2.0, 1e-14);
  EXPECT_EQ(hertzContactStress(0.0, 0.01, estar, 0.02, 0.03), 0.0);
}

TEST(SafetyFactors, KbPairAgainstHandIsoCalculation) {
  const Pair p = kbPair();
  ASSERT_TRUE(p.result.converged);
  const GearSystem& s = p.system;
  const double m = s.module, alpha = s.pressureAngle, b = s.faceWidth;
  const int z = s.pinion.teeth;
  const double d = m * z, da = s.pinion.outsideDiameter;
  const double Ft = s.torque / (d / 2.0);  // nominal tangential load at the reference circle, N
  const double eps = p.geometry.contactRatio;
  ASSERT_NEAR(eps, 1.755, 0.001);  // the published pair's contact ratio

  // ISO 6336-2: σ_H = Z_B Z_H Z_E √(F_t (u + 1)/(d₁ b u)) with K_A = K_v = K_Hα = K_Hβ = 1 and
  // Z_ε = 1 (at B one pair carries the whole load, which GearOpt's load sharing gives directly).
  const double aw = p.geometry.operatingPressureAngle;
  const double zE = std::sqrt(1.0 / (kPi * 2.0 * (1.0 - 0.09) / s.pinion.youngsModulus));
  const double zH = std::sqrt(2.0 * std::cos(aw) / (std::cos(alpha) * std::cos(alpha) * std::sin(aw)));
  const double db = d * std::cos(alpha);
  const double tanA = std::sqrt(da * da / (db * db) - 1.0);
  const double m1 = std::tan(aw) / std::sqrt((tanA - 2.0 * kPi / z) * (tanA - (eps - 1.0) * 2.0 * kPi / z));
  const double zB = std::max(1.0, m1);
  const double u = 1.0;
  const double sigmaH = zB * zH * zE * std::sqrt(Ft / (d * b) * (u + 1.0) / u);

  // ISO 6336-3 method B: σ_F = F_t/(b m) Y_F Y_S at the outer point of single contact.
  const IsoRoot root = isoRootFactors(m, z, alpha, 0.0, (s.pinion.cutterAddendum + s.pinion.clearance) * m,
                                      s.pinion.cutterEdgeRadius * m, da, eps);
  const double sigmaF = Ft / (b * m) * root.formFactor * root.stressCorrection;

  const ContactStress contact = contactStress(p.tables, p.result.pairLoad, p.result.transmittedLoad);
  // B and D are mesh positions to within 0.004 mm of a 25 mm radius of curvature: 0.1 % at most
  // in σ_H; the same sampling and the numerically generated fillet's 30° tangent points against
  // ISO's closed form hold σ_F to 0.5 %.
  EXPECT_NEAR(contact.maxDedendum[0] / sigmaH, 1.0, 2e-3) << contact.maxDedendum[0] << " vs " << sigmaH;
  EXPECT_NEAR(contact.maxDedendum[1] / sigmaH, 1.0, 2e-3);  // the 50:50 pair: Z_D = Z_B
  EXPECT_NEAR(p.result.maxFilletStress[0] / sigmaF, 1.0, 5e-3) << p.result.maxFilletStress[0] << " vs " << sigmaF;

  const SafetyFactors f = safetyFactors({s.pinion.material, s.gear.material}, p.result.maxFilletStress,
                                        contact.maxDedendum);
  // S_H = σ_H,lim/σ_H and S_F = 2 σ_F,lim/σ_F (Y_ST = 2, every life and size factor 1).
  EXPECT_NEAR(f.contact[0] / (1500e6 / sigmaH), 1.0, 2e-3);
  EXPECT_NEAR(f.bending[0] / (2.0 * 500e6 / sigmaF), 1.0, 5e-3);
  // Identical gears: the same up to where the mesh positions fall against each gear's own
  // single-pair point (one position step of 0.004 mm).
  EXPECT_NEAR(f.bending[1] / f.bending[0], 1.0, 1e-3);
  std::printf("KB-50-50 at 340 N·m: sigma_H %.2f MPa (ISO %.2f), sigma_F %.2f MPa (ISO %.2f), S_H %.4f, S_F %.4f\n",
              contact.maxDedendum[0] / 1e6, sigmaH / 1e6, p.result.maxFilletStress[0] / 1e6, sigmaF / 1e6, f.contact[0],
              f.bending[0]);
}

TEST(ContactStress, CornerContactIsNotRatedAndUnloadedPairsAreZero) {
  GearSystem s = testing::loadCase("KB-50-50.yaml");
  const MeshGeometry g = buildGeometry(s);
  const MeshTables t = buildMeshTables(s, g);
  const StaticResult r = solveStatic(t, Modification{}, s.torque);
  const ContactStress c = contactStress(t, r.pairLoad, r.transmittedLoad);
  for (std::size_t i = 0; i < c.stress.size(); ++i) {
    if (t.zone[i] != PairZone::Theoretical || r.pairLoad[i] <= 0.0) {
      EXPECT_EQ(c.stress[i], 0.0);
    }
  }
  // Contact extension is on by default: the unmodified pair's tip corners carry load beyond the
  // path of contact at 340 N·m.
  EXPECT_GT(c.maxCornerLoadShare, 0.0);
  EXPECT_LT(c.maxCornerLoadShare, 0.5);
}

TEST(SafetyFactors, NamedGradesAndMissingAllowables) {
  const IsoMaterial* mq = findIsoMaterial("case-hardened-MQ");
  ASSERT_NE(mq, nullptr);
  EXPECT_EQ(mq->contactLimit, 1500e6);
  EXPECT_EQ(findIsoMaterial("unobtainium"), nullptr);
  // No allowables: no safety factor (NaN), never a number made up.
  const SafetyFactors none = safetyFactors({}, {200e6, 200e6}, {900e6, 900e6});
  EXPECT_TRUE(std::isnan(none.bending[0]) && std::isnan(none.contact[1]));
}

}  // namespace
}  // namespace gearopt
