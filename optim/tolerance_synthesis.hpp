// Tolerance synthesis: the widest ± band on the relief as made — amount and start roll angle —
// inside which a design still meets a target on its robust statistic (the study's objective over
// its duty cycle, its statistic over the tolerance samples: RobustObjective). The band keeps the
// proportions of a reference band (the study's `tolerances`) and is scaled by one factor λ: the
// largest λ whose statistic is at most the target, found by bracketing (doubling) and bisection
// on λ. The samples scale with λ (common random numbers), so the statistic is one smooth function
// of λ. The profile slope tolerance f_Hα is held as the study gives it (a quality grade of its
// own, not part of the relief drawn).
//
// A band is a promise about parts not yet made, so it is judged by an upper confidence bound of
// its statistic over the samples, not by the sample value itself (which at the band's limit a
// fresh batch of parts exceeds half the time): one-sided, z = kSynthesisConfidence standard
// errors: mean + z s/√N; mean + 2s + z s √(1/N + 2/(N − 1)); the p95 read z √(N·0.95·0.05)
// places further up the ordered samples (the distribution-free bound of a quantile); worst as it
// is (no bound: a larger batch can only raise it).
//
// The relief envelope of a band is what a profile-tolerance (K-) chart draws: at each roll angle
// the least and the most material removed by any relief inside the band.
#pragma once

#include <array>
#include <vector>

#include "models/gear_system.hpp"
#include "models/modification.hpp"
#include "models/static_analysis.hpp"
#include "optim/objective.hpp"
#include "optim/tolerance.hpp"

namespace gearopt::optim {

inline constexpr double kSynthesisConfidence = 1.645;  // one-sided 95 %

// The upper confidence bound above of `statistic` over `values` (at least 2).
double statisticUpperBound(Statistic statistic, const std::vector<double>& values, double z = kSynthesisConfidence);

struct ToleranceSynthesisOptions {
  // Sobol samples the synthesis evaluates (0 = the study's own): more than a study's search needs,
  // because the band is a promise about parts not yet made — the statistic of a few dozen
  // samples scatters by a few percent around that of the population, which is the margin a band
  // near its limit has. The band's statistic on fresh samples (the points after these) is what
  // the tests check.
  int samples = 256;
  double relativePrecision = 0.01;  // λ to this share of itself
  double maxScale = 64.0;           // λ beyond this counts as unbounded
  unsigned threads = 0;             // of the robust objective; 0 = all
};

struct ToleranceSynthesis {
  double target = 0.0;        // the statistic's limit, SI
  double nominal = 0.0;       // the design as drawn (no tolerance)
  bool feasible = false;      // the design as drawn meets the target
  bool unbounded = false;     // still under the target at maxScale × the reference band
  double scale = 0.0;         // λ: the band is the reference band × λ
  ToleranceSettings band;     // the reference settings with amount and start scaled by λ (and the samples used)
  double statistic = 0.0;     // the statistic's upper confidence bound at the band (≤ target)
  double sampleStatistic = 0.0;  // the plain statistic of the samples there
  double wider = 0.0;         // the bound at the band's first λ found above the target
  double widerScale = 0.0;    // that λ (at most (1 + relativePrecision) λ when bracketed)
  int evaluations = 0;        // robust evaluations (each: samples × cases)
};

// The reference band `settings.tolerances` (active, with some amount or start tolerance) scaled
// so that the robust statistic of `design` is at most `target`. Throws NumericalFailure when an
// evaluation fails, std::invalid_argument for a reference band without amount or start limits.
ToleranceSynthesis synthesiseTolerances(const ObjectiveSettings& settings, const GearSystem& system,
                                        const MeshTables& tables, const Modification& design, double target,
                                        const ToleranceSynthesisOptions& options = {});

// The reference band scaled by λ (amounts and starts; slope and everything else unchanged).
ToleranceSettings scaledTolerances(const ToleranceSettings& reference, double scale);

// One gear's relief envelope at `rolls` (its own roll angles, rad): the least and the most
// deviation (m) of `design` as made at every corner of the band (amount ± t_a, start ± t_s,
// slope ± t_f, in every combination; asMade's clamps applied).
struct ReliefEnvelope {
  std::vector<double> roll;     // rad
  std::vector<double> nominal;  // m, as drawn
  std::vector<double> lower;    // m, least removed
  std::vector<double> upper;    // m, most removed
};
ReliefEnvelope reliefEnvelope(const Modification& design, const ToleranceSettings& band, const MeshGeometry& geometry,
                              int gearIndex, const std::vector<double>& rolls);

}  // namespace gearopt::optim
