#include "src/report/static_report.hpp"

#include <algorithm>
#include <optional>

#include "models/relief_spec.hpp"
#include "src/io/display_units.hpp"
#include "src/io/text.hpp"
#include "src/io/units.hpp"
#include "src/report/csv.hpp"

namespace gearopt::report {

namespace {

const io::SummaryColumns kColumns{31, 19};  // "  label  a  b", columns aligned

double maxOf(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }
double minOf(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end()); }

const ToothGeometry& tooth(const MeshGeometry& g, int gear) { return gear == 0 ? g.pinion : g.gear; }

std::string geometrySummary(const GearSystem& system, const MeshGeometry& g, const io::UnitSet& u) {
  std::string text = "Geometry\n" + kColumns.row("cutter", cutterText(system)) + kColumns.row("", "pinion", "gear");
  const auto both = [&](std::string_view label, auto value) {
    text += kColumns.row(label, value(g.pinion), value(g.gear));
  };
  const auto length = [&](double ToothGeometry::*field) {
    return [&u, field](const ToothGeometry& t) { return io::withUnit(u.length.fromSI(t.*field), u.length.label); };
  };
  const auto roll = [](double ToothGeometry::*field) {
    return [field](const ToothGeometry& t) { return io::withUnit(t.*field * kDegPerRad, "deg", 5); };
  };
  both("teeth", [](const ToothGeometry& t) { return std::to_string(t.teeth); });
  both("profile shift x", [](const ToothGeometry& t) { return io::significant(t.profileShift, 6) + " modules"; });
  both("pitch radius", length(&ToothGeometry::pitchRadius));
  both("base radius", length(&ToothGeometry::baseRadius));
  both("outside radius", length(&ToothGeometry::outsideRadius));
  both("root radius", length(&ToothGeometry::rootRadius));
  both("form radius", length(&ToothGeometry::formRadius));
  both("tip roll angle", roll(&ToothGeometry::tipRoll));
  both("start of active profile roll", roll(&ToothGeometry::sapRoll));
  both("form roll angle", roll(&ToothGeometry::formRoll));
  both("first transition roll angle", roll(&ToothGeometry::firstTransitionRoll));
  for (int gear = 0; gear < 2; ++gear) {
    text += kColumns.row(gear == 0 ? "transition roll angles, pinion" : "transition roll angles, gear",
                io::valueList(tooth(g, gear).transitionRolls, "deg", 6, kDegPerRad));
  }
  text += kColumns.row("centre distance", io::withUnit(u.length.fromSI(g.centerDistance), u.length.label));
  if (g.centerDistance != g.tightCenterDistance) {
    text += kColumns.row("tight-mesh centre distance", io::withUnit(u.length.fromSI(g.tightCenterDistance), u.length.label),
                "(no backlash, inv a_w = inv a + 2 tan a (x1 + x2)/(z1 + z2))");
  }
  text += kColumns.row("operating pressure angle", io::withUnit(g.operatingPressureAngle * kDegPerRad, "deg", 5));
  text += kColumns.row("backlash", io::withUnit(u.length.fromSI(g.backlash), u.length.label),
              g.backlashFromCenterDistance ? "(left by the teeth at the given centre distance)" : "");
  text += kColumns.row("base pitch", io::withUnit(u.length.fromSI(g.basePitch), u.length.label));
  text += kColumns.row("contact ratio", io::significant(g.contactRatio, 4));
  return text;
}

// Each tip relief as ISO 21771 states it: start diameter d_Ca, length L_Ca along the path of contact
// from the tip, and the amount C_a at the tip, drawn or fitted (models/relief_spec.hpp); "none" for a
// flank without one.
std::string reliefSummaryText(const StaticReport& r, const io::UnitSet& u) {
  std::optional<ReliefSummary> relief[2];
  for (int gear = 0; gear < 2; ++gear) {
    relief[gear] = drawingRelief(tooth(r.tables.geometry, gear), r.modification.gear[static_cast<std::size_t>(gear)]);
  }
  if (!relief[0] && !relief[1]) return "";
  const auto both = [&](std::string_view label, auto value) {
    return kColumns.row(label, relief[0] ? value(*relief[0]) : "none", relief[1] ? value(*relief[1]) : "none");
  };
  return "\nTip relief\n" + kColumns.row("", "pinion", "gear") +
         both("start roll angle", [](const ReliefSummary& s) { return io::withUnit(s.startRoll * kDegPerRad, "deg", 5); }) +
         both("start diameter d_Ca",
              [&](const ReliefSummary& s) { return io::withUnit(u.length.fromSI(s.startDiameter), u.length.label); }) +
         both("length from the tip L_Ca",
              [&](const ReliefSummary& s) { return io::withUnit(u.length.fromSI(s.startLength), u.length.label); }) +
         both("amount at the tip C_a",
              [&](const ReliefSummary& s) { return io::withUnit(u.deviation.fromSI(s.tipAmount), u.deviation.label, 4); });
}

nlohmann::ordered_json reliefJson(const StaticReport& r) {
  nlohmann::ordered_json j;
  for (int gear = 0; gear < 2; ++gear) {
    const auto s = drawingRelief(tooth(r.tables.geometry, gear), r.modification.gear[static_cast<std::size_t>(gear)]);
    j[gear == 0 ? "pinion" : "gear"] = s ? nlohmann::ordered_json{{"start_roll_deg", s->startRoll * kDegPerRad},
                                                                  {"start_diameter_m", s->startDiameter},
                                                                  {"start_length_m", s->startLength},
                                                                  {"ca_m", s->tipAmount}}
                                         : nlohmann::ordered_json(nullptr);
  }
  return j;
}

// Whether contact extension is on and what it did here: with it the deflected teeth's tip corners
// touch before the start and after the end of the theoretical path of contact, so a pair takes
// load earlier and keeps it longer (why an unmodified pair's PTP STE can fall as the torque grows).
std::string contactExtensionRow(const StaticReport& r, const io::UnitSet& u) {
  if (!r.system.contactExtension) {
    return kColumns.row("contact extension", "off", "(solution.contact_extension: false: contact on the theoretical path only)");
  }
  const MeshGeometry& g = r.tables.geometry;
  const StaticResult& s = r.result;
  const double before = std::max(0.0, g.sStart - s.loadedZoneStart), after = std::max(0.0, s.loadedZoneEnd - g.sEnd);
  return kColumns.row("contact extension", "on",
             "(tip corners of the deflected teeth touch beyond the path of contact: loaded " +
                 io::withUnit(u.length.fromSI(before), u.length.label, 3) + " before its start and " +
                 io::withUnit(u.length.fromSI(after), u.length.label, 3) + " after its end)");
}

std::string loadSummary(const StaticReport& r, const io::UnitSet& u) {
  const StaticResult& s = r.result;
  const double maxLoad = maxOf(s.pairLoad);
  std::string text = "Static solution\n";
  text += kColumns.row("torque", io::withUnit(u.torque.fromSI(s.torque), u.torque.label));
  text += kColumns.row("transmitted load W = T/Rb1", io::withUnit(u.force.fromSI(s.transmittedLoad), u.force.label));
  text += kColumns.row("static transmission error PTP", io::withUnit(u.deviation.fromSI(s.stePtp), u.deviation.label, 4));
  text += kColumns.row("mesh stiffness mean", io::withUnit(u.stiffness.fromSI(s.meanMeshStiffness), u.stiffness.label, 4));
  text += kColumns.row("mesh stiffness min, max", io::withUnit(u.stiffness.fromSI(minOf(s.meshStiffness)), u.stiffness.label, 4),
              io::withUnit(u.stiffness.fromSI(maxOf(s.meshStiffness)), u.stiffness.label, 4));
  const std::string share = std::string("(").append(io::significant(100.0 * maxLoad / s.transmittedLoad, 4)).append(" % of W)");
  text += kColumns.row("max load on one tooth pair", io::withUnit(u.force.fromSI(maxLoad), u.force.label), share);
  text += kColumns.row("loaded contact ratio", io::significant(s.meanLoadedPairs, 4), "(mean number of loaded pairs)");
  text += contactExtensionRow(r, u);
  text += kColumns.row("max fillet stress, pinion", io::withUnit(u.stress.fromSI(s.maxFilletStress[0]), u.stress.label, 5));
  text += kColumns.row("max fillet stress, gear", io::withUnit(u.stress.fromSI(s.maxFilletStress[1]), u.stress.label, 5));
  text += kColumns.row("natural frequencies", io::valueList(r.naturalFrequencies, "Hz"));
  text += kColumns.row("mesh positions", std::to_string(s.positions) + " per base pitch, " + std::to_string(s.pairs) +
                                   " tooth pairs tracked");
  return text;
}

std::string pairColumn(int pair, std::string_view what, std::string_view suffix) {
  return "pair" + std::to_string(pair) + "_" + std::string(what) + "_" + std::string(suffix);
}

// A table over the mesh positions with one column per pair for each of `series`.
struct Series {
  std::string what;
  const std::vector<double>* values;
  io::Unit unit;
};
std::string perPairTable(const StaticResult& s, const std::vector<Series>& series) {
  std::vector<std::string> header{"roll_angle_deg"};
  for (int p = 0; p < s.pairs; ++p) {
    for (const auto& one : series) header.push_back(pairColumn(p, one.what, one.unit.suffix));
  }
  CsvTable table(header);
  for (int k = 0; k < s.positions; ++k) {
    std::vector<double> cells{s.rollAngle[static_cast<std::size_t>(k)] * kDegPerRad};
    for (int p = 0; p < s.pairs; ++p) {
      const std::size_t i = static_cast<std::size_t>(p) * static_cast<std::size_t>(s.positions) + static_cast<std::size_t>(k);
      for (const auto& one : series) cells.push_back(one.unit.fromSI((*one.values)[i]));
    }
    table.addRow(cells);
  }
  return table.text();
}

std::string steTable(const StaticResult& s, const io::UnitSet& u) {
  CsvTable table({"roll_angle_deg", "ste_" + std::string(u.deviation.suffix),
                  "mesh_stiffness_" + std::string(u.stiffness.suffix)});
  for (std::size_t k = 0; k < static_cast<std::size_t>(s.positions); ++k) {
    table.addRow({s.rollAngle[k] * kDegPerRad, u.deviation.fromSI(s.ste[k]), u.stiffness.fromSI(s.meshStiffness[k])});
  }
  return table.text();
}

const char* cutterName(CutterType type) { return type == CutterType::Shaper ? "shaper" : "hob"; }

std::string geometryTable(const MeshGeometry& g, const std::vector<ToothGeometry>& hobReference, const io::UnitSet& u) {
  const std::string l(u.length.suffix);
  CsvTable table({"gear", "cutter", "y_" + l, "h_" + l});
  const auto add = [&](const ToothGeometry& t, const char* gear) {
    for (const auto& point : t.outline) {
      table.addRow(std::vector<std::string>{gear, cutterName(t.cutter.type)},
                   {u.length.fromSI(point.y), u.length.fromSI(point.h)});
    }
  };
  for (int gear = 0; gear < 2; ++gear) add(tooth(g, gear), gear == 0 ? "pinion" : "gear");
  for (std::size_t gear = 0; gear < hobReference.size(); ++gear) add(hobReference[gear], gear == 0 ? "pinion" : "gear");
  return table.text();
}

// δ(ε) over each gear's active profile, start of active profile to tip, in its own roll angle.
std::string modificationTable(const MeshGeometry& g, const Modification& m, const io::UnitSet& u) {
  constexpr int kSamples = 101;
  CsvTable table({"gear", "roll_angle_deg", "deviation_" + std::string(u.deviation.suffix)});
  for (int gear = 0; gear < 2; ++gear) {
    const ToothGeometry& t = tooth(g, gear);
    for (int i = 0; i < kSamples; ++i) {
      const double roll = t.sapRoll + (t.tipRoll - t.sapRoll) * i / (kSamples - 1);
      const double deviation = deviationAt(m.gear[static_cast<std::size_t>(gear)], roll);
      table.addRow(gear == 0 ? "pinion" : "gear", {roll * kDegPerRad, u.deviation.fromSI(deviation)});
    }
  }
  return table.text();
}

nlohmann::ordered_json toothJson(const ToothGeometry& t) {
  nlohmann::ordered_json j;
  j["teeth"] = t.teeth;
  j["profile_shift"] = t.profileShift;
  j["pitch_radius_m"] = t.pitchRadius;
  j["base_radius_m"] = t.baseRadius;
  j["outside_radius_m"] = t.outsideRadius;
  j["root_radius_m"] = t.rootRadius;
  j["form_radius_m"] = t.formRadius;
  j["tip_roll_deg"] = t.tipRoll * kDegPerRad;
  j["sap_roll_deg"] = t.sapRoll * kDegPerRad;
  j["form_roll_deg"] = t.formRoll * kDegPerRad;
  j["critical_section_chord_m"] = t.criticalChord;
  j["critical_fillet_radius_m"] = t.criticalFilletRadius;
  j["first_transition_roll_deg"] = t.firstTransitionRoll * kDegPerRad;
  j["transition_roll_deg"] = degrees(t.transitionRolls);
  return j;
}

}  // namespace

std::string cutterText(const GearSystem& system) {
  if (system.cutterType == CutterType::Hob) return "hob";
  return "shaper, " + std::to_string(system.cutterTeeth) + " teeth, x0 = " + io::significant(system.cutterProfileShift, 6);
}

std::vector<std::vector<double>> perPair(const std::vector<double>& flat, int pairs, int positions) {
  std::vector<std::vector<double>> rows(static_cast<std::size_t>(pairs));
  for (std::size_t p = 0; p < rows.size(); ++p) {
    const auto begin = flat.begin() + static_cast<std::ptrdiff_t>(p * static_cast<std::size_t>(positions));
    rows[p].assign(begin, begin + positions);
  }
  return rows;
}

std::vector<double> degrees(const std::vector<double>& radians) {
  std::vector<double> result;
  result.reserve(radians.size());
  for (const double r : radians) result.push_back(r * kDegPerRad);
  return result;
}

std::string staticSummary(const StaticReport& r) {
  const io::UnitSet u = io::summaryUnits(r.system.units);
  std::string title = r.system.name.empty() ? r.modelFile : r.system.name + " (" + r.modelFile + ")";
  return title + ": static analysis\n\n" + geometrySummary(r.system, r.tables.geometry, u) + reliefSummaryText(r, u) +
         "\n" + loadSummary(r, u);
}

nlohmann::ordered_json staticJson(const StaticReport& r) {
  const StaticResult& s = r.result;
  const MeshGeometry& g = r.tables.geometry;
  const auto pairs = [&](const std::vector<double>& flat) { return perPair(flat, s.pairs, s.positions); };
  const double maxLoad = maxOf(s.pairLoad);
  nlohmann::ordered_json j;
  j["model"] = r.modelFile;
  j["name"] = r.system.name;
  j["contact_ratio"] = g.contactRatio;
  j["contact_extension"] = r.system.contactExtension;
  // The loaded zone over the cycle on the line of action, beside the theoretical path s_A … s_E.
  j["loaded_zone_m"] = {s.loadedZoneStart, s.loadedZoneEnd};
  j["path_of_contact_m"] = {g.sStart, g.sEnd};
  j["torque_Nm"] = s.torque;
  j["transmitted_load_N"] = s.transmittedLoad;
  j["converged"] = s.converged;
  j["mesh_positions"] = s.positions;
  j["pairs"] = s.pairs;
  j["roll_angle_deg"] = degrees(s.rollAngle);
  j["ste_m"] = s.ste;
  j["ste_ptp_m"] = s.stePtp;
  j["pair_load_N"] = pairs(s.pairLoad);
  j["pair_arm_m"] = pairs(s.pairArm);
  j["pair_stiffness_N_per_m"] = pairs(s.pairStiffness);
  j["separation_m"] = pairs(s.separation);
  j["pinion_deflection_m"] = pairs(s.pinionDeflection);
  j["gear_deflection_m"] = pairs(s.gearDeflection);
  j["mesh_stiffness_N_per_m"] = s.meshStiffness;
  j["mean_mesh_stiffness_N_per_m"] = s.meanMeshStiffness;
  j["min_mesh_stiffness_N_per_m"] = minOf(s.meshStiffness);
  j["max_mesh_stiffness_N_per_m"] = maxOf(s.meshStiffness);
  j["max_pair_load_N"] = maxLoad;
  j["max_load_share"] = maxLoad / s.transmittedLoad;
  j["loaded_contact_ratio"] = s.meanLoadedPairs;
  j["max_fillet_stress_Pa"] = {{"pinion", s.maxFilletStress[0]}, {"gear", s.maxFilletStress[1]}};
  j["pinion_fillet_stress_Pa"] = pairs(s.pinionStress);
  j["gear_fillet_stress_Pa"] = pairs(s.gearStress);
  j["natural_frequencies_Hz"] = r.naturalFrequencies;
  nlohmann::ordered_json geometry;
  geometry["cutter"] = {{"type", cutterName(r.system.cutterType)},
                        {"teeth", r.system.cutterTeeth},
                        {"profile_shift", r.system.cutterProfileShift}};
  geometry["pinion"] = toothJson(g.pinion);
  geometry["gear"] = toothJson(g.gear);
  geometry["center_distance_m"] = g.centerDistance;
  geometry["operating_pressure_angle_deg"] = g.operatingPressureAngle * kDegPerRad;
  geometry["tight_center_distance_m"] = g.tightCenterDistance;
  geometry["tight_pressure_angle_deg"] = g.tightPressureAngle * kDegPerRad;
  geometry["backlash_m"] = g.backlash;
  geometry["backlash_from_center_distance"] = g.backlashFromCenterDistance;
  geometry["base_pitch_m"] = g.basePitch;
  geometry["line_of_action_length_m"] = g.lineOfActionLength;
  j["geometry"] = geometry;
  j["tip_relief"] = reliefJson(r);
  j["interrupted"] = false;  // a complete document (a signal while the charts are drawn: true)
  return j;
}

std::vector<OutputFile> staticCsvFiles(const StaticReport& r, const std::filesystem::path& folder) {
  const io::UnitSet u = io::fileUnits(r.system.units);
  const StaticResult& s = r.result;
  return {
      {folder / "ste.csv", steTable(s, u)},
      {folder / "pair_loads.csv", perPairTable(s, {{"load", &s.pairLoad, u.force}})},
      {folder / "pair_stiffness.csv", perPairTable(s, {{"stiffness", &s.pairStiffness, u.stiffness}})},
      {folder / "fillet_stress.csv",
       perPairTable(s, {{"pinion_stress", &s.pinionStress, u.stress}, {"gear_stress", &s.gearStress, u.stress}})},
      {folder / "deflection.csv", perPairTable(s, {{"pinion_deflection", &s.pinionDeflection, u.length},
                                                   {"gear_deflection", &s.gearDeflection, u.length},
                                                   {"separation", &s.separation, u.length}})},
      {folder / "geometry.csv", geometryTable(r.tables.geometry, r.hobReference, u)},
      {folder / "modification.csv", modificationTable(r.tables.geometry, r.modification, u)},
  };
}

}  // namespace gearopt::report
