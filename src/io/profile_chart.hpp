// Profile charts for gearopt fit-profile: deviation from the involute per gear, as a DANST-PC
// .MOD file (manual, "USER-DIGITIZED PROFILE"; read by src/io/digitised_profile, which also
// takes a `sign` line) or as a delimited text file (src/io/csv_records: BOM, quotes, `,` `;` or
// tab, decimal commas with `;` or tab, CRLF):
//
//   # comment lines start with '#'; blank lines are skipped
//   scale,72.46e-6            optional, before the header: the .MOD chart scale factor
//   scale,gear,72.46e-6       ... or for one gear
//   sign,removed-negative     optional: removed material is plotted negative (default positive)
//   evaluation_range,pinion,8,34          optional: only points in [8, 34] (the x axis's unit) are
//   evaluation_range,gear,diameter_mm,41.2,46.8    fitted, or in another axis's unit
//   gear,tooth,roll_angle_deg,deviation_um,weight
//   pinion,1,5.0,9.9,1
//
// Columns by header name, any order, case-insensitive, a unit in brackets or parentheses read as
// its suffix ("Diameter [mm]" = diameter_mm, "Deviation (µm)" = deviation_um): one abscissa
// (roll_angle_deg, roll_length_mm, roll_length_in, diameter_mm or diameter_in) and one
// deviation_<unit> (in, mm, um or m) are required, or --columns names the file's own; gear (pinion or gear; without it every row is --gear's, default the pinion's), tooth
// (any label: the traces of several measured teeth) and weight (> 0, default 1) are optional. A
// file whose first row is all numbers has no header: two columns, x and y, named by --x and --y.
// Deviations are multiplied by the scale and turned to GearOpt's sign (removed material
// positive); they are then in the chart's unit.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "src/io/digitised_profile.hpp"

namespace gearopt::io {

// The chart's abscissa. Roll length is the length along the line of action from the base
// circle, r_b·ε; diameter the diameter through the point, 2·r_b·√(1 + ε²). Both need the gear's
// base radius r_b (resolveProfileChart).
enum class ChartAxis { RollAngleDeg, RollLengthMm, RollLengthIn, DiameterMm, DiameterIn };
std::optional<ChartAxis> parseChartAxis(std::string_view name);  // the column names above
std::string_view chartAxisName(ChartAxis axis);
inline bool axisNeedsBaseRadius(ChartAxis axis) { return axis != ChartAxis::RollAngleDeg; }

struct ChartSample {
  double x = 0.0;          // the chart's own abscissa, in its axis's unit
  double rollDeg = 0.0;    // the gear's own roll angle, deg (resolveProfileChart; = x for roll-angle charts)
  double deviation = 0.0;  // chart units, scale applied, removed material positive
  double weight = 1.0;
  int line = 0;            // physical line of the file
  int trace = 0;           // index into GearChart::teeth
  bool evaluated = true;   // inside the evaluation range (resolveProfileChart)
};

// Points outside [from, to] (in `axis`'s unit) are shown but not fitted.
struct EvaluationRange {
  ChartAxis axis = ChartAxis::RollAngleDeg;
  double from = 0.0, to = 0.0;
  int line = 0;
  double fromRollDeg = 0.0, toRollDeg = 0.0;  // the same as roll angles (resolveProfileChart)
};

struct GearChart {
  int gear = 0;  // 0 pinion, 1 gear
  double scale = 1.0;
  // The measured teeth's labels in order of appearance; one empty label without a tooth column.
  std::vector<std::string> teeth;
  std::vector<ChartSample> points;  // file order; x strictly increasing within each trace
  std::optional<EvaluationRange> evaluation;
  // Where a message about the points as a whole points: .MOD "modification.pinion.points" at
  // its end marker; empty and 0 for CSV (then "pinion.points" at the gear's last point).
  std::string pointsField;
  int pointsLine = 0;
  std::vector<ChartSample> trace(int index) const;  // one tooth's points, in order
};

enum class ChartFormat { Mod, Csv };

struct ChartDialect {
  char delimiter = ',';
  bool delimiterDetected = true;
  bool byteOrderMark = false;
  bool crlf = false;
  bool decimalComma = false;  // some number was written with a decimal comma
  bool header = true;         // false: a two-column file read with --x/--y
  bool quoted = false;        // the header or a row used quotes
};

struct ProfileChart {
  std::string file;  // as the user named it
  ChartFormat format = ChartFormat::Mod;
  std::string unitLabel;          // "in", "mm", "µm", "m": the chart's deviation unit for people
  std::string unitSuffix;         // "in", "mm", "um", "m": for CSV headers
  double metresPerUnit = 0.0254;  // chart unit → m
  ChartAxis axis = ChartAxis::RollAngleDeg;
  DeviationSign sign = DeviationSign::RemovedPositive;  // as the file plots removed material
  std::string signSource = "default";                   // "default", "--sign" or "line N"
  int headerLine = 1;  // the header (or first data row): where messages about the whole chart point
  bool toothColumn = false;
  ChartDialect dialect;
  std::vector<GearChart> gears;  // in file order, pinion before gear for .MOD
};

// What the command line says about the chart.
struct ChartReadOptions {
  std::optional<ChartAxis> x;          // --x: the abscissa of a header-less file
  std::optional<std::string> y;        // --y: its deviation column, e.g. "deviation_um"
  std::optional<int> gear;             // --gear: the gear of a chart without a gear column
  std::optional<char> delimiter;       // --delimiter; detected without it
  std::optional<DeviationSign> sign;   // --sign; the file's sign line, else removed-positive
  // --columns: (role, the file's column name) for roles x, y, gear, tooth, weight; with it the
  // other columns are ignored, --x/--y give the named columns' axis and unit.
  std::vector<std::pair<std::string, std::string>> columns;
};

// "x=Durchmesser,y=Abweichung [µm]" → [(x, Durchmesser), (y, Abweichung [µm])]; nothing (and
// the message in `problem`) for an item that is not ROLE=NAME, an unknown role or one twice.
std::optional<std::vector<std::pair<std::string, std::string>>> parseColumnMapping(std::string_view text,
                                                                                   std::string* problem = nullptr);

// CSV for a .csv or .tsv extension (any case), the .MOD format otherwise. Every problem of the
// file is collected and thrown as one InputError, each `FILE:LINE: FIELD = VALUE: what
// (expected …)`: unreadable numbers (NaN, text), abscissas not strictly increasing within a
// trace, a missing end marker (.MOD), a scale or weight that is not positive, options that
// contradict the file's header or sign line.
ProfileChart readProfileChart(const std::filesystem::path& file, const ChartReadOptions& options = {});

struct ChartResolveOptions {
  int minimumPoints = 6;                 // per trace, inside the evaluation range
  std::string shapeName = "tip-root";    // for the message about too few points
  // Base radius of [pinion, gear], m: needed for roll-length and diameter axes or ranges.
  std::optional<std::array<double, 2>> baseRadius;
  std::string modelHint = "--model MODEL";  // how the user gives the gear system
};

// Converts every abscissa to the gear's roll angle (ε = L/r_b; ε = √((d/2r_b)² − 1)), marks the
// points outside each gear's evaluation range, and checks every trace has minimumPoints
// evaluated points. Problems (a length axis without base radii, a diameter inside the base
// circle, a negative roll length, too few points) are thrown as one InputError.
void resolveProfileChart(ProfileChart& chart, const ChartResolveOptions& options);

}  // namespace gearopt::io
