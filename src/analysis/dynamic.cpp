#include "src/analysis/dynamic.hpp"

#include <cmath>

#include "models/errors.hpp"
#include "models/geometry.hpp"
#include "src/analysis/checks.hpp"
#include "src/analysis/static.hpp"
#include "src/io/numbers.hpp"
#include "src/io/speed_range.hpp"
#include "src/io/system_builder.hpp"
#include "src/io/units.hpp"
#include "src/parallel/batch.hpp"
#include "src/parallel/distributed.hpp"
#include "src/study/fitted_spread.hpp"

namespace gearopt::analysis {

namespace {

namespace fs = std::filesystem;

std::string rpmText(double rpm) { return io::formatNumber(rpm) + " rpm"; }

// "6000 rpm and 700 lb·in": the operating point of a run, torque (N·m) in the model's units.
std::string pointText(const std::string& speeds, double torque, UnitSystem units) {
  return speeds + " and " + io::formatNumber(torque / io::siFactor(io::Quantity::Torque, units)) + " " +
         std::string(io::unitLabel(io::Quantity::Torque, units));
}

// `NAME VALUE: FIELD = FIELD_VALUE: what (expected …)`, the form of --set errors.
[[noreturn]] void badArgument(const std::string& name, double value, const std::string& fieldName, double fieldValue,
                              const std::string& what, const std::string& expected) {
  throw InputError(name + " " + io::formatNumber(value) + ": " +
                   io::problemText(fieldName, io::formatNumber(fieldValue), what, expected));
}

[[noreturn]] void badSpeed(const std::string& name, double value, const std::string& what, const std::string& expected) {
  badArgument(name, value, fieldOf(name), value, what, expected);
}

// Everything the dynamic solution needs at the run's torque, with the static solutions checked:
// a static failure is a numerical failure too.
DynamicWorkspace checkedWorkspace(const io::LoadedModel& model, double torque) {
  const GearSystem& system = model.system;
  DynamicWorkspace workspace = io::withModelErrors(model.tree, [&] { return buildDynamicWorkspace(system, torque); });
  for (const StaticResult* s : {&workspace.modified, &workspace.unmodified}) {
    if (const auto problem = staticResultProblem(*s)) {
      throw NumericalFailure(*problem + " " + torqueText(torque, system.units) +
                             (s == &workspace.unmodified ? " (unmodified flanks, for back contact)" : ""));
    }
  }
  return workspace;
}

// The torque of the run: the request's, checked as static checks its own (positive, and a tooth
// deflection a real pair could carry: a unit slip such as N·m entered as N·mm is an input error,
// exit 2, before the costly solution), or the model's (checked when the model was read).
double runTorque(const io::LoadedModel& model, const std::optional<double>& torque, const ArgumentNames& names) {
  if (!torque) return model.system.torque;
  const double si = torqueArgument(names.torque, *torque, model.system.units);
  if (!model.system.allowImplausible) {
    const MeshTables tables =
        io::withModelErrors(model.tree, [&] { return buildMeshTables(model.system, buildGeometry(model.system)); });
    checkTorqueArgument(names.torque, *torque, si, model, tables);
  }
  return si;
}

}  // namespace

DynamicRun runDynamic(const io::LoadedModel& model, const DynamicRequest& request) {
  const GearSystem& system = model.system;
  const ArgumentNames& names = request.names;
  if (request.rpm) positiveArgument(names.rpm, fieldOf(names.rpm), *request.rpm, "rpm");
  DynamicRun c;
  c.torque = runTorque(model, request.torque, names);
  DynamicWorkspace workspace = checkedWorkspace(model, c.torque);
  const double speed = request.rpm.value_or(system.rpmStart);
  c.result = io::withModelErrors(model.tree, [&] { return solveDynamic(workspace.drive, workspace.mesh, speed); });
  const std::string where = "the dynamic solution at " + pointText(rpmText(speed), c.torque, system.units) + ": ";
  if (const auto problem = dynamicResultProblem(c.result)) throw NumericalFailure(where + *problem);
  if (request.strict && !c.result.settled && !c.result.undamped) {
    throw NumericalFailure(where + unsettledText(c.result) + " (" + names.strict + ")");
  }
  c.drive = std::move(workspace.drive);
  c.tables = std::move(workspace.tables);
  return c;
}

Outputs dynamicOutputs(const io::LoadedModel& model, const fs::path& modelFile, const DynamicRun& run,
                       const DynamicRequest& request, const report::PlotSelection& plots,
                       const Destination& destination) {
  const report::DynamicReport report{modelFile.filename().string(), model.system, run.torque, run.result, run.drive};
  const fs::path folder = modelFolder(modelFile, "dynamic", destination);
  Outputs out;
  out.document = report::dynamicJson(report);
  out.document["run"] = modelRunJson(modelFile, folder, destination, request.threads);
  out.files = report::dynamicCsvFiles(report, folder);
  for (auto& chart : report::dynamicChartFiles(report, run.tables, plots, folder)) out.files.push_back(std::move(chart));
  out.summary = report::dynamicSummary(report);
  return out;
}

SweepRun runSweep(const io::LoadedModel& model, const SweepRequest& request, const ProgressFn& progress,
                  StopFlag stop) {
  const GearSystem& system = model.system;
  const ArgumentNames& names = request.names;
  if (request.samples) checkSamples(*request.samples, system, names.samples);
  if (request.from) positiveArgument(names.from, fieldOf(names.from), *request.from, "rpm");
  if (request.to) positiveArgument(names.to, fieldOf(names.to), *request.to, "rpm");
  // Each end defaults to the model's; the model's own range was checked when it was read.
  const double from = request.from.value_or(system.rpmStart);
  const double to = request.to.value_or(system.rpmEnd);
  const double step = request.step.value_or(system.rpmStep);
  if (to < from) {
    if (request.to) badSpeed(names.to, to, "below the start speed", "a number ≥ " + rpmText(from));
    badSpeed(names.from, from, "above the model's end speed operating.rpm_end = " + rpmText(to),
             "a number ≤ " + rpmText(to) + ", or give " + names.to);
  }
  if (to > from && !(std::isfinite(step) && step > 0.0)) {
    if (request.step) badSpeed(names.step, step, "not positive while the end speed is above the start", "a number > 0 rpm");
    // The model's own step: it may be anything when the model holds one speed.
    badArgument(request.to ? names.to : names.from, request.to ? to : from, "step", step,
                "the model's operating.rpm_step is not positive and " + rpmText(from) + " to " + rpmText(to) +
                    " needs one",
                names.step + " S with S > 0 rpm");
  }
  if (io::speedCount(from, to, step) > io::kMaxSpeeds) {
    badArgument(request.step ? names.step : names.from, request.step ? step : from, "step", step,
                "gives more than " + io::formatNumber(io::kMaxSpeeds) + " speeds from " + rpmText(from) + " to " +
                    rpmText(to),
                "a step ≥ " + io::formatNumber((to - from) / io::kMaxSpeeds) + " rpm");
  }
  SweepRun c;
  c.rpms = io::speedRange(from, to, step);
  c.torque = runTorque(model, request.torque, names);
  DynamicWorkspace workspace = checkedWorkspace(model, c.torque);
  const DriveTrain& drive = workspace.drive;
  const DynamicMesh& mesh = workspace.mesh;
  // Refinement adds speeds around resonance speeds between the survey's speeds and around sharp
  // peaks (docs/sweep.md "Refinement").
  const parallel::Ranks ranks = parallel::ranks();
  const auto speeds = [&](int done, int total) {
    if (progress) {
      progress({"sweep", done, total, ranks.size > 1 ? "chunks of rank 0" : "speeds", "", done == total});
    }
  };
  c.results = io::withModelErrors(model.tree, [&] {
    // Under MPI the chunks across the ranks (docs/map.md "MPI"), the same results.
    if (ranks.size > 1) return parallel::distributedSweep(drive, mesh, c.rpms, request.refine, request.threads, speeds, stop);
    return request.refine ? refinedSweep(drive, mesh, c.rpms, request.threads, speeds, stop)
                          : sweepDynamic(drive, mesh, c.rpms, {}, request.threads, speeds, stop);
  });
  c.interrupted = parallel::anyRankStopped(stop != nullptr && stop->load());
  std::string failedSpeeds, firstProblem, unsettled;
  for (const auto& r : c.results) {
    if (const auto problem = dynamicResultProblem(r)) {
      failedSpeeds += (failedSpeeds.empty() ? "" : ", ") + io::formatNumber(r.rpm);
      if (firstProblem.empty()) firstProblem = "at " + rpmText(r.rpm) + ": " + *problem;
    } else if (!r.settled && !r.undamped) {
      unsettled += (unsettled.empty() ? "" : ", ") + io::formatNumber(r.rpm) + " (" +
                   responseName(r.response, r.orbitPeriods) + ")";
    }
  }
  if (!failedSpeeds.empty()) {
    throw NumericalFailure("the dynamic solution failed at " + pointText(failedSpeeds + " rpm", c.torque, system.units) +
                           "; first, " + firstProblem);
  }
  c.harmonics = significantHarmonics(amplitudeSpectrum(workspace.modified.ste));
  {
    std::vector<double> rpm, value;
    std::vector<bool> loss;
    for (const DynamicResult& r : c.results) {
      rpm.push_back(r.rpm);
      value.push_back(r.dynamicFactor);
      loss.push_back(r.contactLoss);
    }
    c.peaks = attributePeaks(rpm, value, system.pinion.teeth, workspace.drive.modes, c.harmonics, loss);
  }
  if (request.strict && !unsettled.empty()) {
    throw NumericalFailure("the dynamic solution found no orbit of up to " + std::to_string(kMaxOrbitPeriods) +
                           " mesh periods at " + pointText(unsettled + " rpm", c.torque, system.units) + " (" +
                           names.strict + "; without it they are reported with their window statistics)");
  }
  c.drive = std::move(workspace.drive);
  c.naturalFrequencies = c.drive.naturalFrequencies;
  c.resonanceSpeeds = resonanceSpeeds(workspace.tables.geometry, c.naturalFrequencies);
  c.tables = std::move(workspace.tables);
  c.modification = std::move(workspace.modification);
  return c;
}

optim::RobustEvaluation sweepSpread(const io::LoadedModel& model, const SweepRun& run, int samples,
                                    const std::string& name, unsigned threads) {
  return sampledSpread(model, samples, name, [&] {
    return study::fittedDynamicFactorSpread(model.system, run.tables, run.modification, run.torque, run.rpms,
                                            samples, threads);
  });
}

Outputs sweepOutputs(const io::LoadedModel& model, const fs::path& modelFile, const SweepRun& run,
                     const SweepRequest& request, const report::PlotSelection& plots, const Destination& destination) {
  Outputs out;
  out.interrupted = run.interrupted;
  if (run.interrupted && run.results.empty()) {
    out.message = "interrupted before any speed was completed; nothing written\n";
    return out;
  }
  const GearSystem& system = model.system;
  const report::SweepReport report{modelFile.filename().string(), system,         run.torque, run.results,
                                   run.drive,                     request.factor, &run.harmonics, &run.peaks};
  const fs::path folder = modelFolder(modelFile, "sweep", destination);
  out.document = report::sweepJson(report);
  out.document["interrupted"] = run.interrupted;
  out.document["run"] = modelRunJson(modelFile, folder, destination, request.threads);
  out.document["run"]["ranks"] = parallel::ranks().size;  // MPI ranks the speeds went across
  out.summary = report::sweepSummary(report);
  if (request.samples && !run.interrupted) {
    // The spread over the asked speeds (not the refinement's), every speed valued as the
    // objectives value it (an unsettled one by its window statistics).
    const optim::RobustEvaluation spread = sweepSpread(model, run, *request.samples, request.names.samples,
                                                       request.threads);
    out.document["samples"] = study::dynamicSpreadJson(spread, run.rpms);
    out.summary += study::dynamicSpreadText(spread, run.rpms);
  }
  if (run.interrupted) {
    out.summary += "\nINTERRUPTED: " + std::to_string(run.results.size()) + " speeds completed of " +
                   std::to_string(run.rpms.size()) + " (and those added by refinement); the files hold those.\n";
  }
  out.files = report::sweepCsvFiles(report, folder);
  for (auto& chart : report::sweepChartFiles(report, plots, folder)) out.files.push_back(std::move(chart));
  return out;
}

}  // namespace gearopt::analysis
