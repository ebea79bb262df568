// What the comparison's text and page share (comparison_summary.cpp, comparison_page.cpp): the
// table of the designs, the notes on the dynamic optimum, the plateau, the robust optimum and
// the survey, and the number formats. Internal to src/report.
#pragma once

#include <string>
#include <vector>

#include "src/io/display_units.hpp"
#include "src/report/comparison_report.hpp"

namespace gearopt::report::comparison {

// The table both the summary and the Markdown report show: one row per quantity, one column per
// design, in `units` (the summary's).
struct Row {
  std::string label;
  std::vector<std::string> cells;
};

std::string num(double value, int digits = 5);
std::string rpmText(double rpm);
std::string torqueLabel(double torque, const io::Unit& unit);
// "6000–10000 rpm (7 points)", the values × factor.
std::string rangeText(const std::vector<double>& values, const std::string& unit, double factor = 1.0);
// "p95 of 16 samples".
std::string statisticText(const RobustComparison& robust);

// One row per quantity, one column per design, in `u` (the summary's units).
std::vector<Row> tableRows(const ComparisonReport& r, const io::UnitSet& u);

std::string plateauNote(const ComparisonReport& r);
// How the robust optimum was found, in words.
std::string robustNote(const ComparisonReport& r);
// What happened to the dynamic optimum, in words.
std::string dynamicNote(const ComparisonReport& r);
// Which speeds reached no orbit, per design (band, table and survey); empty when all did.
std::string surveyGaps(const ComparisonReport& r);

}  // namespace gearopt::report::comparison
