// The charts of `gearopt report`: the unmodified gears, the static, the dynamic and (with a duty
// cycle or tolerances) the robust optimum overlaid on one chart each (one colour per design, in
// that order: kSeriesColours[0], [1], [2], [3]), built with the DANST chart functions of plots.hpp
// from the ComparisonReport's results; then the robust-design charts of robust_charts.hpp.
#pragma once

#include <string>
#include <vector>

#include "models/geometry.hpp"
#include "models/static_analysis.hpp"
#include "src/report/chart.hpp"
#include "src/report/comparison_report.hpp"
#include "src/report/report_document.hpp"

namespace gearopt::report {

struct ReportChart {
  std::string name;     // file stem: "static_transmission_error" → static_transmission_error.png
  std::string heading;  // "Static transmission error over one mesh cycle"
  std::string caption;  // what it shows, in the report's words
  Chart chart;
};

// In the report's order: profile_modification, static_transmission_error, harris_map,
// dynamic_factor_speed_survey (speeds without a periodic steady state are gaps),
// dynamic_and_static_load (at the model's design speed, ComparisonReport::designSpeed); with
// ComparisonReport::robust robust_ste_distribution (each design's objective per duty-cycle torque
// over the tolerance samples) and robust_dynamic_factor_distribution (its max dynamic factor per
// speed of the band); with ComparisonReport::pareto pareto_front (the four designs marked).
std::vector<ReportChart> comparisonCharts(const ComparisonReport& report, const MeshGeometry& geometry,
                                          const MeshTables& tables);

// The robust-design and Pareto charts alone, appended to `charts`.
void robustCharts(const ComparisonReport& report, const std::string& subtitle, std::vector<ReportChart>& charts);

// Each chart rendered to PNG (kChartWidth × kChartHeight), as a figure of the report; at a signal
// (drawingStopped) the figures drawn so far.
std::vector<Figure> renderFigures(const std::vector<ReportChart>& charts);

}  // namespace gearopt::report
