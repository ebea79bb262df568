#include "src/analysis/assessment.hpp"

#include <algorithm>
#include <cmath>

#include "models/dynamic_analysis.hpp"
#include "optim/dynamic_objective.hpp"
#include "optim/robust_objective.hpp"
#include "optim/tolerance_synthesis.hpp"

namespace gearopt::analysis {

namespace {

// The index of the lowest value; the first of equal ones.
std::size_t lowest(const std::vector<double>& values) {
  return static_cast<std::size_t>(std::min_element(values.begin(), values.end()) - values.begin());
}

std::size_t designIndex(const report::ComparisonReport& r, const std::string& key) {
  for (std::size_t i = 0; i < r.designs.size(); ++i) {
    if (r.designs[i].key == key) return i;
  }
  return r.designs.size();
}

}  // namespace

void assessDesign(report::DesignEvaluation& d, const GearSystem& system, const MeshTables& tables,
                  const StaticResult& unmodified, double torque, optim::ObjectiveKind kind) {
  d.cost = designCost(system, tables, d.designStatic, d.band, torque);
  std::vector<double> rpm, value;
  std::vector<bool> loss;
  for (const DynamicResult& x : d.survey) {
    rpm.push_back(x.rpm);
    value.push_back(x.dynamicLoadFactor);  // the common scale
    loss.push_back(x.contactLoss);
  }
  d.peaks = attributePeaks(rpm, value, tables.geometry.pinion.teeth, d.cost.modes, d.cost.harmonics, loss);
  // The band's worst speed for the dynamic objective, solved with every output (the band's own
  // results carry no spectra).
  const DynamicMesh mesh = buildDynamicMesh(tables, d.designStatic, unmodified);
  const DriveTrain drive = buildDriveTrain(system, tables.geometry, d.designStatic.meanMeshStiffness, torque);
  d.worstSpeed = solveDynamic(drive, mesh, d.band.empty() ? system.rpmStart : d.maxBandObjectiveRpm(kind));
}

void concludeComparison(report::ComparisonReport& r, const std::string& drawing) {
  const double lo = r.bandSpeeds.empty() ? 0.0 : *std::min_element(r.bandSpeeds.begin(), r.bandSpeeds.end());
  const double hi = r.bandSpeeds.empty() ? 0.0 : *std::max_element(r.bandSpeeds.begin(), r.bandSpeeds.end());
  const int teeth = r.system.pinion.teeth;
  for (std::size_t i = 1; i < r.designs.size(); ++i) {
    r.designs[i].warnings = costWarnings(r.designs[0].cost, r.designs[i].cost, teeth, lo, hi);
  }
  std::vector<double> ste, load, root;
  for (const report::DesignEvaluation& d : r.designs) {
    ste.push_back(d.designStatic.stePtp);
    load.push_back(d.cost.maxDynamicToothLoad);
    root.push_back(std::max(d.cost.maxDynamicFilletStress[0], d.cost.maxDynamicFilletStress[1]));
  }
  report::Verdict& v = r.verdict;
  v.quietest = lowest(ste);
  v.leastLoad = lowest(load);
  v.lowestRootStress = lowest(root);
  if (r.robust && r.robust->designs.size() == r.designs.size()) {
    std::vector<double> robust;
    for (const report::RobustDesign& d : r.robust->designs) robust.push_back(d.ste.value);
    v.robust = lowest(robust);
  }
  const std::size_t chosen = designIndex(r, drawing);
  if (chosen < r.designs.size()) {
    v.drawing = chosen;
  } else {
    const std::size_t robust = designIndex(r, "robust_optimum");
    v.drawing = robust < r.designs.size() ? robust : designIndex(r, "dynamic_optimum");
    if (v.drawing >= r.designs.size()) v.drawing = 0;
  }
}

report::DrawingRecord drawingFor(const report::ComparisonReport& r, const study::Study& study, const MeshTables& tables,
                                 std::optional<double> target) {
  report::DrawingRecord record;
  record.design = r.verdict.drawing;
  const Modification& design = r.designs[record.design].modification;
  const optim::ObjectiveSettings& settings = study.objective;
  record.objective = std::string(optim::objectiveName(settings.kind));
  optim::ToleranceSynthesis synthesis;
  bool banded = false;
  for (const optim::GearTolerance& g : settings.tolerances.gear) banded = banded || g.amount > 0.0 || g.startRoll > 0.0;
  if (settings.tolerances.active() && banded && r.robust && record.design < r.robust->designs.size()) {
    const double own = r.robust->designs[record.design].ste.value;
    record.defaultTarget = !target;
    optim::ToleranceSynthesisOptions options;
    // A static objective affords 256 samples (a band judged on parts not yet made); a dynamic one
    // costs a speed band per sample: the study's own.
    options.samples = optim::isDynamic(settings.kind) ? 0 : std::max(256, settings.tolerances.samples);
    synthesis = optim::synthesiseTolerances(settings, study.model.system, tables, design, target.value_or(1.1 * own),
                                            options);
  } else {
    synthesis.band = optim::scaledTolerances(settings.tolerances, 0.0);
  }
  record.spec = optim::drawingSpec(design, tables.geometry, settings.tolerances, synthesis);
  return record;
}

DesignCost evaluateCost(const GearSystem& system, const MeshTables& tables, const Modification& mod, double torque,
                        const std::vector<double>& speeds) {
  const StaticResult s = solveStatic(tables, mod, torque);
  std::vector<DynamicResult> band;
  if (!speeds.empty()) {
    optim::DynamicObjective objective(optim::kDefaultDynamicObjective, system, tables, torque, speeds, 0,
                                      optim::DynamicObjectiveOptions{0, false});
    objective(mod);
    band = objective.lastResults();
  }
  return designCost(system, tables, s, band, torque);
}

report::GainRecord gainAgainstNoise(const report::ComparisonReport& r, double start, double value,
                                    std::size_t startDesign) {
  report::GainRecord g;
  g.start = start;
  g.value = value;
  // The larger of the two where both are known (the unmodified gears have no relief for the
  // tolerances to scatter: their samples' spread is 0).
  if (r.robust && r.robust->tolerances.active() && !r.robust->dynamicSpeeds.empty() &&
      startDesign < r.robust->designs.size()) {
    g.noise = r.robust->designs[startDesign].dynamic.statistics.sd;
    g.noiseSource = "tolerance samples";
  }
  if (r.plateau.ran && 0.5 * (r.plateau.factorMax - r.plateau.factorMin) > g.noise) {
    g.noise = 0.5 * (r.plateau.factorMax - r.plateau.factorMin);
    g.noiseSource = "neighbourhood";
  }
  g.belowNoise = start - value < g.noise;
  return g;
}

}  // namespace gearopt::analysis
