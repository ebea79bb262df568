#include "optim/tolerance_synthesis.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "optim/robust_objective.hpp"

namespace gearopt::optim {

ToleranceSettings scaledTolerances(const ToleranceSettings& reference, double scale) {
  ToleranceSettings t = reference;
  for (GearTolerance& g : t.gear) {
    g.amount *= scale;
    g.startRoll *= scale;
  }
  return t;
}

double statisticUpperBound(Statistic statistic, const std::vector<double>& values, double z) {
  if (values.size() < 2) throw std::invalid_argument("statisticUpperBound: at least two values");
  const Statistics s = statisticsOf(values);
  const double n = static_cast<double>(values.size());
  switch (statistic) {
    case Statistic::Mean: return s.mean + z * s.sd / std::sqrt(n);
    case Statistic::MeanPlus2Sd: return s.mean + 2.0 * s.sd + z * s.sd * std::sqrt(1.0 / n + 2.0 / (n - 1.0));
    case Statistic::P95: {
      // Type-7 position 0.95 (n − 1), moved up by z binomial standard deviations of the count below it.
      const double position = std::min(n - 1.0, 0.95 * (n - 1.0) + z * std::sqrt(n * 0.95 * 0.05));
      return quantile(values, position / (n - 1.0));
    }
    case Statistic::Worst: return s.worst;
  }
  return s.worst;
}

ToleranceSynthesis synthesiseTolerances(const ObjectiveSettings& settings, const GearSystem& system,
                                        const MeshTables& tables, const Modification& design, double target,
                                        const ToleranceSynthesisOptions& options) {
  const ToleranceSettings& reference = settings.tolerances;
  bool banded = false;
  for (const GearTolerance& g : reference.gear) banded = banded || g.amount > 0.0 || g.startRoll > 0.0;
  if (!reference.active() || !banded) {
    throw std::invalid_argument("synthesiseTolerances: the reference band has no samples or no amount or start limit");
  }
  ToleranceSynthesis out;
  out.target = target;
  ToleranceSettings sampled = reference;
  double lastSample = 0.0, loSample = 0.0;
  if (options.samples > 0) sampled.samples = options.samples;
  // The statistic at λ; the samples are the same points for every λ, scaled.
  const auto at = [&](double scale) {
    ObjectiveSettings s = settings;
    s.tolerances = scaledTolerances(sampled, scale);
    const RobustObjective objective(s, system, tables, options.threads);
    const RobustEvaluation e = objective.evaluate(design);
    ++out.evaluations;
    if (!e.ok()) throw NumericalFailure("tolerance synthesis at " + std::to_string(scale) + " × the band: " + e.failure);
    lastSample = e.value;
    return scale == 0.0 || e.sampleValues.size() < 2
               ? e.nominal
               : statisticUpperBound(sampled.statistic, e.sampleValues);
  };
  out.nominal = at(0.0);
  loSample = out.nominal;
  out.feasible = out.nominal <= target;
  if (!out.feasible) {
    out.band = scaledTolerances(sampled, 0.0);
    out.statistic = out.nominal;
    return out;
  }
  // Bracket: lo meets the target, hi does not.
  double lo = 0.0, loValue = out.nominal;
  double hi = 1.0, hiValue = at(hi);
  while (hiValue <= target) {
    lo = hi;
    loValue = hiValue;
    loSample = lastSample;
    if (hi >= options.maxScale) {
      out.unbounded = true;
      out.scale = lo;
      out.band = scaledTolerances(sampled, lo);
      out.statistic = loValue;
      out.sampleStatistic = loSample;
      return out;
    }
    hi = std::min(2.0 * hi, options.maxScale);
    hiValue = at(hi);
  }
  while (hi - lo > options.relativePrecision * std::max(lo, 1e-3 * hi)) {
    const double mid = 0.5 * (lo + hi);
    const double v = at(mid);
    if (v <= target) {
      lo = mid;
      loValue = v;
      loSample = lastSample;
    } else {
      hi = mid;
      hiValue = v;
    }
  }
  out.scale = lo;
  out.band = scaledTolerances(sampled, lo);
  out.statistic = loValue;
  out.sampleStatistic = loSample;
  out.widerScale = hi;
  out.wider = hiValue;
  return out;
}

ReliefEnvelope reliefEnvelope(const Modification& design, const ToleranceSettings& band, const MeshGeometry& geometry,
                              int gearIndex, const std::vector<double>& rolls) {
  const auto g = static_cast<std::size_t>(gearIndex);
  const GearTolerance& t = band.gear.at(g);
  ReliefEnvelope e;
  e.roll = rolls;
  for (const double r : rolls) e.nominal.push_back(flankDeviation(design, gearIndex, r));
  e.lower = e.nominal;
  e.upper = e.nominal;
  for (const double a : {-1.0, 1.0}) {
    for (const double s : {-1.0, 1.0}) {
      for (const double f : {-1.0, 1.0}) {
        ReliefDeviation d;
        d.amount[g] = a * t.amount;
        d.startRoll[g] = s * t.startRoll;
        d.slope[g] = f * t.slope;
        const Modification made = asMade(design, d, geometry);
        for (std::size_t i = 0; i < rolls.size(); ++i) {
          const double v = flankDeviation(made, gearIndex, rolls[i]);
          e.lower[i] = std::min(e.lower[i], v);
          e.upper[i] = std::max(e.upper[i], v);
        }
      }
    }
  }
  return e;
}

}  // namespace gearopt::optim
