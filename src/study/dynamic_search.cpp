#include "src/study/dynamic_search.hpp"

#include <algorithm>
#include <cmath>

namespace gearopt::study {

DynamicSearchResult searchDynamicOptimum(const GearSystem& system, const MeshGeometry& geometry,
                                         const MeshTables& tables, double torque, const std::vector<double>& speeds,
                                         const optim::ReliefStudySettings& settings, const Modification& fixed,
                                         const optim::ShapeRun& start, const optim::SearchOptions& options,
                                         const optim::ProgressFn& progress, const optim::Runners& runners,
                                         optim::ObjectiveKind kind) {
  const optim::ReliefProblem problem(geometry, settings.variables, start.shapes, settings.bounds, fixed, settings.reliefs);
  Modification mod = problem.workspace();
  const optim::StaticConstraints constraints(tables, torque, settings.constraints);
  optim::DynamicObjective objective(kind, system, tables, torque, speeds, runners,
                                    kDynamicSearchOptions);
  const optim::SearchProblem sp = optim::reliefSearchProblem(problem, mod, objective, constraints, start.summary.x);
  DynamicSearchResult result;
  result.summary = optim::search(sp, options, progress);
  result.unsettled = objective.unsettled();
  result.shapes = start.shapes;
  return result;
}

namespace {

// The band's dynamic objective and dynamic-load-rms of one design from one set of steady states.
struct BandValues {
  double factor = 0.0;
  double rms = 0.0;
};

BandValues bandValues(optim::DynamicObjective& objective, const Modification& mod, double transmittedLoad) {
  BandValues v;
  v.factor = objective(mod);
  v.rms = optim::dynamicObjectiveValue(optim::ObjectiveKind::DynamicLoadRms, objective.lastResults(), transmittedLoad);
  // An unsettled speed contributes its window statistics to both values, as to the objective.
  return v;
}

}  // namespace

TieBreakResult tieBreakDynamicOptimum(const GearSystem& system, const MeshTables& tables, double torque,
                                      const std::vector<double>& speeds, const optim::ReliefProblem& problem,
                                      const std::vector<double>& x, double factor, double bound, int budget,
                                      const std::atomic<bool>* stop, const optim::Runners& runners,
                                      optim::ObjectiveKind kind) {
  optim::DynamicObjective objective(kind, system, tables, torque, speeds, runners,
                                    kDynamicSearchOptions);
  const double W = torque / tables.geometry.pinion.baseRadius;
  Modification mod = problem.workspace();
  // The last point evaluated and its values: NLopt asks for the objective and the constraint at
  // the same point, and both come from one band solution.
  std::vector<double> lastX;
  BandValues last;
  const auto at = [&](const double* p) {
    if (lastX.empty() || !std::equal(lastX.begin(), lastX.end(), p)) {
      lastX.assign(p, p + problem.dimension());
      problem.apply(p, mod);
      last = bandValues(objective, mod, W);
    }
    return last;
  };
  optim::SearchProblem sp;
  sp.dimension = problem.dimension();
  sp.lower.assign(static_cast<std::size_t>(sp.dimension), 0.0);
  sp.upper.assign(static_cast<std::size_t>(sp.dimension), 1.0);
  sp.start = x;
  sp.objective = [&](const double* p) { return at(p).rms; };
  sp.constraintCount = 1;
  // O(1)-scaled: the factor's excess over the bound, relative to the slack.
  sp.constraints = [&](const double* p, double* c) { c[0] = (at(p).factor - bound) / (factor * kTieBreakSlack); };
  optim::SearchOptions options;
  options.algorithm = {optim::Algorithm::Cobyla, std::nullopt};
  options.maxEvaluations = std::max(1, budget);
  options.stop = stop;
  TieBreakResult result;
  result.startRms = at(x.data()).rms;
  result.summary = optim::search(sp, options);
  if (!result.summary.x.empty()) result.factor = at(result.summary.x.data()).factor;
  result.improved = result.summary.status == optim::SearchStatus::Ok && result.summary.feasible &&
                    result.summary.value < result.startRms && result.factor <= bound;
  return result;
}

PlateauFlatness plateauAround(const GearSystem& system, const MeshTables& tables, double torque,
                              const std::vector<double>& speeds, const optim::ReliefProblem& problem,
                              const std::vector<double>& x, double step, const optim::Runners& runners,
                              optim::ObjectiveKind kind) {
  optim::DynamicObjective objective(kind, system, tables, torque, speeds, runners,
                                    kDynamicSearchOptions);
  const double W = torque / tables.geometry.pinion.baseRadius;
  Modification mod = problem.workspace();
  PlateauFlatness f;
  f.step = step;
  problem.apply(x.data(), mod);
  const BandValues centre = bandValues(objective, mod, W);
  f.factor = f.factorMin = f.factorMax = centre.factor;
  f.rms = f.rmsMin = f.rmsMax = centre.rms;
  for (int i = 0; i < problem.dimension(); ++i) {
    for (const double sign : {-1.0, 1.0}) {
      std::vector<double> p = x;
      const auto k = static_cast<std::size_t>(i);
      p[k] = std::clamp(p[k] + sign * step, 0.0, 1.0);
      if (p[k] == x[k]) continue;
      problem.apply(p.data(), mod);
      const BandValues v = bandValues(objective, mod, W);
      f.factorMin = std::min(f.factorMin, v.factor);
      f.factorMax = std::max(f.factorMax, v.factor);
      f.rmsMin = std::min(f.rmsMin, v.rms);
      f.rmsMax = std::max(f.rmsMax, v.rms);
      ++f.neighbours;
    }
  }
  return f;
}

}  // namespace gearopt::study
