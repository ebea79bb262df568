#include "models/static_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "models/fitted_profile.hpp"
#include "models/helical.hpp"
#include "models/load_sharing_workspace.hpp"

namespace gearopt {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kMaxPairs = 8;

struct Vec {
  double x;
  double y;
};
Vec operator+(Vec a, Vec b) { return {a.x + b.x, a.y + b.y}; }
Vec operator-(Vec a, Vec b) { return {a.x - b.x, a.y - b.y}; }
Vec operator*(double k, Vec a) { return {k * a.x, k * a.y}; }
double cross(Vec a, Vec b) { return a.x * b.y - a.y * b.x; }
double norm(Vec a) { return std::hypot(a.x, a.y); }
Vec rotate(Vec a, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * a.x - s * a.y, s * a.x + c * a.y};
}
double wrap(double a) { return std::remainder(a, 2.0 * kPi); }

// The mesh in a world frame: pinion centre at the origin, the line of action from the pinion's
// tangent point T1 = R_b1(cos φ', sin φ') along u = (sin φ', −cos φ'), so the contact point at s
// is T1 + s u. Both drive flanks are involutes unwound clockwise from their base circles: the
// point of roll ε of an involute whose base start lies at polar angle a0 is
// b(a0 + ε) + R_b ε t(a0 + ε), t(a) = (sin a, −cos a), at polar angle a0 + ε − atan ε. With the
// pair's theoretical contact at s the pinion's start is a0 = φ' − s/R_b1 and the gear's
// a0 = φ' + π − (L − s)/R_b2: the rigid, conjugate position of every pair at this rotation.
struct MeshFrame {
  double phi;  // operating pressure angle
  double L;
  double rb1, rb2;
  Vec o2;
  Vec u;
  Vec t1;

  explicit MeshFrame(const MeshGeometry& g)
      : phi(g.operatingPressureAngle),
        L(g.lineOfActionLength),
        rb1(g.pinion.baseRadius),
        rb2(g.gear.baseRadius) {
    u = {std::sin(phi), -std::cos(phi)};
    t1 = rb1 * Vec{std::cos(phi), std::sin(phi)};
    o2 = (rb1 + rb2) * Vec{std::cos(phi), std::sin(phi)} + L * u;
  }
  double pinionStart(double s) const { return phi - s / rb1; }
  double gearStart(double s) const { return phi + kPi - (L - s) / rb2; }
  static Vec tangent(double a) { return {std::sin(a), -std::cos(a)}; }
  static Vec involute(Vec centre, double rb, double a0, double eps) {
    const double a = a0 + eps;
    return centre + rb * Vec{std::cos(a), std::sin(a)} + (rb * eps) * tangent(a);
  }
};

// Where and how one pair touches at line-of-action coordinate s (rigid bodies).
struct Contact {
  bool valid = false;
  Vec point{};        // world
  Vec force{};        // unit direction of the force on the gear
  double gap = 0.0;   // along the force line
  double pinionRoll = 0.0, gearRoll = 0.0;  // where each flank's deviation is read
  double rho1 = 0.0, rho2 = 0.0;            // radii of curvature at the contact
};

Contact contactAt(const MeshGeometry& g, const MeshFrame& f, double s, PairZone zone) {
  const auto& p = g.pinion;
  const auto& q = g.gear;
  Contact c;
  switch (zone) {
    case PairZone::Theoretical: {
      c.valid = true;
      c.point = f.t1 + s * f.u;
      c.force = f.u;
      c.pinionRoll = s / p.baseRadius;
      c.gearRoll = (f.L - s) / q.baseRadius;
      c.rho1 = s;
      c.rho2 = f.L - s;
      return c;
    }
    case PairZone::Approach: {
      // The gear's tip corner against the pinion's flank below its start of active profile.
      const double a1 = f.pinionStart(s);
      const Vec tip = MeshFrame::involute(f.o2, q.baseRadius, f.gearStart(s), q.tipRoll);
      const double r = norm(tip);
      if (r < std::max(p.formRadius, p.baseRadius) || r > p.outsideRadius) return c;
      const double eps = std::sqrt(r * r / (p.baseRadius * p.baseRadius) - 1.0);
      const Vec flank = MeshFrame::involute({0, 0}, p.baseRadius, a1, eps);
      c.valid = true;
      c.point = tip;
      c.gap = p.baseRadius * wrap(std::atan2(flank.y, flank.x) - std::atan2(tip.y, tip.x));
      c.force = MeshFrame::tangent(a1 + eps);  // the pinion involute's normal at the corner
      c.pinionRoll = eps;
      c.gearRoll = q.tipRoll;
      c.rho1 = p.baseRadius * eps;
      c.rho2 = q.baseRadius * q.tipRoll;
      return c;
    }
    case PairZone::Recess: {
      // The pinion's tip corner against the gear's flank below its start of active profile.
      const double a2 = f.gearStart(s);
      const Vec tip = MeshFrame::involute({0, 0}, p.baseRadius, f.pinionStart(s), p.tipRoll);
      const Vec rel = tip - f.o2;
      const double r = norm(rel);
      if (r < std::max(q.formRadius, q.baseRadius) || r > q.outsideRadius) return c;
      const double eps = std::sqrt(r * r / (q.baseRadius * q.baseRadius) - 1.0);
      const Vec flank = MeshFrame::involute(f.o2, q.baseRadius, a2, eps) - f.o2;
      c.valid = true;
      c.point = tip;
      c.gap = q.baseRadius * wrap(std::atan2(flank.y, flank.x) - std::atan2(rel.y, rel.x));
      c.force = -1.0 * MeshFrame::tangent(a2 + eps);  // the gear involute's normal at the corner
      c.pinionRoll = p.tipRoll;
      c.gearRoll = eps;
      c.rho1 = p.baseRadius * p.tipRoll;
      c.rho2 = q.baseRadius * eps;
      return c;
    }
    case PairZone::Unavailable: return c;
  }
  return c;
}

double involuteFn(double a) { return std::tan(a) - a; }

// Rotation from a tooth's own frame (centreline +y, drive flank x > 0) to the world frame, for
// an involute whose base start is at a0: Θ = a0 − π/2 + t/(2R) + inv φ (independent of radius).
double toothFrameAngle(const ToothGeometry& t, double a0) {
  return a0 - kPi / 2 + t.pitchThickness / (2.0 * t.pitchRadius) + involuteFn(t.pressureAngle);
}

ToothLoad loadInToothFrame(Vec pointRel, Vec push, double frameAngle) {
  const Vec p = rotate(pointRel, -frameAngle);
  const Vec d = rotate(push, -frameAngle);
  return {p.y, p.x, std::atan2(-d.y, -d.x)};
}

// ISO 6336-3 method B nominal root stress for a load W at this point, per newton:
// σ = 6 W h_F cos β /(b s_Fn²)·Y_S, h_F the height of the load line's crossing of the
// centreline above the 30° critical section, Y_S = (1.2 + 0.13 L) q_s^(1/(1.21 + 2.3/L)),
// L = s_Fn/h_F, q_s = s_Fn/(2 ρ_F).
double stressPerLoad(const ToothGeometry& t, const ToothLoad& load, double faceWidth) {
  const double hF = load.y - load.x * std::tan(load.beta) - t.criticalY;
  if (hF <= 0.0) return 0.0;
  const double sFn = t.criticalChord;
  const double L = sFn / hF;
  const double qs = sFn / (2.0 * t.criticalFilletRadius);
  const double ys = (1.2 + 0.13 * L) * std::pow(qs, 1.0 / (1.21 + 2.3 / L));
  return 6.0 * hF * std::cos(load.beta) / (faceWidth * sFn * sFn) * ys;
}

double rollAtRadius(const ToothGeometry& tooth, double radius) {
  const double q = radius / tooth.baseRadius;
  return std::sqrt(std::max(0.0, q * q - 1.0));
}

double radiusAtRoll(const ToothGeometry& tooth, double roll) { return tooth.baseRadius * std::hypot(1.0, roll); }

// The involute point at diameter d lies at s = √((d/2)² − r_b²) along the line of action from the
// base circle's tangent point, so its roll angle is s/r_b (MODEL.md §1). The active profile runs
// from the start of active profile (where the mate's tip meets this flank) to the tip.
double reliefStartRollAtDiameter(const ToothGeometry& tooth, double diameter, const std::string& key) {
  const double lo = 2.0 * radiusAtRoll(tooth, tooth.sapRoll), hi = 2.0 * tooth.outsideRadius;
  if (!(diameter >= lo && diameter < hi)) {
    throw ModelError(key, "relief start diameter {0} lies outside the active profile, from {1} (start of active "
                     "profile) to {2} (tip)",
                     {lengthValue(diameter), lengthValue(lo), lengthValue(hi)},
                     {{{key}, "a diameter from {0} up to, but below, {1}", {lengthValue(lo), lengthValue(hi)}}});
  }
  return rollAtRadius(tooth, 0.5 * diameter);
}

// L_Ca along the path of contact from the tip: a roll angle L/r_b below the tip's.
double reliefStartRollAtLength(const ToothGeometry& tooth, double length, const std::string& key) {
  const double most = tooth.baseRadius * (tooth.tipRoll - tooth.sapRoll);
  if (!(length > 0.0 && length <= most)) {
    throw ModelError(key, "relief length {0} along the path of contact exceeds the active profile's {1}",
                     {lengthValue(length), lengthValue(most)},
                     {{{key}, "a length above 0 and at most {0}", {lengthValue(most)}}});
  }
  return tooth.tipRoll - length / tooth.baseRadius;
}

}  // namespace

MeshTables buildMeshTables(const GearSystem& sys, const MeshGeometry& g, double rollOffset) {
  requireSpurFace(sys);
  requireNoBevel(sys.bevel);
  MeshTables t;
  t.geometry = g;
  t.positions = sys.meshPositions;
  t.contactExtension = sys.contactExtension;
  t.modulusPinion = effectiveModulus(sys, g.pinion.youngsModulus, g.pinion.poisson);
  t.modulusGear = effectiveModulus(sys, g.gear.youngsModulus, g.gear.poisson);
  t.combinedModulus = 1.0 / ((1 - g.pinion.poisson * g.pinion.poisson) / g.pinion.youngsModulus +
                             (1 - g.gear.poisson * g.gear.poisson) / g.gear.youngsModulus);
  if (t.positions < 2) {
    throw ModelError("solution.mesh_positions", "there must be at least 2 mesh positions", {},
                     {{{"solution.mesh_positions"}, "an integer ≥ 16", {}}});
  }

  const MeshFrame frame(g);
  const double pb = g.basePitch;
  // Pair j sits at s = s_ref + j p_b; j = −1 may touch before s_A (approach extension), the
  // highest j after s_E (recess extension). Pair index = jMax − j: pair 0 leaves first.
  const int jMax = static_cast<int>(std::floor((g.sEnd - g.sStart) / pb)) + 1;
  // A roll offset, reduced to one base pitch, moves every position up to a base pitch further
  // along: one more pair may then touch before s_A.
  const double pitchRoll = pb / g.pinion.baseRadius;
  t.rollOffset = rollOffset - pitchRoll * std::floor(rollOffset / pitchRoll);
  if (!(t.rollOffset >= 0.0 && t.rollOffset < pitchRoll)) t.rollOffset = 0.0;
  const double offset = t.rollOffset * g.pinion.baseRadius;
  const int jMin = offset > 0.0 ? -2 : -1;
  const int candidates = jMax - jMin + 1;
  if (candidates > kMaxPairs) {
    throw ModelError("mesh.contact_ratio", "too many tooth pairs in contact ({0})", {plainValue(candidates)},
                     {{{"pinion.outside_diameter", "gear.outside_diameter"}, "smaller outside diameters", {}}});
  }

  const int M = t.positions;
  t.referenceRoll.resize(static_cast<std::size_t>(M));
  const double tol = 1e-12 * pb;

  struct Cell {
    PairZone zone;
    double s;
    Contact c;
  };
  std::vector<Cell> cells(static_cast<std::size_t>(candidates * M));
  std::vector<bool> used(static_cast<std::size_t>(candidates), false);
  for (int k = 0; k < M; ++k) {
    const double sRef = g.sStart + pb * k / M + offset;
    t.referenceRoll[static_cast<std::size_t>(k)] = sRef / g.pinion.baseRadius;
    for (int j = jMin; j <= jMax; ++j) {
      const int pair = jMax - j;
      const double s = sRef + j * pb;
      PairZone zone = PairZone::Unavailable;
      if (s >= g.sStart - tol && s <= g.sEnd + tol) {
        zone = PairZone::Theoretical;
      } else if (sys.contactExtension && s < g.sStart && s > g.sStart - pb) {
        zone = PairZone::Approach;
      } else if (sys.contactExtension && s > g.sEnd && s < g.sEnd + pb) {
        zone = PairZone::Recess;
      }
      Contact c = contactAt(g, frame, s, zone);
      if (!c.valid) zone = PairZone::Unavailable;
      cells[static_cast<std::size_t>(pair * M + k)] = {zone, s, c};
      if (zone != PairZone::Unavailable) used[static_cast<std::size_t>(pair)] = true;
    }
  }

  // Keep only pairs that can touch somewhere in the cycle, in order.
  std::vector<int> keep;
  for (int p = 0; p < candidates; ++p) {
    if (used[static_cast<std::size_t>(p)]) keep.push_back(p);
  }
  t.pairs = static_cast<int>(keep.size());
  const std::size_t n = static_cast<std::size_t>(t.pairs * M);
  t.zone.assign(n, PairZone::Unavailable);
  t.s.assign(n, 0.0);
  t.pinionRoll.assign(n, 0.0);
  t.gearRoll.assign(n, 0.0);
  t.gap.assign(n, 0.0);
  t.lambda.assign(n, 1.0);
  t.pinionCompliance.assign(n, 0.0);
  t.gearCompliance.assign(n, 0.0);
  t.weber.assign(n, {});
  t.pinionStressPerLoad.assign(n, 0.0);
  t.gearStressPerLoad.assign(n, 0.0);

  for (int p = 0; p < t.pairs; ++p) {
    for (int k = 0; k < M; ++k) {
      const Cell& cell = cells[static_cast<std::size_t>(keep[static_cast<std::size_t>(p)] * M + k)];
      const std::size_t idx = t.at(p, k);
      t.s[idx] = cell.s;
      t.zone[idx] = cell.zone;
      if (cell.zone == PairZone::Unavailable) continue;
      const Contact& c = cell.c;
      t.pinionRoll[idx] = c.pinionRoll;
      t.gearRoll[idx] = c.gearRoll;
      t.gap[idx] = std::max(0.0, c.gap);
      // Virtual work with the gear held: the pair's approach per pinion rotation is its arm
      // about the pinion axis, so λ = arm/R_b1 (1 on the line of action and at the gear's tip).
      const double arm1 = -cross(c.point, c.force);
      t.lambda[idx] = arm1 / g.pinion.baseRadius;

      const ToothLoad l1 = loadInToothFrame(c.point, -1.0 * c.force,
                                            toothFrameAngle(g.pinion, frame.pinionStart(cell.s)));
      const ToothLoad l2 = loadInToothFrame(c.point - frame.o2, c.force,
                                            toothFrameAngle(g.gear, frame.gearStart(cell.s)));
      t.pinionCompliance[idx] = toothCompliance(g.pinion, l1, g.faceWidth, t.modulusPinion).total();
      t.gearCompliance[idx] = toothCompliance(g.gear, l2, g.faceWidth, t.modulusGear).total();
      const double relativeRadius = 1.0 / (1.0 / std::max(c.rho1, 1e-9) + 1.0 / std::max(c.rho2, 1e-9));
      t.weber[idx].pinion = weberTerm(g.pinion.youngsModulus, g.pinion.poisson, l1.x / std::cos(l1.beta),
                                      relativeRadius, g.faceWidth, t.combinedModulus);
      t.weber[idx].gear = weberTerm(g.gear.youngsModulus, g.gear.poisson, l2.x / std::cos(l2.beta),
                                    relativeRadius, g.faceWidth, t.combinedModulus);
      t.pinionStressPerLoad[idx] = stressPerLoad(g.pinion, l1, g.faceWidth);
      t.gearStressPerLoad[idx] = stressPerLoad(g.gear, l2, g.faceWidth);
    }
  }
  if (!sys.allowImplausible) checkLoadPlausible(t, sys.torque, "operating.torque");
  packMeshTables(t);
  return t;
}

void packMeshTables(MeshTables& t) { t.plan = buildContactPlan({&t}, {PlanSlice{}}); }

double pitchPointRoll(const MeshGeometry& g, int gearIndex) {
  const double sPitch = g.pinion.baseRadius * std::tan(g.operatingPressureAngle);
  return gearIndex == 0 ? g.pinionRoll(sPitch) : g.gearRoll(sPitch);
}

PitchPointDeflection pitchPointDeflection(const MeshTables& t, double torque) {
  const MeshGeometry& g = t.geometry;
  const double W = torque / g.pinion.baseRadius;
  return {toothDeflectionAtRoll(t, 0, pitchPointRoll(g, 0), W), toothDeflectionAtRoll(t, 1, pitchPointRoll(g, 1), W)};
}

void checkLoadPlausible(const MeshTables& t, double torque, const std::string& key, double share) {
  const MeshGeometry& g = t.geometry;
  // The pitch point: where both teeth are loaded in the middle of their active profiles.
  const PitchPointDeflection d = pitchPointDeflection(t, torque * share);
  const double deflection = std::max(d.pinion, d.gear);
  const double limit = 0.1 * g.pinion.module;
  if (!(deflection > limit)) return;
  // Deflection grows about linearly with the load (the Weber term only logarithmically).
  throw ModelError(key,
                   share == 1.0 ? "implausible for gears of this module: one tooth pair carrying the torque {0} at the "
                                  "pitch point deflects {1}, more than a tenth of the module ({2}); is the torque, "
                                  "Young's modulus or face width in the wrong unit?"
                                : "implausible for gears of this module: under the torque {0} one tooth pair of a "
                                  "slice, carrying the slice's share at the pitch point, deflects {1}, more than a "
                                  "tenth of the module ({2}); is the torque, Young's modulus or face width in the "
                                  "wrong unit?",
                   {torqueValue(torque), lengthValue(deflection), lengthValue(limit)},
                   {{{key}, "a torque below about {0}, or solution.allow_implausible: true",
                     {torqueValue(torque * limit / deflection)}}});
}

std::size_t tightestSlice(const std::vector<std::shared_ptr<const MeshTables>>& slices,
                          const std::vector<double>& shares, double torque) {
  std::size_t worst = 0;
  double most = -1.0;
  for (std::size_t j = 0; j < slices.size(); ++j) {
    const PitchPointDeflection d = pitchPointDeflection(*slices[j], torque * shares[j]);
    const double part = std::max(d.pinion, d.gear) / (0.1 * slices[j]->geometry.pinion.module);
    if (part > most) most = part, worst = j;
  }
  return worst;
}

namespace {
// One gear's tooth deflection (structural plus its own Weber term) under `load` at the
// theoretical contact point s on the line of action.
double toothDeflectionAt(const MeshTables& t, int gearIndex, double s, double load) {
  const MeshGeometry& g = t.geometry;
  const MeshFrame frame(g);
  const Contact c = contactAt(g, frame, s, PairZone::Theoretical);
  const double relativeRadius = 1.0 / (1.0 / std::max(c.rho1, 1e-9) + 1.0 / std::max(c.rho2, 1e-9));
  const ToothGeometry& tooth = gearIndex == 0 ? g.pinion : g.gear;
  const ToothLoad l = gearIndex == 0
                          ? loadInToothFrame(c.point, -1.0 * c.force, toothFrameAngle(g.pinion, frame.pinionStart(s)))
                          : loadInToothFrame(c.point - frame.o2, c.force, toothFrameAngle(g.gear, frame.gearStart(s)));
  if (t.flankCompliance) {
    // The tables' own compliance at the contact's height on this flank (applyNormalSectionCompliance
    // maps every theoretical contact the same way).
    const double roll = gearIndex == 0 ? c.pinionRoll : c.gearRoll;
    const FlankCompliance::Value v =
        (*t.flankCompliance)[static_cast<std::size_t>(gearIndex)].atHeight(heightOverReference(tooth, roll));
    return load * (v.structural + WeberTerm{v.a, v.b}.at(load));
  }
  const double modulus = gearIndex == 0 ? t.modulusPinion : t.modulusGear;
  const WeberTerm w =
      weberTerm(tooth.youngsModulus, tooth.poisson, l.x / std::cos(l.beta), relativeRadius, g.faceWidth, t.combinedModulus);
  return load * (toothCompliance(tooth, l, g.faceWidth, modulus).total() + w.at(load));
}

double lineOfActionAt(const MeshGeometry& g, int gearIndex, double roll) {
  return gearIndex == 0 ? roll * g.pinion.baseRadius : g.lineOfActionLength - roll * g.gear.baseRadius;
}
}  // namespace

FlankCompliance::Value FlankCompliance::atHeight(double height) const {
  const double r = referenceRadius + height;
  const double at = std::sqrt(std::max(r * r / (baseRadius * baseRadius) - 1.0, 0.0));
  const std::vector<double>& x = roll;
  std::size_t hi = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), at) - x.begin());
  std::size_t lo = 0;
  double f = 0.0;
  if (hi == x.size()) {
    lo = hi = x.size() - 1;
  } else if (hi > 0) {
    lo = hi - 1;
    f = (at - x[lo]) / (x[hi] - x[lo]);
  }
  auto value = [lo, hi, f](const std::vector<double>& y) { return y[lo] + f * (y[hi] - y[lo]); };
  return {value(structural), value(weberA), value(weberB)};
}

double heightOverReference(const ToothGeometry& tooth, double roll) {
  return tooth.baseRadius * std::sqrt(1.0 + roll * roll) - 0.5 * tooth.teeth * tooth.module;
}

double toothDeflectionAtRoll(const MeshTables& t, int gearIndex, double roll, double load) {
  return toothDeflectionAt(t, gearIndex, lineOfActionAt(t.geometry, gearIndex, roll), load);
}

double pairDeflectionAtRoll(const MeshTables& t, int gearIndex, double roll, double load) {
  const double s = lineOfActionAt(t.geometry, gearIndex, roll);
  return toothDeflectionAt(t, 0, s, load) + toothDeflectionAt(t, 1, s, load);
}

double transitionApproach(const MeshTables& t, int gearIndex, double roll, double load) {
  const MeshGeometry& g = t.geometry;
  const double st = lineOfActionAt(g, gearIndex, roll);
  // The pairs on the theoretical line of action just below and just above the transition; the
  // side with fewer pairs is the one before the next pair touches.
  auto pairsAt = [&](double s0) {
    std::vector<double> on;
    for (int j = -3; j <= 3; ++j) {
      const double sj = s0 + j * g.basePitch;
      if (sj >= g.sStart && sj <= g.sEnd) on.push_back(std::clamp(sj, g.sStart, g.sEnd));
    }
    return on;
  };
  const double eps = 1e-9 * g.basePitch;
  std::vector<double> below = pairsAt(st - eps), above = pairsAt(st + eps);
  std::vector<double>& on = below.size() <= above.size() ? below : above;
  for (double& sj : on) sj = std::abs(sj - st) < 2.0 * eps ? st : sj;  // the transition pair itself
  if (on.empty()) return 0.0;
  // Rigid-extension-free sharing, Δ = W/Σ(1/q_j), with each pair's Weber term at its own share.
  std::vector<double> share(on.size(), load / static_cast<double>(on.size()));
  double delta = 0.0;
  for (int iteration = 0; iteration < 8; ++iteration) {
    double sum = 0.0;
    std::vector<double> q(on.size());
    for (std::size_t j = 0; j < on.size(); ++j) {
      q[j] = (toothDeflectionAt(t, 0, on[j], share[j]) + toothDeflectionAt(t, 1, on[j], share[j])) / share[j];
      sum += 1.0 / q[j];
    }
    delta = load / sum;
    for (std::size_t j = 0; j < on.size(); ++j) share[j] = delta / q[j];
  }
  return delta;
}

Modification resolveModification(const GearSystem& sys, const MeshTables& t, double torque) {
  Modification mod;
  const double W = torque / t.geometry.pinion.baseRadius;
  for (int gi = 0; gi < 2; ++gi) {
    const ModificationSpec& spec = sys.modification[static_cast<std::size_t>(gi)];
    const ToothGeometry& tooth = gi == 0 ? t.geometry.pinion : t.geometry.gear;
    const std::string key = std::string("modification.") + (gi == 0 ? "pinion" : "gear");
    auto startRoll = [&]() {
      switch (spec.start.kind) {
        case ReliefStart::Kind::RollAngle: return spec.start.value;
        case ReliefStart::Kind::Percent: break;
        case ReliefStart::Kind::Diameter: return reliefStartRollAtDiameter(tooth, spec.start.value, key + ".start_diameter");
        case ReliefStart::Kind::Length: return reliefStartRollAtLength(tooth, spec.start.value, key + ".start_length");
      }
      return tooth.tipRoll - spec.start.value / 100.0 * (tooth.tipRoll - tooth.firstTransitionRoll);
    };
    auto relief = [&](ReliefShape shape, double amount) -> Deviation {
      const double start = startRoll();
      if (!(start < tooth.tipRoll)) {
        throw ModelError(key + ".start_roll_deg", "relief starts at roll {0}, at or beyond the tip roll angle {1}",
                         {angleValue(start), angleValue(tooth.tipRoll)},
                         {{{key + ".start_roll_deg", key + ".start_percent", key + ".start_diameter", key + ".start_length"},
                           "a start below the tip roll angle", {}}});
      }
      const TipRelief tip{start, tooth.tipRoll, amount, shape};
      if (!(spec.rootAmount > 0.0)) return tip;
      // Root relief between the root form point and the tip relief's start.
      const double rootStart = spec.rootStartRoll;
      if (!(rootStart > tooth.formRoll && rootStart <= start)) {
        throw ModelError(key + ".root_start_roll_deg",
                         "root relief starts at roll {0}, outside the form roll angle {1} to the tip relief's start {2}",
                         {angleValue(rootStart), angleValue(tooth.formRoll), angleValue(start)},
                         {{{key + ".root_start_roll_deg"}, "a roll angle above {0} and at most {1}",
                           {angleValue(tooth.formRoll), angleValue(start)}}});
      }
      return ProfileRelief{tip, RootRelief{rootStart, tooth.formRoll, spec.rootAmount, shape}};
    };
    Deviation& d = mod.gear[static_cast<std::size_t>(gi)];
    switch (spec.type) {
      case ModificationType::None: d = NoDeviation{}; break;
      case ModificationType::Linear: d = relief(ReliefShape::Linear, spec.amount); break;
      case ModificationType::Parabolic1: d = relief(ReliefShape::Parabolic1, spec.amount); break;
      case ModificationType::Parabolic2: d = relief(ReliefShape::Parabolic2, spec.amount); break;
      case ModificationType::Conventional: {
        // The manual: linear relief from the first transition point, "equal to the tooth
        // deflection". Read as the deflection of the loaded teeth there, both gears' and both
        // contact terms, just before the next pair touches: how far the mesh has closed when this
        // tip meets its mate, so a tip relieved by less meets it early. Low contact ratio: one
        // pair carries W (TEST-1: 0.00083 in; the manual's cases relieve 0.0010 in, a tooth's
        // own share is 0.00036–0.00047 in); high contact ratio: two pairs share it
        // (docs/modelling-choices.md).
        const double amount = transitionApproach(t, gi, tooth.firstTransitionRoll, W);
        d = TipRelief{tooth.firstTransitionRoll, tooth.tipRoll, amount, ReliefShape::Linear};
        break;
      }
      case ModificationType::Digitised: {
        PiecewiseLinearProfile p;
        for (const auto& pt : spec.points) {
          p.roll.push_back(pt.rollAngle);
          p.deviation.push_back(pt.deviation);
        }
        if (p.roll.size() < 2) throw ModelError(key + ".points", "a digitised profile needs at least 2 points");
        d = std::move(p);
        break;
      }
      case ModificationType::Fitted: {
        if (spec.fitted.shape == FittedShape::Spline && spec.fitted.knots.size() < 2) {
          throw ModelError(key + ".spline_knots", "a fitted spline needs at least 2 knots");
        }
        d = fittedDeviation(spec.fitted);
        break;
      }
    }
  }
  return mod;
}

std::optional<ReliefSummary> reliefSummary(const ToothGeometry& tooth, const Deviation& deviation) {
  const TipRelief* relief = tipReliefOf(deviation);
  if (!relief) return std::nullopt;
  return ReliefSummary{relief->startRoll, 2.0 * radiusAtRoll(tooth, relief->startRoll),
                       tooth.baseRadius * (relief->tipRoll - relief->startRoll), relief->at(relief->tipRoll)};
}

StaticResult solveStatic(const MeshTables& t, const Modification& mod, double torque) {
  const int M = t.positions, P = t.pairs;
  const std::size_t n = static_cast<std::size_t>(M * P);
  const ContactPlan& plan = t.plan;
  StaticResult r;
  r.torque = torque;
  r.transmittedLoad = torque / t.geometry.pinion.baseRadius;
  r.positions = M;
  r.pairs = P;
  r.rollAngle = t.referenceRoll;
  r.ste.assign(static_cast<std::size_t>(M), 0.0);
  r.meshStiffness.assign(static_cast<std::size_t>(M), 0.0);
  r.pairLoad.assign(n, 0.0);
  r.pairArm.assign(n, 0.0);
  r.pairStiffness.assign(n, 0.0);
  r.separation.assign(n, 0.0);
  r.pinionDeflection.assign(n, 0.0);
  r.gearDeflection.assign(n, 0.0);
  r.pinionStress.assign(n, 0.0);
  r.gearStress.assign(n, 0.0);

  const double W = r.transmittedLoad;
  LoadSharingWorkspace s;
  prepareScratch(plan, W, s);
  const SliceDesign design{&mod, {}};
  cellSeparations(plan, &design, s);
  const SolveStatus status = solveSampledPositions(plan, W, s);
  r.converged = status.converged;
  r.maxIterations = status.maxIterations;

  double loadedPairs = 0.0;
  r.loadedZoneStart = std::numeric_limits<double>::infinity();
  r.loadedZoneEnd = -std::numeric_limits<double>::infinity();
  const double floorLoad = s.sliceFloor[0];
  for (int k = 0; k < M; ++k) {
    r.ste[static_cast<std::size_t>(k)] = s.approach[static_cast<std::size_t>(k)];
    double stiffness = 0.0;
    for (int c = plan.first[static_cast<std::size_t>(k)]; c < plan.first[static_cast<std::size_t>(k) + 1]; ++c) {
      const auto i = static_cast<std::size_t>(c);
      const std::size_t idx = plan.index[i];
      const double load = s.load[i];
      const double wc = std::max(load, floorLoad);
      // The pair's compliance at its solved load (its secant: W q(W) + e = λΔ).
      const double q = plan.compliance[i] - plan.contactB[i] * (load > floorLoad ? std::log(load) : s.logFloor[i]);
      const double pairK = t.lambda[idx] * t.lambda[idx] / q;
      r.separation[idx] = s.separation[i];
      r.pairLoad[idx] = load;
      r.pairArm[idx] = t.lambda[idx] * t.geometry.pinion.baseRadius;
      r.pairStiffness[idx] = pairK;
      r.pinionDeflection[idx] = load * (t.pinionCompliance[idx] + t.weber[idx].pinion.at(wc));
      r.gearDeflection[idx] = load * (t.gearCompliance[idx] + t.weber[idx].gear.at(wc));
      r.pinionStress[idx] = load * t.pinionStressPerLoad[idx];
      r.gearStress[idx] = load * t.gearStressPerLoad[idx];
      r.maxFilletStress[0] = std::max(r.maxFilletStress[0], r.pinionStress[idx]);
      r.maxFilletStress[1] = std::max(r.maxFilletStress[1], r.gearStress[idx]);
      if (load > 0.0) {
        stiffness += pairK;
        loadedPairs += 1.0;
        r.loadedZoneStart = std::min(r.loadedZoneStart, t.s[idx]);
        r.loadedZoneEnd = std::max(r.loadedZoneEnd, t.s[idx]);
      }
    }
    r.meshStiffness[static_cast<std::size_t>(k)] = stiffness;
  }
  const ApproachExtremes x = refinedExtremes(plan, &design, W, s);
  r.steMax = x.max;
  r.steMin = x.min;
  r.stePtp = r.steMax - r.steMin;
  double sum = 0.0;
  for (double k : r.meshStiffness) sum += k;
  r.meanMeshStiffness = sum / M;
  r.meanLoadedPairs = loadedPairs / M;
  return r;
}

double staticTransmissionErrorPtp(const MeshTables& t, const Modification& mod, double torque,
                                  StaticScratch& scratch, bool* converged) {
  const double W = torque / t.geometry.pinion.baseRadius;
  LoadSharingWorkspace& s = scratch.workspace();
  prepareScratch(t.plan, W, s);
  const SliceDesign design{&mod, {}};
  cellSeparations(t.plan, &design, s);
  const SolveStatus status = solveSampledPositions(t.plan, W, s);
  if (converged) *converged = status.converged;
  const ApproachExtremes x = refinedExtremes(t.plan, &design, W, s);
  return x.max - x.min;
}

void staticTransmissionErrorPtpBatch(const MeshTables& t, const Modification* mods, std::size_t count, double torque,
                                     StaticScratch& scratch, double* ptp, bool* converged) {
  for (std::size_t d = 0; d < count; ++d) {
    bool ok = true;
    ptp[d] = staticTransmissionErrorPtp(t, mods[d], torque, scratch, &ok);
    if (converged) converged[d] = ok;
  }
}

}  // namespace gearopt
