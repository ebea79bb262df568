#include "src/analysis/report_sliced.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "models/continuation.hpp"
#include "models/errors.hpp"
#include "optim/sliced_objective.hpp"
#include "src/analysis/bifurcation.hpp"
#include "src/analysis/dynamic.hpp"
#include "src/analysis/static.hpp"
#include "src/explorer/explore.hpp"
#include "src/io/system_builder.hpp"
#include "src/io/units.hpp"
#include "src/io/yaml_reader.hpp"
#include "src/io/yaml_writer.hpp"
#include "src/parallel/batch.hpp"
#include "src/parallel/distributed.hpp"
#include "src/report/build_info.hpp"
#include "src/report/nonlinear_report.hpp"
#include "src/report/sliced_comparison.hpp"
#include "src/study/robust_designs.hpp"
#include "src/study/study_config.hpp"

namespace gearopt::analysis {

namespace {

namespace fs = std::filesystem;

// The design as a model: the study's model with the relief written in (study::designModelYaml,
// the file `report` writes), or for the unmodified gears the model without its profile and lead
// modifications (its misalignment stays: it is the assembly's, not a design's); then read back, so
// that every figure of the design is the written model's.
void designModel(SlicedReportDesign& d, const study::Study& s, const std::string& header) {
  std::string stem = d.key;  // static_optimum → <study>-static-optimum.yaml, as the spur report names them
  std::replace(stem.begin(), stem.end(), '_', '-');
  d.modelFile = s.name + "-" + stem + ".yaml";
  if (d.key == "unmodified") {
    io::ModelTree tree = s.model.tree.clone();
    for (const char* key : {"modification", "lead_modification"}) tree.erase(key);
    d.modelYaml = io::writeYamlModel(tree, "Unmodified gears (no profile or lead modification), " + header);
  } else {
    d.modelYaml = study::designModelYaml(s.model.tree, s.model.system.units, d.design, d.title + ", " + header,
                                         "gearopt report");
  }
  io::ModelTree tree = io::parseYamlModel(d.modelYaml, d.modelFile);
  auto model = std::make_shared<io::LoadedModel>();
  model->system = io::buildGearSystem(tree);
  model->tree = std::move(tree);
  d.model = std::move(model);
}

// The study's torque (N·m) as the model commands take it: in the model's units.
double modelTorque(const study::Study& s, double torque) {
  return torque / io::siFactor(io::Quantity::Torque, s.model.system.units);
}

}  // namespace

SlicedComparison compareSlicedDesigns(study::Study study, unsigned threads, const ProgressFn& progress, StopFlag stop) {
  SlicedComparison c;
  c.threads = threads;
  c.bevel = study.model.system.bevel.active();
  c.torque = study.relief.designTorque;
  const auto stopped = [&] { return parallel::anyRankStopped(stop != nullptr && stop->load()); };
  const auto milestone = [&](const std::string& stage) {
    if (progress) progress({stage, 0, 0, "", "", true});
  };
  // A bevel report's dynamics need their ratio grid: there is no default a published study could
  // be compared with.
  if (c.bevel) {
    for (const auto& [given, key] : {std::pair{study.report.ratioSweep.has_value(), "report.ratio_sweep"},
                                     std::pair{study.report.designRatio.has_value(), "report.design_ratio"},
                                     std::pair{study.report.bifurcation.has_value(), "report.bifurcation"}}) {
      if (!given) {
        throw InputError(study.file + ": " + std::string(key) +
                         " = (missing): the bevel report compares the designs' continuation sweeps over the "
                         "frequency ratio ω_m/ω_n, docs/report.md \"Sliced models\" (expected report.ratio_sweep: "
                         "{from, to, step}, report.design_ratio on its grid and report.bifurcation: {from, to, "
                         "points, periods})");
      }
    }
  }

  // The dynamic stage's study: the same study read again (a Study is not copyable: it holds its
  // model), its objective dynamic_search's, at speed_band.ratio [report.design_ratio], searched
  // with dynamic_search's settings (the command-line budget and seed included), no duty cycle, no
  // tolerances: what `optimise` runs for configs/studies/BEVEL-32-32-dynamic.yaml.
  std::optional<study::Study> dynamicStudy;
  if (c.bevel) {
    dynamicStudy = study::loadStudyText(study.text, study.file, fs::path(study.file).parent_path(), study.name, true);
    study::Study& d = *dynamicStudy;
    d.objective.kind = study.report.dynamicObjective;
    d.objective.dutyCycle.clear();
    d.objective.tolerances = {};
    d.objective.speeds.clear();
    d.speeds.clear();
    d.speedRatios = {*study.report.designRatio};
    d.speedRatioWhere = study.file;
    d.relief.search = study.report.dynamicSearch;
    d.pareto.enabled = false;
  }

  // 1. The study's searches, as `optimise` runs them: the static (nominal) optimum, and with
  // tolerances the robust one, every design on the same samples.
  milestone("static search");
  c.optimised = optimise({std::move(study), threads}, progress, stop);
  // Every rank asks (a collective under MPI), whatever its own search's end.
  const bool stoppedAfterSearch = stopped();
  if (c.optimised.interrupted || stoppedAfterSearch) {
    c.interrupted = true;
    c.stage = "static search";
    return c;
  }
  const study::Study& s = c.optimised.study;
  const bool tolerances = s.objective.tolerances.active();
  const optim::ShapeRun& best = c.optimised.search.bestRun();
  const optim::ShapeRun& nominal = tolerances ? c.optimised.nominal.bestRun() : best;
  const auto evaluationOf = [&](const std::string& key) -> std::optional<optim::RobustEvaluation> {
    const report::DesignSet& set = c.optimised.designs;
    for (std::size_t i = 0; i < set.keys.size(); ++i) {
      if (set.keys[i] == key) return set.evaluations[i];
    }
    return std::nullopt;
  };

  const auto add = [&](const std::string& key, const std::string& title) -> SlicedReportDesign& {
    SlicedReportDesign& d = c.designs.emplace_back();
    d.key = key;
    d.title = title;
    return d;
  };
  {
    SlicedReportDesign& d = add("unmodified", "unmodified");
    d.evaluation = evaluationOf("unmodified");
  }
  {
    SlicedReportDesign& d = add("static_optimum", "static optimum");
    d.design = nominal.design;
    d.modification = nominal.modification;
    d.evaluation = evaluationOf("nominal_optimum");
  }
  // The dynamic stage's search and objective (a bevel pair), kept for the robust optimum's value.
  parallel::DistributedObjectives distributed(stop);
  std::optional<OptimiseResult> dynamicRun;
  std::unique_ptr<optim::Objective> objective;
  if (c.bevel) {
    // 2. The dynamic optimum: `optimise` of the dynamic study (its objective on the slices'
    // dynamic model at the design ratio of the model's gear-pair mode). As the spur report keeps
    // its start, the static optimum or the unmodified gears stay the answer unless the search
    // beats them on the same objective (all three valued by the one objective below).
    milestone("dynamic search");
    OptimiseResult dyn = optimise({std::move(*dynamicStudy), threads}, progress, stop);
    const bool stoppedAfterDynamic = stopped();
    if (dyn.interrupted || stoppedAfterDynamic) {
      c.interrupted = true;
      c.stage = "dynamic search";
      return c;
    }
    dynamicRun = std::move(dyn);
    const study::Study& ds = dynamicRun->study;
    objective = studyObjective(ds.objective, ds.model.system, dynamicRun->tables, dynamicRun->sliced,
                               distributed.runners(threads));
    for (SlicedReportDesign& d : c.designs) d.dynamicValue = (*objective)(d.modification);
    const optim::ShapeRun& found = dynamicRun->search.bestRun();
    const double foundValue = (*objective)(found.modification);
    SlicedReportDesign& d = add("dynamic_optimum", "dynamic optimum");
    SlicedComparison::DynamicStage stage;
    stage.objective = std::string(optim::objectiveName(ds.objective.kind));
    stage.ratio = *s.report.designRatio;
    stage.gearPairModeHz = ds.gearPairModeHz;
    stage.rpm = ds.speeds.front();
    stage.search = {ds.relief.search.algorithm.text(), ds.relief.search.maxEvaluations,
                    static_cast<long long>(ds.relief.search.seed), dynamicRun->search.evaluations,
                    dynamicRun->search.seconds};
    // The better start (the static optimum first, as the spur report's tie goes), then the search.
    const SlicedReportDesign& start = *c.designs[1].dynamicValue <= *c.designs[0].dynamicValue ? c.designs[1] : c.designs[0];
    if (foundValue < *start.dynamicValue) {
      d.design = found.design;
      d.modification = found.modification;
      d.dynamicValue = foundValue;
      stage.kept = "the search's best";
    } else {
      d.design = start.design;
      d.modification = start.modification;
      d.dynamicValue = start.dynamicValue;
      stage.kept = start.key == "static_optimum" ? "the static optimum (the search did not beat it)"
                                                 : "the unmodified gears (the search did not beat them)";
    }
    c.dynamic = std::move(stage);
  }
  if (tolerances) {
    SlicedReportDesign& d = add("robust_optimum", "robust optimum");
    d.design = best.design;
    d.modification = best.modification;
    d.evaluation = evaluationOf("robust_optimum");
    if (objective) d.dynamicValue = (*objective)(d.modification);
  }

  // 2. Each design as a model, through the model commands' computations.
  const std::string header = "from model " + s.modelPath.filename().string() + " by gearopt report " +
                             std::string(GEAROPT_VERSION) + ", study " + fs::path(s.file).filename().string();
  const double torque = modelTorque(s, c.torque);
  for (SlicedReportDesign& d : c.designs) {
    milestone(d.title + ": static solution");
    designModel(d, s, header);
    const io::LoadedModel& model = *d.model;
    StaticRequest request;
    request.torque = torque;
    request.threads = threads;
    d.statics = runStatic(model, request);
    if (stopped()) break;
    if (c.bevel) {
      const auto& grid = *s.report.ratioSweep;
      SweepRequest sweep;
      sweep.from = grid.from;
      sweep.to = grid.to;
      sweep.step = grid.step;
      sweep.torque = torque;
      sweep.mode = SweepMode::Both;
      sweep.ratio = true;
      sweep.refine = false;
      sweep.threads = threads;
      const auto counted = [&, title = d.title](const Progress& p) {
        if (progress) progress({title + " sweeps up and down", p.done, p.total, p.unit, "", false});
      };
      d.sweep = runSweep(model, sweep, counted, stop);
      if (stopped()) break;
      // The design ratio's step: the grid holds it (the study reader checked), within rounding.
      const std::vector<double> ratios = report::frequencyRatios(d.sweep->drive, d.sweep->up);
      std::size_t nearest = 0;
      for (std::size_t i = 1; i < ratios.size(); ++i) {
        if (std::abs(ratios[i] - *s.report.designRatio) < std::abs(ratios[nearest] - *s.report.designRatio)) nearest = i;
      }
      if (ratios.empty() || std::abs(ratios[nearest] - *s.report.designRatio) > 1e-6 * grid.step ||
          d.sweep->down.size() != d.sweep->up.size()) {
        throw std::logic_error("the design ratio is not a step of both sweeps");
      }
      d.designStep = nearest;
      const auto& bif = *s.report.bifurcation;
      BifurcationRequest diagram;
      diagram.from = bif.from;
      diagram.to = bif.to;
      diagram.points = bif.points;
      diagram.periods = bif.periods;
      diagram.direction = SweepDirection::Up;
      diagram.ratio = true;
      diagram.torque = torque;
      diagram.threads = threads;
      const auto stepped = [&, title = d.title](const Progress& p) {
        if (progress) progress({title + " bifurcation diagram", p.done, p.total, "steps", "", false});
      };
      d.bifurcation = runBifurcation(model, diagram, stepped, stop);
      if (stopped()) break;
    }
  }
  if (stopped()) {
    c.interrupted = true;
    c.stage = "the designs' evaluation";
    return c;
  }

  // 3. A face: the misalignment sensitivity, the study objective's evaluator at f_ma from 0 to
  // twice the model's (0–20 µm when the model is aligned), 9 points.
  if (!c.bevel) {
    milestone("misalignment sensitivity");
    const optim::SlicedModel& sliced = *c.optimised.sliced;
    const double fma = s.model.system.face.misalignment;
    const double top = fma > 0.0 ? 2.0 * fma : 20e-6;
    constexpr int kPoints = 9;
    for (int i = 0; i < kPoints; ++i) c.misalignments.push_back(top * i / (kPoints - 1));
    optim::SlicedEvaluator evaluate(sliced);
    for (SlicedReportDesign& d : c.designs) {
      for (const double f : c.misalignments) {
        d.faceLoadFactor.push_back(evaluate(optim::ObjectiveKind::FaceLoadFactor, d.modification, c.torque, f - fma));
        d.stePtp.push_back(evaluate(optim::ObjectiveKind::StePtp, d.modification, c.torque, f - fma));
      }
    }
  }
  return c;
}

Outputs slicedComparisonOutputs(const SlicedComparison& c, const Destination& destination) {
  const study::Study& s = c.optimised.study;
  const fs::path folder = studyFolder(s, destination);
  Outputs out;
  if (c.interrupted) {
    // As the spur report: a comparison of half-evaluated designs is no report.
    out.interrupted = true;
    Json json;
    json["study"] = s.name;
    json["model"] = s.modelPath.filename().string();
    json["interrupted"] = true;
    json["stage"] = c.stage;
    if (!c.optimised.search.runs.empty()) {
      json["static_search"] = {{"evaluations", c.optimised.search.evaluations},
                               {"best_value", c.optimised.search.bestRun().summary.value}};
    }
    json["run"] = studyRunRecord(destination, c.threads, s.file, folder);
    out.files = {{folder / "summary.json", json.dump(2) + "\n"}};
    out.document = std::move(json);
    out.message = "interrupted during the " + c.stage + "; only " + (folder / "summary.json").string() +
                  " was written, with what was completed\n";
    return out;
  }

  // Each design's files: what `static`, `sweep --direction both --ratio` and `bifurcation
  // --ratio` write for its model, under <design>/static, /sweep, /bifurcation; their documents go
  // into summary.json.
  const report::PlotSelection all = report::plotSelection(s.model.system, std::string("all"));
  report::SlicedComparisonReport r(s.model.system);
  r.studyFile = fs::path(s.file).filename().string();
  r.studyName = s.name;
  r.modelFile = s.modelPath.filename().string();
  r.version = GEAROPT_VERSION;
  r.bevel = c.bevel;
  r.torque = c.torque;
  r.objective = std::string(optim::objectiveName(s.objective.kind));
  if (c.dynamic) {
    const auto& d = *c.dynamic;
    r.dynamic = report::SlicedComparisonReport::Dynamic{
        d.objective, d.ratio, d.gearPairModeHz, d.rpm,
        {d.search.algorithm, d.search.maxEvaluations, d.search.seed, d.search.evaluations, d.search.seconds}, d.kept};
  }
  r.reliefKinds = optim::reliefKindsText(s.relief.reliefs);
  r.variables = std::string(optim::variablesName(s.relief.variables));
  r.dimension = c.optimised.search.runs.empty() ? 0 : static_cast<int>(c.optimised.search.bestRun().summary.x.size());
  r.search = {s.relief.search.algorithm.text(), s.relief.search.maxEvaluations,
              static_cast<long long>(s.relief.search.seed),
              c.optimised.search.evaluations, c.optimised.search.seconds};
  r.tolerances = s.objective.tolerances;
  r.dutyCycle = s.objective.dutyCycle;
  if (s.report.ratioSweep) r.ratioSweep = {s.report.ratioSweep->from, s.report.ratioSweep->to, s.report.ratioSweep->step};
  r.designRatio = s.report.designRatio.value_or(0.0);
  if (s.report.bifurcation) {
    r.bifurcation = {s.report.bifurcation->from, s.report.bifurcation->to, s.report.bifurcation->points,
                     s.report.bifurcation->periods};
  }
  r.misalignments = c.misalignments;
  r.modelMisalignment = s.model.system.face.misalignment;
  r.studyText = s.text;
  r.modelText = io::writeYamlModel(s.model.tree, "Model " + r.modelFile + " as gearopt report " +
                                                     std::string(GEAROPT_VERSION) + " used it, study " + r.studyFile);
  std::vector<report::OutputFile> files;
  Json designDocs = Json::object();
  for (const SlicedReportDesign& d : c.designs) {
    report::SlicedDesignRecord& rec = r.designs.emplace_back();
    rec.key = d.key;
    rec.title = d.title;
    rec.modelFile = d.modelFile;
    rec.design = d.design;
    rec.modification = d.modification;
    rec.evaluation = d.evaluation;
    rec.dynamicValue = d.dynamicValue;
    const io::LoadedModel& model = *d.model;
    const fs::path modelPath = folder / d.modelFile;
    files.push_back({modelPath, d.modelYaml});
    Json doc;
    const Outputs st = staticOutputs(model, modelPath, d.statics, StaticRequest{}, all, {folder / d.key / "static", "", destination.start});
    doc["static"] = st.document;
    doc["static"].erase("run");  // the report's own "run" records the run
    std::move(st.files.begin(), st.files.end(), std::back_inserter(files));
    if (d.statics.bevel) {
      rec.bevelMesh = &d.statics.bevel->mesh;
      rec.bevelStatic = &d.statics.bevel->result;
    }
    if (d.statics.helical) {
      rec.face = &d.statics.helical->face;
      rec.helicalStatic = &d.statics.helical->result;
    }
    if (d.sweep) {
      SweepRequest request;
      request.mode = SweepMode::Both;
      request.ratio = true;
      request.threads = c.threads;
      const Outputs sw = sweepOutputs(model, modelPath, *d.sweep, request, all, {folder / d.key / "sweep", "", destination.start});
      doc["sweep"] = sw.document;
    doc["sweep"].erase("run");  // the report's own "run" records the run
      std::move(sw.files.begin(), sw.files.end(), std::back_inserter(files));
      rec.up = &d.sweep->up;
      rec.down = &d.sweep->down;
      rec.jumps = &d.sweep->jumps;
      rec.drive = &d.sweep->drive;
      rec.designStep = d.designStep;
    }
    if (d.bifurcation) {
      BifurcationRequest request;
      request.ratio = true;
      request.threads = c.threads;
      const Outputs bf = bifurcationOutputs(model, modelPath, *d.bifurcation, request,
                                            {folder / d.key / "bifurcation", "", destination.start});
      doc["bifurcation"] = bf.document;
    doc["bifurcation"].erase("run");  // the report's own "run" records the run
      std::move(bf.files.begin(), bf.files.end(), std::back_inserter(files));
      rec.bifurcationSteps = &d.bifurcation->steps;
      rec.bifurcationDrive = &d.bifurcation->drive;
      rec.poincarePeriods = d.bifurcation->poincarePeriods;
    }
    rec.faceLoadFactor = d.faceLoadFactor;
    rec.stePtp = d.stePtp;
    designDocs[d.key] = std::move(doc);
  }
  // The page's figures: the combined charts, then each design's own (rendered once, by its
  // command's outputs above: the PNG files' bytes).
  const auto pngOf = [&](const fs::path& path) -> const std::string* {
    for (const auto& f : files) {
      if (f.path == path) return &f.content;
    }
    return nullptr;
  };
  for (report::SlicedDesignRecord& rec : r.designs) {
    for (const char* chart : {"static/static_transmission_error", "static/line_load_contour", "sweep/dte_rms_up_down",
                              "bifurcation/bifurcation"}) {
      if (const std::string* png = pngOf(folder / rec.key / (std::string(chart) + ".png"))) {
        rec.chartFiles.push_back({rec.key + "/" + chart + ".png", *png});
      }
    }
  }
  // The relief explorer beside the report, each design loaded as its written model holds it, when
  // this build has it (src/explorer).
  std::vector<explorer::PageDesign> explore;
  for (const SlicedReportDesign& d : c.designs) {
    explore.push_back(explorer::modelDesign(d.title, d.model->tree, d.model->system));
  }
  std::string exploreNote;
  const auto explorePage = explorer::reportPage(s.model.tree, s.model.system, s.modelPath, explore,
                                                s.report.surveySpeeds.empty() ? s.speeds : s.report.surveySpeeds,
                                                r.studyFile, exploreNote);
  if (explorePage) files.push_back({folder / "explore.html", *explorePage});
  r.explorePage = explorePage.has_value();
  r.seconds = secondsSince(destination.start);
  std::vector<report::OutputFile> pages = report::slicedComparisonFiles(r, folder);
  std::move(pages.begin(), pages.end(), std::back_inserter(files));

  Json json = report::slicedComparisonJson(r);
  json["designs_outputs"] = std::move(designDocs);
  json["interrupted"] = false;
  Json run = runHead(destination, c.threads);
  run["ranks"] = parallel::ranks().size;
  run["static_search_seconds"] = c.optimised.search.seconds;
  report::addBuildInfo(run);
  run["study_path"] = absolutePath(s.file);
  run["model_path"] = absolutePath(s.modelPath);
  run["out_dir"] = absolutePath(folder);
  run["report_html"] = absolutePath(folder / "report.html");
  run["report_md"] = absolutePath(folder / "report.md");
  run["explore_html"] = explorePage ? Json(absolutePath(folder / "explore.html")) : Json(nullptr);
  addJsonPath(run, destination);
  json["run"] = run;
  files.push_back({folder / "summary.json", json.dump(2) + "\n"});
  out.document = std::move(json);
  out.files = std::move(files);
  out.summary = report::slicedComparisonSummary(r, folder) + exploreNote + "\n";
  return out;
}

}  // namespace gearopt::analysis
