#include "src/analysis/fit_profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <yaml-cpp/yaml.h>

#include "models/errors.hpp"
#include "models/fitted_profile.hpp"
#include "models/geometry.hpp"
#include "models/static_analysis.hpp"
#include "optim/profile_fit.hpp"
#include "src/analysis/checks.hpp"
#include "src/io/csv_records.hpp"
#include "src/io/fitted_covariance.hpp"
#include "src/io/numbers.hpp"
#include "src/io/schema.hpp"
#include "src/io/system_builder.hpp"
#include "src/io/units.hpp"
#include "src/io/yaml_reader.hpp"
#include "src/io/yaml_writer.hpp"
#include "src/report/build_info.hpp"

namespace gearopt::analysis {

namespace {

using report::ChartUnit;
using report::GearFit;
using report::ModelCheck;
using report::Trace;
namespace fs = std::filesystem;
// The likely sign flip: most deviations negative while the largest fitted deviation stays
// below a tenth of the chart's largest magnitude (a relief fit of a flipped chart is ~0).
constexpr double kMostlyNegative = 0.5;
constexpr double kNoRelief = 0.1;

YAML::Node nameList(const std::vector<std::string>& names) {
  YAML::Node list(YAML::NodeType::Sequence);
  for (const auto& n : names) list.push_back(n);
  return list;
}

// modification.<gear>.covariance in the model's units over the identifiable parameters (the
// fit's own uncertainty plus the tooth-to-tooth spread); returns what was written, for the
// summary.
std::string setCovariance(io::ModelTree& tree, const std::string& p, const GearFit& fit, UnitSystem units,
                          const io::Origin& origin) {
  const optim::TraceFits& f = fit.fits;
  std::vector<std::size_t> kept;
  std::vector<std::string> names, held;
  for (std::size_t i = 0; i < f.parameterNames.size(); ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    if (f.identifiable[i] && std::isfinite(f.covariance(ii, ii))) {
      kept.push_back(i);
      names.push_back(f.parameterNames[i]);
    } else {
      held.push_back(f.parameterNames[i]);
    }
  }
  if (!names.empty()) {
    tree.setNode(p + "covariance.parameters", nameList(names), origin);
    YAML::Node matrix(YAML::NodeType::Sequence);
    for (const std::size_t i : kept) {
      YAML::Node row(YAML::NodeType::Sequence);
      for (const std::size_t j : kept) {
        // Symmetric to the bit: the upper triangle's value both ways.
        const auto a = static_cast<Eigen::Index>(std::min(i, j)), b = static_cast<Eigen::Index>(std::max(i, j));
        const double si = f.covariance(a, b);
        const double factor = io::fittedParameterSiFactor(f.parameterNames[i], units) *
                              io::fittedParameterSiFactor(f.parameterNames[j], units);
        row.push_back(io::formatReal(si / factor));
      }
      matrix.push_back(row);
    }
    tree.setNode(p + "covariance.matrix", matrix, origin);
  }
  if (!held.empty()) tree.setNode(p + "covariance.not_identifiable", nameList(held), origin);
  std::string note = fit.name + ": covariance over " + std::to_string(names.size()) + " parameters (" +
                     (fit.several() ? "fit of the mean + spread of " + std::to_string(fit.traces.size()) + " teeth"
                                    : "the fit's uncertainty") +
                     ")";
  if (!held.empty()) note += ", " + std::to_string(held.size()) + " not identifiable left out";
  return note;
}

// A copy of the model's tree with each fitted gear's modification replaced by type fitted, in
// the model's own units.
std::string fittedModelYaml(const io::LoadedModel& model, const std::vector<GearFit>& fits, const std::string& header,
                            std::vector<std::string>& notes) {
  io::ModelTree tree = model.tree.clone();
  const UnitSystem units = model.system.units;
  const double perMetre = 1.0 / io::siFactor(io::Quantity::Deviation, units);  // amounts and knots: µm in metric
  io::Origin origin;
  origin.option = "gearopt fit-profile";
  for (const auto& fit : fits) {
    const std::string p = "modification." + fit.name + ".";
    for (const char* key : {"start_percent", "start_roll_deg", "start_diameter", "start_length", "amount", "scale", "points", "fitted_shape",
                            "tip_start_roll_deg", "tip_end_roll_deg", "tip_amount", "tip_exponent",
                            "root_start_roll_deg", "root_end_roll_deg", "root_amount", "root_exponent", "blend_deg",
                            "spline_knots", "covariance"}) {
      tree.erase(p + key);
    }
    const FittedModification& m = fit.fits.modification;
    tree.setScalar(p + "type", "fitted", origin);
    const auto set = [&](const std::string& key, double value) { tree.setScalar(p + key, io::formatReal(value), origin); };
    if (m.shape == FittedShape::Spline) {
      tree.setScalar(p + "fitted_shape", "spline", origin);
      YAML::Node knots(YAML::NodeType::Sequence);
      for (const auto& k : m.knots) {
        YAML::Node pair(YAML::NodeType::Sequence);
        pair.push_back(io::formatReal(k.rollAngle * kDegPerRad));
        pair.push_back(io::formatReal(k.deviation * perMetre));
        knots.push_back(pair);
      }
      tree.setNode(p + "spline_knots", knots, origin);
    } else {
      tree.setScalar(p + "fitted_shape", "tip-root", origin);
      for (const auto& [prefix, relief] : {std::pair{"tip_", m.tip}, std::pair{"root_", m.root}}) {
        const std::string r(prefix);
        set(r + "start_roll_deg", relief.startRoll * kDegPerRad);
        set(r + "end_roll_deg", relief.endRoll * kDegPerRad);
        set(r + "amount", relief.amount * perMetre);
        set(r + "exponent", relief.exponent);
      }
      set("blend_deg", m.blendWidth * kDegPerRad);
    }
    notes.push_back(setCovariance(tree, p, fit, units, origin));
  }
  return io::writeYamlModel(tree, header);
}

double stePtp(const MeshTables& tables, const GearSystem& system, const io::ModelTree& tree, double torque,
              const std::string& what) {
  const StaticResult r =
      io::withModelErrors(tree, [&] { return solveStatic(tables, resolveModification(system, tables, torque), torque); });
  if (const auto problem = staticResultProblem(r)) throw NumericalFailure(*problem + " " + what);
  return r.stePtp;
}

ModelCheck checkModel(const FitRequest& options, const std::vector<GearFit>& fits, const fs::path& folder,
                      const io::LoadedModel& model) {
  ModelCheck check;
  const fs::path modelPath(options.writeModel);
  const GearSystem& system = model.system;
  check.name = modelPath.filename().string();
  check.units = system.units;
  check.torque = system.torque;
  check.written = folder / (modelPath.stem().string() + "-fitted.yaml");
  for (const auto& fit : fits) {
    const auto g = static_cast<std::size_t>(fit.chart->gear);
    check.replaced.push_back(fit.name + " (was " + std::string(modificationTypeName(system.modification[g].type)) + ")");
  }
  const std::string header = "Written by gearopt " + std::string(GEAROPT_VERSION) + " fit-profile from " +
                             check.name + ": the modification of the fitted gears\nfitted to " +
                             fs::path(options.chart).filename().string() + " (shape " + options.shape + ", loss " +
                             options.loss + ")";
  check.yaml = fittedModelYaml(model, fits, header, check.covarianceNotes);
  // Read the written model back, as `gearopt static` will: what is checked is what is written.
  const io::ModelTree reread = io::parseYamlModel(check.yaml, check.written.string());
  const GearSystem fitted = io::buildGearSystem(reread);
  check.tables = io::withModelErrors(model.tree, [&] { return buildMeshTables(system, buildGeometry(system)); });
  check.steOriginal = stePtp(check.tables, system, model.tree, check.torque, "with the model's own modification");
  check.steFitted = stePtp(check.tables, fitted, reread, check.torque, "with the fitted modification");
  return check;
}

// ---- Reading ----------------------------------------------------------------------------------

io::ChartReadOptions readOptions(const FitRequest& options) {
  io::ChartReadOptions r;
  if (!options.x.empty()) r.x = io::parseChartAxis(options.x);
  if (!options.y.empty()) r.y = options.y;
  if (!options.gear.empty()) r.gear = options.gear == "gear" ? 1 : 0;
  if (!options.delimiter.empty()) r.delimiter = io::parseDelimiter(options.delimiter);
  if (!options.sign.empty()) r.sign = io::parseDeviationSign(options.sign);
  if (!options.columns.empty()) {
    std::string problem;
    const auto mapping = io::parseColumnMapping(options.columns, &problem);
    if (!mapping) throw InputError(problem);
    r.columns = *mapping;
  }
  return r;
}

// The gear system for roll-length and diameter axes and for --write-model: one model, named by
// --model or --write-model.
std::optional<io::LoadedModel> loadChartModel(const FitRequest& options) {
  if (!options.model.empty() && !options.writeModel.empty()) {
    std::error_code ignored;
    if (fs::weakly_canonical(options.model, ignored) != fs::weakly_canonical(options.writeModel, ignored)) {
      throw InputError("--write-model " + options.writeModel + ": write_model = " + options.writeModel +
                       ": not the model --model names, " + options.model +
                       " (expected one gear system: --write-model alone serves as --model too)");
    }
  }
  const std::string path = options.model.empty() ? options.writeModel : options.model;
  if (path.empty()) return std::nullopt;
  return io::loadModel(path);
}

// Most deviations negative and no relief fitted: the chart likely plots relief negative.
std::optional<std::string> signFlipProblem(const GearFit& fit, const ChartUnit& u) {
  std::size_t negative = 0, n = 0;
  double largest = 0.0, lowest = 0.0, fittedMax = -std::numeric_limits<double>::infinity();
  for (const auto& t : fit.traces) {
    for (const auto& p : t.points) {
      ++n;
      negative += p.deviation < 0.0 ? 1 : 0;
      largest = std::max(largest, std::fabs(p.deviation));
      lowest = std::min(lowest, p.deviation);
      fittedMax = std::max(fittedMax, fit.fits.curve->at(p.roll));
    }
  }
  if (!(static_cast<double>(negative) > kMostlyNegative * static_cast<double>(n)) || !(fittedMax < kNoRelief * largest)) {
    return std::nullopt;
  }
  return std::to_string(negative) + " of " + std::to_string(n) + " " + fit.name +
         " deviations are negative and the fit finds no relief (largest fitted deviation " +
         u.text(std::max(fittedMax, 0.0), 3) + ", the chart's down to " + u.text(lowest, 3) +
         "): the chart likely plots removed material as negative";
}

}  // namespace

FitResult fitProfile(const FitRequest& options, const Destination& destination) {
  FitResult result;
  result.request = options;
  const auto shape = optim::parseFitShape(options.shape);
  if (!shape) throw InputError("shape = " + options.shape + ": unknown shape (expected tip-root, spline or auto)");
  const auto loss = optim::parseRobustLoss(options.loss);
  if (!loss) throw InputError("loss = " + options.loss + ": unknown loss (expected cauchy, huber or none)");
  optim::quietSolverLogging();
  optim::ProfileFitOptions fitOptions;
  fitOptions.shape = *shape;
  fitOptions.loss = *loss;
  result.chart = std::make_unique<io::ProfileChart>(io::readProfileChart(options.chart, readOptions(options)));
  io::ProfileChart& chart = *result.chart;
  result.model = loadChartModel(options);
  const std::optional<io::LoadedModel>& model = result.model;
  io::ChartResolveOptions resolve;
  resolve.minimumPoints = optim::minimumPoints(fitOptions.shape);
  resolve.shapeName = std::string(optim::fitShapeName(fitOptions.shape));
  if (model) {
    const MeshGeometry geometry =
        io::withModelErrors(model->tree, [&] { return buildGeometry(model->system); });
    resolve.baseRadius = std::array<double, 2>{geometry.pinion.baseRadius, geometry.gear.baseRadius};
  }
  io::resolveProfileChart(chart, resolve);
  result.unit = ChartUnit{chart.unitLabel, chart.unitSuffix, chart.metresPerUnit};
  const ChartUnit& unit = result.unit;
  if (options.lossScale) {
    fitOptions.lossScale =
        positiveArgument(options.names.lossScale, "loss_scale", *options.lossScale, chart.unitLabel) *
        chart.metresPerUnit;
  }

  std::vector<GearFit>& fits = result.fits;
  std::vector<std::string>& warnings = result.warnings;
  std::vector<std::string> signProblems;
  for (const auto& gear : chart.gears) {
    GearFit fit;
    fit.chart = &gear;
    fit.name = std::string(io::kGearNames[gear.gear]);
    fit.traces.resize(gear.teeth.size());
    for (std::size_t t = 0; t < gear.teeth.size(); ++t) fit.traces[t].label = gear.teeth[t];
    for (const auto& p : gear.points) {
      Trace& trace = fit.traces[static_cast<std::size_t>(p.trace)];
      trace.all.push_back(&p);
      if (!p.evaluated) {
        ++fit.outside;
        continue;
      }
      trace.evaluated.push_back(&p);
      trace.points.push_back({p.rollDeg / kDegPerRad, p.deviation * chart.metresPerUnit, p.weight});
    }
    std::vector<std::vector<optim::ChartPoint>> traces;
    for (const auto& t : fit.traces) traces.push_back(t.points);
    fit.fits = optim::fitProfileTraces(traces, fitOptions);
    if (!fit.fits.converged) throw NumericalFailure(fit.name + ": " + fit.fits.failure);
    for (std::size_t t = 0; t < fit.traces.size(); ++t) {
      if (const auto problem = nonFinite(fit.fitOf(t).fitted, fit.name + " fitted deviation")) {
        throw NumericalFailure(*problem);
      }
    }
    for (std::size_t t = 0; t < fit.traces.size(); ++t) {
      const std::size_t used = fit.fitOf(t).pointsFitted, all = fit.traces[t].points.size();
      if (used < all) {
        warnings.push_back(fit.name + (fit.traces.size() > 1 ? " tooth " + fit.traces[t].label : std::string()) +
                           ": fitted on " + std::to_string(used) + " of its " + std::to_string(all) +
                           " points, evenly spaced (at most " + std::to_string(optim::kMaxFitPoints) +
                           " per trace); the residuals are every point's");
      }
    }
    if (const auto flip = signFlipProblem(fit, unit)) {
      if (chart.signSource == "default") {
        signProblems.push_back(*flip);
      } else {
        warnings.push_back(*flip + "; the chart's sign is " + std::string(io::deviationSignName(chart.sign)) + " (" +
                           chart.signSource + ")");
      }
    }
    fits.push_back(std::move(fit));
  }
  if (!signProblems.empty()) {
    std::vector<std::string> messages;
    const std::string fix = chart.format == io::ChartFormat::Mod ? "a first line \"sign removed-negative\""
                                                                  : "a line sign,removed-negative before the header";
    for (const auto& p : signProblems) {
      messages.push_back(chart.file + ":" + std::to_string(chart.headerLine) + ": " +
                         io::problemText("sign", "removed-positive (default)", p,
                                         "--sign removed-negative or " + fix +
                                             "; --sign removed-positive if the negative values are material added"));
    }
    throw InputError(messages);
  }

  result.folder = destination.folder.empty() ? fs::path("results") / options.chart.stem() / "fit-profile"
                                             : destination.folder;
  if (!options.writeModel.empty()) result.check = checkModel(options, fits, result.folder, *model);

  return result;
}

Outputs fitOutputs(const FitResult& result, const Destination& destination) {
  const FitRequest& options = result.request;
  const io::ProfileChart& chart = *result.chart;
  const std::vector<GearFit>& fits = result.fits;
  const std::optional<ModelCheck>& check = result.check;
  const ChartUnit& unit = result.unit;
  const std::vector<std::string>& warnings = result.warnings;
  const fs::path& folder = result.folder;
  const std::optional<io::LoadedModel>& model = result.model;
  Json json;
  json["chart"] = fs::path(chart.file).filename().string();
  json["format"] = chart.format == io::ChartFormat::Mod ? "mod" : "csv";
  json["chart_unit"] = chart.unitSuffix;
  json["abscissa"] = io::chartAxisName(chart.axis);
  json["sign"] = {{"chart", io::deviationSignName(chart.sign)},
                  {"source", chart.signSource},
                  {"fitted", "removed-positive"}};
  if (chart.format == io::ChartFormat::Csv) {
    const io::ChartDialect& d = chart.dialect;
    json["dialect"] = {{"delimiter", io::delimiterName(d.delimiter)}, {"delimiter_detected", d.delimiterDetected},
                       {"byte_order_mark", d.byteOrderMark},          {"crlf", d.crlf},
                       {"quoted", d.quoted},                          {"decimal_comma", d.decimalComma},
                       {"header", d.header},                          {"tooth_column", chart.toothColumn}};
  }
  json["shape"] = options.shape;
  json["loss"] = options.loss;
  Json gears = Json::object();
  for (const auto& fit : fits) gears[fit.name] = gearJson(fit);
  json["gears"] = gears;
  json["warnings"] = warnings;
  if (check) {
    json["model_check"] = {{"model", check->name},
                           {"torque_Nm", check->torque},
                           {"ste_ptp_original_m", check->steOriginal},
                           {"ste_ptp_fitted_m", check->steFitted},
                           {"relative_change", (check->steFitted - check->steOriginal) / check->steOriginal}};
  }
  std::vector<report::OutputFile> files{{folder / "fit_points.csv", pointsCsv(chart, fits, unit)},
                                        {folder / "fitted_profile.csv", meshCsv(fits, unit, check ? &*check : nullptr)}};
  if (check) files.push_back({check->written, check->yaml});
  Json run;
  run["seconds"] = secondsSince(destination.start);
  report::addBuildInfo(run);
  run["chart_path"] = absolutePath(options.chart);
  run["out_dir"] = absolutePath(folder);
  if (model) run["model_path"] = absolutePath(options.model.empty() ? options.writeModel : options.model);
  if (check) run["written_model"] = absolutePath(check->written);
  addJsonPath(run, destination);
  json["interrupted"] = false;
  json["run"] = run;

  Outputs out;
  out.document = std::move(json);
  out.files = std::move(files);
  out.summary = report::fitSummary(chart, fits, {options.shape, options.loss, options.x, options.y,
                                                 options.model.empty() ? options.writeModel : options.model},
                                   unit, check ? &*check : nullptr, folder, warnings);
  return out;
}

}  // namespace gearopt::analysis
