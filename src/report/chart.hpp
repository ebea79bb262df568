// A small chart layer on PLplot (C++ API, cairo drivers): a Chart is plain data (title, axes
// with units, series, legend); renderChart() draws it to PNG or SVG bytes, chartFiles() makes the
// OutputFiles for writeFiles() (temporary name + rename, all or nothing with the CSV tables).
//
// The layout is fixed so that a chart's pixels can be located from its data: the plot area is
// the viewport kViewport (normalised page coordinates, origin bottom left) of a
// kChartWidth × kChartHeight page, and spans plotWindow(chart) exactly. A data point (x, y) is at
//   px = W (vx0 + (x − x0)/(x1 − x0) (vx1 − vx0)),  py = H (1 − vy0 − (y − y0)/(y1 − y0) (vy1 − vy0))
// in PNG pixels (origin top left) and in SVG user units (points) alike.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "src/report/output_files.hpp"

class plstream;

namespace gearopt::report {

struct Rgb {
  std::uint8_t r, g, b;
  bool operator==(const Rgb&) const = default;
};

// Series colours, in order: series i without an explicit colour gets kSeriesColours[i % 8]
// (Okabe–Ito's colour-blind-safe palette without black and yellow, plus brown and olive).
// Documented in docs/charts.md; tests look for them.
inline constexpr std::array<Rgb, 8> kSeriesColours = {{
    {0, 114, 178},    // 0 blue
    {213, 94, 0},     // 1 vermillion
    {0, 158, 115},    // 2 bluish green
    {204, 121, 167},  // 3 reddish purple
    {230, 159, 0},    // 4 orange
    {86, 180, 233},   // 5 sky blue
    {140, 86, 75},    // 6 brown
    {153, 153, 51},   // 7 olive
}};
inline constexpr Rgb kBackgroundColour{255, 255, 255};
inline constexpr Rgb kAxisColour{0, 0, 0};        // frame, ticks, labels, text
inline constexpr Rgb kGridColour{217, 217, 217};  // grid lines at the major ticks

inline constexpr int kChartWidth = 1000;  // PNG pixels; SVG points
inline constexpr int kChartHeight = 600;
// Plot area in normalised page coordinates {x0, x1, y0, y1} (y up); the legend sits right of it.
inline constexpr std::array<double, 4> kViewport = {0.12, 0.70, 0.12, 0.86};

enum class LineStyle { Solid, Dashed, Dotted, None };
enum class Marker { None, Circle, Square, Triangle, Diamond };

struct SeriesStyle {
  std::optional<int> colour;  // index into kSeriesColours; default: the series' index
  LineStyle line = LineStyle::Solid;
  Marker marker = Marker::None;
  bool stems = false;  // a vertical line from y = 0 to each point (spectra)
  double width = 2.0;  // line width, PLplot units (about pixels)
};

// A curve. Non-finite y values (NaN) break the line: the points either side are not joined.
struct Series {
  std::string label;  // legend text; empty = not in the legend
  std::vector<double> x;
  std::vector<double> y;
  SeriesStyle style;
};

struct Axis {
  std::string label;  // "Roll angle"
  std::string unit;   // "deg"; shown as "Roll angle (deg)"
  std::optional<double> min;  // fixed range end; default from the data
  std::optional<double> max;
  bool includeZero = false;   // extend the data range to 0 (loads, stresses, spectra)
  std::string text() const { return unit.empty() ? label : label + " (" + unit + ")"; }
};

struct Chart {
  std::string title;
  std::string subtitle;  // a second, smaller line: the model's name, the torque
  Axis x;
  Axis y;
  std::vector<Series> series;
  bool legend = true;
};

struct Range {
  double min = 0.0;
  double max = 1.0;
};
struct PlotWindow {
  Range x;
  Range y;
};

// The data ranges the plot area spans: a fixed axis end where given; otherwise x exactly the
// data range (plus 3 % either side when a series has markers), y the data range (with 0 if
// includeZero) plus 5 % either side; a range starting at 0 with non-negative data starts at 0. A
// degenerate range is widened.
PlotWindow plotWindow(const Chart& chart);

enum class ImageFormat { Png, Svg };

// A chart that cannot be drawn: no series, series of unequal lengths, nothing finite to show,
// or the PLplot cairo driver missing.
class ChartError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Draws the chart with PLplot (pngcairo or svgcairo) and returns the file's bytes. Serialised
// internally (PLplot keeps global state), so it may be called from any thread.
std::string renderChart(const Chart& chart, ImageFormat format);

// cmap0 slots every chart sets: background, axes and text, grid, then kSeriesColours.
inline constexpr int kBackgroundSlot = 0;
inline constexpr int kAxisSlot = 1;
inline constexpr int kGridSlot = 2;
inline constexpr int kFirstSeriesSlot = 3;

// For charts that draw with PLplot directly (the map's contour and surface): a page of
// kChartWidth × kChartHeight with cmap0 as above, initialised, then `draw(pls)`; returns the
// file's bytes. Serialised with renderChart.
std::string renderWithPlplot(ImageFormat format, const std::function<void(plstream&)>& draw);

// A signal came (signals::received()): every loop that draws a run's charts stops between charts
// and returns those drawn, so that the run publishes what it computed, marked interrupted.
bool drawingStopped();

// `<stem>.png` and `<stem>.svg` in `folder`, rendered now, written later by writeFiles().
std::vector<OutputFile> chartFiles(const Chart& chart, const std::filesystem::path& folder, const std::string& stem);

// Writes `<stem>.png` and `<stem>.svg` (atomically, through writeFiles()).
void writeChart(const Chart& chart, const std::filesystem::path& folder, const std::string& stem);

// Several designs on one chart: the series of each design's chart, labelled "design: series"
// (or just "design" when the chart has one unlabelled or single series), coloured by design and
// styled (dashes, markers) as in their own chart. Axes come from the first chart.
struct LabelledChart {
  std::string design;
  Chart chart;
};
Chart overlay(const std::string& title, const std::string& subtitle, const std::vector<LabelledChart>& designs);

}  // namespace gearopt::report
