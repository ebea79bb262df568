#include "src/cli/commands.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <ostream>
#include <stdexcept>

#include "models/dynamic_analysis.hpp"
#include "models/geometry.hpp"
#include "models/static_analysis.hpp"
#include "src/cli/result_checks.hpp"
#include "src/io/input_error.hpp"
#include "src/io/model_loader.hpp"
#include "src/io/numbers.hpp"
#include "src/io/system_builder.hpp"
#include "src/io/units.hpp"
#include "src/io/yaml_writer.hpp"
#include "src/report/harris_report.hpp"
#include "src/report/model_json.hpp"
#include "src/report/output_files.hpp"
#include "src/report/static_report.hpp"

namespace gearopt::cli {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// A result the physics could not deliver: no convergence, NaN or infinity (exit code 3).
class NumericalFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Runs a command body and turns its failures into the contract's messages and exit codes.
int guarded(std::ostream& err, const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& error) {
    for (const auto& message : error.messages()) err << message << '\n';
    return kBadInput;
  } catch (const report::OutputError& error) {
    err << error.what() << '\n';
    return kBadInput;
  } catch (const NumericalFailure& error) {
    err << "numerical failure: " << error.what() << '\n';
    return kNumericalFailure;
  } catch (const std::exception& error) {
    err << "gearopt: internal error: " << error.what() << '\n';
    return kInternalError;
  }
}

io::LoadOptions loadOptions(const CommonOptions& options) {
  io::LoadOptions load;
  load.overrides = options.sets;
  if (!options.mod.empty()) load.modFile = options.mod;
  return load;
}

// Physics failures of the model itself (impossible geometry) are input errors: point at the file.
template <typename F>
auto withModelErrors(const io::ModelTree& tree, F&& compute) {
  try {
    return compute();
  } catch (const ModelError& error) {
    throw InputError(io::modelErrorMessage(tree, error));
  }
}

// A torque option in the model's units, to N·m.
double torqueOption(const std::string& option, double value, UnitSystem units) {
  if (!(std::isfinite(value) && value > 0.0)) {
    const std::string unit(io::unitLabel(io::Quantity::Torque, units));
    throw InputError(option + " " + io::formatNumber(value) + ": " +
                     io::problemText("torque", io::formatNumber(value), "out of range", "a number > 0 " + unit));
  }
  return value * io::siFactor(io::Quantity::Torque, units);
}

// A result is only reported if the solver converged and every number in it is finite.
void requireSound(const StaticResult& result, const std::string& context) {
  if (const auto problem = staticResultProblem(result)) throw NumericalFailure(*problem + " " + context);
}

std::string torqueText(double torque, UnitSystem units) {
  return "at " + io::formatNumber(torque / io::siFactor(io::Quantity::Torque, units)) + " " +
         std::string(io::unitLabel(io::Quantity::Torque, units));
}

fs::path outputFolder(const CommonOptions& options, const std::string& subcommand) {
  if (!options.out.empty()) return options.out;
  return fs::path("results") / fs::path(options.model).stem() / subcommand;
}

std::string absolutePath(const fs::path& path) {
  std::error_code error;
  const auto full = fs::absolute(path, error);
  return (error ? path : full).lexically_normal().string();
}

Json runJson(const CommonOptions& options, const fs::path& folder, double seconds) {
  Json run;
  run["seconds"] = seconds;
  run["gearopt_version"] = GEAROPT_VERSION;
  run["model_path"] = absolutePath(options.model);
  run["out_dir"] = absolutePath(folder);
  if (!options.json.empty() && options.json != "-") run["json_path"] = absolutePath(options.json);
  return run;
}

// Writes the files (JSON among them unless it goes to standard output), then prints.
void deliver(const CommonOptions& options, std::vector<report::OutputFile> files, const Json& json,
             const std::string& summary, std::ostream& out, std::ostream& err) {
  const std::string jsonText = json.dump(2) + "\n";
  const bool jsonToStdout = options.json == "-";
  if (!options.json.empty() && !jsonToStdout) files.push_back({options.json, jsonText});
  report::writeFiles(files);
  if (!options.quiet) (jsonToStdout ? err : out) << summary;
  if (jsonToStdout) out << jsonText;
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int runStatic(const StaticOptions& options, std::ostream& out, std::ostream& err) {
  return guarded(err, [&] {
    const auto start = std::chrono::steady_clock::now();
    const io::LoadedModel model = io::loadModel(options.common.model, loadOptions(options.common));
    const GearSystem& system = model.system;
    const double torque = options.torque ? torqueOption("--torque", *options.torque, system.units) : system.torque;
    const MeshTables tables = withModelErrors(model.tree, [&] {
      return buildMeshTables(system, buildGeometry(system));
    });
    const Modification modification =
        withModelErrors(model.tree, [&] { return resolveModification(system, tables, torque); });
    const StaticResult result = withModelErrors(model.tree, [&] { return solveStatic(tables, modification, torque); });
    requireSound(result, torqueText(torque, system.units));
    const std::vector<double> frequencies = withModelErrors(
        model.tree, [&] { return naturalFrequencies(system, tables.geometry, result.meanMeshStiffness); });
    if (const auto problem = nonFinite(frequencies, "natural frequency")) throw NumericalFailure(*problem);

    const report::StaticReport report{fs::path(options.common.model).filename().string(), system, tables,
                                      modification, result, frequencies};
    const fs::path folder = outputFolder(options.common, "static");
    Json json = report::staticJson(report);
    json["run"] = runJson(options.common, folder, secondsSince(start));
    deliver(options.common, report::staticCsvFiles(report, folder), json, report::staticSummary(report), out, err);
    return kOk;
  });
}

int runHarris(const HarrisOptions& options, std::ostream& out, std::ostream& err) {
  return guarded(err, [&] {
    const auto start = std::chrono::steady_clock::now();
    const io::LoadedModel model = io::loadModel(options.common.model, loadOptions(options.common));
    const GearSystem& system = model.system;
    std::vector<double> torques;
    for (const double t : options.torques) torques.push_back(torqueOption("--torques", t, system.units));
    // The tables do not depend on torque; the modification may (conventional relief).
    const MeshTables tables = withModelErrors(model.tree, [&] {
      return buildMeshTables(system, buildGeometry(system));
    });
    std::vector<StaticResult> results;
    for (const double torque : torques) {
      results.push_back(withModelErrors(model.tree, [&] {
        return solveStatic(tables, resolveModification(system, tables, torque), torque);
      }));
      requireSound(results.back(), torqueText(torque, system.units));
    }
    const report::HarrisReport report{fs::path(options.common.model).filename().string(), system, results};
    const fs::path folder = outputFolder(options.common, "harris");
    Json json = report::harrisJson(report);
    json["run"] = runJson(options.common, folder, secondsSince(start));
    deliver(options.common, report::harrisCsvFiles(report, folder), json, report::harrisSummary(report), out, err);
    return kOk;
  });
}

int runConvert(const CommonOptions& options, std::ostream& out, std::ostream& err) {
  return guarded(err, [&] {
    const io::LoadedModel model = io::loadModel(options.model, loadOptions(options));
    const fs::path source(options.model);
    std::string header = "Converted by gearopt " + std::string(GEAROPT_VERSION) + " from " +
                         source.filename().string() +
                         (model.tree.format == io::ModelFormat::Legacy
                              ? " (DANST-PC 50-line input format);\ncomments give each value's unit and its DANST-PC "
                                "name and line there"
                              : "");
    for (const auto& set : options.sets) header += "\nwith --set " + set;
    if (!options.mod.empty()) header += "\nwith --mod " + fs::path(options.mod).filename().string();
    const std::string yaml = io::writeYamlModel(model.tree, header);
    std::vector<report::OutputFile> files;
    if (!options.out.empty()) files.push_back({fs::path(options.out) / (source.stem().string() + ".yaml"), yaml});
    Json json = report::systemJson(model.system);
    deliver(options, std::move(files), json, yaml, out, err);
    return kOk;
  });
}

}  // namespace gearopt::cli
