// The helical static solution on the slice core (models/helical_static.hpp): the spur limit, the
// convergence in the number of slices, the contact-line closed form for an ideal mesh, the ISO
// 6336-1 stiffness and face load factor, and crowning against misalignment on HELICAL-1.
#include "models/helical_static.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <variant>

#include "models/lead_modification.hpp"
#include "tests/figures.hpp"
#include "tests/models/cases.hpp"
#include "tests/models/helical_cases.hpp"
#include "tests/models/slice_cases.hpp"

namespace gearopt {
namespace {

using testing::recordFigure;

using testing::relative;
using testing::unmodified;

HelicalStaticResult solve(const GearSystem& s, int slices) {
  const HelicalFace face = buildHelicalFace(s, slices);
  return solveHelicalStatic(face, helicalFaceDesign(s, face, resolveModelProfile(face, s.torque)), s.torque);
}

// --- β = 0: the spur mesh of today ------------------------------------------------------------------

void expectSpurFaceIsTheSpur(const GearSystem& s, int N) {
  SCOPED_TRACE(s.name + ", N = " + std::to_string(N));
  const MeshGeometry g = buildGeometry(s);
  const MeshTables tables = buildMeshTables(s, g);
  const StaticResult spur = solveStatic(tables, resolveModification(s, tables, s.torque), s.torque);
  const HelicalStaticResult r = solve(s, N);
  ASSERT_TRUE(r.sliced.converged);
  // N slices of b/N of one spur pair: the slice core's identity (tests/models/slices_test.cpp),
  // equal up to the rounding of Weber's logarithms and of N-term sums, ~1e-15, amplified in the
  // PTP (a difference of two STEs); one slice is the spur's own solve.
  const double tolerance = N == 1 ? 1e-15 : 1e-12;
  EXPECT_LE(relative(r.sliced.stePtp, spur.stePtp), tolerance);
  EXPECT_LE(relative(r.sliced.meanMeshStiffness, spur.meanMeshStiffness), tolerance);
  const auto M = static_cast<std::size_t>(spur.positions);
  ASSERT_EQ(r.sliced.ste.size(), M);
  double meanLoad = 0.0;
  for (std::size_t k = 0; k < M; ++k) {
    EXPECT_LE(relative(r.sliced.ste[k], spur.ste[k]), tolerance) << "position " << k;
    EXPECT_LE(relative(r.sliced.meshStiffness[k], spur.meshStiffness[k]), tolerance) << "position " << k;
    double load = 0.0;
    for (int p = 0; p < spur.pairs; ++p) load += spur.pairLoad[static_cast<std::size_t>(p) * M + k];
    meanLoad += load / s.faceWidth / static_cast<double>(M);
    // Every slice carries the spur's line load at every position: a uniform face.
    for (const SliceStaticResult& x : r.sliced.slices) {
      EXPECT_NEAR(x.lineLoad[k], load / s.faceWidth, tolerance * spur.transmittedLoad / s.faceWidth);
    }
  }
  // Sums over positions in another order than the spur's: ~M ulps.
  EXPECT_LE(relative(r.meanLineLoad, meanLoad), 1e-13);
  // A uniform face: K_Hβ = 1 to rounding.
  EXPECT_NEAR(r.faceLoadFactor, 1.0, 1e-13);
}

TEST(HelicalStatic, SpurFaceWithAnyNumberOfSlicesIsTheSpur) {
  for (const char* file : {"TEST-1.IN", "SI-27-35.yaml"}) {
    const GearSystem s = testing::loadCase(file);
    for (const int N : {1, 3, 8}) {
      expectSpurFaceIsTheSpur(s, N);
      expectSpurFaceIsTheSpur(unmodified(s), N);
    }
  }
}

TEST(HelicalStatic, TheSingleMeshAnalysesStillRefuseAHelicalFace) {
  // The gate stays for one spur mesh's tables; the slice path builds plain spur slices.
  GearSystem s = testing::loadCase("HELICAL-1.yaml");
  EXPECT_THROW(buildMeshTables(s, buildHelicalGeometry(s).transverse), ModelError);
  EXPECT_NO_THROW(buildHelicalFace(s, 4));
  GearSystem crowned = testing::loadCase("SI-27-35.yaml");
  crowned.face.lead[0].crowning = 5e-6;
  EXPECT_THROW(buildMeshTables(crowned, buildGeometry(crowned)), ModelError);
  EXPECT_NO_THROW(buildHelicalFace(crowned, 4));
}

// --- Convergence in N --------------------------------------------------------------------------------

TEST(HelicalStatic, ConvergesInTheNumberOfSlices) {
  // HELICAL-1 with its profile as given, aligned and with f_ma = 8 µm: the default N against 2N.
  for (const double fma : {0.0, 8e-6}) {
    GearSystem s = testing::loadCase("HELICAL-1.yaml");
    s.face.misalignment = fma;
    const HelicalStaticResult a = solve(s, kDefaultFaceSlices);
    const HelicalStaticResult b = solve(s, 2 * kDefaultFaceSlices);
    ASSERT_TRUE(a.sliced.converged && b.sliced.converged);
    const std::string tag = fma == 0.0 ? "aligned" : "misaligned";
    recordFigure(tag + "_ptp_N_um", a.sliced.stePtp * 1e6);
    recordFigure(tag + "_ptp_2N_um", b.sliced.stePtp * 1e6);
    recordFigure(tag + "_KHb_N", a.faceLoadFactor);
    recordFigure(tag + "_KHb_2N", b.faceLoadFactor);
    // The slices sample the contact lines at N points across the face: each line end is placed to
    // half a slice, an O(1/N) ripple on a small aligned PTP (0.34 µm, 4 % of the mean approach);
    // measured 2.8 % at 48 vs 96 aligned (96 within 0.7 % of 192), 0.5 % misaligned; 4 % holds
    // that (the transverse section's stiffer compliance gave 0.9 %, held to 2 %).
    EXPECT_LE(relative(a.sliced.stePtp, b.sliced.stePtp), 0.04) << tag;
    // K_Hβ from the cycle's line load, linear between slice centres and extrapolated to the face
    // ends: O(1/N²) for a smooth load; measured < 0.01 %.
    EXPECT_LE(relative(a.faceLoadFactor, b.faceLoadFactor), 1e-3) << tag;
    EXPECT_LE(relative(a.sliced.meanMeshStiffness, b.sliced.meanMeshStiffness), 1e-3) << tag;
  }
}

// --- The ideal mesh: constant stiffness per unit contact-line length --------------------------------

void expectIdealStiffnessFollowsContactLines(const GearSystem& s, int N, bool integerOverlap) {
  const HelicalFace face = buildHelicalFace(s, N);
  const HelicalGeometry& h = face.helix;
  SCOPED_TRACE("ε_β = " + std::to_string(h.overlapRatio) + ", N = " + std::to_string(N));
  const ContactLinePattern pattern = contactLinePattern(h);
  const SlicedMesh mesh = testing::idealMesh(face);
  const Modification none;
  const std::vector<SliceDesign> designs(face.layout.size(), SliceDesign{&none, {}});
  const SlicedStaticResult r = solveSlicedStatic(mesh, designs, s.torque);
  ASSERT_TRUE(r.converged);
  const double Lm = meanContactLineLength(pattern);
  const double kPerLength = r.meanMeshStiffness / Lm;  // the constant stiffness per unit line length
  // Position k at the face centre is s_A + k p_bt / M; the line through it meets end I (y = −b/2)
  // ε_β/2 base pitches earlier (right hand): τ_k = k/M − ε_β/2.
  const int M = r.positions;
  // Each line crossing a zone boundary inside the face is placed to half a slice (b/(2N) of face,
  // b/(2N cos β_b) of line); at most ⌊ε_β⌋ + 1 lines cross each of the two boundaries.
  const double bound = (std::floor(h.overlapRatio) + 1.0) / (N * h.transverseContactRatio);
  double lo = 1e300, hi = -1e300, worst = 0.0;
  for (int k = 0; k < M; ++k) {
    const double tau = static_cast<double>(k) / M - 0.5 * h.overlapRatio;
    const double L = contactLineLength(pattern, tau);
    const double modelled = r.meshStiffness[static_cast<std::size_t>(k)] / kPerLength;
    worst = std::max(worst, std::abs(modelled - L) / Lm);
    EXPECT_LE(std::abs(modelled - L) / Lm, bound + 1e-12) << "position " << k;  // rounding of sums
    lo = std::min(lo, modelled);
    hi = std::max(hi, modelled);
  }
  const std::string tag = integerOverlap ? "integer" : "helical1";
  recordFigure(tag + "_worst_relative_error", worst);
  recordFigure(tag + "_bound", bound);
  recordFigure(tag + "_fluctuation_model", (hi - lo) / Lm);
  recordFigure(tag + "_fluctuation_closed_form", contactLineLengthFluctuation(pattern) / Lm);
  if (integerOverlap) {
    EXPECT_EQ(contactLineLengthFluctuation(pattern), 0.0);
    EXPECT_LE((hi - lo) / Lm, 2.0 * bound);  // the discrete ripple only
  } else {
    // The fluctuation follows ΔL = b/(ε_β cos β_b) min({ε_α}, 1 − {ε_α}, {ε_β}, 1 − {ε_β}) to the
    // two extremes' discretisation.
    EXPECT_NEAR((hi - lo) / Lm, contactLineLengthFluctuation(pattern) / Lm, 2.0 * bound);
  }
}

TEST(HelicalStatic, IdealMeshStiffnessFollowsTheContactLineClosedForm) {
  GearSystem s = unmodified(testing::loadCase("HELICAL-1.yaml"));
  s.contactExtension = false;
  s.meshPositions = 120;
  // HELICAL-1 itself (ε_β = 1.089: ΔL/L_m = 5.3 %), 240 slices: the bound 2/(240 ε_α) = 0.55 %.
  expectIdealStiffnessFollowsContactLines(s, 240, false);
  // Faces of one and two axial pitches (ε_β = 1, 2): the length is constant.
  for (const double overlap : {1.0, 2.0}) {
    GearSystem t = s;
    t.faceWidth = overlap * 3.14159265358979323846 * s.module / std::sin(s.face.helix.angle);
    expectIdealStiffnessFollowsContactLines(t, 240, true);
  }
}

// --- ISO 6336-1 ---------------------------------------------------------------------------------------

// ISO 6336-1:2006 method B by hand, for an unmodified pair (x1 = x2 = 0) on the ISO 53 basic
// rack (h_fP = 1.25 m_n, α_n = 20°) of solid steel gears:
//   z_n = z / (cos² β_b cos β)                                  the virtual spur gears
//   q' = C1 + C2/z_n1 + C3/z_n2 (mm·µm/N, Table 8 with x = 0),   c'_th = 1/q'
//   c' = c'_th C_M C_R C_B cos β                                C_M = 0.8 (measured gears against
//        the theory), C_R = 1 (solid blanks), C_B = [1 + 0.5 (1.2 − 1.25)] [1 − 0.02 (20° − 20°)] =
//        0.975, cos β ISO's helix factor; no load factor, F_t/b ≥ 100 N/mm (asserted)
//   c_γα = c' (0.75 ε_α + 0.25)                                 ε_α the transverse contact ratio
double isoMeshStiffnessByHand(const HelicalGeometry& h, int z1, int z2) {
  const double cb = std::cos(h.baseHelixAngle), beta = h.helixAngle;
  const double zn1 = z1 / (cb * cb * std::cos(beta)), zn2 = z2 / (cb * cb * std::cos(beta));
  const double q = 0.04723 + 0.15551 / zn1 + 0.25791 / zn2;  // mm·µm/N
  const double cth = 1e9 / q;                                 // N/(mm·µm) → N/m²
  const double cPrime = cth * 0.8 * 1.0 * 0.975 * std::cos(beta);
  return cPrime * (0.75 * h.transverseContactRatio + 0.25);
}

TEST(HelicalStatic, MeanMeshStiffnessAgainstIso6336) {
  // HELICAL-1 (β = 20°, ε_β = 1.09) and the same pair at β = 30° (ε_β = 1.59), unmodified.
  for (const double betaDeg : {20.0, 30.0}) {
    GearSystem s = unmodified(testing::loadCase("HELICAL-1.yaml"));
    s.face.helix.angle = betaDeg * 3.14159265358979323846 / 180.0;
    const std::string tag = betaDeg == 20.0 ? "" : "beta30_";
    SCOPED_TRACE("β = " + std::to_string(betaDeg));
    const HelicalStaticResult r = solve(s, kDefaultFaceSlices);
    ASSERT_TRUE(r.sliced.converged);
    const HelicalGeometry& h = buildHelicalFace(s, 1).helix;
    const double cGamma = isoMeshStiffnessByHand(h, s.pinion.teeth, s.gear.teeth);
    const IsoStiffnessEstimate iso = isoStiffnessEstimate(s, h, s.torque);
    EXPECT_NEAR(iso.mesh, cGamma, 1e-9 * cGamma);          // the library's ISO function is the hand's
    ASSERT_GE(iso.transverseLoad / s.faceWidth, 100e3);     // ISO's c' needs no load factor
    const double ratio = r.sliced.meanMeshStiffness / (cGamma * s.faceWidth);
    recordFigure(tag + "model_N_per_um", r.sliced.meanMeshStiffness * 1e-6);
    recordFigure(tag + "iso_cgamma_b_N_per_um", cGamma * s.faceWidth * 1e-6);
    recordFigure(tag + "ratio_to_cgamma_b", ratio);
    recordFigure(tag + "ratio_to_theoretical", ratio * 0.8);  // against c_γα b / C_M
    // The band: a Cornell-type compliance against ISO's measured-gear estimate (the same
    // ±25 % as the spur checks, StaticAnalysis.StiffnessInTheIsoBand).
    EXPECT_LT(std::abs(ratio - 1.0), 0.25);
  }
}

TEST(HelicalStatic, SliceComplianceIsTheNormalSectionsProjected) {
  // The slices' tooth compliance (structural + Weber) at a flank height is the virtual spur
  // tooth's at that height, of the slice's width, over cos β_b: checked at every theoretical
  // contact of one slice against the virtual tables' own tooth deflection recomputed from the
  // geometry (toothDeflectionAtRoll), at the slice's share of the load.
  const GearSystem s = unmodified(testing::loadCase("HELICAL-1.yaml"));
  const int N = kDefaultFaceSlices;
  const HelicalFace face = buildHelicalFace(s, N);
  const MeshTables& t = *face.mesh.slices[N / 3];
  GearSystem v = sliceSystem(normalSection(s), s.faceWidth / N);
  v.face = FaceSpec{};
  const MeshTables vt = buildMeshTables(v, buildGeometry(v));
  EXPECT_EQ(v.pinion.teeth, 32);  // z_n = 32.05
  EXPECT_EQ(v.gear.teeth, 42);    // z_n = 41.54
  const double cb = std::cos(face.helix.baseHelixAngle);
  const double W = s.torque / face.transverse.pinion.baseRadius / N;
  double worst = 0.0;
  int checked = 0;
  for (std::size_t idx = 0; idx < t.zone.size(); ++idx) {
    if (t.zone[idx] != PairZone::Theoretical) continue;
    for (int i = 0; i < 2; ++i) {
      const ToothGeometry& tooth = i == 0 ? t.geometry.pinion : t.geometry.gear;
      const ToothGeometry& virt = i == 0 ? vt.geometry.pinion : vt.geometry.gear;
      const double roll = i == 0 ? t.pinionRoll[idx] : t.gearRoll[idx];
      const double height = tooth.baseRadius * std::sqrt(1.0 + roll * roll) - 0.5 * tooth.teeth * tooth.module;
      const double r = 0.5 * virt.teeth * virt.module + height;
      const double virtualRoll = std::sqrt(r * r / (virt.baseRadius * virt.baseRadius) - 1.0);
      // Outside the virtual flank's active profile (its start lies a hair higher than the
      // transverse one's: the mates differ) the end sample stands in.
      if (virtualRoll > virt.tipRoll || virtualRoll < virt.sapRoll) continue;
      const double expected = toothDeflectionAtRoll(vt, i, virtualRoll, W) / W / cb;
      const double modelled = i == 0 ? t.pinionCompliance[idx] + t.weber[idx].pinion.at(W)
                                     : t.gearCompliance[idx] + t.weber[idx].gear.at(W);
      worst = std::max(worst, relative(modelled, expected));
      ++checked;
    }
  }
  recordFigure("worst_relative_error", worst);
  EXPECT_GT(checked, 2 * s.meshPositions);
  // Linear between samples 1/256 of a base pitch apart on a smooth compliance: O(h²), ~1e-5.
  EXPECT_LT(worst, 1e-4);
}

// --- Deflections of a helical face: the slices' own compliance ------------------------------------

// The slice tables of `s` as built, before the normal section's compliance replaced theirs: the
// transverse section's (what the load check, the conventional relief and the default bounds read
// before).
MeshTables transverseSliceTables(const HelicalFace& face) {
  GearSystem t = face.sliceModel;
  t.allowImplausible = true;
  return buildMeshTables(t, buildGeometry(t));
}

TEST(HelicalStatic, ToothDeflectionsAreTheSlicesOwnCompliance) {
  const GearSystem s = unmodified(testing::loadCase("HELICAL-1.yaml"));
  const int N = kDefaultFaceSlices;
  const HelicalFace face = buildHelicalFace(s, N);
  const MeshTables& t = *face.mesh.slices[N / 3];
  ASSERT_TRUE(t.flankCompliance);
  const double W = s.torque / face.transverse.pinion.baseRadius / N;  // the slice's share
  // Exact: at every theoretical contact of the slice the tooth deflection is its table's own
  // compliance (structural + Weber) times the load; the roll → s → roll round trip moves the
  // interpolation point by ulps.
  double worst = 0.0;
  for (std::size_t idx = 0; idx < t.zone.size(); ++idx) {
    if (t.zone[idx] != PairZone::Theoretical) continue;
    for (int i = 0; i < 2; ++i) {
      const double roll = i == 0 ? t.pinionRoll[idx] : t.gearRoll[idx];
      const double own = W * (i == 0 ? t.pinionCompliance[idx] + t.weber[idx].pinion.at(W)
                                     : t.gearCompliance[idx] + t.weber[idx].gear.at(W));
      worst = std::max(worst, relative(toothDeflectionAtRoll(t, i, roll, W), own));
    }
  }
  recordFigure("worst_relative_to_tables", worst);
  EXPECT_LT(worst, 1e-12);
  // Physics: the pitch-point deflection (the load check's and the default bounds') is the normal
  // section's virtual pair at the pitch point's heights, of the slice's width, over cos β_b: the
  // face of width b carrying W_t uniformly on one contact line per transverse section.
  const MeshTables vt = testing::normalSectionTables(s, s.faceWidth / N);
  const double cb = std::cos(face.helix.baseHelixAngle);
  const double expected = testing::normalSectionPairDeflection(vt, t.geometry, testing::pitchPointS(t.geometry), W, cb);
  const PitchPointDeflection d = pitchPointDeflection(t, s.torque / N);
  const PitchPointDeflection transverse = pitchPointDeflection(transverseSliceTables(face), s.torque / N);
  recordFigure("pitch_deflection_um", (d.pinion + d.gear) * 1e6);
  recordFigure("pitch_deflection_transverse_section_um", (transverse.pinion + transverse.gear) * 1e6);
  // Linear between samples 1/256 of a base pitch apart on a smooth compliance: O(h²), ~1e-5.
  EXPECT_LT(relative(d.pinion + d.gear, expected), 1e-4);
  // The normal section is the softer (HELICAL-1: mean stiffness 626 against 691 N/µm).
  EXPECT_GT(d.pinion + d.gear, transverse.pinion + transverse.gear);
  // Every slice has the same pitch-point deflection (a point of the line of action, not a sample).
  const PitchPointDeflection other = pitchPointDeflection(*face.mesh.slices.front(), s.torque / N);
  EXPECT_EQ(other.pinion, d.pinion);
  EXPECT_EQ(other.gear, d.gear);
}

TEST(HelicalStatic, DeflectionsTendToTheSpursAsTheHelixVanishes) {
  GearSystem s = unmodified(testing::loadCase("HELICAL-1.yaml"));
  const int N = 8;
  s.face.helix.angle = 0.0;
  // β = 0: the model unchanged, the slices the spur's of width b/N, no mapping.
  const HelicalFace spurFace = buildHelicalFace(s, N);
  const MeshTables& spurSlice = *spurFace.mesh.slices.front();
  EXPECT_FALSE(spurSlice.flankCompliance);
  const MeshTables spur = buildMeshTables(s, buildGeometry(s));
  const PitchPointDeflection whole = pitchPointDeflection(spur, s.torque);
  const PitchPointDeflection slice = pitchPointDeflection(spurSlice, s.torque / N);
  // The slice's compliance is b/b_j times the face's at the same line load (structural and
  // Weber's a, b in 1/b): equal to rounding.
  EXPECT_LE(relative(slice.pinion, whole.pinion), 1e-12);
  EXPECT_LE(relative(slice.gear, whole.gear), 1e-12);
  // β → 0: the normal section's mapping is on (any β ≠ 0), its virtual pair the spur itself
  // (z_n = z), read by linear interpolation between samples 1/256 of a base pitch apart: the
  // spur's deflection to that interpolation, O(h²) on a smooth compliance (measured 7e-7).
  s.face.helix.angle = 1e-6;
  const HelicalFace nearly = buildHelicalFace(s, N);
  ASSERT_TRUE(nearly.mesh.slices.front()->flankCompliance);
  const PitchPointDeflection mapped = pitchPointDeflection(*nearly.mesh.slices.front(), s.torque / N);
  recordFigure("relative_to_spur_pinion", relative(mapped.pinion, whole.pinion));
  recordFigure("relative_to_spur_gear", relative(mapped.gear, whole.gear));
  EXPECT_LE(relative(mapped.pinion, whole.pinion), 1e-5);
  EXPECT_LE(relative(mapped.gear, whole.gear), 1e-5);
}

TEST(HelicalStatic, ConventionalReliefIsTheNormalSectionsTransitionDeflection) {
  // DANST's conventional relief: linear from each gear's first transition point, its amount the
  // deflection of the loaded teeth there just before the next pair touches (transitionApproach).
  // On the face: each slice's share T/N on the slice's own compliance, the normal section's.
  GearSystem s = testing::loadCase("HELICAL-1.yaml");
  for (auto& m : s.modification) m.type = ModificationType::Conventional;
  const int N = kDefaultFaceSlices;
  const HelicalFace face = buildHelicalFace(s, N);
  const Modification mod = resolveModelProfile(face, s.torque);
  const MeshGeometry& g = face.transverse;
  // ε_α < 2: on the side with fewer pairs the transition pair carries the slice's whole share
  // alone (models/static_analysis.hpp transitionApproach).
  ASSERT_LT(face.helix.transverseContactRatio, 2.0);
  const MeshTables vt = testing::normalSectionTables(s, s.faceWidth / N);
  const double cb = std::cos(face.helix.baseHelixAngle);
  const double W = s.torque / g.pinion.baseRadius / N;
  const MeshTables transverse = transverseSliceTables(face);
  for (int gi = 0; gi < 2; ++gi) {
    const ToothGeometry& tooth = gi == 0 ? g.pinion : g.gear;
    const double roll = tooth.firstTransitionRoll;
    const double st = gi == 0 ? roll * g.pinion.baseRadius : g.lineOfActionLength - roll * g.gear.baseRadius;
    const double expected = testing::normalSectionPairDeflection(vt, g, st, W, cb);
    const auto& relief = std::get<TipRelief>(mod.gear[static_cast<std::size_t>(gi)]);
    const std::string tag = gi == 0 ? "pinion" : "gear";
    recordFigure(tag + "_amount_um", relief.amount * 1e6);
    recordFigure(tag + "_amount_transverse_section_um", transitionApproach(transverse, gi, roll, W) * 1e6);
    // The interpolation of the normal section's samples, ~1e-5 (as above).
    EXPECT_LT(relative(relief.amount, expected), 1e-4) << tag;
    EXPECT_GT(relief.amount, transitionApproach(transverse, gi, roll, W)) << tag;  // the softer section
    EXPECT_EQ(relief.startRoll, roll);
  }
}

TEST(HelicalStatic, LoadCheckIsTheSlicesOwnDeflection) {
  // The torque at which one slice's pair at the pitch point deflects a tenth of the module, on
  // the slices' tables (the normal section's) and on the transverse section's: between the two a
  // face is refused, as the slices see it, that the transverse section would have passed.
  GearSystem s = unmodified(testing::loadCase("HELICAL-1.yaml"));
  const int N = 8;
  const HelicalFace face = buildHelicalFace(s, N);
  const MeshTables& mapped = *face.mesh.slices.front();
  const MeshTables transverse = transverseSliceTables(face);
  const double limit = 0.1 * mapped.geometry.pinion.module;
  auto threshold = [&](const MeshTables& t) {
    auto worst = [&](double torque) {
      const PitchPointDeflection d = pitchPointDeflection(t, torque / N);
      return std::max(d.pinion, d.gear);
    };
    double lo = s.torque, hi = s.torque;
    while (worst(hi) <= limit) hi *= 2.0;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (worst(mid) > limit ? hi : lo) = mid;
    }
    return hi;
  };
  const double normal = threshold(mapped), plain = threshold(transverse);
  recordFigure("limit_torque_Nm", normal);
  recordFigure("limit_torque_transverse_section_Nm", plain);
  ASSERT_LT(normal, 0.99 * plain);  // the normal section is the softer
  s.torque = std::sqrt(normal * plain);
  EXPECT_THROW(buildHelicalFace(s, N), ModelError);
  s.allowImplausible = true;
  EXPECT_NO_THROW(buildHelicalFace(s, N));
  s.allowImplausible = false;
  s.torque = 0.99 * normal;
  EXPECT_NO_THROW(buildHelicalFace(s, N));
}

TEST(HelicalStatic, FaceLoadFactorFollowsTheIsoLinearDistribution) {
  GearSystem s = unmodified(testing::loadCase("HELICAL-1.yaml"));
  const HelicalStaticResult aligned = solve(s, kDefaultFaceSlices);
  // The aligned face: uniform up to the contact pattern's sampling by the cycle, < 0.5 %.
  EXPECT_LT(aligned.faceLoadFactor, 1.005);
  for (const double fma : {4e-6, 8e-6}) {
    s.face.misalignment = fma;
    const HelicalStaticResult r = solve(s, kDefaultFaceSlices);
    ASSERT_TRUE(r.sliced.converged);
    // ISO 6336-1's linear distribution K_Hβ = 1 + F_βy c_γ b / (2 F_m) with the mesh's own mean
    // stiffness c_γ b and its load along the line of action, T1/r_b1 (the formula's independent
    // springs are the uncoupled slices): it applies while K_Hβ ≤ 2.
    const double Fbt = s.torque / buildHelicalFace(s, 1).transverse.pinion.baseRadius;
    const double linear = isoFaceLoadFactor(fma, r.sliced.meanMeshStiffness / s.faceWidth, s.faceWidth, Fbt);
    ASSERT_LE(linear, 2.0);
    const std::string tag = "fma_" + std::to_string(static_cast<int>(fma * 1e6)) + "um";
    recordFigure(tag + "_model", r.faceLoadFactor);
    recordFigure(tag + "_iso_linear", linear);
    // The contact stiffens with load (Weber's logarithm), so the loaded end carries a little more
    // than the linear theory's constant stiffness says: measured 1.6 % at 8 µm (2 % with the
    // transverse section's compliance; the formula takes the mesh's own stiffness either way).
    EXPECT_NEAR(r.faceLoadFactor, linear, 0.03 * linear) << tag;
    // f_ma > 0 opens the flanks towards end II: the load gathers at end I.
    EXPECT_EQ(r.faceLoadFactorPosition, -0.5 * s.faceWidth) << tag;
    // The ISO estimate with ISO's own c_γβ = 0.85 c_γα and F_t at the reference circle, for the
    // page: it differs by the stiffness ratio of MeanMeshStiffnessAgainstIso6336.
    const IsoStiffnessEstimate iso = isoStiffnessEstimate(s, buildHelicalFace(s, 1).helix, s.torque);
    recordFigure(tag + "_iso_own_cgamma",
                 isoFaceLoadFactor(fma, 0.85 * iso.mesh, s.faceWidth, iso.transverseLoad));
  }
}

// --- Lead modifications on HELICAL-1 -------------------------------------------------------------

TEST(HelicalStatic, CrowningLowersTheFaceLoadFactorUnderMisalignment) {
  const GearSystem base = testing::loadCase("HELICAL-1.yaml");
  GearSystem misaligned = base;
  misaligned.face.misalignment = 15e-6;
  GearSystem crowned = misaligned;
  crowned.face.lead[0].crowning = 8e-6;
  const HelicalStaticResult a = solve(base, kDefaultFaceSlices);
  const HelicalStaticResult m = solve(misaligned, kDefaultFaceSlices);
  const HelicalStaticResult c = solve(crowned, kDefaultFaceSlices);
  recordFigure("aligned_KHb", a.faceLoadFactor);
  recordFigure("misaligned_KHb", m.faceLoadFactor);
  recordFigure("crowned_KHb", c.faceLoadFactor);
  recordFigure("aligned_ptp_um", a.sliced.stePtp * 1e6);
  recordFigure("misaligned_ptp_um", m.sliced.stePtp * 1e6);
  recordFigure("crowned_ptp_um", c.sliced.stePtp * 1e6);
  EXPECT_GT(m.faceLoadFactor, a.faceLoadFactor + 0.1);  // misalignment concentrates the load
  EXPECT_LT(c.faceLoadFactor, m.faceLoadFactor - 0.1);  // crowning moves it back towards the centre
  EXPECT_GT(c.faceLoadFactorPosition, m.faceLoadFactorPosition);  // off the face end
  // A crowned, aligned face carries its load at the centre.
  GearSystem crownedAligned = base;
  crownedAligned.face.lead[0].crowning = 8e-6;
  const HelicalStaticResult ca = solve(crownedAligned, kDefaultFaceSlices);
  EXPECT_LE(std::abs(ca.faceLoadFactorPosition), 0.5 * base.faceWidth / kDefaultFaceSlices + 1e-12);
  EXPECT_GT(ca.faceLoadFactor, a.faceLoadFactor);
}

TEST(HelicalStatic, AMeasuredTopographyOfTheCrowningIsTheCrowning) {
  // A gear's topography whose rows, at the slice centres, hold the crowning's lead deviation
  // (constant over the roll angles) is that crowning: the slice sees the same separation either as
  // its lead or as its profile.
  GearSystem crowned = unmodified(testing::loadCase("HELICAL-1.yaml"));
  crowned.face.misalignment = 6e-6;
  crowned.face.lead[1].crowning = 7e-6;
  const int N = 12;
  GearSystem measured = crowned;
  measured.face.lead[1] = {};
  Topography& t = measured.face.topography[1];
  t.rollAngle = {0.1, 0.9};
  for (const double y : sliceCentres(crowned.faceWidth, N)) {
    t.facePosition.push_back(y);
    const double d = leadDeviation(crowned.face.lead[1], crowned.faceWidth, y);
    t.deviation.insert(t.deviation.end(), {d, d});
  }
  const HelicalStaticResult a = solve(crowned, N), b = solve(measured, N);
  // The same separations by two sums in another order: rounding, ~1e-15 relative.
  EXPECT_LE(relative(a.sliced.stePtp, b.sliced.stePtp), 1e-9);
  EXPECT_LE(relative(a.faceLoadFactor, b.faceLoadFactor), 1e-12);
}

}  // namespace
}  // namespace gearopt
