// The dynamic objectives (MODEL.md §7): the worst dynamic factor, dynamic load factor, dynamic
// tooth load, dynamic fillet stress or RMS dynamic transmission error over a band of pinion
// speeds, at one torque.
// Everything that does not depend on the modification (mesh tables, the unmodified static
// solution that gives the coast mesh) is built once; each evaluation solves the static load
// sharing of the proposed relief, then the steady state at every speed of the band in parallel,
// each speed warm-started from the previous evaluation's orbit at the same speed.
#pragma once

#include <vector>

#include "models/dynamic_analysis.hpp"
#include "optim/objective.hpp"
#include "optim/runners.hpp"

namespace gearopt::optim {

struct DynamicObjectiveOptions {
  // At most this many mesh periods per speed to find an orbit (the model's max_periods if lower;
  // 0 = the model's). A speed with no orbit within it is valued by its window statistics like
  // any other unsettled speed.
  int maxPeriods = 0;
  // Start each speed from the previous evaluation's orbit at that speed (its state, load torque
  // and the Jacobian of its period map). The previous evaluation is the same whichever thread
  // ran it, so results do not depend on the thread count.
  bool warmStart = true;
};

class DynamicObjective final : public Objective {
 public:
  // `kind` is DynamicFactor, DynamicLoadFactor, DynamicLoad, DteRms, DynamicLoadRms or
  // DynamicFilletStress; `speeds` in rpm (one or a band), `torque` N·m. `system` and `tables` must
  // outlive the objective. The band's speeds run on runners.dynamicBatch, else on runners.threads
  // (0: all CPUs).
  DynamicObjective(ObjectiveKind kind, const GearSystem& system, const MeshTables& tables, double torque,
                   std::vector<double> speeds, Runners runners = {}, DynamicObjectiveOptions options = {});
  // Speeds with no orbit are valued by the documented window statistic (the window's maximum, as
  // DynamicResult reports it); a non-finite result is a NumericalFailure.
  double operator()(const Modification& mod) override;
  Capabilities capabilities() const override { return {.batch = true, .acrossRanks = true}; }

  // The band's results of the last evaluation, in the order of the speeds.
  const std::vector<DynamicResult>& lastResults() const { return last_; }
  // Evaluations so far with at least one speed that reached no orbit.
  int unsettled() const { return unsettled_; }
  // Forget the warm starts (the next evaluation starts every speed from its static state).
  void forgetWarmStarts();

 private:
  ObjectiveKind kind_;
  const GearSystem& system_;
  const MeshTables& tables_;
  double torque_;
  std::vector<double> speeds_;
  Runners runners_;
  DynamicObjectiveOptions options_;
  StaticResult unmodified_;
  std::vector<DynamicResult> last_;
  std::vector<WarmStart> warm_;
  int unsettled_ = 0;
};

// The value an objective of `kind` takes at one speed; `transmittedLoad` W = T/R_b1 (N) scales
// dynamic-load-rms: √(mean over the cycle of ((F_dyn − F_static)/W)²), F the total drive-side
// tooth load at each mesh position.
double dynamicValue(ObjectiveKind kind, const DynamicResult& result, double transmittedLoad);

// The value an objective of `kind` takes over a band's results: the worst speed.
double dynamicObjectiveValue(ObjectiveKind kind, const std::vector<DynamicResult>& band, double transmittedLoad);

}  // namespace gearopt::optim
