// Static load sharing and static transmission error over the mesh cycle (MODEL.md §4), with
// contact extension, and the static fillet stress (MODEL.md §6).
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "models/compliance.hpp"
#include "models/geometry.hpp"
#include "models/load_sharing.hpp"
#include "models/modification.hpp"

namespace gearopt {

enum class PairZone : unsigned char {
  Unavailable,  // the pair cannot touch at this position
  Approach,     // before the start of active profile: the gear's tip corner on the pinion flank
  Theoretical,  // on the line of action between s_A and s_E
  Recess,       // after the end of contact: the pinion's tip corner on the gear flank
};

// One tooth's compliance sampled over its flank, for tables whose compliance is not the one their
// own geometry gives: a helical slice's is its normal section's (models/helical_static.hpp
// applyNormalSectionCompliance). Structural compliance and Weber's a, b (m/N) at increasing roll
// angles of the sampled gear, whose reference and base radii place a height on its flank.
struct FlankCompliance {
  double referenceRadius = 0.0;  // m
  double baseRadius = 0.0;       // m
  std::vector<double> roll, structural, weberA, weberB;
  struct Value {
    double structural = 0.0, a = 0.0, b = 0.0;
  };
  // At `height` (m) over the reference circle: linear between the samples, the end sample beyond them.
  Value atHeight(double height) const;
};

// The height over its reference circle (m) of the point at roll angle `roll` (rad) on `tooth`'s flank.
double heightOverReference(const ToothGeometry& tooth, double roll);

// Everything about the mesh that does not depend on the modification or the torque: computed once
// per study and reused by every evaluation. Per-pair arrays are flattened [pair * positions + k],
// pair 0 being the pair that leaves contact first (docs/contract.md).
struct MeshTables {
  MeshGeometry geometry;
  int positions = 0;         // M, samples per base pitch
  int pairs = 0;             // P
  std::vector<double> referenceRoll;  // pinion roll angle of each position (rad), size M

  std::vector<PairZone> zone;
  std::vector<double> s;            // line-of-action coordinate of the (theoretical) contact
  std::vector<double> pinionRoll;   // roll angle of the contact point on the pinion flank
  std::vector<double> gearRoll;     // ... on the gear flank
  std::vector<double> gap;          // rigid-body gap along the load line (0 on the line of action)
  std::vector<double> lambda;       // moment arm about the pinion axis / R_b1
  std::vector<double> pinionCompliance;  // structural, m/N
  std::vector<double> gearCompliance;
  std::vector<WeberTermPair> weber;      // local contact terms of both teeth
  std::vector<double> pinionStressPerLoad;  // fillet stress per newton of pair load, Pa/N
  std::vector<double> gearStressPerLoad;
  // Weber's term grows without bound as W → 0: it is evaluated at no less than this fraction of
  // the transmitted load (MODEL.md §3).
  double contactFloorFraction = 0.01;
  bool contactExtension = true;
  double modulusPinion = 0.0;  // effective moduli (plane stress or strain)
  double modulusGear = 0.0;
  double combinedModulus = 0.0;  // Hertz E*
  // Pinion roll added to every position's reference roll (rad, in [0, one base pitch)): a slice
  // of a helical face staggered along the line of action (models/slices.hpp). 0 for a spur mesh.
  double rollOffset = 0.0;
  // Each tooth's flank compliance (pinion, gear) when the compliance arrays above hold it in
  // place of the geometry's own (a helical slice's, from the normal section); null otherwise. The
  // tooth deflections below (toothDeflectionAtRoll, pitchPointDeflection, transitionApproach) take
  // it, so the load check, the conventional relief and the optimiser's default bounds see the
  // compliance the solve sees.
  std::shared_ptr<const std::array<FlankCompliance, 2>> flankCompliance;
  // The pairs that can touch, packed for the static solve (models/load_sharing.hpp): derived
  // from the arrays above by buildMeshTables; call packMeshTables after changing them.
  ContactPlan plan;

  std::size_t at(int pair, int k) const { return static_cast<std::size_t>(pair) * positions + k; }
};

// Unless the model allows implausible values, also checks the model's torque with
// checkLoadPlausible. `rollOffset` (rad of pinion roll) shifts every position along the line of
// action, reduced to one base pitch: the tables of a staggered slice (0: the spur mesh).
MeshTables buildMeshTables(const GearSystem& system, const MeshGeometry& geometry, double rollOffset = 0.0);
// Rebuilds tables.plan from the tables' arrays (buildMeshTables does it).
void packMeshTables(MeshTables& tables);

// A torque whose load bends the teeth like rubber points at a unit slip (torque, Young's modulus
// or face width): throws ModelError naming `key` if one unmodified tooth pair carrying the whole
// transmitted load of `torque` (N·m) at the pitch point deflects, on either tooth, more than a
// tenth of the module (pitchPointDeflection).
// A slice's tables check their `share` of the whole `torque` (T/N on a face's slices, a bevel
// slice's share of T/cos δ₁); the message and its remedy name the whole torque.
void checkLoadPlausible(const MeshTables& tables, double torque, const std::string& key, double share = 1.0);
// Of slices carrying `shares` of `torque`, the one whose pitch-point deflection is the largest
// part of its tenth of the module: the one to check, whose limit is the lowest.
std::size_t tightestSlice(const std::vector<std::shared_ptr<const MeshTables>>& slices,
                          const std::vector<double>& shares, double torque);

// Resolves the model's modification specs (percent starts, conventional relief, digitised
// tables) into deviation curves. Conventional relief needs the pair deflection at the first
// transition point under the full transmitted load of `torque`.
Modification resolveModification(const GearSystem& system, const MeshTables& tables, double torque);

// A resolved tip relief as ISO 21771 states it: where it starts (roll angle, diameter d_Ca and
// length L_Ca along the path of contact from the tip) and its amount C_a at the tip. Present for
// the tip-relief shapes (linear, parabolic, conventional), absent for other deviations.
struct ReliefSummary {
  double startRoll = 0.0;      // rad
  double startDiameter = 0.0;  // d_Ca, m
  double startLength = 0.0;    // L_Ca, m
  double tipAmount = 0.0;      // C_a, m
};
std::optional<ReliefSummary> reliefSummary(const ToothGeometry& tooth, const Deviation& deviation);

// The deflection of one gear's tooth under load W at that gear's roll angle on the line of
// action (structural plus its own Weber term), m. gearIndex 0 = pinion.
double toothDeflectionAtRoll(const MeshTables& tables, int gearIndex, double roll, double load);
// The deflection of the tooth pair in contact there: both teeth, structural and Weber, under W.
// Both take the tables' flankCompliance where they have one (a helical slice: the normal
// section's, at the contact's height on each flank), else the geometry's own compliance.
double pairDeflectionAtRoll(const MeshTables& tables, int gearIndex, double roll, double load);
// Each gear's roll angle (rad) at the operating pitch point, where the pitch circles touch on the
// line of action. gearIndex 0 = pinion.
double pitchPointRoll(const MeshGeometry& geometry, int gearIndex);
// Each tooth's deflection (toothDeflectionAtRoll) at the pitch point when one pair carries the
// whole transmitted load of `torque` (N·m), W = T/R_b1: the single-pair deflection that
// checkLoadPlausible holds against the module and the optimiser's default relief bounds scale
// (optim/relief_problem.hpp singlePairDeflection: their sum). On a helical slice's tables at the
// slice's share of the torque it is the face's (docs/helical.md, "Deflections of a helical face").
struct PitchPointDeflection {
  double pinion = 0.0;  // m
  double gear = 0.0;    // m
};
PitchPointDeflection pitchPointDeflection(const MeshTables& tables, double torque);
// The approach of the unmodified mesh (no contact extension) at a transition point under W, on
// the side with fewer pairs in contact: the loaded pairs' deflection just before the next pair
// touches. Low contact ratio: pairDeflectionAtRoll; high: two pairs share W. Conventional relief
// (Imod −1) takes this at each gear's first transition point.
double transitionApproach(const MeshTables& tables, int gearIndex, double roll, double load);

struct StaticResult {
  double torque = 0.0;
  double transmittedLoad = 0.0;  // W = T1 / R_b1
  int positions = 0;
  int pairs = 0;
  std::vector<double> rollAngle;  // pinion roll at each position, rad
  std::vector<double> ste;        // m
  // Extremes of the STE between the samples too (golden-section refinement at each sampled
  // extreme); stePtp = steMax − steMin.
  double steMax = 0.0;
  double steMin = 0.0;
  double stePtp = 0.0;
  std::vector<double> meshStiffness;  // N/m, Σ λ²/q over loaded pairs
  double meanMeshStiffness = 0.0;
  // [pair * positions + k]
  std::vector<double> pairLoad;       // N
  std::vector<double> pairArm;        // m, about the pinion axis
  std::vector<double> pairStiffness;  // N/m at the solved load (λ²/q), also for unloaded pairs
  std::vector<double> separation;     // gap + modification, m
  std::vector<double> pinionDeflection;  // m
  std::vector<double> gearDeflection;
  std::vector<double> pinionStress;      // Pa, fillet stress of the pinion tooth of the pair
  std::vector<double> gearStress;
  std::array<double, 2> maxFilletStress{};  // Pa
  double meanLoadedPairs = 0.0;             // loaded contact ratio: mean number of loaded pairs
  double loadedZoneStart = 0.0;             // s of the first loaded contact over the cycle, m
  double loadedZoneEnd = 0.0;               // s of the last
  bool converged = true;
  int maxIterations = 0;
};

StaticResult solveStatic(const MeshTables& tables, const Modification& mod, double torque);

// The optimiser's call: peak-to-peak STE only, no allocation when `scratch` is reused
// (StaticScratch: models/load_sharing.hpp).
double staticTransmissionErrorPtp(const MeshTables& tables, const Modification& mod, double torque,
                                  StaticScratch& scratch, bool* converged = nullptr);

// The same for several designs in one call (an optimiser's population, a robust study's
// samples): the values, in order, into `ptp`, and each one's convergence into `converged` (may be
// null). Each value is bit for bit the single call's; the designs share the tables and scratch.
void staticTransmissionErrorPtpBatch(const MeshTables& tables, const Modification* mods, std::size_t count,
                                     double torque, StaticScratch& scratch, double* ptp, bool* converged = nullptr);

}  // namespace gearopt
