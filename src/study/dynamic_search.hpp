// The search for the dynamic optimum of `gearopt report` (and its benchmark): minimise a dynamic
// objective over a speed band (by default the max dynamic load factor, max tooth load / W, one
// scale for every design), from a given start (the better of the static optimum and the
// unmodified gears), with the same design variables, shapes, bounds and constraints.
#pragma once

#include <array>
#include <atomic>
#include <vector>

#include "optim/dynamic_objective.hpp"
#include "optim/objective.hpp"
#include "optim/relief_problem.hpp"
#include "optim/relief_search.hpp"
#include "optim/search.hpp"

namespace gearopt::study {

// The dynamic search looks for an orbit within 2000 mesh periods per speed (or the model's
// max_periods if lower); a candidate with a speed that finds none is valued by that speed's
// window statistics, like any unsettled speed. Reported designs are evaluated again with the
// model's own setting.
inline constexpr optim::DynamicObjectiveOptions kDynamicSearchOptions{2000, true};

struct DynamicSearchResult {
  optim::SearchSummary summary;
  int unsettled = 0;              // candidates with a speed of the band that reached no orbit
  std::array<ReliefShape, 2> shapes{};
};

// Searches `kind` (a dynamic objective) from `start` (a design of the shapes `start.shapes`, its
// scaled point in start.summary.x) with `options`; `settings` gives the variables, bounds and
// constraints.
DynamicSearchResult searchDynamicOptimum(const GearSystem& system, const MeshGeometry& geometry,
                                         const MeshTables& tables, double torque, const std::vector<double>& speeds,
                                         const optim::ReliefStudySettings& settings, const Modification& fixed,
                                         const optim::ShapeRun& start, const optim::SearchOptions& options,
                                         const optim::ProgressFn& progress = {}, const optim::Runners& runners = {},
                                         optim::ObjectiveKind kind = optim::kDefaultDynamicObjective);

// The tie-break on the plateau of the dynamic objective `kind` (docs/optimise.md,
// dynamic-load-rms): from the dynamic optimum `x` (scaled, of `problem`), minimise
// dynamic-load-rms over the band subject to the objective staying at most `bound` (the optimum's
// own `factor` plus kTieBreakSlack of it, or less); COBYLA (it takes the constraint natively) with
// `budget` evaluations. Each evaluation solves the band once and reads both values from the same
// steady states. `factor` below is the objective's value.
struct TieBreakResult {
  optim::SearchSummary summary;  // value: dynamic-load-rms; feasible: within the slack
  double startRms = 0.0;         // dynamic-load-rms at `x`
  double factor = 0.0;           // the max dynamic factor at summary.x
  bool improved = false;         // feasible and below startRms
};
inline constexpr double kTieBreakSlack = 1e-3;
TieBreakResult tieBreakDynamicOptimum(const GearSystem& system, const MeshTables& tables, double torque,
                                      const std::vector<double>& speeds, const optim::ReliefProblem& problem,
                                      const std::vector<double>& x, double factor, double bound, int budget,
                                      const std::atomic<bool>* stop = nullptr, const optim::Runners& runners = {},
                                      optim::ObjectiveKind kind = optim::kDefaultDynamicObjective);

// How flat the objectives are around a design: the dynamic objective `kind` over the band and
// dynamic-load-rms at x ± `step` along each scaled variable (clamped to the box); `factor` is the
// objective's value.
struct PlateauFlatness {
  double step = 0.02;              // of each variable's range
  double factor = 0.0;             // at x
  double factorMin = 0.0, factorMax = 0.0;  // over the neighbours
  double rms = 0.0;
  double rmsMin = 0.0, rmsMax = 0.0;
  int neighbours = 0;
};
PlateauFlatness plateauAround(const GearSystem& system, const MeshTables& tables, double torque,
                              const std::vector<double>& speeds, const optim::ReliefProblem& problem,
                              const std::vector<double>& x, double step = 0.02, const optim::Runners& runners = {},
                              optim::ObjectiveKind kind = optim::kDefaultDynamicObjective);

}  // namespace gearopt::study
