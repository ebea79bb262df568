#include "src/analysis/comparison.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>

#include "models/dynamic_analysis.hpp"
#include "models/errors.hpp"
#include "optim/dynamic_objective.hpp"
#include "optim/objective.hpp"
#include "optim/relief_search.hpp"
#include "optim/robust_objective.hpp"
#include "src/analysis/arguments.hpp"
#include "src/analysis/assessment.hpp"
#include "src/analysis/checks.hpp"
#include "src/analysis/optimise.hpp"
#include "src/explorer/explore.hpp"
#include "src/io/display_units.hpp"
#include "src/io/numbers.hpp"
#include "src/io/plausibility.hpp"
#include "src/io/schema.hpp"
#include "src/io/system_builder.hpp"
#include "src/io/text.hpp"
#include "src/io/yaml_writer.hpp"
#include "src/parallel/batch.hpp"
#include "src/parallel/distributed.hpp"
#include "src/report/build_info.hpp"
#include "src/report/comparison_charts.hpp"
#include "src/study/dynamic_search.hpp"
#include "src/study/pareto_study.hpp"
#include "src/study/robust_designs.hpp"

namespace gearopt::analysis {

namespace {

namespace fs = std::filesystem;

// Each gear's relief as the table shows it: the designed relief (none when its amount is 0), or a
// fixed gear's own tip relief.
std::array<std::optional<optim::GearRelief>, 2> reliefOf(const std::array<std::optional<optim::GearRelief>, 2>& design,
                                                         const Modification& mod) {
  std::array<std::optional<optim::GearRelief>, 2> relief = design;
  for (std::size_t g = 0; g < 2; ++g) {
    if (relief[g] && relief[g]->amount == 0.0) relief[g].reset();
    if (relief[g]) continue;
    const TipRelief* tip = tipReliefOf(mod.gear[g]);
    const auto* both = std::get_if<ProfileRelief>(&mod.gear[g]);
    if (tip && (tip->amount > 0.0 || (both && both->root.amount > 0.0))) {
      relief[g] = optim::GearRelief{tip->startRoll, tip->amount, tip->shape, std::nullopt, std::nullopt};
      if (both) relief[g]->root = optim::RootReliefDesign{both->root.startRoll, both->root.amount};
    }
  }
  return relief;
}

std::vector<std::string> terminations(const optim::SearchSummary& summary) {
  std::vector<std::string> t;
  for (const auto& st : summary.stages) t.push_back(std::string(optim::algorithmName(st.algorithm)) + ": " + st.termination);
  return t;
}

}  // namespace

ComparisonResult compareDesigns(ComparisonRequest request, const ProgressFn& progress, StopFlag stop) {
  ComparisonResult result;
  // A sliced model (a bevel pair on its Tredgold slices, a face of thin slices): its own stages,
  // never a one-mesh comparison of one slice.
  if (optim::isSliced(request.study.model.system)) {
    result.threads = request.threads;
    result.sliced = std::make_shared<const SlicedComparison>(
        compareSlicedDesigns(std::move(request.study), request.threads, progress, stop));
    return result;
  }
  result.study = std::make_unique<study::Study>(std::move(request.study));
  result.threads = request.threads;
  study::Study& s = *result.study;
  // Under several MPI ranks the dynamic and robust objectives' batches and the speed surveys go
  // across the ranks, so every rank runs the same stages: the searches of those objectives stop
  // with the collective stop, the static search (on each rank alone) with the rank's own, and
  // between stages the ranks agree whether any was stopped.
  parallel::DistributedObjectives distributed(stop);
  const optim::Runners runners = distributed.runners(request.threads);
  const auto stopRequested = [&distributed] { return distributed.anyStopped(); };
  s.relief.search.stop = stop;
  s.report.dynamicSearch.stop = distributed.stop();
  s.report.robustSearch.stop = distributed.stop();
  const GearSystem& system = s.model.system;
  const double torque = s.relief.designTorque;
  StudyMeshes meshes = studyMeshes(s);
  result.geometry = std::move(meshes.geometry);
  result.tables = std::move(meshes.tables);
  const MeshGeometry& geometry = result.geometry;
  const MeshTables& tables = result.tables;
  const Modification fixed = std::move(meshes.fixed);
  s.relief.bounds = study::resolveBounds(s, tables);
  const io::UnitSet su = io::summaryUnits(system.units);
  // Progress: a search's evaluations with its best value so far, a stage that begins.
  const auto searching = [&](const std::string& stage, std::function<std::string(double)> best) {
    return progress ? optim::ProgressFn([&progress, stage, best](int evaluations, double value) {
      progress({stage, evaluations, 0, "evaluations", best(value), false});
    })
                    : optim::ProgressFn{};
  };
  const auto milestone = [&](const std::string& stage, bool now = true) {
    if (progress) progress({stage, 0, 0, "", "", now});
  };
  // Stopped (SIGINT, SIGTERM, Ctrl-C in Python): a comparison of half-searched designs is no
  // report. The running stage stops at its next evaluation or speed; the result holds what the
  // searches completed (their best designs so far).
  const auto stopped = [&](const std::string& stage, const optim::ReliefStudyResult* statics,
                           const optim::SearchSummary* dynamics) {
    result.interrupted = true;
    result.stage = stage;
    if (statics && !statics->runs.empty()) {
      const optim::ShapeRun& best = statics->bestRun();
      result.staticSoFar = SearchSoFar{statics->evaluations, best.summary.value, reliefOf(best.design, best.modification)};
    }
    if (dynamics) result.dynamicSoFar = SearchSoFar{dynamics->evaluations, dynamics->value, {}};
    return std::move(result);
  };

  // 1. The static optimum: min PTP STE at the design torque, one search per shape combination.
  optim::StePtpObjective steObjective(tables, torque);
  const optim::ReliefStudyResult statics =
      optim::optimiseRelief(geometry, tables, steObjective, s.relief, fixed, searching("static search", [&](double best) {
        return "best PTP STE " + io::significant(su.length.fromSI(best), 5) + " " + std::string(su.length.label);
      }));
  if (statics.status == optim::SearchStatus::NumericalFailure) throw NumericalFailure(statics.failure);
  if (stopRequested()) return stopped("static search", &statics, nullptr);
  const optim::ShapeRun& staticBest = statics.bestRun();

  // 2. The dynamic optimum: min of the dynamic objective over the speed band (by default the max
  // dynamic load factor, max tooth load / W: one scale for every design), with the static
  // optimum's shapes, from the better of two starts — the static optimum and the unmodified
  // gears (the designed gears' amounts at 0) — evaluated first: the better stays the answer
  // unless the search beats it, so the dynamic optimum is never worse over the band than either
  // (a local first stage starts there, a global one searches the box and its polish starts
  // from its best). The reported designs are evaluated from cold starts (the static state at
  // every speed), so their values do not depend on the order they are evaluated in; the
  // search warm-starts.
  const optim::ObjectiveKind dynamicKind = s.report.dynamicObjective;
  const std::string dynamicName(optim::objectiveName(dynamicKind));
  const optim::DynamicObjectiveOptions cold{0, false};
  optim::DynamicObjective bandObjective(dynamicKind, system, tables, torque, s.speeds, runners, cold);
  const double staticBandValue = bandObjective(staticBest.modification);
  const optim::ReliefProblem staticProblem(geometry, s.relief.variables, staticBest.shapes, s.relief.bounds, fixed,
                                           s.relief.reliefs);
  // The unmodified start: every designed amount at 0, when the bounds reach 0 and the design
  // meets the constraints.
  optim::ShapeRun startRun = staticBest;
  double startValue = staticBandValue;
  bool unmodifiedStart = false;
  {
    std::vector<double> x0 = staticBest.summary.x;
    bool reachable = !x0.empty();
    for (int i = 0; i < staticProblem.dimension() && reachable; ++i) {
      if (!staticProblem.isAmount(i)) continue;
      reachable = staticProblem.physical(i, 0.0) == 0.0;
      x0[static_cast<std::size_t>(i)] = 0.0;
    }
    if (reachable) {
      Modification zero = staticProblem.workspace();
      staticProblem.apply(x0.data(), zero);
      const optim::StaticConstraints constraints(tables, torque, s.relief.constraints);
      std::vector<double> c(static_cast<std::size_t>(constraints.count()));
      if (!c.empty()) constraints.evaluate(zero, c.data());
      const bool feasible = std::all_of(c.begin(), c.end(), [](double v) { return v <= 0.0; });
      const double zeroValue = bandObjective(zero);
      if (feasible && (zeroValue < staticBandValue || !staticBest.summary.feasible)) {
        unmodifiedStart = true;
        startValue = zeroValue;
        startRun.summary.x = x0;
        startRun.summary.value = zeroValue;
        startRun.summary.feasible = true;
        startRun.modification = zero;
        startRun.design = staticProblem.design(x0.data());
      }
    }
  }
  const study::DynamicSearchResult dynamicRun = study::searchDynamicOptimum(
      system, geometry, tables, torque, s.speeds, s.relief, fixed, startRun, s.report.dynamicSearch,
      searching("dynamic search", [&](double best) { return "best " + dynamicName + " " + io::significant(best, 5); }),
      runners, dynamicKind);
  const optim::SearchSummary& dynamics = dynamicRun.summary;
  if (dynamics.status == optim::SearchStatus::NumericalFailure) throw NumericalFailure(dynamics.failure);
  if (stopRequested()) return stopped("dynamic search", &statics, &dynamics);
  const bool startFeasible = startRun.summary.feasible;
  // Better than the start beyond the steady-state tolerance (the search's values come from
  // warm starts, the start's from a cold one): a gain of rounding is no gain.
  const bool improved =
      dynamics.feasible == startFeasible ? dynamics.value < startValue * (1.0 - 1e-6) : dynamics.feasible;
  Modification dynamicMod = startRun.modification;
  std::array<std::optional<optim::GearRelief>, 2> dynamicDesign = startRun.design;
  std::vector<double> dynamicX = improved ? dynamics.x : startRun.summary.x;
  const double dynamicFactor = improved ? dynamics.value : startValue;
  // 2b. The tie-break on the plateau: dynamic-load-rms, the max dynamic factor held within
  // kTieBreakSlack of the optimum's (and never above the static optimum's), then how flat the
  // plateau is around the design reported.
  report::PlateauRecord plateau;
  const study::TieBreakResult tie = study::tieBreakDynamicOptimum(
      system, tables, torque, s.speeds, staticProblem, dynamicX, dynamicFactor,
      std::min(dynamicFactor * (1.0 + study::kTieBreakSlack), startValue),
      std::max(1, s.report.dynamicSearch.maxEvaluations / 2), distributed.stop(), runners, dynamicKind);
  if (tie.summary.status == optim::SearchStatus::NumericalFailure) throw NumericalFailure(tie.summary.failure);
  if (stopRequested()) return stopped("dynamic tie-break", &statics, &dynamics);
  plateau.ran = true;
  plateau.startRms = tie.startRms;
  plateau.rms = tie.improved ? tie.summary.value : tie.startRms;
  plateau.tieBreakImproved = tie.improved;
  plateau.evaluations = tie.summary.evaluations;
  if (tie.improved) dynamicX = tie.summary.x;
  // A designed amount below any manufacturable relief (io::kMinReliefAmount) is no relief: set
  // to 0 before the design is evaluated and written (a model holding it would be refused as a
  // unit slip); should that make it worse than its start, the start stays the answer.
  bool snapped = false, keptAfterSnap = false;
  if (improved || tie.improved) {
    std::vector<double> x = dynamicX;
    for (int i = 0; i < staticProblem.dimension(); ++i) {
      const double amount = staticProblem.physical(i, x[static_cast<std::size_t>(i)]);
      if (staticProblem.isAmount(i) && amount > 0.0 && amount < io::kMinReliefAmount &&
          staticProblem.physical(i, 0.0) == 0.0) {
        x[static_cast<std::size_t>(i)] = 0.0;
        snapped = true;
      }
    }
    if (snapped) {
      Modification m = staticProblem.workspace();
      staticProblem.apply(x.data(), m);
      if (bandObjective(m) < startValue) {
        dynamicX = x;
      } else {
        dynamicX = startRun.summary.x;
        keptAfterSnap = true;
      }
    }
    if (!keptAfterSnap) {
      dynamicMod = staticProblem.workspace();
      staticProblem.apply(dynamicX.data(), dynamicMod);
      dynamicDesign = staticProblem.design(dynamicX.data());
    }
  }
  milestone("plateau around the dynamic optimum");
  const study::PlateauFlatness flat =
      study::plateauAround(system, tables, torque, s.speeds, staticProblem, dynamicX, 0.02, runners, dynamicKind);
  if (stopRequested()) return stopped("plateau around the dynamic optimum", &statics, &dynamics);
  plateau.step = flat.step;
  plateau.factorMin = flat.factorMin;
  plateau.factorMax = flat.factorMax;
  plateau.rmsMin = flat.rmsMin;
  plateau.rmsMax = flat.rmsMax;
  plateau.neighbours = flat.neighbours;

  // 3. Every quantity of the table and the curves, for the three designs.
  milestone("evaluating the three designs");
  optim::DynamicObjective tableObjective(optim::ObjectiveKind::DynamicFactor, system, tables, torque,
                                         s.report.tableSpeeds, runners, cold);
  const StaticResult unmodifiedStatic = solveStatic(tables, Modification{}, torque);
  // Every speed delivers a result: one with no orbit is reported with its window statistics
  // and flagged (the table and the survey mark it). The same mesh and drive train as
  // DynamicObjective builds; the dynamic load chart is at the model's design speed.
  const auto evaluateDynamics = [&](report::DesignEvaluation& d) {
    const DynamicMesh mesh = buildDynamicMesh(tables, d.designStatic, unmodifiedStatic);
    const DriveTrain drive = buildDriveTrain(system, geometry, d.designStatic.meanMeshStiffness, torque);
    const auto surveyProgress = [&](int done, int total) {
      if (progress) {
        progress({d.title + " speed survey", done, total, distributed.active() ? "chunks of rank 0" : "speeds", "",
                  false});
      }
    };
    d.survey = distributed.active() ? parallel::distributedSweep(drive, mesh, s.report.surveySpeeds, false,
                                                                 request.threads, surveyProgress, stop)
                                    : sweepDynamic(drive, mesh, s.report.surveySpeeds, {}, request.threads,
                                                   surveyProgress, stop);
    if (stopRequested()) return;
    d.designSpeed = solveDynamic(drive, mesh, system.rpmStart);
    d.modes = drive.modes;
    if (const auto problemText = dynamicResultProblem(d.designSpeed)) {
      throw NumericalFailure(d.title + ": the dynamic solution at the design speed, " +
                             io::formatNumber(system.rpmStart) + " rpm: " + *problemText);
    }
  };
  StaticScratch scratch;
  const auto ptp = [&](const Modification& m, double t) {
    bool converged = true;
    const double v = staticTransmissionErrorPtp(tables, m, t, scratch, &converged);
    if (!converged || !std::isfinite(v)) {
      throw NumericalFailure("the static solution did not converge " + torqueText(t, system.units));
    }
    return v;
  };
  const auto evaluate = [&](const std::string& key, const std::string& title, const Modification& m,
                            const std::array<std::optional<optim::GearRelief>, 2>& design) {
    report::DesignEvaluation d;
    d.key = key;
    d.title = title;
    d.relief = reliefOf(design, m);
    d.modification = m;
    d.designStatic = solveStatic(tables, m, torque);
    if (const auto problemText = staticResultProblem(d.designStatic)) {
      throw NumericalFailure(title + ": " + *problemText + " " + torqueText(torque, system.units));
    }
    for (const double t : s.report.torqueBand) d.bandStePtp.push_back(ptp(m, t));
    for (const double t : s.report.harrisTorques) d.harrisStePtp.push_back(ptp(m, t));
    bandObjective(m);
    d.band = bandObjective.lastResults();
    tableObjective(m);
    d.tableSpeeds = tableObjective.lastResults();
    for (const auto* list : {&d.band, &d.tableSpeeds}) {
      for (const DynamicResult& r : *list) {
        if (const auto problemText = dynamicResultProblem(r)) {
          throw NumericalFailure(title + ": the dynamic solution at " + io::formatNumber(r.rpm) + " rpm: " +
                                 *problemText);
        }
      }
    }
    evaluateDynamics(d);
    for (const DynamicResult& r : d.survey) {
      if (const auto problemText = dynamicResultProblem(r)) {
        throw NumericalFailure(title + ": the dynamic solution at " + io::formatNumber(r.rpm) + " rpm: " +
                               *problemText);
      }
      d.surveySettled.push_back(r.settled);
    }
    d.naturalFrequencies = naturalFrequencies(system, geometry, d.designStatic.meanMeshStiffness);
    assessDesign(d, system, tables, unmodifiedStatic, torque, dynamicKind);
    return d;
  };
  const Modification none{};
  std::vector<report::DesignEvaluation> designs;
  const std::array<std::string, 3> stages{"unmodified gears' evaluation", "static optimum's evaluation",
                                          "dynamic optimum's evaluation"};
  for (std::size_t i = 0; i < 3; ++i) {
    designs.push_back(i == 0   ? evaluate("unmodified", "unmodified", none, {})
                      : i == 1 ? evaluate("static_optimum", "static optimum", staticBest.modification,
                                          staticBest.design)
                               : evaluate("dynamic_optimum", "dynamic optimum", dynamicMod, dynamicDesign));
    if (stopRequested()) return stopped(stages[i], &statics, &dynamics);
  }
  // The construction guarantees these up to the steady-state tolerance (the searches' values
  // come from warm starts, the reported ones from cold starts); a larger difference would be a
  // bug, not a result to publish.
  const double tolerance = 1e-6 * designs[1].maxBandObjective(dynamicKind);
  const double reported = tie.improved ? tie.factor : dynamicFactor;
  const double better = std::min(designs[1].maxBandObjective(dynamicKind), unmodifiedStart
                                                                               ? designs[0].maxBandObjective(dynamicKind)
                                                                               : designs[1].maxBandObjective(dynamicKind));
  if (designs[2].maxBandObjective(dynamicKind) > better + tolerance ||
      ((improved || tie.improved) && !snapped &&
       std::abs(designs[2].maxBandObjective(dynamicKind) - reported) > tolerance)) {
    throw std::logic_error("the dynamic optimum's band value differs from the search's, or is worse than its "
                           "start's");
  }

  // 4. With a duty cycle or tolerances: the robust optimum (the study's objective over the duty
  // cycle, its statistic over the tolerance samples), with the static optimum's shapes; then
  // every design on the same samples.
  std::optional<report::RobustComparison> robust;
  report::SearchRecord robustSearch;
  std::array<std::optional<optim::GearRelief>, 2> robustDesign;
  if (!s.objective.dutyCycle.empty() || s.objective.tolerances.active()) {
    const bool dynamicObjective = optim::isDynamic(s.objective.kind);
    // A dynamic objective with the dynamic search's orbit budget and warm starts.
    optim::RobustObjective robustObjective(s.objective, system, tables, runners, study::kDynamicSearchOptions);
    optim::ReliefStudySettings settings = s.relief;
    settings.shapes = {optim::ShapeChoice::Kind::Fixed, staticBest.shapes};
    settings.search = s.report.robustSearch;
    settings.search.stop = distributed.stop();
    const optim::ReliefStudyResult robustRun = optim::optimiseRelief(
        geometry, tables, robustObjective, settings, fixed,
        searching("robust search", [](double best) { return "best " + io::significant(best, 5); }));
    if (robustRun.status == optim::SearchStatus::NumericalFailure) throw NumericalFailure(robustRun.failure);
    if (stopRequested()) return stopped("robust search", &statics, &dynamics);
    const optim::ShapeRun& robustBest = robustRun.bestRun();
    robustDesign = robustBest.design;
    designs.push_back(evaluate("robust_optimum", "robust optimum", robustBest.modification, robustBest.design));
    if (stopRequested()) return stopped("robust optimum's evaluation", &statics, &dynamics);
    robustSearch = {settings.search.algorithm.text(), settings.search.maxEvaluations, settings.search.seed,
                    robustRun.evaluations, robustRun.seconds, terminations(robustBest.summary)};

    milestone("the designs on the tolerance samples");
    report::RobustComparison rb;
    rb.objective = std::string(optim::objectiveName(s.objective.kind));
    rb.tolerances = s.objective.tolerances;
    rb.value = robustBest.summary.value;
    // The static objective per duty-cycle case (the study's, or PTP STE when it is dynamic).
    optim::ObjectiveSettings steSettings = s.objective;
    if (dynamicObjective) steSettings.kind = optim::ObjectiveKind::StePtp;
    const optim::RobustObjective caseObjective(steSettings, system, tables, runners);
    rb.cases = caseObjective.cases();
    rb.aggregate = caseObjective.aggregate();
    // The dynamic optimum's objective over the speeds of the first case with speeds (else the
    // speed band at the design torque), every speed of every sample reported (a speed without an
    // orbit is valued by its window statistics and counted, not fatal), from cold starts.
    optim::ObjectiveSettings dfSettings = s.objective;
    dfSettings.kind = dynamicKind;
    optim::LoadCase dfCase{torque, 1.0, s.speeds};
    for (const optim::LoadCase& c : s.objective.dutyCycle) {
      if (!c.speeds.empty()) {
        dfCase = c;
        break;
      }
    }
    dfCase.weight = 1.0;
    dfSettings.dutyCycle = {dfCase};
    const optim::RobustObjective dfObjective(dfSettings, system, tables, runners);
    rb.dynamicTorque = dfCase.torque;
    rb.dynamicSpeeds = dfCase.speeds;
    std::vector<Modification> mods;
    for (const auto& d : designs) mods.push_back(d.modification);
    const std::vector<optim::RobustEvaluation> ste = caseObjective.evaluateBatch(mods);
    const std::vector<optim::RobustEvaluation> df = dfObjective.evaluateBatch(mods);
    const std::array<const optim::ShapeRun*, 4> runs{nullptr, &staticBest, nullptr, &robustBest};
    for (std::size_t d = 0; d < designs.size(); ++d) {
      for (const auto* e : {&ste[d], &df[d]}) {
        if (!e->ok()) throw NumericalFailure(designs[d].title + " on the tolerance samples: " + e->failure);
      }
      report::RobustDesign one{ste[d], df[d], {}};
      if (d == 2) {
        one.onBound = study::onBound(staticProblem, dynamicX);
      } else if (runs[d]) {
        one.onBound = study::onBound(*runs[d], geometry, s.relief, fixed);
      }
      rb.designs.push_back(std::move(one));
    }
    robust = std::move(rb);
    if (stopRequested()) return stopped("designs on the tolerance samples", &statics, &dynamics);
  }

  // 5. With objectives: the Pareto front, and where each design lies on it.
  std::optional<report::ParetoComparison> pareto;
  if (s.pareto.enabled) {
    const study::ParetoStudyResult front = study::runParetoStudy(
        s, tables, fixed, [&](const std::string& text) { milestone(text, false); }, distributed.stop(), runners);
    if (stopRequested()) return stopped("Pareto search", &statics, &dynamics);
    if (front.front.empty()) throw NumericalFailure("no candidate of the Pareto search could be evaluated");
    report::ParetoComparison p;
    p.objectives = s.pareto.objectives;
    for (const auto& d : front.front) p.front.push_back(d.values);
    p.knee = front.knee;
    p.singleOptima = {front.single[0].design.values[0], front.single[1].design.values[1]};
    p.evaluations = front.evaluations;
    p.generations = front.generations;
    p.population = s.pareto.population;
    p.seconds = front.seconds;
    std::vector<Modification> mods;
    for (const auto& d : designs) mods.push_back(d.modification);
    p.designs.assign(designs.size(), {});
    for (std::size_t k = 0; k < 2; ++k) {
      const optim::RobustObjective objective(study::objectiveFor(s, s.pareto.objectives[k]), system, tables, runners);
      const std::vector<optim::RobustEvaluation> e = objective.evaluateBatch(mods);
      for (std::size_t d = 0; d < designs.size(); ++d) {
        if (!e[d].ok()) throw NumericalFailure(designs[d].title + ": " + e[d].failure);
        p.designs[d][k] = e[d].value;
      }
    }
    pareto = std::move(p);
    if (stopRequested()) return stopped("designs on the Pareto front", &statics, &dynamics);
  }
  report::ComparisonReport& r = result.report.emplace(system);
  r.studyFile = fs::path(s.file).filename().string();
  r.studyName = s.name;
  r.modelFile = s.modelPath.filename().string();
  r.torque = torque;
  r.variables = std::string(optim::variablesName(s.relief.variables));
  r.bandSpeeds = s.speeds;
  r.tableSpeeds = s.report.tableSpeeds;
  r.surveySpeeds = s.report.surveySpeeds;
  r.torqueBand = s.report.torqueBand;
  r.harrisTorques = s.report.harrisTorques;
  r.resonanceSpeeds = resonanceSpeeds(geometry, designs[0].naturalFrequencies);
  r.modeDrive = buildDriveTrain(system, geometry, designs[0].designStatic.meanMeshStiffness, torque);
  r.designs = std::move(designs);
  r.modelReliefStePtp = ptp(fixed, torque);
  r.staticSearch = {s.relief.search.algorithm.text(), s.relief.search.maxEvaluations, s.relief.search.seed,
                    statics.evaluations, statics.seconds, {}};
  for (const auto& run : statics.runs) {
    r.staticRuns.push_back({optim::shapesName(run.shapes, s.relief.variables), run.summary.value});
    for (const auto& t : terminations(run.summary)) {
      r.staticSearch.terminations.push_back(optim::shapesName(run.shapes, s.relief.variables) + " " + t);
    }
  }
  r.dynamicSearch = {s.report.dynamicSearch.algorithm.text(), s.report.dynamicSearch.maxEvaluations,
                     s.report.dynamicSearch.seed, dynamics.evaluations, dynamics.seconds, terminations(dynamics)};
  r.dynamicStartValue = startValue;
  r.dynamicStart = unmodifiedStart ? "unmodified gears" : "static optimum";
  r.dynamicObjective = dynamicKind;
  r.dynamicIsUnmodified = ((!improved && !tie.improved) || keptAfterSnap) && unmodifiedStart;
  r.dynamicSearchValue = dynamics.value;
  r.dynamicSearchFeasible = dynamics.feasible;
  r.keptStart = !improved || keptAfterSnap;
  r.dynamicSnapped = snapped && !keptAfterSnap;
  r.dynamicSnappedToStart = keptAfterSnap;
  r.dynamicUnsettled = dynamicRun.unsettled;
  r.plateau = plateau;
  r.robust = std::move(robust);
  r.pareto = std::move(pareto);
  r.robustSearch = robustSearch;
  r.version = GEAROPT_VERSION;
  // What the comparison concludes: warnings, the verdict, the drawing spec of the chosen design
  // (with the widest tolerance band under the study's target), the dynamic search's gain against
  // its own noise.
  concludeComparison(r, s.report.drawingDesign);
  milestone("the drawing spec's tolerance band");
  r.drawing = drawingFor(r, s, tables, s.report.drawingTarget);
  r.dynamicGain = gainAgainstNoise(r, startValue, r.designs[2].maxBandObjective(dynamicKind), unmodifiedStart ? 0 : 1);
  r.designSpeed = system.rpmStart;
  r.studyText = s.text;
  r.modelText = io::writeYamlModel(s.model.tree, "Model " + s.modelPath.filename().string() +
                                                     " as gearopt report " + std::string(GEAROPT_VERSION) +
                                                     " used it, study " + r.studyFile);
  result.staticDesign = staticBest.design;
  result.dynamicDesign = dynamicDesign;
  result.robustDesign = robustDesign;
  result.dynamicImproved = improved || tie.improved;
  return result;

}

Outputs comparisonOutputs(const ComparisonResult& result, const Destination& destination) {
  if (result.sliced) return slicedComparisonOutputs(*result.sliced, destination);
  const study::Study& s = *result.study;
  const fs::path folder = studyFolder(s, destination);
  Outputs out;
  if (result.interrupted) {
    out.interrupted = true;
    Json& json = out.document;
    json["study"] = s.name;
    json["model"] = s.modelPath.filename().string();
    json["interrupted"] = true;
    json["stage"] = result.stage;
    if (const auto& st = result.staticSoFar) {
      Json j;
      j["evaluations"] = st->evaluations;
      j["best_value_m"] = st->best;
      for (std::size_t g = 0; g < 2; ++g) {
        const auto& relief = st->relief[g];
        j[std::string(io::kGearNames[g])] = relief ? Json{{"shape", optim::shapeName(relief->shape)},
                                                          {"start_roll_deg", relief->startRoll * kDegPerRad},
                                                          {"amount_m", relief->amount}}
                                                   : Json{{"shape", "none"}};
      }
      json["static_search"] = j;
    }
    if (const auto& d = result.dynamicSoFar) json["dynamic_search"] = {{"evaluations", d->evaluations}, {"best_value", d->best}};
    json["run"] = studyRunRecord(destination, result.threads, s.file, folder);
    out.files = {{folder / "summary.json", json.dump(2) + "\n"}};
    out.message = "interrupted during the " + result.stage + "; only " + (folder / "summary.json").string() +
                  " was written, with what was completed\n";
    return out;
  }
  // The report records the run's time, so the page is made from a copy.
  report::ComparisonReport r = *result.report;
  report::ReportFileNames names;
  names.staticModel = s.name + "-static-optimum.yaml";
  names.dynamicModel = s.name + "-dynamic-optimum.yaml";
  names.robustModel = s.name + "-robust-optimum.yaml";
  // The report page: the charts rendered once, embedded in the HTML and written as PNG files
  // beside the Markdown page. report_seconds is what this adds to the run.
  const auto reportStart = Clock::now();
  const std::vector<report::Figure> figures =
      report::renderFigures(report::comparisonCharts(r, result.geometry, result.tables));
  r.seconds = secondsSince(destination.start);
  std::vector<report::OutputFile> pages = report::comparisonPages(r, folder, names, figures);
  const double reportSeconds = secondsSince(reportStart);
  // The relief explorer beside the report, its designs loaded, when this build has it (src/explorer).
  std::vector<explorer::PageDesign> explore;
  for (const auto& d : r.designs) explore.push_back(explorer::reportDesign(d.title, d.modification, s.model.system.units));
  std::string exploreNote;
  const auto explorePage = explorer::reportPage(s.model.tree, s.model.system, s.modelPath, explore,
                                                s.report.surveySpeeds.empty() ? s.speeds : s.report.surveySpeeds,
                                                exploreNote);

  Json json = report::comparisonJson(r);
  json["interrupted"] = false;  // a signal while the page is drawn: the face marks it
  Json run;
  run["seconds"] = r.seconds;
  run["static_search_seconds"] = r.staticSearch.seconds;
  run["dynamic_search_seconds"] = r.dynamicSearch.seconds;
  run["report_seconds"] = reportSeconds;
  run["threads"] = threadCount(result.threads);
  run["ranks"] = parallel::ranks().size;  // MPI ranks the evaluation batches went across
  report::addBuildInfo(run);
  run["study_path"] = absolutePath(s.file);
  run["model_path"] = absolutePath(s.modelPath);
  run["out_dir"] = absolutePath(folder);
  run["report_html"] = absolutePath(folder / names.html);
  run["report_md"] = absolutePath(folder / names.markdown);
  run["explore_html"] = explorePage ? Json(absolutePath(folder / "explore.html")) : Json(nullptr);
  run["static_optimum_model"] = absolutePath(folder / names.staticModel);
  run["dynamic_optimum_model"] = absolutePath(folder / names.dynamicModel);
  if (r.robust) {
    run["robust_search_seconds"] = r.robustSearch.seconds;
    run["robust_optimum_model"] = absolutePath(folder / names.robustModel);
  }
  if (r.pareto) run["pareto_seconds"] = r.pareto->seconds;
  addJsonPath(run, destination);
  json["run"] = run;

  const std::string header = "from model " + s.modelPath.filename().string() + " by gearopt report " +
                             std::string(GEAROPT_VERSION) + ", study " + r.studyFile;
  const auto modelYaml = [&](const std::array<std::optional<optim::GearRelief>, 2>& design, const std::string& what) {
    return study::designModelYaml(s.model.tree, s.model.system.units, design, what + ", " + header, "gearopt report");
  };
  std::vector<report::OutputFile> files = report::comparisonCsvFiles(r, folder, names);
  std::move(pages.begin(), pages.end(), std::back_inserter(files));
  if (explorePage) files.push_back({folder / "explore.html", *explorePage});
  files.push_back({folder / names.staticModel,
                   modelYaml(result.staticDesign, "Static optimum (min PTP STE at the design torque)")});
  files.push_back({folder / names.dynamicModel,
                   modelYaml(result.dynamicDesign,
                             "Dynamic optimum (min " + std::string(optim::objectiveName(r.dynamicObjective)) +
                                 " over the speed band" +
                                 (result.dynamicImproved ? std::string()
                                                         : "; the " + r.dynamicStart + ", which the search did not beat") +
                                 ")")});
  if (r.robust) {
    files.push_back({folder / names.robustModel,
                     modelYaml(result.robustDesign,
                               "Robust optimum (min " + r.robust->objective + " over the duty cycle" +
                                   (r.robust->tolerances.active()
                                        ? ", " + std::string(optim::statisticName(r.robust->tolerances.statistic)) +
                                              " of " + std::to_string(r.robust->tolerances.samples) +
                                              " tolerance samples"
                                        : std::string()) +
                                   ")")});
  }
  files.push_back({folder / names.json, json.dump(2) + "\n"});
  out.document = std::move(json);
  out.files = std::move(files);
  out.summary = report::comparisonSummary(r, folder) + exploreNote + "\n";
  return out;
}

}  // namespace gearopt::analysis
