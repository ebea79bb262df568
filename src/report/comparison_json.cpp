#include "src/report/comparison_table.hpp"

#include "src/report/cost_report.hpp"
#include "src/report/dynamic_report.hpp"
#include "src/report/static_report.hpp"
#include "src/study/dynamic_search.hpp"
#include "src/study/robust_designs.hpp"

namespace gearopt::report {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using namespace comparison;

namespace {

Json reliefJson(const std::optional<optim::GearRelief>& relief) {
  if (!relief) return Json{{"shape", "none"}, {"start_roll_deg", nullptr}, {"amount_m", 0.0}};
  Json j{{"shape", optim::shapeName(relief->shape)},
         {"start_roll_deg", relief->startRoll * kDegPerRad},
         {"amount_m", relief->amount}};
  if (relief->root) {
    j["root_start_roll_deg"] = relief->root->startRoll * kDegPerRad;
    j["root_amount_m"] = relief->root->amount;
  }
  return j;
}

Json gearsJson(const std::array<double, 2>& values) { return Json{{"pinion", values[0]}, {"gear", values[1]}}; }

Json toleranceJson(const optim::GearTolerance& t) {
  return Json{{"amount_m", t.amount}, {"start_roll_deg", t.startRoll * kDegPerRad}, {"slope_m", t.slope}};
}

Json searchJson(const SearchRecord& s, const std::string& objective) {
  return Json{{"objective", objective},
              {"algorithm", s.algorithm},
              {"max_evaluations", s.maxEvaluations},
              {"seed", s.seed},
              {"evaluations", s.evaluations},
              {"terminations", s.terminations}};
}

// Column name of a design's curve: "ste_static_optimum_in".
}  // namespace

Json comparisonJson(const ComparisonReport& r) {
  Json j;
  j["study"] = r.studyName;
  j["model"] = r.modelFile;
  j["torque_Nm"] = r.torque;
  j["variables"] = r.variables;
  j["speed_band_rpm"] = r.bandSpeeds;
  j["table_speeds_rpm"] = r.tableSpeeds;
  j["survey_rpm"] = r.surveySpeeds;
  j["torque_band_Nm"] = r.torqueBand;
  j["harris_torques_Nm"] = r.harrisTorques;
  j["resonance_speeds_rpm"] = r.resonanceSpeeds;
  j["modes"] = modesJson(r.modeDrive);
  j["design_speed_rpm"] = r.designSpeed;
  j["model_relief_ste_ptp_m"] = r.modelReliefStePtp;
  Json designs;
  for (const DesignEvaluation& d : r.designs) {
    Json e;
    e["title"] = d.title;
    e["pinion"] = reliefJson(d.relief[0]);
    e["gear"] = reliefJson(d.relief[1]);
    e["ste_ptp_m"] = d.designStatic.stePtp;
    e["torque_band_ste_ptp_m"] = d.bandStePtp;
    e["torque_band_worst_ste_ptp_m"] = d.worstBandStePtp();
    e["max_dynamic_factor"] = d.maxBandDynamicFactor();
    e["max_dynamic_factor_rpm"] = d.maxBandDynamicFactorRpm();
    e["max_dynamic_load_factor"] = d.maxBandDynamicLoadFactor();
    std::vector<double> bandFactor, tableFactor, bandLoadFactor, tableLoadFactor;
    std::vector<bool> bandLoss, bandSettled, tableSettled;
    std::vector<std::string> bandResponse, tableResponse;
    for (const auto& b : d.band) {
      bandFactor.push_back(b.dynamicFactor);
      bandLoadFactor.push_back(b.dynamicLoadFactor);
      bandLoss.push_back(b.contactLoss);
      bandSettled.push_back(b.settled);
      bandResponse.push_back(responseName(b.response, b.orbitPeriods));
    }
    for (const auto& t : d.tableSpeeds) {
      tableFactor.push_back(t.dynamicFactor);
      tableLoadFactor.push_back(t.dynamicLoadFactor);
      tableSettled.push_back(t.settled);
      tableResponse.push_back(responseName(t.response, t.orbitPeriods));
    }
    e["band_dynamic_factor"] = bandFactor;
    e["band_dynamic_load_factor"] = bandLoadFactor;
    e["band_settled"] = bandSettled;
    e["band_response"] = bandResponse;
    e["table_dynamic_factor"] = tableFactor;
    e["table_dynamic_load_factor"] = tableLoadFactor;
    e["table_settled"] = tableSettled;
    e["table_response"] = tableResponse;
    e["contact_loss"] = d.bandContactLoss();
    e["band_contact_loss"] = bandLoss;
    e["max_static_fillet_stress_Pa"] = gearsJson(d.designStatic.maxFilletStress);
    e["max_dynamic_fillet_stress_Pa"] = gearsJson(d.maxBandDynamicFilletStress());
    e["mean_mesh_stiffness_N_per_m"] = d.designStatic.meanMeshStiffness;
    e["natural_frequencies_Hz"] = d.naturalFrequencies;
    e["design_speed_dynamic_factor"] = d.designSpeed.dynamicFactor;
    e["design_speed_dynamic_load_factor"] = d.designSpeed.dynamicLoadFactor;
    e["max_dynamic_objective"] = d.maxBandObjective(r.dynamicObjective);
    e["worst_speed_rpm"] = d.worstSpeed.rpm;
    e["cost"] = costJson(d.cost, r.system.pinion.teeth);
    e["warnings"] = costWarningsJson(d.warnings);
    e["survey_peaks"] = peaksJson(d.peaks);
    Json curves;
    curves["roll_angle_deg"] = degrees(d.designStatic.rollAngle);
    curves["ste_m"] = d.designStatic.ste;
    curves["harris_ste_ptp_m"] = d.harrisStePtp;
    std::vector<double> surveyFactor, surveyLoadFactor, surveyLoad;
    std::vector<bool> surveyLoss;
    std::vector<std::string> surveyResponse;
    for (const DynamicResult& x : d.survey) {
      surveyFactor.push_back(x.dynamicFactor);
      surveyLoadFactor.push_back(x.dynamicLoadFactor);
      surveyLoad.push_back(x.maxDynamicLoad);
      surveyLoss.push_back(x.contactLoss);
      surveyResponse.push_back(responseName(x.response, x.orbitPeriods));
    }
    // Every speed has its values; one with no orbit gives its window's (survey_settled false).
    curves["survey_dynamic_factor"] = surveyFactor;
    curves["survey_dynamic_load_factor"] = surveyLoadFactor;
    curves["survey_max_dynamic_load_N"] = surveyLoad;
    curves["survey_contact_loss"] = surveyLoss;
    curves["survey_settled"] = d.surveySettled;
    curves["survey_converged"] = d.surveySettled;
    curves["survey_response"] = surveyResponse;
    e["curves"] = curves;
    designs[d.key] = e;
  }
  j["designs"] = designs;
  j["dynamic_objective"] = optim::objectiveName(r.dynamicObjective);
  {
    const Verdict& v = r.verdict;
    Json verdict;
    verdict["quietest"] = r.designs[v.quietest].key;
    verdict["carries_least"] = r.designs[v.leastLoad].key;
    verdict["lowest_root_stress"] = r.designs[v.lowestRootStress].key;
    verdict["robust"] = v.robust ? Json(r.designs[*v.robust].key) : Json(nullptr);
    verdict["drawing_spec"] = r.designs[v.drawing].key;
    verdict["text"] = verdictText(r);
    verdict["warnings"] = warningLines(r);
    j["verdict"] = verdict;
  }
  if (r.drawing) {
    const DrawingRecord& dr = *r.drawing;
    const optim::ToleranceSynthesis& t = dr.spec.synthesis;
    Json spec;
    spec["design"] = r.designs[dr.design].key;
    spec["objective"] = dr.objective;
    spec["target"] = t.target;
    spec["default_target"] = dr.defaultTarget;
    spec["nominal"] = t.nominal;
    spec["feasible"] = t.feasible;
    spec["unbounded"] = t.unbounded;
    spec["scale"] = t.scale;
    spec["statistic_upper_bound"] = t.statistic;
    spec["statistic"] = t.sampleStatistic;
    spec["samples"] = t.band.samples;
    spec["wider_scale"] = t.widerScale;
    spec["wider_statistic_upper_bound"] = t.wider;
    spec["evaluations"] = t.evaluations;
    for (std::size_t g = 0; g < 2; ++g) {
      const optim::GearDrawing& gd = dr.spec.gear[g];
      Json one;
      one["shape"] = !gd.relief ? "none" : gd.fitted ? "fitted" : std::string(optim::shapeName(gd.shape));
      if (gd.relief) {
        one["ca_m"] = gd.relief->tipAmount;
        one["start_diameter_m"] = gd.relief->startDiameter;
        one["start_length_m"] = gd.relief->startLength;
        one["start_roll_deg"] = gd.relief->startRoll * kDegPerRad;
      }
      one["evaluated_band"] = toleranceJson(gd.evaluated);
      one["widest_band"] = toleranceJson(gd.widest);
      one["k_chart"] = {{"diameter_m", gd.diameter}, {"roll_deg", degrees(gd.roll)}, {"nominal_m", gd.envelope.nominal},
                        {"least_m", gd.envelope.lower}, {"most_m", gd.envelope.upper}};
      spec[g == 0 ? "pinion" : "gear"] = one;
    }
    j["drawing_spec"] = spec;
  }
  Json staticSearch = searchJson(r.staticSearch, "ste-ptp");
  Json runs = Json::array();
  for (const auto& [shapes, value] : r.staticRuns) runs.push_back({{"shapes", shapes}, {"value", value}});
  staticSearch["runs"] = runs;
  j["static_search"] = staticSearch;
  Json dynamicSearch = searchJson(r.dynamicSearch, std::string(optim::objectiveName(r.dynamicObjective)));
  dynamicSearch["start_value"] = r.dynamicStartValue;
  dynamicSearch["search_value"] = r.dynamicSearchValue;
  dynamicSearch["search_feasible"] = r.dynamicSearchFeasible;
  dynamicSearch["start"] = r.dynamicStart == "unmodified gears" ? "unmodified" : "static_optimum";
  dynamicSearch["kept_start"] = r.keptStart;
  dynamicSearch["is_unmodified"] = r.dynamicIsUnmodified;
  dynamicSearch["gain_below_noise"] = r.dynamicGain.belowNoise;
  dynamicSearch["noise"] = r.dynamicGain.noise;
  dynamicSearch["noise_source"] = r.dynamicGain.noiseSource;
  dynamicSearch["unsettled_evaluations"] = r.dynamicUnsettled;
  if (r.plateau.ran) {
    Json tie;
    tie["objective"] = "dynamic-load-rms";
    tie["factor_slack"] = study::kTieBreakSlack;
    tie["evaluations"] = r.plateau.evaluations;
    tie["start_dynamic_load_rms"] = r.plateau.startRms;
    tie["dynamic_load_rms"] = r.plateau.rms;
    tie["improved"] = r.plateau.tieBreakImproved;
    dynamicSearch["tie_break"] = tie;
    dynamicSearch["plateau"] = {{"step", r.plateau.step},
                                {"neighbours", r.plateau.neighbours},
                                {"max_dynamic_factor_min", r.plateau.factorMin},
                                {"max_dynamic_factor_max", r.plateau.factorMax},
                                {"dynamic_load_rms_min", r.plateau.rmsMin},
                                {"dynamic_load_rms_max", r.plateau.rmsMax}};
  }
  j["dynamic_search"] = dynamicSearch;
  if (r.robust) {
    const RobustComparison& rb = *r.robust;
    Json robust;
    robust["objective"] = rb.objective;
    robust["duty_cycle"] = study::dutyCycleJson(rb.cases, rb.aggregate);
    if (rb.tolerances.active()) robust["tolerances"] = study::tolerancesJson(rb.tolerances);
    robust["dynamic_objective"] = optim::objectiveName(r.dynamicObjective);
    robust["dynamic_torque_Nm"] = rb.dynamicTorque;
    robust["dynamic_speeds_rpm"] = rb.dynamicSpeeds;
    Json robustDesigns;
    for (std::size_t d = 0; d < rb.designs.size(); ++d) {
      const RobustDesign& e = rb.designs[d];
      Json one;
      one["ste"] = study::evaluationJson(e.ste);
      if (!rb.dynamicSpeeds.empty()) {
        Json df = study::evaluationJson(e.dynamic);
        // Per speed: the samples' statistics and the design as drawn.
        Json perSpeed = Json::array();
        const std::vector<double>& values = e.dynamic.speedValues.front();
        const std::size_t K = rb.dynamicSpeeds.size();
        for (std::size_t k = 0; k < K; ++k) {
          std::vector<double> samples;
          for (std::size_t s = 1; s * K + k < values.size(); ++s) samples.push_back(values[s * K + k]);
          const optim::Statistics st = optim::statisticsOf(samples.empty() ? std::vector<double>{values[k]} : samples);
          perSpeed.push_back({{"rpm", rb.dynamicSpeeds[k]}, {"mean", st.mean}, {"sd", st.sd}, {"p95", st.p95},
                              {"worst", st.worst}, {"nominal", values[k]}});
        }
        df["per_speed"] = perSpeed;
        one["dynamic"] = df;
      }
      one["on_bound"] = study::onBoundJson(e.onBound);
      robustDesigns[r.designs[d].key] = one;
    }
    robust["designs"] = robustDesigns;
    j["robust"] = robust;
    j["robust_search"] = searchJson(r.robustSearch, rb.objective);
    j["robust_search"]["value"] = rb.value;
  }
  if (r.pareto) {
    const ParetoComparison& p = *r.pareto;
    Json pareto;
    pareto["objectives"] = {optim::objectiveName(p.objectives[0]), optim::objectiveName(p.objectives[1])};
    Json front = Json::array();
    for (const auto& v : p.front) front.push_back({v[0], v[1]});
    pareto["front"] = front;
    pareto["knee"] = p.knee;
    pareto["single_objective_optima"] = {p.singleOptima[0], p.singleOptima[1]};
    Json paretoDesigns;
    for (std::size_t d = 0; d < p.designs.size(); ++d) paretoDesigns[r.designs[d].key] = {p.designs[d][0], p.designs[d][1]};
    pareto["designs"] = paretoDesigns;
    pareto["population"] = p.population;
    pareto["generations"] = p.generations;
    pareto["evaluations"] = p.evaluations;
    j["pareto"] = pareto;
  }
  return j;
}

}  // namespace gearopt::report
