// Helical geometry against hand calculation (ISO 21771 formulas written out here, not taken from
// the code), the contact lines of an ideal helical mesh against an independent clipping of each
// line to the zone of contact, and the ISO 6336-1 stiffness estimates recomputed by hand.
#include "models/helical.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "tests/models/cases.hpp"

namespace gearopt {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// HELICAL-1 by hand: m_n 3 mm, α_n 20°, β 20°, z 27/35, b 30 mm, x = 0, addendum 1 m_n.
struct HandCalculation {
  double mt, alphaT, betaB, pbt, epsAlpha, epsBeta;
};

HandCalculation helicalOneByHand() {
  const double mn = 3e-3, alphaN = 20 * kDeg, beta = 20 * kDeg, b = 30e-3;
  const int z1 = 27, z2 = 35;
  HandCalculation h;
  h.mt = mn / std::cos(beta);
  h.alphaT = std::atan(std::tan(alphaN) / std::cos(beta));
  h.betaB = std::asin(std::sin(beta) * std::cos(alphaN));  // ISO 21771 form, not the code's tan form
  const double r1 = z1 * h.mt / 2, r2 = z2 * h.mt / 2;
  const double rb1 = r1 * std::cos(h.alphaT), rb2 = r2 * std::cos(h.alphaT);
  const double ra1 = r1 + mn, ra2 = r2 + mn;  // h_a = m_n, no shift
  const double a = r1 + r2;                   // x1 + x2 = 0: the reference centre distance, α_wt = α_t
  h.pbt = kPi * h.mt * std::cos(h.alphaT);
  h.epsAlpha = (std::sqrt(ra1 * ra1 - rb1 * rb1) + std::sqrt(ra2 * ra2 - rb2 * rb2) - a * std::sin(h.alphaT)) / h.pbt;
  h.epsBeta = b * std::sin(beta) / (kPi * mn);
  return h;
}

TEST(HelicalGeometry, HelicalOneMatchesTheHandCalculation) {
  const GearSystem s = testing::loadCase("HELICAL-1.yaml");
  const HelicalMesh mesh = buildHelicalGeometry(s);
  const HelicalGeometry& g = mesh.helix;
  const HandCalculation h = helicalOneByHand();
  // Closed forms evaluated two ways (different but exact formulas): agreement to round-off, 1e-9
  // absolute on ratios and angles, 1e-9 relative on lengths as the issue asks.
  EXPECT_NEAR(g.transverseModule, h.mt, 1e-9 * h.mt);
  EXPECT_NEAR(g.transversePressureAngle, h.alphaT, 1e-9);
  EXPECT_NEAR(g.baseHelixAngle, h.betaB, 1e-9);
  EXPECT_NEAR(g.transverseBasePitch, h.pbt, 1e-9 * h.pbt);
  EXPECT_NEAR(g.normalBasePitch, h.pbt * std::cos(h.betaB), 1e-9 * h.pbt);  // p_bn = p_bt cos β_b
  EXPECT_NEAR(g.transverseContactRatio, h.epsAlpha, 1e-9);
  EXPECT_NEAR(g.overlapRatio, h.epsBeta, 1e-9);
  EXPECT_NEAR(g.totalContactRatio, h.epsAlpha + h.epsBeta, 1e-9);
  EXPECT_NEAR(g.overlapRatio, 1.0886839289455739, 1e-12);  // 30 sin 20° / (3π)
  // ε_β = b tan β_b / p_bt: the stagger over the face is ε_β base pitches.
  EXPECT_NEAR(g.faceWidth * std::tan(g.baseHelixAngle) / g.transverseBasePitch, g.overlapRatio, 1e-12);
  EXPECT_NEAR(std::abs(g.stagger(0.5 * g.faceWidth) - g.stagger(-0.5 * g.faceWidth)), h.epsBeta * h.pbt, 1e-15);
  EXPECT_NEAR(g.axialPitch, kPi * 3e-3 / std::sin(20 * kDeg), 1e-15);
  // The transverse section's base radius: r cos α_t.
  EXPECT_NEAR(mesh.transverse.pinion.baseRadius, 27 * h.mt / 2 * std::cos(h.alphaT), 1e-15);
  EXPECT_NEAR(mesh.transverse.basePitch, h.pbt, 1e-15);
  // buildGeometry of the helical model is its transverse section's.
  EXPECT_EQ(buildGeometry(s).contactRatio, mesh.transverse.contactRatio);
}

TEST(HelicalGeometry, HandOnlyReversesTheStagger) {
  GearSystem s = testing::loadCase("HELICAL-1.yaml");
  const HelicalGeometry right = buildHelicalGeometry(s).helix;
  s.face.helix.hand = HelixHand::Left;
  const HelicalGeometry left = buildHelicalGeometry(s).helix;
  EXPECT_EQ(right.totalContactRatio, left.totalContactRatio);
  EXPECT_GT(right.stagger(1e-3), 0.0);
  EXPECT_EQ(left.stagger(1e-3), -right.stagger(1e-3));
}

TEST(HelicalGeometry, ZeroHelixIsTheSpurModelExactly) {
  for (const char* file : {"TEST-1.IN", "TEST-3.IN", "SI-27-35.yaml"}) {
    const GearSystem s = testing::loadCase(file);
    const GearSystem t = transverseSection(s);
    EXPECT_EQ(t.module, s.module) << file;
    EXPECT_EQ(t.pressureAngle, s.pressureAngle) << file;
    EXPECT_EQ(t.pinion.cutterEdgeRadius, s.pinion.cutterEdgeRadius) << file;
    EXPECT_EQ(t.elasticity, s.elasticity) << file;
    const MeshGeometry spur = buildGeometry(s);
    const HelicalMesh helical = buildHelicalGeometry(s);
    EXPECT_EQ(helical.transverse.contactRatio, spur.contactRatio) << file;
    EXPECT_EQ(helical.transverse.sStart, spur.sStart) << file;
    EXPECT_EQ(helical.transverse.gear.outsideRadius, spur.gear.outsideRadius) << file;
    EXPECT_EQ(helical.helix.overlapRatio, 0.0) << file;
    EXPECT_EQ(helical.helix.totalContactRatio, spur.contactRatio) << file;
    EXPECT_EQ(helical.helix.transverseModule, s.module) << file;
    EXPECT_EQ(helical.helix.stagger(1e-3), 0.0) << file;
  }
}

TEST(HelicalGeometry, TransverseSectionKeepsTheToothHeights) {
  GearSystem s = testing::loadCase("HELICAL-1.yaml");
  s.pinion.profileShift = 0.3;
  s.gear.profileShift = -0.2;
  const HelicalMesh mesh = buildHelicalGeometry(s);
  const double mt = s.module / std::cos(s.face.helix.angle);
  // Tip radius r + (1 + x) m_n and root radius r − (1.25 − x) m_n, with r = z m_t / 2: the
  // heights of the normal section (ISO 21771).
  EXPECT_NEAR(mesh.transverse.pinion.outsideRadius, 27 * mt / 2 + 1.3 * s.module, 1e-15);
  EXPECT_NEAR(mesh.transverse.gear.outsideRadius, 35 * mt / 2 + 0.8 * s.module, 1e-15);
  EXPECT_NEAR(mesh.transverse.pinion.rootRadius, 27 * mt / 2 - 0.95 * s.module, 1e-12);
  EXPECT_NEAR(mesh.transverse.gear.rootRadius, 35 * mt / 2 - 1.45 * s.module, 1e-12);
}

TEST(HelicalGeometry, TotalContactRatioBelowOneIsRefused) {
  GearSystem s = testing::loadCase("HELICAL-1.yaml");
  // Tip diameters cut until ε_α ≈ 0.9, on a narrow face: ε_γ < 1.
  s.pinion.outsideDiameter = 2 * (27 * s.module / std::cos(s.face.helix.angle) / 2 + 0.55 * s.module);
  s.gear.outsideDiameter = 2 * (35 * s.module / std::cos(s.face.helix.angle) / 2 + 0.55 * s.module);
  s.faceWidth = 1e-3;
  try {
    buildHelicalGeometry(s);
    FAIL() << "ε_γ < 1 accepted";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.field(), "mesh.total_contact_ratio");
    EXPECT_LT(e.values().at(2).si, 1.0);
  }
  // A wide face makes ε_γ ≥ 1, but the slices still need ε_α ≥ 1.
  s.faceWidth = 30e-3;
  try {
    buildHelicalGeometry(s);
    FAIL() << "ε_α < 1 accepted";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.field(), "mesh.contact_ratio");
    EXPECT_GT(e.values().at(1).si, 1.0);
  }
}

TEST(HelicalGeometry, AnalysesOfOneSpurMeshRefuseAHelicalFace) {
  const GearSystem s = testing::loadCase("HELICAL-1.yaml");
  EXPECT_THROW(requireSpurFace(s), ModelError);
  GearSystem spur = testing::loadCase("SI-27-35.yaml");
  EXPECT_NO_THROW(requireSpurFace(spur));
  spur.face.lead[1].crowning = 5e-6;
  try {
    requireSpurFace(spur);
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_EQ(e.field(), "lead_modification.gear.crowning");
  }
}

// --- Slices ---------------------------------------------------------------------------------------

TEST(FaceSlices, StaggerSpansTheOverlapAndSeparationsAreTheLeadsAtTheCentres) {
  GearSystem s = testing::loadCase("HELICAL-1.yaml");
  s.face.lead[0].crowning = 10e-6;
  s.face.misalignment = 12e-6;
  const HelicalGeometry h = buildHelicalGeometry(s).helix;
  const int n = 24;
  const auto slices = faceSlices(s, h, n);
  ASSERT_EQ(slices.size(), 24u);
  double width = 0.0;
  for (const FaceSlice& slice : slices) {
    width += slice.width;
    // y tan β_b along the line of action, right hand: closed form.
    EXPECT_NEAR(slice.stagger, slice.y * std::tan(h.baseHelixAngle), 1e-15);
    const double r = slice.y / (0.5 * s.faceWidth);
    EXPECT_NEAR(slice.separation, 10e-6 * r * r + 12e-6 * slice.y / s.faceWidth, 1e-18);
  }
  EXPECT_NEAR(width, s.faceWidth, 1e-15);
  // The staggers of the end slices are (N − 1)/N of the overlap apart: ε_β p_bt over the face.
  EXPECT_NEAR(slices.back().stagger - slices.front().stagger, (n - 1.0) / n * h.overlapRatio * h.transverseBasePitch,
              1e-15);
}

TEST(FaceSlices, SliceSystemIsTheTransverseSectionOfItsWidth) {
  const GearSystem s = testing::loadCase("HELICAL-1.yaml");
  const GearSystem one = faceSliceSystem(s, 10);
  EXPECT_TRUE(one.face.spur());
  EXPECT_NEAR(one.faceWidth, 3e-3, 1e-18);
  EXPECT_NEAR(one.torque, 20.0, 1e-12);
  EXPECT_EQ(one.elasticity, Elasticity::PlaneStrain);  // b = 10 m_n: plane strain for the face
  EXPECT_EQ(one.module, transverseSection(s).module);
  // A spur model's single slice is the model, its elasticity made explicit.
  const GearSystem spur = testing::loadCase("SI-27-35.yaml");
  const GearSystem whole = faceSliceSystem(spur, 1);
  EXPECT_EQ(whole.faceWidth, spur.faceWidth);
  EXPECT_EQ(whole.torque, spur.torque);
  EXPECT_EQ(whole.elasticity, Elasticity::PlaneStrain);  // 25 mm ≥ 5 × 3 mm
  EXPECT_EQ(faceSliceSystem(spur, 20).elasticity, Elasticity::PlaneStrain);  // not plane stress at 1.25 mm
}

// --- Contact lines -------------------------------------------------------------------------------

// The zone of contact in the plane of action, independently of the code's closed form: lines
// u = τ + n + ε_β η (η ∈ [0, 1] across the face), each clipped to [0, ε_α) and measured along
// its own length (b / cos β_b per unit η).
double clippedLength(const ContactLinePattern& p, double tau) {
  double total = 0.0;
  for (int n = -10; n <= 10; ++n) {
    const double u0 = tau + n, u1 = tau + n + p.overlapRatio;
    if (p.overlapRatio == 0.0) {
      if (u0 >= 0.0 && u0 < p.transverseContactRatio) total += p.faceWidth;
      continue;
    }
    const double lo = std::max(u0, 0.0), hi = std::min(u1, p.transverseContactRatio);
    if (hi > lo) total += (hi - lo) / p.overlapRatio * p.faceWidth / std::cos(p.baseHelixAngle);
  }
  return total;
}

// The extremes of L over τ: L is piecewise linear with kinks where a line's end crosses an edge
// of the zone (τ + n or τ + n + ε_β at 0 or ε_α), so its extremes lie among these points.
std::pair<double, double> extremes(const ContactLinePattern& p) {
  std::vector<double> taus;
  for (double edge : {0.0, p.transverseContactRatio}) {
    for (double shift : {0.0, p.overlapRatio}) taus.push_back(std::fmod(std::fmod(edge - shift, 1.0) + 1.0, 1.0));
  }
  double lo = 1e300, hi = -1e300;
  for (double t : taus) {
    for (double d : {0.0, 1e-13, -1e-13}) {
      const double l = contactLineLength(p, t + d);
      lo = std::min(lo, l);
      hi = std::max(hi, l);
    }
  }
  return {lo, hi};
}

TEST(ContactLines, ClosedFormEqualsTheClippedLines) {
  const HelicalGeometry h = buildHelicalGeometry(testing::loadCase("HELICAL-1.yaml")).helix;
  for (const ContactLinePattern& p :
       {contactLinePattern(h), ContactLinePattern{1.45, 0.3, 0.02, 0.2}, ContactLinePattern{2.2, 2.7, 0.05, 0.5},
        ContactLinePattern{1.6, 0.0, 0.01, 0.0}}) {
    for (int k = 0; k < 97; ++k) {
      const double tau = (k + 0.37) / 97.0;
      // Two exact computations of the same lengths: round-off only.
      EXPECT_NEAR(contactLineLength(p, tau), clippedLength(p, tau), 1e-12 * p.faceWidth) << tau;
    }
  }
}

TEST(ContactLines, ConstantWhenTheOverlapRatioIsAnInteger) {
  GearSystem s = testing::loadCase("HELICAL-1.yaml");
  for (int overlap : {1, 2}) {
    // ε_β = b sin β / (π m_n) = overlap exactly.
    s.faceWidth = overlap * kPi * s.module / std::sin(s.face.helix.angle);
    const HelicalGeometry h = buildHelicalGeometry(s).helix;
    ASSERT_NEAR(h.overlapRatio, overlap, 1e-12);
    const ContactLinePattern p = contactLinePattern(h);
    const double mean = meanContactLineLength(p);
    EXPECT_NEAR(mean, s.faceWidth * h.transverseContactRatio / std::cos(h.baseHelixAngle), 1e-15);
    for (int k = 0; k < 200; ++k) {
      // Constant to round-off of ε_β's own rounding (1e-12 relative).
      EXPECT_NEAR(contactLineLength(p, k / 200.0), mean, 1e-11 * mean);
    }
    EXPECT_NEAR(contactLineLengthFluctuation(p), 0.0, 1e-11 * mean);
  }
  // An integer ε_α gives a constant length too, whatever ε_β.
  const ContactLinePattern p{2.0, 0.37, 0.03, 0.3};
  EXPECT_NEAR(extremes(p).second - extremes(p).first, 0.0, 1e-14);
}

TEST(ContactLines, FluctuationFollowsTheKnownExpression) {
  const HelicalGeometry h = buildHelicalGeometry(testing::loadCase("HELICAL-1.yaml")).helix;
  for (const ContactLinePattern& p : {contactLinePattern(h), ContactLinePattern{1.45, 0.3, 0.02, 0.2},
                                      ContactLinePattern{1.3, 1.8, 0.05, 0.4}, ContactLinePattern{1.8, 0.5, 0.05, 0.4},
                                      ContactLinePattern{1.6, 0.0, 0.01, 0.0}}) {
    const auto [lo, hi] = extremes(p);
    // ΔL = b / (ε_β cos β_b) · min({ε_α}, 1 − {ε_α}, {ε_β}, 1 − {ε_β}): exact, so round-off.
    EXPECT_NEAR(hi - lo, contactLineLengthFluctuation(p), 1e-12 * p.faceWidth);
    // The mean over a base pitch is L_m = b ε_α / cos β_b (midpoint rule on a piecewise-linear
    // function with kinks: error below 1e-6 of L_m at 20000 points).
    double sum = 0.0;
    constexpr int kSamples = 20000;
    for (int k = 0; k < kSamples; ++k) sum += contactLineLength(p, (k + 0.5) / kSamples);
    EXPECT_NEAR(sum / kSamples, meanContactLineLength(p), 1e-6 * meanContactLineLength(p));
  }
  // HELICAL-1 by hand: {ε_β} = 0.0887 is the smallest of the four, ΔL = b {ε_β} / (ε_β cos β_b).
  const double beta = 20 * kDeg, betaB = std::asin(std::sin(beta) * std::cos(20 * kDeg));
  const double epsBeta = 0.030 * std::sin(beta) / (kPi * 3e-3);
  EXPECT_NEAR(contactLineLengthFluctuation(contactLinePattern(h)),
              0.030 * (epsBeta - 1.0) / (epsBeta * std::cos(betaB)), 1e-12);
}

TEST(ContactLines, FourierSeriesConvergesToTheExactLength) {
  const HelicalGeometry h = buildHelicalGeometry(testing::loadCase("HELICAL-1.yaml")).helix;
  for (const ContactLinePattern& p : {contactLinePattern(h), ContactLinePattern{1.45, 0.3, 0.02, 0.2}}) {
    double previous = 1e300;
    for (int terms : {50, 400, 3200}) {
      double worst = 0.0;
      for (int k = 0; k < 101; ++k) {
        const double tau = k / 101.0;
        worst = std::max(worst, std::abs(contactLineLengthSeries(p, tau, terms) - contactLineLength(p, tau)));
      }
      // L is continuous and piecewise linear (ε_β > 0): coefficients fall as 1/k², the error of
      // K terms as 1/K; each eightfold refinement must shrink it at least fourfold, and 3200
      // terms come within 1e-3 of L_m.
      EXPECT_LT(worst, previous / 4.0) << terms;
      previous = worst;
    }
    EXPECT_LT(previous, 1e-3 * meanContactLineLength(p));
  }
}

TEST(ContactLines, ThinSlicesConvergeToTheContinuousLength) {
  // What N slices of width b/N see of the ideal mesh: slice j at η_j = (j + ½)/N carries a line
  // wherever τ + n + ε_β η_j lies in [0, ε_α). The count converges to L(τ) as 1/N.
  const HelicalGeometry h = buildHelicalGeometry(testing::loadCase("HELICAL-1.yaml")).helix;
  const ContactLinePattern p = contactLinePattern(h);
  double previous = 1e300;
  for (int slices : {10, 40, 160}) {
    double worst = 0.0;
    for (int k = 0; k < 53; ++k) {
      const double tau = (k + 0.5) / 53.0;
      double length = 0.0;
      for (int j = 0; j < slices; ++j) {
        const double u = tau + p.overlapRatio * (j + 0.5) / slices;
        for (int n = -5; n <= 5; ++n) {
          const bool inside = u + n >= 0.0 && u + n < p.transverseContactRatio;
          if (inside) length += p.faceWidth / slices / std::cos(p.baseHelixAngle);
        }
      }
      worst = std::max(worst, std::abs(length - contactLineLength(p, tau)));
    }
    // Each line's clipped length is off by less than one slice at each of its two ends.
    EXPECT_LE(worst, 2.0 * 3 * p.faceWidth / slices / std::cos(p.baseHelixAngle)) << slices;
    EXPECT_LT(worst, previous) << slices;
    previous = worst;
  }
}

// --- ISO 6336-1 ----------------------------------------------------------------------------------

TEST(IsoStiffness, SpurTestCaseOneIsTheManualsSanityValue) {
  const GearSystem s = testing::loadCase("TEST-1.IN");
  const HelicalGeometry h = buildHelicalGeometry(s).helix;
  const IsoStiffnessEstimate e = isoStiffnessEstimate(s, h, s.torque);
  // By hand: z_n = 28, x = 0: q' = 0.04723 + 0.15551/28 + 0.25791/28 mm·µm/N; C_B for
  // h_fP = 1.25 m, α_n 20°: 0.975; C_M 0.8. MODEL.md §3 quotes ≈ 12.6 N/(mm·µm).
  const double q = 0.04723 + 0.15551 / 28 + 0.25791 / 28;
  const double cth = 1.0 / q * 1e9;
  EXPECT_NEAR(e.theoreticalSingle, cth, 1e-9 * cth);
  EXPECT_NEAR(e.basicRackFactor, 0.975, 1e-12);
  const double lineLoad = 2 * s.torque / (28 * s.module) / s.faceWidth;  // N/m
  const double loadFactor = lineLoad < 1e5 ? std::pow(lineLoad / 1e5, 0.25) : 1.0;
  EXPECT_NEAR(e.single, cth * 0.8 * 0.975 * loadFactor, 1e-9 * cth);
  EXPECT_NEAR(cth * 0.8 * 0.975 / 1e9, 12.6, 0.05);  // MODEL.md's figure, to its rounding
  EXPECT_NEAR(e.mesh, e.single * (0.75 * h.transverseContactRatio + 0.25), 1e-9 * cth);
}

TEST(IsoStiffness, HelicalOneByHand) {
  const GearSystem s = testing::loadCase("HELICAL-1.yaml");
  const HelicalGeometry h = buildHelicalGeometry(s).helix;
  const IsoStiffnessEstimate e = isoStiffnessEstimate(s, h, s.torque);
  const HandCalculation hand = helicalOneByHand();
  const double beta = 20 * kDeg, cb = std::cos(hand.betaB);
  const double zn1 = 27 / (cb * cb * std::cos(beta)), zn2 = 35 / (cb * cb * std::cos(beta));
  EXPECT_NEAR(e.virtualTeeth[0], zn1, 1e-9);
  EXPECT_NEAR(e.virtualTeeth[1], zn2, 1e-9);
  const double cth = 1e9 / (0.04723 + 0.15551 / zn1 + 0.25791 / zn2);
  // HELICAL-1 runs at F_t/b = 155 N/mm: no load correction.
  const double ft = 2 * 200.0 / (27 * hand.mt);
  EXPECT_NEAR(e.transverseLoad, ft, 1e-9 * ft);
  EXPECT_GT(ft / 0.030, 1e5);
  const double single = cth * 0.8 * 0.975 * std::cos(beta);
  EXPECT_NEAR(e.single, single, 1e-9 * single);
  EXPECT_NEAR(e.mesh, single * (0.75 * hand.epsAlpha + 0.25), 1e-9 * single);
}

TEST(IsoStiffness, FaceLoadFactorIsLinearUpToTwoThenTheRoot) {
  const double c = 20e9, b = 0.03, ft = 4641.0;  // N/m², m, N
  for (double f : {2e-6, 5e-6, 10e-6, 20e-6, 40e-6}) {
    const double x = f * c * b / ft;
    const double expected = 1 + x / 2 <= 2 ? 1 + x / 2 : std::sqrt(2 * x);
    EXPECT_NEAR(isoFaceLoadFactor(f, c, b, ft), expected, 1e-12);
  }
  // Continuous where the branches meet (F_βy c_γ b / F_t = 2).
  const double fSwitch = 2 * ft / (c * b);
  EXPECT_NEAR(isoFaceLoadFactor(fSwitch * (1 - 1e-9), c, b, ft), isoFaceLoadFactor(fSwitch * (1 + 1e-9), c, b, ft),
              1e-8);
}

}  // namespace
}  // namespace gearopt
