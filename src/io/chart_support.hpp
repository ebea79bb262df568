// What the profile chart readers share (chart_mod_reader.cpp: DANST-PC .MOD charts;
// chart_csv_reader.cpp: CSV charts; profile_chart.cpp: the entry points, axes and evaluation
// range): the abscissa and deviation units, gear names. Internal to src/io.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "src/io/profile_chart.hpp"
#include "src/io/units.hpp"

namespace gearopt::io::chart {

std::string lower(std::string text);
// `text` without its leading and trailing blanks and tabs.
std::string trimmed(std::string_view text);
// The unit in a header cell's brackets or parentheses ("Diameter [mm]" → mm, "µm" → um), if any.
std::optional<std::string> bracketUnit(const std::string& cell);
// A header cell as GearOpt's column name: lower case, words joined by underscores and a unit in
// brackets or parentheses appended: "Diameter [mm]" → diameter_mm, "Roll angle (°)" →
// roll_angle_deg, "Deviation [µm]" → deviation_um.
std::string canonicalColumn(const std::string& cell);
// "(3 points)".
std::string pointsText(std::size_t n);

struct AxisInfo {
  ChartAxis axis;
  const char* name;
  double metres;  // per unit; 0 for degrees
};
inline constexpr AxisInfo kAxes[] = {{ChartAxis::RollAngleDeg, "roll_angle_deg", 0.0},
                                     {ChartAxis::RollLengthMm, "roll_length_mm", 1e-3},
                                     {ChartAxis::RollLengthIn, "roll_length_in", kMetresPerInch},
                                     {ChartAxis::DiameterMm, "diameter_mm", 1e-3},
                                     {ChartAxis::DiameterIn, "diameter_in", kMetresPerInch}};
inline constexpr const char* kAxisList = "roll_angle_deg, roll_length_mm, roll_length_in, diameter_mm or diameter_in";
const AxisInfo& axisInfo(ChartAxis axis);
bool isDiameter(ChartAxis a);
std::string axisUnit(ChartAxis a);

struct DeviationUnit {
  const char* suffix;
  const char* label;
  double metres;
};
inline constexpr DeviationUnit kUnits[] = {
    {"in", "in", kMetresPerInch}, {"mm", "mm", 1e-3}, {"um", "µm", 1e-6}, {"m", "m", 1.0}};
// The unit of a deviation column ("deviation_um"); nullptr if none.
const DeviationUnit* deviationUnit(std::string_view column);

// 0 for "pinion", 1 for "gear".
std::optional<int> gearIndex(std::string_view name);

ProfileChart readMod(const std::filesystem::path& file, const ChartReadOptions& options);
ProfileChart readCsv(const std::filesystem::path& file, const ChartReadOptions& options);

}  // namespace gearopt::io::chart
