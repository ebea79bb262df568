#include "src/study/fitted_spread.hpp"

#include <algorithm>

#include "optim/objective.hpp"
#include "src/io/text.hpp"

namespace gearopt::study {

namespace {

using Json = nlohmann::ordered_json;

optim::ObjectiveSettings sampledSettings(optim::ObjectiveKind kind, double torque, int samples) {
  optim::ObjectiveSettings settings;
  settings.kind = kind;
  settings.torque = torque;
  settings.tolerances.samples = samples;
  settings.tolerances.fittedCovariance = true;  // the limits stay zero: only the fit's covariance
  return settings;
}

optim::RobustEvaluation checked(optim::RobustEvaluation e) {
  if (!e.ok()) throw NumericalFailure(e.failure);
  return e;
}

Json statisticsJson(const optim::Statistics& s, double nominal) {
  return Json{{"nominal", nominal}, {"mean", s.mean}, {"sd", s.sd}, {"p95", s.p95}, {"worst", s.worst}};
}

// Statistics at speed k over the samples (s = 1 … N) of speedValues[0].
optim::Statistics speedStatistics(const optim::RobustEvaluation& e, std::size_t speeds, std::size_t k) {
  std::vector<double> values;
  for (int s = 1; s <= e.samples; ++s) values.push_back(e.speedValues[0][static_cast<std::size_t>(s) * speeds + k]);
  return optim::statisticsOf(std::move(values));
}

// Each sample's largest factor over the band (s = 0 as drawn).
double bandMax(const optim::RobustEvaluation& e, std::size_t speeds, std::size_t s) {
  const auto first = e.speedValues[0].begin() + static_cast<std::ptrdiff_t>(s * speeds);
  return *std::max_element(first, first + static_cast<std::ptrdiff_t>(speeds));
}

}  // namespace

bool hasFittedCovariance(const GearSystem& system) {
  return std::any_of(system.modification.begin(), system.modification.end(), [](const ModificationSpec& m) {
    return m.type == ModificationType::Fitted && !m.fitted.covariance.empty();
  });
}

optim::RobustEvaluation fittedSteSpread(const GearSystem& system, const MeshTables& tables, const Modification& nominal,
                                        double torque, int samples, const optim::Runners& runners) {
  const optim::RobustObjective objective(sampledSettings(optim::ObjectiveKind::StePtp, torque, samples), system, tables,
                                         runners);
  return checked(objective.evaluate(nominal));
}

optim::RobustEvaluation fittedDynamicFactorSpread(const GearSystem& system, const MeshTables& tables,
                                                  const Modification& nominal, double torque,
                                                  const std::vector<double>& speeds, int samples,
                                                  const optim::Runners& runners) {
  optim::ObjectiveSettings settings = sampledSettings(optim::ObjectiveKind::DynamicFactor, torque, samples);
  settings.speeds = speeds;
  const optim::RobustObjective objective(settings, system, tables, runners);
  return checked(objective.evaluate(nominal));
}

Json steSpreadJson(const optim::RobustEvaluation& e) {
  return Json{{"count", e.samples}, {"source", "fitted covariance"}, {"ste_ptp_m", statisticsJson(e.statistics, e.nominal)}};
}

std::string steSpreadText(const optim::RobustEvaluation& e, const io::UnitSet& units) {
  const auto v = [&](double x) { return io::significant(units.deviation.fromSI(x), 4); };
  const std::string unit = " " + std::string(units.deviation.label);
  return "\n  PTP STE over " + std::to_string(e.samples) + " samples of the fitted covariance: as drawn " +
         v(e.nominal) + unit + "; mean " + v(e.statistics.mean) + ", sd " + v(e.statistics.sd) + ", p95 " +
         v(e.statistics.p95) + ", worst " + v(e.statistics.worst) + unit + "\n";
}

Json dynamicSpreadJson(const optim::RobustEvaluation& e, const std::vector<double>& speeds) {
  const std::size_t K = speeds.size();
  Json perSpeed{{"nominal", Json::array()}, {"mean", Json::array()}, {"sd", Json::array()}, {"p95", Json::array()},
                {"worst", Json::array()}};
  for (std::size_t k = 0; k < K; ++k) {
    const optim::Statistics s = speedStatistics(e, K, k);
    perSpeed["nominal"].push_back(e.speedValues[0][k]);
    perSpeed["mean"].push_back(s.mean);
    perSpeed["sd"].push_back(s.sd);
    perSpeed["p95"].push_back(s.p95);
    perSpeed["worst"].push_back(s.worst);
  }
  std::vector<double> maxima;
  for (int s = 1; s <= e.samples; ++s) maxima.push_back(bandMax(e, K, static_cast<std::size_t>(s)));
  return Json{{"count", e.samples},
              {"source", "fitted covariance"},
              {"rpm", speeds},
              {"dynamic_factor", perSpeed},
              {"max_dynamic_factor", statisticsJson(optim::statisticsOf(maxima), bandMax(e, K, 0))}};
}

std::string dynamicSpreadText(const optim::RobustEvaluation& e, const std::vector<double>& speeds) {
  const std::size_t K = speeds.size();
  const auto v = [](double x) { return io::significant(x, 4); };
  std::string text = "\n  dynamic factor over " + std::to_string(e.samples) + " samples of the fitted covariance:\n  " +
                     io::padLeft("rpm", 10) + io::padLeft("as drawn", 12) + io::padLeft("mean", 12) +
                     io::padLeft("sd", 12) + io::padLeft("p95", 12) + io::padLeft("worst", 12) + "\n";
  for (std::size_t k = 0; k < K; ++k) {
    const optim::Statistics s = speedStatistics(e, K, k);
    text += "  " + io::padLeft(io::significant(speeds[k], 6), 10) + io::padLeft(v(e.speedValues[0][k]), 12) +
            io::padLeft(v(s.mean), 12) + io::padLeft(v(s.sd), 12) + io::padLeft(v(s.p95), 12) +
            io::padLeft(v(s.worst), 12) + "\n";
  }
  return text;
}

}  // namespace gearopt::study
