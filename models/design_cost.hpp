// What a design costs (issue 20): the quantities a designer signs a relief by, from the design's
// own static solution at the design torque and its steady states over the speed band — loaded
// contact ratio, mean mesh stiffness, its own modes and resonance speeds, max static and dynamic
// tooth load, fillet and contact stress, and the safety factors when the model gives allowables
// (models/safety_factors.hpp). And the warnings a comparison owes the designer: a design whose
// resonance moves into the band, a relief that raises the fillet stress by more than a stated
// share.
#pragma once

#include <array>
#include <vector>

#include "models/contact_stress.hpp"
#include "models/dynamic_analysis.hpp"
#include "models/peak_attribution.hpp"
#include "models/safety_factors.hpp"

namespace gearopt {

struct DesignCost {
  double transmittedLoad = 0.0;      // W = T/R_b1, N
  // Static, at the design torque.
  double loadedContactRatio = 0.0;   // mean number of loaded pairs
  double meanMeshStiffness = 0.0;    // N/m
  double stePtp = 0.0;               // m
  double maxStaticToothLoad = 0.0;   // N, the largest pair load over the cycle
  std::array<double, 2> maxStaticFilletStress{};  // Pa, pinion and gear
  ContactStress staticContact;       // σ_H per pair and position; max and per-gear dedendum maxima
  // The drive train with this design's mean mesh stiffness: its modes (named, damped) and the
  // speeds where the mesh frequency meets each (h = 1).
  std::vector<DriveMode> modes;
  std::vector<double> resonanceSpeeds;  // rpm
  // The harmonics the design's STE carries (models/peak_attribution.hpp).
  std::vector<MeshHarmonic> harmonics;
  // Dynamic, the worst over the band's speeds.
  double maxDynamicToothLoad = 0.0;  // N
  double maxDynamicToothLoadRpm = 0.0;
  double maxDynamicLoadFactor = 0.0;  // maxDynamicToothLoad / W
  std::array<double, 2> maxDynamicFilletStress{};  // Pa
  std::array<double, 2> maxDynamicFilletStressRpm{};
  double maxDynamicContactStress = 0.0;            // Pa, every rated contact
  std::array<double, 2> maxDynamicContactDedendum{};  // Pa, per gear on its dedendum
  double maxDynamicContactStressRpm = 0.0;
  // Safety factors (NaN without allowables): static, and with the dynamic loads as computed.
  bool allowables = false;
  SafetyFactors staticSafety;
  SafetyFactors dynamicSafety;
};

// `designStatic` the design's static solution at `torque` (N·m), `band` its steady states over
// the speed band (DynamicResult's per-pair loads laid out as `tables`'); `geometry` = tables'.
DesignCost designCost(const GearSystem& system, const MeshTables& tables, const StaticResult& designStatic,
                      const std::vector<DynamicResult>& band, double torque);

// A relief that raises the max fillet stress (static or dynamic, either gear) above the
// unmodified gears' by more than this share is worth a warning: it is what the relief costs the
// root.
inline constexpr double kFilletStressRiseShare = 0.10;

enum class CostWarningKind {
  ResonanceInBand,  // a mode met by a significant mesh harmonic inside the band, the reference's not
  FilletStressRise, // the max fillet stress above the reference's by more than kFilletStressRiseShare
};

struct CostWarning {
  CostWarningKind kind = CostWarningKind::ResonanceInBand;
  int gear = -1;           // FilletStressRise: 0 pinion, 1 gear
  bool dynamic = false;    // FilletStressRise: over the band (else static at the design torque)
  int mode = -1;           // ResonanceInBand: index into the modes
  ModeKind modeKind = ModeKind::GearPair;
  int harmonic = 0;        // ResonanceInBand: h
  double before = 0.0;     // the reference's value (rpm of the same mode and harmonic, or Pa)
  double after = 0.0;      // the design's
  double share = 0.0;      // FilletStressRise: after/before − 1
};

// The warnings of `design` against `reference` (the unmodified gears), band [bandFrom, bandTo] rpm.
std::vector<CostWarning> costWarnings(const DesignCost& reference, const DesignCost& design, int pinionTeeth,
                                      double bandFrom, double bandTo);

}  // namespace gearopt
