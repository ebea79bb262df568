// `fit-profile`: digitised profile charts (.MOD or CSV) fitted into smooth modifications per gear
// (optim/profile_fit.hpp): tip-root relief or a smoothing spline, with a robust loss; with a model,
// its base radii convert roll lengths and diameters, and the fitted model it writes is checked by
// its static PTP STE against the model's own.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "src/analysis/analysis.hpp"
#include "src/analysis/arguments.hpp"
#include "src/io/model_loader.hpp"
#include "src/io/profile_chart.hpp"
#include "src/report/fit_report.hpp"

namespace gearopt::analysis {

struct FitRequest {
  std::filesystem::path chart;
  std::string shape = "tip-root";   // tip-root, spline or auto
  std::string loss = "cauchy";      // huber, cauchy or none
  std::optional<double> lossScale;  // in the chart's deviation unit
  std::string writeModel;           // write <stem>-fitted.yaml: this model with the fitted modification
  std::string model;                // the model of the base radii (roll-length and diameter abscissas)
  std::string x, y;                 // a header-less chart's abscissa and deviation columns
  std::string gear;                 // pinion or gear: a chart without a gear column
  std::string delimiter;            // ",", ";", "tab" (detected without)
  std::string sign;                 // removed-positive or removed-negative
  std::string columns;              // x=NAME,y=NAME[,gear=,tooth=,weight=]: the file's own column names
  ArgumentNames names;
};

struct FitResult {
  FitRequest request;
  std::unique_ptr<io::ProfileChart> chart;  // on the heap: the fits point into it
  std::optional<io::LoadedModel> model;
  std::vector<report::GearFit> fits;
  report::ChartUnit unit;
  std::vector<std::string> warnings;
  std::filesystem::path folder;             // where the files go
  std::optional<report::ModelCheck> check;  // with writeModel
};

// InputError for a bad chart, argument or model (and a chart that likely plots relief negative
// without saying so); NumericalFailure when a fit does not converge.
FitResult fitProfile(const FitRequest& request, const Destination& destination);

// fit_points.csv, fitted_profile.csv, the fitted model, the document (with "run") and the summary.
Outputs fitOutputs(const FitResult& result, const Destination& destination);

}  // namespace gearopt::analysis
