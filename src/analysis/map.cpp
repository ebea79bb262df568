#include "src/analysis/map.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <mutex>

#include "models/dynamic_analysis.hpp"
#include "models/errors.hpp"
#include "models/geometry.hpp"
#include "models/static_analysis.hpp"
#include "optim/sliced_objective.hpp"
#include "src/analysis/checks.hpp"
#include "src/analysis/dynamic.hpp"
#include "src/io/model_loader.hpp"
#include "src/io/numbers.hpp"
#include "src/io/overrides.hpp"
#include "src/io/system_builder.hpp"
#include "src/parallel/batch.hpp"
#include "src/report/build_info.hpp"
#include "src/report/map_report.hpp"

namespace gearopt::analysis {

using study::MapPoint;
using study::MapResult;
using study::OutputNeed;
using study::OutputSpec;
using study::PointStatus;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using Kind = study::MapAxis::Kind;

std::string joinedMessages(const InputError& error) {
  std::string text;
  for (const auto& m : error.messages()) text += (text.empty() ? "" : "; ") + m;
  return text;
}

// The model of a point: the study's model tree with the point's --set values, validated.
struct PointModel {
  io::LoadedModel loaded;  // the tree (for messages) and the system
  std::string problem;     // non-empty: the model is invalid
};

// yaml-cpp nodes are not safe to read from several threads at once: one clone at a time.
std::mutex gCloneMutex;

PointModel buildModel(const io::ModelTree& base, const std::vector<std::string>& sets) {
  PointModel m;
  {
    const std::lock_guard<std::mutex> lock(gCloneMutex);
    m.loaded.tree = base.clone();
  }
  io::applyOverrides(m.loaded.tree, sets);
  try {
    m.loaded.system = io::buildGearSystem(m.loaded.tree);
  } catch (const InputError& error) {
    m.problem = joinedMessages(error);
  }
  return m;
}

// Runs a computation on a point's model; a ModelError (impossible geometry, a pointed tooth) or
// an InputError becomes the point's problem.
template <typename F>
bool guardModel(const io::ModelTree& tree, std::string& problem, F&& compute) {
  try {
    io::withModelErrors(tree, compute);
    return true;
  } catch (const InputError& error) {
    problem = joinedMessages(error);
  }
  return false;
}

// What one x holds for its points, prepared once by the first item that needs it.
struct XState {
  std::once_flag once;
  bool valid = false;
  std::string message;
  double derived = kNaN;
  PointModel model;
  std::optional<MeshTables> tables;       // torque axis: shared by its points
  std::shared_ptr<const optim::SlicedModel> sliced;  // a sliced model's slices, for the same
  std::optional<DynamicWorkspace> workspace;  // speed axis
  std::optional<DynamicSetup> setup;          // speed axis, a sliced model: `gearopt sweep`'s setup
};

double maxOf(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, x);
  return m;
}

double staticValue(const study::OutputSpec& spec, const StaticResult& s) {
  const std::string_view n = spec.name;
  if (n == "ste_ptp") return s.stePtp;
  if (n == "max_static_load") return maxOf(s.pairLoad);
  if (n == "loaded_contact_ratio") return s.meanLoadedPairs;
  if (n == "mean_mesh_stiffness") return s.meanMeshStiffness;
  if (n == "max_pinion_fillet_stress") return s.maxFilletStress[0];
  if (n == "max_gear_fillet_stress") return s.maxFilletStress[1];
  if (n == "face_load_factor") return 1.0;  // a plain spur face: the same line load all across it
  return kNaN;
}

double dynamicValue(const study::OutputSpec& spec, const DynamicResult& r) {
  const std::string_view n = spec.name;
  if (n == "dynamic_load_factor") return r.dynamicLoadFactor;
  if (n == "dynamic_factor") return r.dynamicFactor;
  if (n == "dynamic_mesh_torque_factor") return r.dynamicMeshTorqueFactor;
  if (n == "contact_loss_fraction") return r.contactLossFraction;
  if (n == "max_dynamic_load") return r.maxDynamicLoad;
  if (n == "dte_rms") return r.dteRms;
  if (n == "dte_ptp") return r.dtePtp;
  if (n == "contact_loss") return r.contactLoss ? 1.0 : 0.0;
  if (n == "mesh_efficiency") return r.meshEfficiency;
  if (n == "ste_ptp") return r.stePtp;
  if (n == "max_static_load") return r.maxStaticLoad;
  return kNaN;
}

// A sliced model's static figures at `torque` with the model's own modifications, as `gearopt
// static` solves it (analysis/static.cpp runHelicalStatic, runBevelStatic).
struct SlicedFigures {
  double stePtp = 0.0, meanMeshStiffness = 0.0, faceLoadFactor = 0.0;
  bool converged = true;
};

SlicedFigures slicedFigures(const optim::SlicedModel& m, double torque) {
  SlicedFigures f;
  const GearSystem& system = m.system;
  const SlicedStaticResult* sliced = nullptr;
  HelicalStaticResult h;
  BevelStaticResult b;
  if (m.helical) {
    h = solveHelicalStatic(*m.helical, helicalFaceDesign(system, *m.helical, resolveModelProfile(*m.helical, torque)), torque);
    sliced = &h.sliced;
    f.faceLoadFactor = h.faceLoadFactor;
  } else {
    b = solveBevelStatic(*m.bevel, bevelModifications(system, *m.bevel), torque);
    sliced = &b.sliced;
    f.faceLoadFactor = kNaN;
  }
  f.stePtp = sliced->stePtp;
  f.meanMeshStiffness = sliced->meanMeshStiffness;
  f.converged = sliced->converged;
  return f;
}

double slicedValue(const study::OutputSpec& spec, const SlicedFigures& f) {
  const std::string_view n = spec.name;
  if (n == "ste_ptp") return f.stePtp;
  if (n == "mean_mesh_stiffness") return f.meanMeshStiffness;
  if (n == "face_load_factor") return f.faceLoadFactor;
  return kNaN;
}

class MapRunner {
 public:
  MapRunner(const study::Study& study, const io::ModelTree& base)
      : study_(study), map_(*study.map), base_(base), torque_(study.objective.torque) {
    for (const auto& name : map_.outputs) outputs_.push_back(study::findOutput(name));
    for (const study::OutputSpec* o : outputs_) dynamic_ = dynamic_ || o->need == study::OutputNeed::Dynamic;
    speed_ = map_.y.kind == Kind::Speed;
    dynamic_ = dynamic_ || speed_;
    for (std::size_t i = 0; i < map_.x.values.size(); ++i) xs_.push_back(std::make_unique<XState>());
    ny_ = map_.y.values.size();
    chunks_ = (ny_ + kSurveyChunk - 1) / kSurveyChunk;
  }

  std::size_t items() const { return speed_ ? xs_.size() * chunks_ : xs_.size() * ny_; }
  // The x and the range of y of item i.
  std::size_t itemX(std::size_t i) const { return speed_ ? i / chunks_ : i / ny_; }
  std::pair<std::size_t, std::size_t> itemY(std::size_t i) const {
    if (!speed_) return {i % ny_, i % ny_ + 1};
    const std::size_t c = i % chunks_;
    return {c * kSurveyChunk, std::min(ny_, (c + 1) * kSurveyChunk)};
  }

  std::string item(std::size_t i, const std::atomic<bool>* stop) {
    const std::size_t ix = itemX(i);
    XState& x = prepared(ix);
    const auto [y0, y1] = itemY(i);
    std::vector<MapPoint> points;
    if (!x.valid) {
      for (std::size_t iy = y0; iy < y1; ++iy) points.push_back(invalid(x.message));
    } else if (speed_) {
      const std::vector<double> rpms(map_.y.values.begin() + static_cast<std::ptrdiff_t>(y0),
                                     map_.y.values.begin() + static_cast<std::ptrdiff_t>(y1));
      std::vector<DynamicResult> results;
      std::string problem;
      // As `gearopt sweep --no-refine` solves the chunk (one thread: the batch is the parallelism);
      // a sliced model on its setup at the solver's speeds (a bevel pair's virtual pinions'), the
      // results back in the model's terms (the bevel pinion's speed and torques).
      if (x.setup) {
        const DynamicSetup& setup = *x.setup;
        guardModel(x.model.loaded.tree, problem, [&] {
          results = sweepDynamic(setup.drive, setup.mesh, solverSpeeds(setup, rpms), {}, 1, {}, stop);
          for (DynamicResult& r : results) modelTerms(setup, r, rpms);
        });
      } else {
        const DynamicWorkspace& w = *x.workspace;
        guardModel(x.model.loaded.tree, problem, [&] { results = sweepDynamic(w.drive, w.mesh, rpms, {}, 1, {}, stop); });
      }
      for (std::size_t k = 0; k < rpms.size(); ++k) {
        if (!problem.empty()) {
          points.push_back(invalid(problem));
        } else if (k < results.size()) {
          points.push_back(fromDynamic(results[k]));
        } else {
          points.emplace_back();  // stopped before this speed
        }
      }
    } else {
      points.push_back(staticPoint(x, ix, y0));
    }
    return pack(x, points);
  }

  void unpack(std::size_t i, const std::string& bytes, MapResult& result) const {
    parallel::Reader in(bytes);
    const std::size_t ix = itemX(i);
    const bool valid = in.integer() != 0;
    result.valid[ix] = valid;
    result.xMessage[ix] = in.text();
    result.xDerived[ix] = in.number();
    const auto [y0, y1] = itemY(i);
    for (std::size_t iy = y0; iy < y1; ++iy) {
      MapPoint& p = result.points[ix * ny_ + iy];
      p.status = static_cast<PointStatus>(in.integer());
      p.settled = in.integer() != 0;
      p.response = in.text();
      p.values.resize(static_cast<std::size_t>(in.integer()));
      for (double& v : p.values) v = in.number();
      p.message = in.text();
    }
  }

 private:
  static MapPoint invalid(const std::string& message) {
    MapPoint p;
    p.status = PointStatus::Invalid;
    p.message = message;
    return p;
  }

  std::string pack(const XState& x, const std::vector<MapPoint>& points) const {
    parallel::Writer w;
    w.integer(x.valid ? 1 : 0);
    w.text(x.message);
    w.number(x.derived);
    for (const MapPoint& p : points) {
      w.integer(static_cast<long long>(p.status));
      w.integer(p.settled ? 1 : 0);
      w.text(p.response);
      std::vector<double> values = p.values;
      values.resize(outputs_.size(), kNaN);
      w.integer(static_cast<long long>(values.size()));
      for (double v : values) w.number(v);
      w.text(p.message);
    }
    return w.take();
  }

  // The outputs of a dynamic solution; the static ones of a torque or keys axis from the point's
  // static solution (`s` of a spur model; `f` of a sliced one: its mean_mesh_stiffness and
  // face_load_factor, while its ste_ptp and max_static_load are the dynamic mesh's, as `gearopt
  // dynamic` prints them — ste_ptp the same static solution's).
  MapPoint fromDynamic(const DynamicResult& r, const StaticResult* s = nullptr, const SlicedFigures* f = nullptr) const {
    MapPoint p;
    if (const auto problem = dynamicResultProblem(r)) {
      p.status = PointStatus::Failed;
      p.message = "the dynamic solution at " + io::formatNumber(r.rpm) + " rpm: " + *problem;
      return p;
    }
    p.settled = r.settled || r.undamped;
    p.status = p.settled ? PointStatus::Ok : PointStatus::Unsettled;
    p.response = responseName(r.response, r.orbitPeriods);
    for (const study::OutputSpec* o : outputs_) {
      if (s && o->need != study::OutputNeed::Dynamic) {
        p.values.push_back(staticValue(*o, *s));
      } else if (f && o->need == study::OutputNeed::Static) {
        p.values.push_back(slicedValue(*o, *f));
      } else {
        p.values.push_back(dynamicValue(*o, r));
      }
    }
    return p;
  }

  XState& prepared(std::size_t ix) {
    XState& x = *xs_[ix];
    std::call_once(x.once, [&] { prepare(x, ix); });
    return x;
  }

  void prepare(XState& x, std::size_t ix) {
    x.model = buildModel(base_, study::pointOverrides(map_, ix, std::nullopt));
    if (!x.model.problem.empty()) {
      x.message = x.model.problem;
      return;
    }
    const GearSystem& system = x.model.loaded.system;
    std::string problem;
    if (optim::isSliced(system)) {
      if (speed_) {
        // The dynamic setup `gearopt sweep` builds for this model at the map's torque.
        x.valid = guardSetup(x.model.loaded, problem, [&] { x.setup = dynamicSetup(x.model.loaded, torque_); });
        x.message = problem;
        return;
      }
      // Its slices, shared by the x's points (a torque axis); a keys axis builds each point's.
      const bool shared = map_.y.kind != Kind::Keys && (!dynamic_ || needsStatic());
      x.valid = !shared || guardModel(x.model.loaded.tree, problem, [&] { x.sliced = optim::buildSlicedModel(system); });
      x.message = problem;
      return;
    }
    MeshGeometry geometry;
    bool ok = guardModel(x.model.loaded.tree, problem, [&] { geometry = buildGeometry(system); });
    if (ok && map_.xLabel == "contact_ratio") x.derived = geometry.contactRatio;
    if (ok && speed_) {
      ok = guardModel(x.model.loaded.tree, problem, [&] { x.workspace = buildDynamicWorkspace(system, torque_); });
      if (ok) {
        for (const StaticResult* s : {&x.workspace->modified, &x.workspace->unmodified}) {
          if (const auto p = staticResultProblem(*s); p && problem.empty()) {
            problem = "the static solution: " + *p;
            ok = false;
          }
        }
        if (ok && map_.xLabel == "loaded_contact_ratio") x.derived = x.workspace->modified.meanLoadedPairs;
      }
    } else if (ok) {
      ok = guardModel(x.model.loaded.tree, problem, [&] { x.tables = buildMeshTables(system, geometry); });
      if (ok && map_.xLabel == "loaded_contact_ratio") {
        StaticResult s;
        ok = guardModel(x.model.loaded.tree, problem, [&] {
          s = solveStatic(*x.tables, resolveModification(system, *x.tables, torque_), torque_);
        });
        if (ok) {
          if (const auto p = staticResultProblem(s)) {
            problem = "the static solution: " + *p;
            ok = false;
          } else {
            x.derived = s.meanLoadedPairs;
          }
        }
      }
    }
    x.valid = ok;
    x.message = problem;
    if (!ok) x.derived = kNaN;
  }

  // A point of a torque or keys axis: its static solution, and the steady state at map.rpm when
  // a dynamic output is asked for.
  MapPoint staticPoint(const XState& x, std::size_t ix, std::size_t iy) const {
    const double torque = map_.y.kind == Kind::Torque ? map_.y.values[iy] : torque_;
    PointModel own;
    const PointModel* model = &x.model;
    std::optional<MeshTables> ownTables;
    const MeshTables* tables = x.tables ? &*x.tables : nullptr;
    std::string problem;
    if (map_.y.kind == Kind::Keys) {
      own = buildModel(base_, study::pointOverrides(map_, ix, iy));
      if (!own.problem.empty()) return invalid(own.problem);
      model = &own;
      if (optim::isSliced(own.loaded.system)) return slicedPoint(own, nullptr, torque);
      if (!guardModel(own.loaded.tree, problem, [&] { ownTables = buildMeshTables(own.loaded.system, buildGeometry(own.loaded.system)); })) {
        return invalid(problem);
      }
      tables = &*ownTables;
    }
    const GearSystem& system = model->loaded.system;
    if (optim::isSliced(system)) return slicedPoint(*model, x.sliced.get(), torque);
    StaticResult modified;
    if (!guardModel(model->loaded.tree, problem,
                    [&] { modified = solveStatic(*tables, resolveModification(system, *tables, torque), torque); })) {
      return invalid(problem);
    }
    if (const auto p = staticResultProblem(modified)) {
      MapPoint f;
      f.status = PointStatus::Failed;
      f.message = "the static solution: " + *p;
      return f;
    }
    if (!dynamic_) {
      MapPoint p;
      p.status = PointStatus::Ok;
      p.settled = true;
      for (const study::OutputSpec* o : outputs_) p.values.push_back(staticValue(*o, modified));
      return p;
    }
    DynamicResult r;
    if (!guardModel(model->loaded.tree, problem, [&] {
          const StaticResult unmodified = solveStatic(*tables, Modification{}, torque);
          const DynamicMesh mesh = buildDynamicMesh(*tables, modified, unmodified);
          const DriveTrain drive = buildDriveTrain(system, tables->geometry, modified.meanMeshStiffness, torque);
          r = solveDynamic(drive, mesh, map_.rpm);
        })) {
      return invalid(problem);
    }
    return fromDynamic(r, &modified);
  }

  // Runs the dynamic setup of a point's model (analysis::dynamicSetup); its InputError or ModelError
  // (e.g. more slices × pairs than the solver tracks) and its NumericalFailure (a static solution
  // of the slices that failed: `numerical` set) become the point's problem.
  template <typename F>
  static bool guardSetup(const io::LoadedModel& model, std::string& problem, F&& compute, bool* numerical = nullptr) {
    try {
      return guardModel(model.tree, problem, compute);
    } catch (const NumericalFailure& failure) {
      problem = failure.what();
      if (numerical) *numerical = true;
    }
    return false;
  }

  // A point of a sliced model: its static solution (`sliced`, or the point's own slices), and when
  // a dynamic output is asked for, the steady state at map.rpm on the dynamic setup `gearopt
  // dynamic --torque T --rpm map.rpm` solves for the point's model.
  MapPoint slicedPoint(const PointModel& model, const optim::SlicedModel* sliced, double torque) const {
    std::string problem;
    std::optional<SlicedFigures> f;
    if (!dynamic_ || needsStatic()) {
      std::shared_ptr<const optim::SlicedModel> own;
      if (!sliced) {
        if (!guardModel(model.loaded.tree, problem, [&] { own = optim::buildSlicedModel(model.loaded.system); })) {
          return invalid(problem);
        }
        sliced = own.get();
      }
      if (!guardModel(model.loaded.tree, problem, [&] { f = slicedFigures(*sliced, torque); })) return invalid(problem);
      if (!f->converged) {
        MapPoint failed;
        failed.status = PointStatus::Failed;
        failed.message = "the static solution of the slices did not converge";
        return failed;
      }
    }
    if (!dynamic_) {
      MapPoint p;
      p.status = PointStatus::Ok;
      p.settled = true;
      for (const study::OutputSpec* o : outputs_) p.values.push_back(slicedValue(*o, *f));
      return p;
    }
    std::optional<DynamicSetup> setup;
    bool numerical = false;
    if (!guardSetup(model.loaded, problem, [&] { setup = dynamicSetup(model.loaded, torque); }, &numerical)) {
      MapPoint p = invalid(problem);
      if (numerical) p.status = PointStatus::Failed;  // as a spur point's failed static solution
      return p;
    }
    DynamicResult r;
    if (!guardModel(model.loaded.tree, problem, [&] { r = solveSetup(*setup, map_.rpm); })) return invalid(problem);
    return fromDynamic(r, nullptr, f ? &*f : nullptr);
  }

  // A static output (mean_mesh_stiffness, face_load_factor) beside the dynamic ones.
  bool needsStatic() const {
    for (const study::OutputSpec* o : outputs_) {
      if (o->need == study::OutputNeed::Static) return true;
    }
    return false;
  }

  const study::Study& study_;
  const study::MapSettings& map_;
  const io::ModelTree& base_;
  double torque_;
  std::vector<const study::OutputSpec*> outputs_;
  bool dynamic_ = false;
  bool speed_ = false;
  std::vector<std::unique_ptr<XState>> xs_;
  std::size_t ny_ = 0;
  std::size_t chunks_ = 0;
};

}  // namespace

MapResult runMap(const MapRequest& request, const ProgressFn& progress, StopFlag stop) {
  const study::Study& study = request.study;
  if (!study.map) {
    throw InputError(study.file + ":1: " +
                     io::problemText("map", "(missing)", "required by gearopt map",
                                     "a map: section with x, y and outputs (docs: map)"));
  }
  const study::MapSettings& map = *study.map;
  const io::ModelTree base = io::readModelTree(study.modelPath);
  MapRunner runner(study, base);
  const parallel::Ranks ranks = parallel::ranks();
  parallel::BatchOptions b;
  b.threads = request.threads;
  const std::string label = ranks.size > 1 ? "map (rank 0 of " + std::to_string(ranks.size) + ")" : "map";
  if (progress) b.progress = [&](int done, int total) { progress({label, done, total, "items", "", done == total}); };
  b.stop = stop;
  // An exception of a work item, as what it stands for.
  b.classify = [](const std::exception_ptr& failure) {
    try {
      std::rethrow_exception(failure);
    } catch (const InputError&) {
      return parallel::FailureKind::Input;
    } catch (const OutputError&) {
      return parallel::FailureKind::Input;
    } catch (const NumericalFailure&) {
      return parallel::FailureKind::Numerical;
    } catch (...) {
      return parallel::FailureKind::Bug;
    }
  };
  b.group = [&](std::size_t i) { return runner.itemX(i); };  // an x's workspace on one rank
  const std::size_t count = runner.items();
  std::vector<std::optional<std::string>> results;
  try {
    results = parallel::runBatch(count, [&](std::size_t i) { return runner.item(i, stop); }, b);
  } catch (const parallel::BatchFailure& failure) {
    if (failure.kind() == parallel::FailureKind::Input) throw InputError(failure.what());
    if (failure.kind() == parallel::FailureKind::Numerical) throw NumericalFailure(failure.what());
    throw;
  }
  const bool stopped = parallel::anyRankStopped(stop && stop->load());

  MapResult result;
  if (!ranks.root()) return result;
  result.x = map.x.values;
  result.y = map.y.values;
  const std::size_t nx = result.x.size(), ny = result.y.size();
  result.valid.assign(nx, std::nullopt);
  result.xMessage.assign(nx, "");
  result.xDerived.assign(nx, kNaN);
  result.points.assign(nx * ny, MapPoint{});
  result.items = count;
  for (std::size_t i = 0; i < count; ++i) {
    if (!results[i]) continue;
    ++result.itemsDone;
    runner.unpack(i, *results[i], result);
  }
  for (MapPoint& p : result.points) p.values.resize(map.outputs.size(), kNaN);
  result.interrupted = stopped;
  return result;
}

Outputs mapOutputs(const MapRequest& request, const MapResult& result, const Destination& destination) {
  const study::Study& s = request.study;
  Outputs out;
  out.interrupted = result.interrupted;
  if (result.interrupted && result.itemsDone == 0) {
    out.message = "interrupted before any point was completed; nothing written\n";
    return out;
  }
  const std::filesystem::path folder =
      destination.folder.empty() ? std::filesystem::path("results") / s.name / "map" : destination.folder;
  out.document = report::mapJson(s, result);
  Json run = runHead(destination, request.threads);
  run["ranks"] = parallel::ranks().size;
  run["rank_cpu_seconds"] = parallel::lastBatchCpuSeconds();  // computing only, per rank
  report::addBuildInfo(run);
  run["study_path"] = absolutePath(s.file);
  run["out_dir"] = absolutePath(folder);
  addJsonPath(run, destination);
  out.document["run"] = run;
  out.files = {{folder / "map.csv", report::mapCsv(s, result)}, {folder / "map.json", out.document.dump(2) + "\n"}};
  // An interrupted map writes its tables at once: a scheduler (or mpirun, 1 s after its SIGTERM)
  // may not wait for the charts.
  if (!result.interrupted) {
    for (auto& f : report::mapChartFiles(s, result, request.charts, folder)) out.files.push_back(std::move(f));
  }
  out.summary = report::mapSummary(s, result);
  return out;
}

}  // namespace gearopt::analysis
