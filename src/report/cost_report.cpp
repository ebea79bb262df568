#include "src/report/cost_report.hpp"

#include <algorithm>
#include <cmath>

#include "src/io/text.hpp"

namespace gearopt::report {

namespace {

using Json = nlohmann::ordered_json;

Json gearsJson(const std::array<double, 2>& values) { return Json{{"pinion", values[0]}, {"gear", values[1]}}; }

std::string num(double value, int digits = 5) { return io::significant(value, digits); }

std::string pair(const std::array<double, 2>& v, const io::Unit& u) {
  return num(u.fromSI(v[0])) + " / " + num(u.fromSI(v[1])) + " " + std::string(u.label);
}

std::string factors(const std::array<double, 2>& v) {
  const auto one = [](double x) { return std::isfinite(x) ? num(x, 4) : std::string("—"); };
  return one(v[0]) + " / " + one(v[1]);
}

}  // namespace

Json safetyJson(const SafetyFactors& f) {
  const auto value = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  return Json{{"S_F", {{"pinion", value(f.bending[0])}, {"gear", value(f.bending[1])}}},
              {"S_H", {{"pinion", value(f.contact[0])}, {"gear", value(f.contact[1])}}}};
}

// What a design costs, SI (DesignCost).
Json costJson(const DesignCost& c, int pinionTeeth) {
  Json j;
  j["loaded_contact_ratio"] = c.loadedContactRatio;
  j["mean_mesh_stiffness_N_per_m"] = c.meanMeshStiffness;
  Json modes = Json::array();
  for (const DriveMode& m : c.modes) {
    modes.push_back({{"frequency_Hz", m.frequency}, {"kind", modeKindName(m.kind)}, {"damping_ratio", m.dampingRatio},
                     {"resonance_rpm", 60.0 * m.frequency / pinionTeeth}});
  }
  j["modes"] = modes;
  Json harmonics = Json::array();
  for (const MeshHarmonic& h : c.harmonics) {
    harmonics.push_back({{"harmonic", h.harmonic}, {"ste_amplitude_m", h.amplitude}, {"share", h.share}});
  }
  j["ste_harmonics"] = harmonics;
  j["max_static_tooth_load_N"] = c.maxStaticToothLoad;
  j["max_dynamic_tooth_load_N"] = c.maxDynamicToothLoad;
  j["max_dynamic_tooth_load_rpm"] = c.maxDynamicToothLoadRpm;
  j["max_dynamic_load_factor"] = c.maxDynamicLoadFactor;
  j["max_static_fillet_stress_Pa"] = gearsJson(c.maxStaticFilletStress);
  j["max_dynamic_fillet_stress_Pa"] = gearsJson(c.maxDynamicFilletStress);
  j["max_static_contact_stress_Pa"] = c.staticContact.max;
  j["max_static_contact_stress_dedendum_Pa"] = gearsJson(c.staticContact.maxDedendum);
  j["max_static_corner_load_share"] = c.staticContact.maxCornerLoadShare;
  j["max_dynamic_contact_stress_Pa"] = c.maxDynamicContactStress;
  j["max_dynamic_contact_stress_dedendum_Pa"] = gearsJson(c.maxDynamicContactDedendum);
  j["max_dynamic_contact_stress_rpm"] = c.maxDynamicContactStressRpm;
  if (c.allowables) {
    j["safety_factors"] = {{"static", safetyJson(c.staticSafety)}, {"dynamic", safetyJson(c.dynamicSafety)}};
  }
  return j;
}

Json costWarningsJson(const std::vector<CostWarning>& warnings) {
  Json list = Json::array();
  for (const CostWarning& w : warnings) {
    if (w.kind == CostWarningKind::ResonanceInBand) {
      list.push_back({{"kind", "resonance_in_band"}, {"mode", w.mode}, {"mode_kind", modeKindName(w.modeKind)},
                      {"harmonic", w.harmonic}, {"rpm", w.after}, {"unmodified_rpm", w.before}});
    } else {
      list.push_back({{"kind", "fillet_stress_rise"}, {"gear", w.gear == 0 ? "pinion" : "gear"},
                      {"dynamic", w.dynamic}, {"stress_Pa", w.after}, {"unmodified_stress_Pa", w.before},
                      {"share", w.share}, {"limit_share", kFilletStressRiseShare}});
    }
  }
  return list;
}


std::vector<std::string> costLines(const DesignCost& d, const DesignCost& ref, const io::UnitSet& u, int z, bool band) {
  std::vector<std::string> lines;
  const auto beside = [](const std::string& a, const std::string& b) { return a + " (unmodified " + b + ")"; };
  lines.push_back("loaded contact ratio " + beside(num(d.loadedContactRatio, 4), num(ref.loadedContactRatio, 4)) +
                  ", mean mesh stiffness " +
                  beside(num(u.stiffness.fromSI(d.meanMeshStiffness), 4) + " " + std::string(u.stiffness.label),
                         num(u.stiffness.fromSI(ref.meanMeshStiffness), 4)));
  std::string modes;
  for (std::size_t i = 0; i < d.modes.size(); ++i) {
    modes += (modes.empty() ? "" : ", ") + num(d.modes[i].frequency) + " Hz " + modeKindName(d.modes[i].kind) + " (" +
             num(60.0 * d.modes[i].frequency / z) + " rpm" +
             (i < ref.modes.size() ? "; unmodified " + num(ref.modes[i].frequency) + " Hz" : std::string()) + ")";
  }
  lines.push_back("its own modes and resonance speeds (mesh frequency = f): " + modes);
  lines.push_back("max static tooth load " +
                  beside(num(u.force.fromSI(d.maxStaticToothLoad)) + " " + std::string(u.force.label),
                         num(u.force.fromSI(ref.maxStaticToothLoad))) +
                  ", max static fillet stress pinion / gear " + beside(pair(d.maxStaticFilletStress, u.stress),
                                                                      pair(ref.maxStaticFilletStress, u.stress)) +
                  ", max static contact stress " + beside(pair(d.staticContact.maxDedendum, u.stress),
                                                           pair(ref.staticContact.maxDedendum, u.stress)));
  if (band) {
    lines.push_back("over the speed band: max dynamic tooth load " +
                    beside(num(u.force.fromSI(d.maxDynamicToothLoad)) + " " + std::string(u.force.label) + " (" +
                               num(d.maxDynamicLoadFactor, 4) + " W)",
                           num(u.force.fromSI(ref.maxDynamicToothLoad))) +
                    ", max dynamic fillet stress " + beside(pair(d.maxDynamicFilletStress, u.stress),
                                                            pair(ref.maxDynamicFilletStress, u.stress)) +
                    ", max dynamic contact stress " + beside(pair(d.maxDynamicContactDedendum, u.stress),
                                                             pair(ref.maxDynamicContactDedendum, u.stress)));
  }
  if (d.allowables) {
    lines.push_back("safety factors pinion / gear: S_F static " + factors(d.staticSafety.bending) +
                    (band ? ", dynamic " + factors(d.dynamicSafety.bending) : std::string()) + "; S_H static " +
                    factors(d.staticSafety.contact) + (band ? ", dynamic " + factors(d.dynamicSafety.contact) : std::string()));
  }
  return lines;
}

std::string costWarningText(const std::string& title, const CostWarning& w, const DesignCost& d, const io::UnitSet& u) {
  if (w.kind == CostWarningKind::ResonanceInBand) {
    return title + ": its " + modeKindName(w.modeKind) + " mode (" + num(d.modes[static_cast<std::size_t>(w.mode)].frequency) +
           " Hz) is met by mesh harmonic " + std::to_string(w.harmonic) + " at " + num(w.after) +
           " rpm, inside the speed band (the unmodified gears': " + num(w.before) + " rpm, outside)";
  }
  return title + ": the relief raises the " + (w.dynamic ? "max dynamic" : "max static") + " fillet stress of the " +
         (w.gear == 0 ? "pinion" : "gear") + " from " + num(u.stress.fromSI(w.before)) + " to " +
         num(u.stress.fromSI(w.after)) + " " + std::string(u.stress.label) + " (+" + num(100.0 * w.share, 3) +
         " %, more than " + num(100.0 * kFilletStressRiseShare, 2) + " %)";
}

}  // namespace gearopt::report
