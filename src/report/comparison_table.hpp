// What the comparison's text and page share (comparison_summary.cpp, comparison_page.cpp): the
// table of the designs, the notes on the dynamic optimum, the plateau, the robust optimum and
// the survey, and the number formats. Internal to src/report.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "src/io/display_units.hpp"
#include "src/report/comparison_report.hpp"

namespace gearopt::report::comparison {

// The table both the summary and the Markdown report show: one row per quantity, one column per
// design, in `units` (the summary's). A row with `rank` values (one per design, SI) marks its best
// design: the lowest, or the highest with `higherIsBetter` (safety factors); equal ones alike.
struct Row {
  std::string label;
  std::vector<std::string> cells;
  std::vector<double> rank;
  bool higherIsBetter = false;
};

// Which cells of a row hold its best value (within 1e-9 of it, relatively).
std::vector<bool> bestCells(const Row& row);
// The mode a cost's table rows name: the gear-pair mode (the one the mesh excites most).
const DriveMode* gearPairMode(const DesignCost& c);
// "pinion / gear" in `unit`.
std::string gearsText(const std::array<double, 2>& v, const io::Unit& unit, int digits = 5);
// The dynamic optimum's objective in words, for labels: "dynamic load factor (max tooth load / W)".
std::string dynamicLabel(optim::ObjectiveKind kind);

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
// The verdict the report opens with: which design is quietest, which carries least, which is
// robust, and what each relief costs against the unmodified gears.
std::string verdictText(const ComparisonReport& r);
// The warnings a comparison owes: resonances moved into the band, root stress raised by a relief,
// an optimum that gains less than its search's noise.
std::vector<std::string> warningLines(const ComparisonReport& r);
// A design's survey peaks: speed, value and the resonance it is (dynamic_report's peakLines).
std::string peaksText(const DesignEvaluation& d, const io::UnitSet& u);
// The drawing spec as rows: one row per quantity, one column per gear.
std::vector<std::array<std::string, 3>> drawingRows(const ComparisonReport& r);
// The drawing spec in words: the band's target and how it was found.
std::string drawingNote(const ComparisonReport& r);

}  // namespace gearopt::report::comparison
