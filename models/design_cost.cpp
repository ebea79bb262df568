#include "models/design_cost.hpp"

#include <algorithm>
#include <cmath>

namespace gearopt {

namespace {

double maxOf(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

}  // namespace

DesignCost designCost(const GearSystem& system, const MeshTables& tables, const StaticResult& s,
                      const std::vector<DynamicResult>& band, double torque) {
  DesignCost c;
  c.transmittedLoad = s.transmittedLoad;
  c.loadedContactRatio = s.meanLoadedPairs;
  c.meanMeshStiffness = s.meanMeshStiffness;
  c.stePtp = s.stePtp;
  c.maxStaticToothLoad = maxOf(s.pairLoad);
  c.maxStaticFilletStress = s.maxFilletStress;
  c.staticContact = contactStress(tables, s.pairLoad, s.transmittedLoad);
  const DriveTrain drive = buildDriveTrain(system, tables.geometry, s.meanMeshStiffness, torque);
  c.modes = drive.modes;
  c.resonanceSpeeds = resonanceSpeeds(tables.geometry, drive.naturalFrequencies);
  c.harmonics = significantHarmonics(amplitudeSpectrum(s.ste));
  for (const DynamicResult& r : band) {
    if (r.maxDynamicLoad > c.maxDynamicToothLoad) {
      c.maxDynamicToothLoad = r.maxDynamicLoad;
      c.maxDynamicToothLoadRpm = r.rpm;
    }
    for (std::size_t g = 0; g < 2; ++g) {
      if (r.maxDynamicFilletStress[g] > c.maxDynamicFilletStress[g]) {
        c.maxDynamicFilletStress[g] = r.maxDynamicFilletStress[g];
        c.maxDynamicFilletStressRpm[g] = r.rpm;
      }
    }
    if (r.dynamicLoad.size() == c.staticContact.stress.size()) {
      const ContactStress d = contactStress(tables, r.dynamicLoad, s.transmittedLoad);
      if (d.max > c.maxDynamicContactStress) {
        c.maxDynamicContactStress = d.max;
        c.maxDynamicContactStressRpm = r.rpm;
      }
      for (std::size_t g = 0; g < 2; ++g) c.maxDynamicContactDedendum[g] = std::max(c.maxDynamicContactDedendum[g], d.maxDedendum[g]);
    }
  }
  c.maxDynamicLoadFactor = c.transmittedLoad > 0.0 ? c.maxDynamicToothLoad / c.transmittedLoad : 0.0;
  const std::array<MaterialAllowables, 2> materials{system.pinion.material, system.gear.material};
  c.allowables = materials[0].any() || materials[1].any();
  c.staticSafety = safetyFactors(materials, c.maxStaticFilletStress, c.staticContact.maxDedendum);
  if (!band.empty()) c.dynamicSafety = safetyFactors(materials, c.maxDynamicFilletStress, c.maxDynamicContactDedendum);
  return c;
}

std::vector<CostWarning> costWarnings(const DesignCost& reference, const DesignCost& design, int pinionTeeth,
                                      double bandFrom, double bandTo) {
  std::vector<CostWarning> warnings;
  const auto inBand = [&](double rpm) { return rpm >= bandFrom && rpm <= bandTo; };
  for (std::size_t n = 0; n < design.modes.size() && n < reference.modes.size(); ++n) {
    for (const MeshHarmonic& h : design.harmonics) {
      const double after = 60.0 * design.modes[n].frequency / (h.harmonic * pinionTeeth);
      const double before = 60.0 * reference.modes[n].frequency / (h.harmonic * pinionTeeth);
      if (!inBand(after) || inBand(before)) continue;
      CostWarning w;
      w.kind = CostWarningKind::ResonanceInBand;
      w.mode = static_cast<int>(n);
      w.modeKind = design.modes[n].kind;
      w.harmonic = h.harmonic;
      w.before = before;
      w.after = after;
      warnings.push_back(w);
    }
  }
  for (const bool dynamic : {false, true}) {
    const auto& a = dynamic ? reference.maxDynamicFilletStress : reference.maxStaticFilletStress;
    const auto& b = dynamic ? design.maxDynamicFilletStress : design.maxStaticFilletStress;
    for (std::size_t g = 0; g < 2; ++g) {
      if (!(a[g] > 0.0) || !(b[g] > a[g] * (1.0 + kFilletStressRiseShare))) continue;
      CostWarning w;
      w.kind = CostWarningKind::FilletStressRise;
      w.gear = static_cast<int>(g);
      w.dynamic = dynamic;
      w.before = a[g];
      w.after = b[g];
      w.share = b[g] / a[g] - 1.0;
      warnings.push_back(w);
    }
  }
  return warnings;
}

}  // namespace gearopt
