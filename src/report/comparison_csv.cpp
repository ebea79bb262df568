#include "src/report/comparison_table.hpp"

#include "src/io/numbers.hpp"
#include "src/io/text.hpp"
#include "src/report/csv.hpp"

namespace gearopt::report {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using namespace comparison;

namespace {

std::string column(const std::string& quantity, const DesignEvaluation& d, std::string_view suffix) {
  return quantity + "_" + d.key + (suffix.empty() ? "" : "_" + std::string(suffix));
}

}  // namespace

std::vector<OutputFile> comparisonCsvFiles(const ComparisonReport& r, const fs::path& folder,
                                           const ReportFileNames& names) {
  const io::UnitSet u = io::fileUnits(r.system.units);
  // Relief amounts and STE in the deviation unit (µm for metric models).
  const std::string len(u.deviation.suffix), stress(u.stress.suffix), torque(u.torque.suffix);
  std::vector<OutputFile> files;

  // comparison.csv: one row per design.
  std::vector<std::string> header{"design"};
  for (const char* gear : {"pinion", "gear"}) {
    const std::string g(gear);
    header.insert(header.end(), {g + "_shape", g + "_start_roll_deg", g + "_amount_" + len});
  }
  header.push_back("ste_ptp_" + len);
  header.push_back("ste_ptp_band_worst_" + len);
  for (const double t : r.torqueBand) header.push_back("ste_ptp_" + len + "_at_" + io::significant(u.torque.fromSI(t), 6) + torque);
  header.push_back("max_dynamic_factor");
  header.push_back("max_dynamic_factor_rpm");
  for (const double rpm : r.tableSpeeds) header.push_back("dynamic_factor_at_" + io::formatNumber(rpm) + "rpm");
  header.push_back("contact_loss");
  header.insert(header.end(), {"max_static_fillet_stress_pinion_" + stress, "max_static_fillet_stress_gear_" + stress,
                               "max_dynamic_fillet_stress_pinion_" + stress, "max_dynamic_fillet_stress_gear_" + stress});
  header.push_back("max_dynamic_load_factor");
  for (const double rpm : r.tableSpeeds) header.push_back("dynamic_load_factor_at_" + io::formatNumber(rpm) + "rpm");
  // What each design costs.
  const std::string force(u.force.suffix), stiffness(u.stiffness.suffix);
  header.insert(header.end(), {"max_static_tooth_load_" + force, "max_dynamic_tooth_load_" + force, "loaded_contact_ratio",
                               "mean_mesh_stiffness_" + stiffness, "gear_pair_mode_Hz",
                               "max_static_contact_stress_pinion_" + stress, "max_static_contact_stress_gear_" + stress,
                               "max_dynamic_contact_stress_pinion_" + stress, "max_dynamic_contact_stress_gear_" + stress});
  const bool allowables = std::any_of(r.designs.begin(), r.designs.end(), [](const DesignEvaluation& d) { return d.cost.allowables; });
  if (allowables) {
    for (const char* f : {"S_F", "S_H"}) {
      for (const char* when : {"static", "dynamic"}) {
        for (const char* gear : {"pinion", "gear"}) header.push_back(std::string(f) + "_" + when + "_" + gear);
      }
    }
  }
  std::string text;
  for (std::size_t i = 0; i < header.size(); ++i) text += (i ? "," : "") + header[i];
  text += "\n";
  const auto cell = [](double v) { return "," + io::formatNumber(v); };
  for (const DesignEvaluation& d : r.designs) {
    text += d.key;
    for (const auto& relief : d.relief) {
      text += relief ? "," + std::string(optim::shapeName(relief->shape)) + cell(relief->startRoll * kDegPerRad) +
                           cell(u.deviation.fromSI(relief->amount))
                     : std::string(",none,,0");
    }
    text += cell(u.deviation.fromSI(d.designStatic.stePtp)) + cell(u.deviation.fromSI(d.worstBandStePtp()));
    for (const double v : d.bandStePtp) text += cell(u.deviation.fromSI(v));
    text += cell(d.maxBandDynamicFactor()) + cell(d.maxBandDynamicFactorRpm());
    for (const auto& t : d.tableSpeeds) text += cell(t.dynamicFactor);
    text += d.bandContactLoss() ? ",1" : ",0";
    const auto dyn = d.maxBandDynamicFilletStress();
    text += cell(u.stress.fromSI(d.designStatic.maxFilletStress[0])) + cell(u.stress.fromSI(d.designStatic.maxFilletStress[1])) +
            cell(u.stress.fromSI(dyn[0])) + cell(u.stress.fromSI(dyn[1]));
    text += cell(d.maxBandDynamicLoadFactor());
    for (const auto& t : d.tableSpeeds) text += cell(t.dynamicLoadFactor);
    const DriveMode* mode = gearPairMode(d.cost);
    text += cell(u.force.fromSI(d.cost.maxStaticToothLoad)) + cell(u.force.fromSI(d.cost.maxDynamicToothLoad)) +
            cell(d.cost.loadedContactRatio) + cell(u.stiffness.fromSI(d.cost.meanMeshStiffness)) +
            cell(mode ? mode->frequency : 0.0);
    for (const auto* v : {&d.cost.staticContact.maxDedendum, &d.cost.maxDynamicContactDedendum}) {
      text += cell(u.stress.fromSI((*v)[0])) + cell(u.stress.fromSI((*v)[1]));
    }
    if (allowables) {
      for (const bool bending : {true, false}) {
        for (const SafetyFactors* f : {&d.cost.staticSafety, &d.cost.dynamicSafety}) {
          for (std::size_t g = 0; g < 2; ++g) {
            const double v = bending ? f->bending[g] : f->contact[g];
            text += std::isfinite(v) ? cell(v) : std::string(",");
          }
        }
      }
    }
    text += "\n";
  }
  files.push_back({folder / names.comparison, text});

  // ste.csv: STE over one mesh cycle (the designs share the mesh positions).
  std::vector<std::string> steHeader{"roll_angle_deg"};
  for (const auto& d : r.designs) steHeader.push_back(column("ste", d, len));
  CsvTable ste(steHeader);
  const StaticResult& first = r.designs[0].designStatic;
  for (std::size_t k = 0; k < first.ste.size(); ++k) {
    std::vector<double> row{first.rollAngle[k] * kDegPerRad};
    for (const auto& d : r.designs) row.push_back(u.deviation.fromSI(d.designStatic.ste[k]));
    ste.addRow(row);
  }
  files.push_back({folder / names.ste, ste.text()});

  // harris.csv: PTP STE against torque.
  std::vector<std::string> harrisHeader{"torque_" + torque};
  for (const auto& d : r.designs) harrisHeader.push_back(column("ste_ptp", d, len));
  CsvTable harris(harrisHeader);
  for (std::size_t i = 0; i < r.harrisTorques.size(); ++i) {
    std::vector<double> row{u.torque.fromSI(r.harrisTorques[i])};
    for (const auto& d : r.designs) row.push_back(u.deviation.fromSI(d.harrisStePtp[i]));
    harris.addRow(row);
  }
  files.push_back({folder / names.harris, harris.text()});

  // dynamic_factor.csv: the survey. A speed with no orbit has its window's values (settled 0).
  std::vector<std::string> surveyHeader{"rpm"};
  for (const auto& d : r.designs) surveyHeader.push_back(column("dynamic_factor", d, ""));
  for (const auto& d : r.designs) surveyHeader.push_back(column("max_dynamic_load", d, u.force.suffix));
  for (const auto& d : r.designs) surveyHeader.push_back(column("contact_loss", d, ""));
  for (const auto& d : r.designs) surveyHeader.push_back(column("converged", d, ""));
  for (const auto& d : r.designs) surveyHeader.push_back(column("dynamic_load_factor", d, ""));
  for (const auto& d : r.designs) surveyHeader.push_back(column("response", d, ""));
  std::string surveyText;
  for (std::size_t i = 0; i < surveyHeader.size(); ++i) surveyText += (i ? "," : "") + surveyHeader[i];
  surveyText += "\n";
  for (std::size_t i = 0; i < r.surveySpeeds.size(); ++i) {
    surveyText += io::formatNumber(r.surveySpeeds[i]);
    for (const auto& d : r.designs) surveyText += cell(d.survey[i].dynamicFactor);
    for (const auto& d : r.designs) surveyText += cell(u.force.fromSI(d.survey[i].maxDynamicLoad));
    for (const auto& d : r.designs) surveyText += d.survey[i].contactLoss ? ",1" : ",0";
    for (const auto& d : r.designs) surveyText += d.surveySettled[i] ? ",1" : ",0";
    for (const auto& d : r.designs) surveyText += cell(d.survey[i].dynamicLoadFactor);
    for (const auto& d : r.designs) surveyText += "," + responseName(d.survey[i].response, d.survey[i].orbitPeriods);
    surveyText += "\n";
  }
  files.push_back({folder / names.survey, surveyText});

  // robust.csv: each design's distribution over the samples, per duty-cycle case and per speed.
  if (r.robust) {
    const RobustComparison& rb = *r.robust;
    const io::Unit value = study::objectiveUnit(*optim::parseObjective(rb.objective), u);
    const std::string suffix = value.suffix.empty() ? "" : "_" + std::string(value.suffix);
    std::string robust = "design,quantity,torque_" + torque + ",rpm,nominal,mean,sd,p5,median,p95,worst\n";
    const auto rowOf = [&](const std::string& key, const std::string& quantity, double t, const std::string& rpm,
                           double nominal, std::vector<double> samples, double scale) {
      if (samples.empty()) samples.push_back(nominal);
      const optim::Statistics st = optim::statisticsOf(samples);
      robust += key + "," + quantity + "," + io::formatNumber(u.torque.fromSI(t)) + "," + rpm;
      for (const double v : {nominal, st.mean, st.sd, optim::quantile(samples, 0.05), optim::quantile(samples, 0.5),
                             st.p95, st.worst}) {
        robust += "," + io::formatNumber(v * scale);
      }
      robust += "\n";
    };
    std::string name = rb.objective;
    for (char& c : name) c = c == '-' ? '_' : c;
    // The dynamic optimum's objective per speed: "dynamic_load_factor", "dynamic_load_N", ...
    const io::Unit dynamicUnit = study::objectiveUnit(r.dynamicObjective, u);
    std::string dynamicQuantity(optim::objectiveName(r.dynamicObjective));
    for (char& c : dynamicQuantity) c = c == '-' ? '_' : c;
    if (!dynamicUnit.suffix.empty()) dynamicQuantity += "_" + std::string(dynamicUnit.suffix);
    for (std::size_t d = 0; d < rb.designs.size(); ++d) {
      const optim::RobustEvaluation& e = rb.designs[d].ste;
      const std::size_t C = e.caseTorques.size();
      for (std::size_t c = 0; c < C; ++c) {
        std::vector<double> samples;
        for (std::size_t s = 0; s < static_cast<std::size_t>(e.samples); ++s) samples.push_back(e.perSample[s * C + c]);
        rowOf(r.designs[d].key, name + suffix, e.caseTorques[c], "", e.nominalPerCase[c], samples, value.perSI);
      }
      if (rb.dynamicSpeeds.empty()) continue;
      const std::vector<double>& v = rb.designs[d].dynamic.speedValues.front();
      const std::size_t K = rb.dynamicSpeeds.size();
      for (std::size_t k = 0; k < K; ++k) {
        std::vector<double> samples;
        for (std::size_t s = 1; s * K + k < v.size(); ++s) samples.push_back(v[s * K + k]);
        rowOf(r.designs[d].key, dynamicQuantity, rb.dynamicTorque, io::formatNumber(rb.dynamicSpeeds[k]), v[k], samples,
              dynamicUnit.perSI);
      }
    }
    files.push_back({folder / names.robust, robust});
  }
  // drawing_spec.csv: the K-chart of the drawing spec's design, per gear over its active profile.
  if (r.drawing) {
    const std::string dia(u.length.suffix);
    std::string kText = "gear,diameter_" + dia + ",roll_angle_deg,nominal_" + std::string(u.deviation.suffix) + ",least_" +
                        std::string(u.deviation.suffix) + ",most_" + std::string(u.deviation.suffix) + "\n";
    for (std::size_t g = 0; g < 2; ++g) {
      const optim::GearDrawing& gd = r.drawing->spec.gear[g];
      for (std::size_t i = 0; i < gd.roll.size(); ++i) {
        kText += std::string(g == 0 ? "pinion" : "gear") + cell(u.length.fromSI(gd.diameter[i])) +
                 cell(gd.roll[i] * kDegPerRad) + cell(u.deviation.fromSI(gd.envelope.nominal[i])) +
                 cell(u.deviation.fromSI(gd.envelope.lower[i])) + cell(u.deviation.fromSI(gd.envelope.upper[i])) + "\n";
      }
    }
    files.push_back({folder / names.drawing, kText});
  }
  // pareto.csv: the front and where each design lies.
  if (r.pareto) {
    const ParetoComparison& p = *r.pareto;
    const std::array<io::Unit, 2> units{study::objectiveUnit(p.objectives[0], u), study::objectiveUnit(p.objectives[1], u)};
    std::string paretoText = "point,design";
    for (std::size_t k = 0; k < 2; ++k) {
      std::string name(optim::objectiveName(p.objectives[k]));
      for (char& c : name) c = c == '-' ? '_' : c;
      paretoText += "," + name + (units[k].suffix.empty() ? "" : "_" + std::string(units[k].suffix));
    }
    paretoText += ",knee\n";
    for (std::size_t i = 0; i < p.front.size(); ++i) {
      paretoText += std::to_string(i) + ",," + io::formatNumber(units[0].fromSI(p.front[i][0])) + "," +
              io::formatNumber(units[1].fromSI(p.front[i][1])) + (i == p.knee ? ",1" : ",0") + "\n";
    }
    for (std::size_t d = 0; d < p.designs.size(); ++d) {
      paretoText += "," + r.designs[d].key + "," + io::formatNumber(units[0].fromSI(p.designs[d][0])) + "," +
              io::formatNumber(units[1].fromSI(p.designs[d][1])) + ",0\n";
    }
    files.push_back({folder / names.pareto, paretoText});
  }
  return files;
}

}  // namespace gearopt::report
