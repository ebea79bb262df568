// gearopt fit-profile's output: the per-gear fits as the computation holds them, and what it
// writes of them (fit_points.csv, fitted_profile.csv, the JSON's per-gear object, the summary). The
// computation itself (reading, fitting, the written model) is src/analysis/fit_profile.cpp.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "models/static_analysis.hpp"
#include "optim/profile_fit.hpp"
#include "src/io/profile_chart.hpp"
#include "src/io/text.hpp"

namespace gearopt::report {

// One measured tooth's trace of a gear (the whole gear's chart without a tooth column).
struct Trace {
  std::string label;
  std::vector<const io::ChartSample*> all;        // file order
  std::vector<const io::ChartSample*> evaluated;  // inside the evaluation range: fitted
  std::vector<optim::ChartPoint> points;          // the evaluated ones in SI
};

struct GearFit {
  const io::GearChart* chart = nullptr;
  std::string name;  // pinion or gear
  std::vector<Trace> traces;
  optim::TraceFits fits;
  std::size_t outside = 0;  // points outside the evaluation range
  bool several() const { return traces.size() > 1; }
  const optim::ProfileFit& fitOf(std::size_t trace) const { return fits.traces[trace].best; }
  std::size_t evaluated() const {
    std::size_t n = 0;
    for (const auto& t : traces) n += t.points.size();
    return n;
  }
};

// The chart's deviation unit, for the summary and the CSV files.
struct ChartUnit {
  std::string label, suffix;
  double metres = 1.0;
  double of(double si) const { return si / metres; }
  std::string text(double si, int digits = 4) const { return io::significant(of(si), digits) + " " + label; }
};

struct ModelCheck {
  std::string name;      // the model file's name
  std::filesystem::path written;  // DIR/<stem>-fitted.yaml
  std::string yaml;
  UnitSystem units = UnitSystem::English;
  double torque = 0.0;   // N·m, the model's
  double steOriginal = 0.0, steFitted = 0.0;
  std::vector<std::string> replaced;  // "pinion (was digitised)"
  MeshTables tables;
  std::vector<std::string> covarianceNotes;  // "pinion: covariance over 4 parameters"
};

// Every chart point, fitted or outside the evaluation range, with its tooth's fitted value.
std::string pointsCsv(const io::ProfileChart& chart, const std::vector<GearFit>& fits, const ChartUnit& u);

// The gear's fitted curve where the evaluator samples it (every mesh position with a model,
// evenly across the chart without), beside the chart's own linear interpolation.
std::string meshCsv(const std::vector<GearFit>& fits, const ChartUnit& u, const ModelCheck* check);

// The JSON's per-gear object (CONTRACT.md fit-profile; docs: fit-profile output).
nlohmann::ordered_json gearJson(const GearFit& gear);

// How the chart was read and fitted, as the summary says it.
struct FitSettings {
  std::string shape;  // tip-root, spline or auto
  std::string loss;   // cauchy, huber or none
  std::string x, y;   // a header-less chart's columns (--x, --y)
  std::string model;  // the model whose base radii convert the abscissa
};

// The human summary: dialect, abscissa, sign convention, per gear the fit (or the teeth's mean,
// spread and each tooth), what the chart cannot determine, the model check.
std::string fitSummary(const io::ProfileChart& chart, const std::vector<GearFit>& fits, const FitSettings& options,
                       const ChartUnit& u, const ModelCheck* check, const std::filesystem::path& folder,
                       const std::vector<std::string>& warnings);

}  // namespace gearopt::report
