// `dynamic` (the steady state at one speed) and `sweep` (a speed survey, refined around
// resonances and sharp peaks; threads, and MPI ranks under mpirun), with the checks of their
// arguments, what counts as a failure, and --strict.
#pragma once

#include <optional>
#include <vector>

#include "optim/robust_objective.hpp"
#include "src/analysis/analysis.hpp"
#include "src/analysis/arguments.hpp"
#include "src/analysis/results.hpp"
#include "src/io/model_loader.hpp"
#include "src/report/dynamic_report.hpp"
#include "src/report/plots.hpp"

namespace gearopt::analysis {

struct DynamicRequest {
  std::optional<double> rpm;     // pinion speed; default operating.rpm_start
  std::optional<double> torque;  // model units; default operating.torque
  bool strict = false;           // a speed with no orbit is a numerical failure
  unsigned threads = 0;          // reported only: one speed is solved on one thread
  ArgumentNames names;
};

// InputError for bad arguments; NumericalFailure for a static solution that failed, a non-finite
// result, or (strict) a speed with no orbit.
DynamicRun runDynamic(const io::LoadedModel& model, const DynamicRequest& request);

Outputs dynamicOutputs(const io::LoadedModel& model, const std::filesystem::path& modelFile, const DynamicRun& run,
                       const DynamicRequest& request, const report::PlotSelection& plots,
                       const Destination& destination);

struct SweepRequest {
  std::optional<double> from, to, step;  // rpm; defaults operating.rpm_start, rpm_end, rpm_step
  std::optional<double> torque;          // model units; default operating.torque
  bool strict = false;                   // any speed with no orbit is a numerical failure
  bool refine = true;                    // add speeds around resonances and sharp peaks (refinedSweep)
  std::optional<int> samples;            // the dynamic factor's spread over a fitted covariance's samples
  report::SurveyFactor factor = report::SurveyFactor::Manual;  // which dynamic factor the chart shows
  unsigned threads = 0;                  // per process; 0 = all CPUs
  ArgumentNames names;
};

// A speed survey on request.threads, and across the MPI ranks of a launcher (every rank gets the
// results). `progress` after each speed (each chunk of rank 0 under MPI); `stop` ends it with the
// completed speeds. InputError for a bad range (io/speed_range's rule, at most io::kMaxSpeeds
// speeds); NumericalFailure naming every speed whose result is not finite, or (strict) every speed
// with no orbit. Speeds with no orbit are otherwise results, flagged (settled, response).
SweepRun runSweep(const io::LoadedModel& model, const SweepRequest& request, const ProgressFn& progress = {},
                  StopFlag stop = nullptr);

// The dynamic factor at each asked speed over `samples` draws of the model's fitted covariance
// (checked as checkSamples), an unsettled speed valued by its window statistics.
optim::RobustEvaluation sweepSpread(const io::LoadedModel& model, const SweepRun& run, int samples,
                                    const std::string& name, unsigned threads = 0);

// With "interrupted" and, of a sweep that ran to its end, "samples"; a sweep stopped before its
// first speed has nothing to report (null document, a message).
Outputs sweepOutputs(const io::LoadedModel& model, const std::filesystem::path& modelFile, const SweepRun& run,
                     const SweepRequest& request, const report::PlotSelection& plots, const Destination& destination);

}  // namespace gearopt::analysis
