#include "src/explorer/summary.hpp"

#include <algorithm>
#include <cmath>

#include "models/errors.hpp"
#include "src/io/units.hpp"
#include "src/report/bevel_report.hpp"
#include "src/io/display_units.hpp"
#include "src/io/text.hpp"

namespace gearopt::explorer {

namespace {

using Json = nlohmann::ordered_json;

constexpr double kDegPerRad = 57.295779513082320876798;  // 180/π

Json unitJson(const io::Unit& u) { return {{"label", std::string(u.label)}, {"per_si", u.perSI}}; }

Json inputUnitJson(io::Quantity q, UnitSystem units) {
  const io::UnitDef u = io::unitOf(q, units);
  return {{"label", std::string(u.label)}, {"per_si", 1.0 / u.toSI}};
}

const SlicedStaticResult& sliced(Session& s) {
  return s.kind() == MeshKind::Face ? s.evaluateFace().sliced : s.evaluateBevel().sliced;
}
const SlicedStaticResult& slicedUnmodified(Session& s) {
  return s.kind() == MeshKind::Face ? s.unmodifiedFace().sliced : s.unmodifiedBevel().sliced;
}

// The largest fillet stress over the slices and their pairs at each position, Pa.
std::vector<double> stressEnvelope(const SlicedStaticResult& r, int gear) {
  const auto M = static_cast<std::size_t>(r.positions);
  std::vector<double> out(M, 0.0);
  for (const SliceStaticResult& x : r.slices) {
    const std::vector<double>& stress = gear == 0 ? x.pinionStress : x.gearStress;
    for (std::size_t i = 0; i < stress.size(); ++i) out[i % M] = std::max(out[i % M], stress[i]);
  }
  return out;
}

// [slice · positions + k] of a per-slice array over the positions.
template <typename F>
std::vector<double> perSlice(const SlicedStaticResult& r, F field) {
  std::vector<double> out;
  for (const SliceStaticResult& x : r.slices) {
    const std::vector<double>& v = field(x);
    out.insert(out.end(), v.begin(), v.end());
  }
  return out;
}

std::vector<double> degrees(std::vector<double> rad) {
  for (double& d : rad) d *= kDegPerRad;
  return rad;
}

}  // namespace

const char* kindName(MeshKind kind) {
  switch (kind) {
    case MeshKind::Face: return "face";
    case MeshKind::Bevel: return "bevel";
    case MeshKind::Spur: break;
  }
  return "spur";
}

Json unitsJson(const Session& session) {
  const UnitSystem u = session.model().units;
  const io::UnitSet s = io::summaryUnits(u);
  Json j;
  j["system"] = std::string(io::unitSystemName(u));
  j["input"] = {{"deviation", inputUnitJson(io::Quantity::Deviation, u)},
                {"length", inputUnitJson(io::Quantity::Length, u)},
                {"torque", inputUnitJson(io::Quantity::Torque, u)}};
  j["summary"] = {{"deviation", unitJson(s.deviation)}, {"length", unitJson(s.length)},
                  {"force", unitJson(s.force)},         {"stress", unitJson(s.stress)},
                  {"torque", unitJson(s.torque)},       {"stiffness", unitJson(s.stiffness)}};
  return j;
}

Json geometryJson(const Session& session) {
  const MeshGeometry& g = session.referenceGeometry();
  const double perLength = 1.0 / io::siFactor(io::Quantity::Length, session.model().units);
  const auto tooth = [&](const ToothGeometry& t) {
    return Json{{"form_roll_deg", t.formRoll * kDegPerRad},  // where root relief reaches its amount
                {"sap_roll_deg", t.sapRoll * kDegPerRad},
                {"tip_roll_deg", t.tipRoll * kDegPerRad},
                {"first_transition_roll_deg", t.firstTransitionRoll * kDegPerRad},
                // On the involute r = r_b √(1 + ε²).
                {"sap_diameter", 2.0 * t.baseRadius * std::hypot(1.0, t.sapRoll) * perLength},
                {"outside_diameter", 2.0 * t.outsideRadius * perLength},
                // The path of contact on this flank, the longest L_Ca.
                {"path_length", t.baseRadius * (t.tipRoll - t.sapRoll) * perLength}};
  };
  Json j{{"kind", kindName(session.kind())},
         {"pinion", tooth(g.pinion)},
         {"gear", tooth(g.gear)},
         {"contact_ratio", g.contactRatio},
         {"pinion_teeth", g.pinion.teeth}};
  // A bevel slice's diameters are its own: a start given as a diameter fits one slice only, a
  // roll angle or a share of the profile every slice (bevelModifications).
  j["start_keys"] = session.kind() == MeshKind::Bevel ? Json{"start_roll_deg", "start_percent"}
                                                       : Json{"start_roll_deg", "start_diameter"};
  if (session.kind() == MeshKind::Face) {
    const HelicalFace& f = session.face();
    j["slices"] = f.layout.size();
    j["face_width"] = f.helix.faceWidth * perLength;
    j["helix_angle_deg"] = f.helix.helixAngle * kDegPerRad;
    j["overlap_ratio"] = f.helix.overlapRatio;
    j["total_contact_ratio"] = f.helix.totalContactRatio;
  } else if (session.kind() == MeshKind::Bevel) {
    j["slices"] = session.bevel().sliceSystems.size();
    j["roll_note"] = "the heel slice's virtual pinion";
  }
  return j;
}

Json staticSummaryJson(Session& session) {
  const io::UnitSet u = io::summaryUnits(session.model().units);
  Json j;
  j["kind"] = kindName(session.kind());
  if (session.kind() == MeshKind::Spur) {
    const StaticResult& s = session.evaluateStatic();
    j["ste_ptp_m"] = s.stePtp;
    j["ste_ptp_text"] = io::withUnit(u.deviation.fromSI(s.stePtp), u.deviation.label, 4);
    j["contact_ratio"] = session.tables().geometry.contactRatio;
    j["contact_ratio_text"] = io::significant(session.tables().geometry.contactRatio, 4);
    j["loaded_contact_ratio"] = s.meanLoadedPairs;
    j["max_fillet_stress_Pa"] = {s.maxFilletStress[0], s.maxFilletStress[1]};
    j["mean_mesh_stiffness_N_per_m"] = s.meanMeshStiffness;
    j["critical_fillet_radius_m"] = {session.tables().geometry.pinion.criticalFilletRadius,
                                     session.tables().geometry.gear.criticalFilletRadius};
    j["transmitted_load_N"] = s.transmittedLoad;
    j["torque_Nm"] = s.torque;
    j["positions"] = s.positions;
    j["pairs"] = s.pairs;
    j["converged"] = s.converged;
    j["unmodified_ste_ptp_m"] = session.unmodifiedStatic().stePtp;
  } else {
    const SlicedStaticResult& s = sliced(session);
    const MeshGeometry& g = session.referenceGeometry();
    j["ste_ptp_m"] = s.stePtp;
    j["ste_ptp_text"] = io::withUnit(u.deviation.fromSI(s.stePtp), u.deviation.label, 4);
    j["angular_ste_ptp_rad"] = session.kind() == MeshKind::Bevel ? session.evaluateBevel().angularStePtp : s.angularStePtp;
    j["reference_radius_m"] = s.referenceRadius;
    std::array<double, 2> stress{};
    for (const SliceStaticResult& x : s.slices) {
      for (std::size_t k = 0; k < 2; ++k) stress[k] = std::max(stress[k], x.maxFilletStress[k]);
    }
    j["max_fillet_stress_Pa"] = {stress[0], stress[1]};
    j["mean_mesh_stiffness_N_per_m"] = s.meanMeshStiffness;
    j["reference_load_N"] = s.referenceLoad;
    j["torque_Nm"] = session.design().torque;  // the pinion's (a bevel's slices carry T/cos δ₁)
    j["positions"] = s.positions;
    j["converged"] = s.converged;
    j["unmodified_ste_ptp_m"] = slicedUnmodified(session).stePtp;
    const double linePerSI = u.force.perSI / u.length.perSI;
    const std::string lineLabel = std::string(u.force.label) + "/" + std::string(u.length.label);
    j["line_load_unit"] = {{"label", lineLabel}, {"per_si", linePerSI}};
    if (session.kind() == MeshKind::Face) {
      const HelicalStaticResult& h = session.evaluateFace();
      const HelicalGeometry& helix = session.face().helix;
      j["contact_ratio"] = helix.totalContactRatio;
      j["contact_ratio_text"] = "ε_γ " + io::significant(helix.totalContactRatio, 4) + " (ε_α " +
                                io::significant(g.contactRatio, 4) + ", ε_β " +
                                io::significant(helix.overlapRatio, 4) + ")";
      j["face_load_factor"] = h.faceLoadFactor;
      j["face_load_factor_text"] = io::significant(h.faceLoadFactor, 4);
      j["face_load_factor_position_m"] = h.faceLoadFactorPosition;
      j["face_load_factor_position_text"] =
          io::withUnit(u.length.fromSI(h.faceLoadFactorPosition), u.length.label, 4);
      j["instantaneous_load_factor"] = h.instantaneousLoadFactor;
      j["mean_line_load_N_per_m"] = h.meanLineLoad;
      j["peak_line_load_N_per_m"] = h.peakLineLoad;
      j["peak_line_load_text"] = io::withUnit(h.peakLineLoad * linePerSI, lineLabel, 4);
      j["peak_line_load_position_m"] = h.peakLineLoadPosition;
      j["peak_line_load_roll_deg"] = h.peakLineLoadRoll * kDegPerRad;
      j["unmodified_face_load_factor"] = session.unmodifiedFace().faceLoadFactor;
    } else {
      const BevelStaticResult& b = session.evaluateBevel();
      j["contact_ratio"] = g.contactRatio;
      j["contact_ratio_text"] = io::significant(g.contactRatio, 4) + " (heel slice)";
      j["face_load_factor"] = s.faceLoadFactor;
      j["angular_ste_ptp_rad"] = b.angularStePtp;
      Json slices = report::bevelSlicesJson(session.bevel(), b);
      for (Json& x : slices) {
        x["ste_ptp_text"] = io::withUnit(u.deviation.fromSI(x["ste_ptp_m"].get<double>()), u.deviation.label, 4);
        x["load_share_text"] = io::significant(100.0 * x["load_share"].get<double>(), 4) + " %";
      }
      j["slices"] = slices;
    }
  }
  const auto stressText = [&](std::size_t g) {
    return io::withUnit(u.stress.fromSI(j["max_fillet_stress_Pa"][g].get<double>()), u.stress.label, 5);
  };
  j["max_fillet_stress_text"] = {stressText(0), stressText(1)};
  return j;
}

std::vector<std::string> staticArrayNames(MeshKind kind) {
  std::vector<std::string> names = {"roll_deg", "ste_m", "unmodified_ste_m", "mesh_stiffness_N_per_m",
                                    "pinion_fillet_stress_Pa", "gear_fillet_stress_Pa"};
  switch (kind) {
    case MeshKind::Spur: names.emplace_back("pair_load_N"); break;
    case MeshKind::Face:
      for (const char* n : {"face_position_m", "cycle_line_load_N_per_m", "line_load_N_per_m"}) names.emplace_back(n);
      break;
    case MeshKind::Bevel:
      for (const char* n : {"slice_load_share", "slice_ste_m"}) names.emplace_back(n);
      break;
  }
  return names;
}

std::vector<double> staticArray(Session& session, const std::string& name) {
  if (session.kind() == MeshKind::Spur) {
    const StaticResult& s = session.evaluateStatic();
    if (name == "roll_deg") return degrees(s.rollAngle);
    if (name == "ste_m") return s.ste;
    if (name == "unmodified_ste_m") return session.unmodifiedStatic().ste;
    if (name == "mesh_stiffness_N_per_m") return s.meshStiffness;
    if (name == "pinion_fillet_stress_Pa") return s.pinionStress;
    if (name == "gear_fillet_stress_Pa") return s.gearStress;
    if (name == "pair_load_N") return s.pairLoad;
  } else {
    const SlicedStaticResult& s = sliced(session);
    if (name == "roll_deg") {
      return degrees(session.kind() == MeshKind::Face ? session.face().rollAngle
                                                      : session.bevel().mesh.slices.front()->referenceRoll);
    }
    if (name == "ste_m") return s.ste;
    if (name == "unmodified_ste_m") return slicedUnmodified(session).ste;
    if (name == "mesh_stiffness_N_per_m") return s.meshStiffness;
    if (name == "pinion_fillet_stress_Pa") return stressEnvelope(s, 0);
    if (name == "gear_fillet_stress_Pa") return stressEnvelope(s, 1);
    if (session.kind() == MeshKind::Face) {
      const HelicalStaticResult& h = session.evaluateFace();
      if (name == "face_position_m") return h.facePosition;
      if (name == "cycle_line_load_N_per_m") return h.cycleLineLoad;
      if (name == "line_load_N_per_m") return perSlice(s, [](const SliceStaticResult& x) -> const auto& { return x.lineLoad; });
    } else {
      if (name == "slice_load_share") return perSlice(s, [](const SliceStaticResult& x) -> const auto& { return x.loadShare; });
      if (name == "slice_ste_m") return perSlice(s, [](const SliceStaticResult& x) -> const auto& { return x.ste; });
    }
  }
  throw InputError(name + ": not an array of a " + std::string(kindName(session.kind())) + " model's static solution");
}

Json surveyJson(const std::vector<DynamicResult>& results) {
  Json list = Json::array();
  for (const DynamicResult& r : results) {
    list.push_back({{"rpm", r.rpm},
                    {"dynamic_factor", r.dynamicFactor},
                    {"dynamic_load_factor", r.dynamicLoadFactor},
                    {"max_dynamic_load_N", r.maxDynamicLoad},
                    {"settled", r.settled},
                    {"finite", r.finite},
                    {"contact_loss", r.contactLoss},
                    {"response", responseName(r.response, r.orbitPeriods)}});
  }
  return list;
}

}  // namespace gearopt::explorer
