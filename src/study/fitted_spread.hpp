// `gearopt static --samples N` and `gearopt sweep --samples N`: the spread of a model's results
// over N samples of its fitted modifications' parameter covariance (the same sampler as a study's
// `tolerances: {fitted: covariance}`, optim/tolerance.hpp addFittedCovarianceSamples), so a
// measured chart's uncertainty shows as a spread of PTP STE and of the dynamic factor.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "models/gear_system.hpp"
#include "models/modification.hpp"
#include "models/static_analysis.hpp"
#include "optim/robust_objective.hpp"
#include "src/io/display_units.hpp"

namespace gearopt::study {

// Whether some gear has a fitted modification with a covariance to sample.
bool hasFittedCovariance(const GearSystem& system);

// PTP STE of `nominal` (the model's modification) at `torque`, as drawn and at each sample (SI,
// m). Throws NumericalFailure (optim) when a sample's static solution fails.
optim::RobustEvaluation fittedSteSpread(const GearSystem& system, const MeshTables& tables, const Modification& nominal,
                                        double torque, int samples, const optim::Runners& runners = {});

// The dynamic factor (max dynamic tooth load / W) at each of `speeds` (rpm), as drawn and at each
// sample: speedValues[0][s * speeds + k], s = 0 as drawn.
optim::RobustEvaluation fittedDynamicFactorSpread(const GearSystem& system, const MeshTables& tables,
                                                  const Modification& nominal, double torque,
                                                  const std::vector<double>& speeds, int samples,
                                                  const optim::Runners& runners = {});

// JSON `samples` of static: {count, source: "fitted covariance", ste_ptp_m: {nominal, mean, sd,
// p95, worst}}.
nlohmann::ordered_json steSpreadJson(const optim::RobustEvaluation& e);
// The summary's lines, in the model's length unit.
std::string steSpreadText(const optim::RobustEvaluation& e, const io::UnitSet& units);

// JSON `samples` of sweep: {count, source, rpm: [...], dynamic_factor: {nominal, mean, sd, p95,
// worst: [per speed]}, max_dynamic_factor: {nominal, mean, sd, p95, worst}} (the band's largest
// factor of each sample).
nlohmann::ordered_json dynamicSpreadJson(const optim::RobustEvaluation& e, const std::vector<double>& speeds);
std::string dynamicSpreadText(const optim::RobustEvaluation& e, const std::vector<double>& speeds);

}  // namespace gearopt::study
