#include "src/report/chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <mutex>
#include <sstream>
#include <system_error>
#include <unistd.h>

#include <plstream.h>

#include "src/io/signals.hpp"

namespace gearopt::report {

namespace {

namespace fs = std::filesystem;

bool finite(double v) { return std::isfinite(v); }

// '#' starts PLplot's text escapes; text from users and models is taken literally.
std::string literal(const std::string& text) {
  std::string out;
  for (const char c : text) {
    out += c;
    if (c == '#') out += '#';
  }
  return out;
}

// A "nice" tick step (1, 2 or 5 × 10^e) giving about `target` intervals over `span`.
double niceStep(double span, double target) {
  const double raw = span / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double m = raw / magnitude;
  const double nice = m < 1.5 ? 1.0 : m < 3.5 ? 2.0 : m < 7.5 ? 5.0 : 10.0;
  return nice * magnitude;
}

// How the tick labels of one axis are written: fixed decimals where they stay short; otherwise
// the values are divided by 10^exponent and the power of ten joins the unit in the axis label
// ("STE (10⁻⁴ in)"), as engineering charts do.
struct TickFormat {
  double step = 1.0;
  int exponent = 0;  // labels show value / 10^exponent
  int decimals = 0;
};

// The next nice step above `step`.
double largerStep(double step) {
  const double magnitude = std::pow(10.0, std::floor(std::log10(step) + 1e-9));
  const double m = step / magnitude;
  return (m < 1.5 ? 2.0 : m < 3.5 ? 5.0 : 10.0) * magnitude;
}

TickFormat tickFormatWithStep(Range range, double step) {
  TickFormat f;
  f.step = step;
  const double largest = std::max(std::fabs(range.min), std::fabs(range.max));
  const int stepExponent = static_cast<int>(std::floor(std::log10(f.step) + 1e-9));
  if (stepExponent < -3 || largest >= 1e5) f.exponent = static_cast<int>(std::floor(std::log10(largest) + 1e-9));
  f.decimals = std::max(0, f.exponent - stepExponent);
  return f;
}

TickFormat tickFormat(Range range, double targetIntervals) {
  return tickFormatWithStep(range, niceStep(range.max - range.min, targetIntervals));
}

std::string formatTick(double value, const TickFormat& f) {
  if (std::fabs(value) < f.step * 1e-6) value = 0.0;
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", f.decimals, value / std::pow(10.0, f.exponent));
  return text;
}

// "Mesh stiffness (10#u7#d lb/in)" when the axis is scaled.
std::string axisText(const Axis& axis, const TickFormat& f) {
  if (f.exponent == 0) return literal(axis.text());
  const std::string power = "10#u" + std::to_string(f.exponent) + "#d";
  return literal(axis.label) + " (" + power + (axis.unit.empty() ? "" : " " + literal(axis.unit)) + ")";
}

// The widest tick label, in characters (to place the axis title clear of it).
std::size_t widestTick(Range range, const TickFormat& f) {
  std::size_t widest = 1;
  for (double v = std::ceil(range.min / f.step - 1e-9) * f.step; v <= range.max + 1e-9 * f.step; v += f.step) {
    widest = std::max(widest, formatTick(v, f).size());
  }
  return widest;
}

struct LabelData {
  TickFormat x;
  TickFormat y;
};

void labelCallback(PLINT axis, PLFLT value, char* text, PLINT length, PLPointer data) {
  const auto* d = static_cast<const LabelData*>(data);
  const std::string label = formatTick(value, axis == PL_X_AXIS ? d->x : d->y);
  std::snprintf(text, static_cast<std::size_t>(length), "%s", label.c_str());
}

// PLplot's default exit handler ends the process; a chart must never do that. The checks in
// renderChart keep PLplot away from its error paths; this turns any remaining one into an
// exception (PLplot's C frames have unwind tables on every Debian architecture).
int exitHandler(const char* message) { throw ChartError(std::string("PLplot: ") + message); }

void requireDriver(const char* device) {
  static std::once_flag once;
  static std::vector<std::string> available;
  std::call_once(once, [] {
    constexpr int kMax = 128;
    const char* menus[kMax];
    const char* devices[kMax];
    const char** menuList = menus;
    const char** deviceList = devices;
    int n = kMax;
    plgDevs(&menuList, &deviceList, &n);
    for (int i = 0; i < n && i < kMax; ++i) available.emplace_back(devices[i]);
  });
  if (std::find(available.begin(), available.end(), device) == available.end()) {
    throw ChartError(std::string("the PLplot driver '") + device +
                     "' is not installed (Debian package plplot-driver-cairo; run scripts/setup.sh)");
  }
}

// A temporary file PLplot writes to by name, read back and removed: in the staging folder of the
// run's output transaction (scratchFolder), so that a killed run leaves it where the next run into
// the folder removes it, never in $TMPDIR.
class TemporaryFile {
 public:
  explicit TemporaryFile(const char* suffix) {
    const fs::path folder = scratchFolder();
    std::string pattern = (folder / ".gearopt-chart-XXXXXX").string() + suffix;
    std::vector<char> name(pattern.begin(), pattern.end());
    name.push_back('\0');
    const int fd = ::mkstemps(name.data(), static_cast<int>(std::char_traits<char>::length(suffix)));
    if (fd < 0) throw ChartError("cannot create a temporary file in " + folder.string());
    ::close(fd);
    path_ = name.data();
  }
  ~TemporaryFile() {
    std::error_code ignored;
    fs::remove(path_, ignored);
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  const fs::path& path() const { return path_; }
  std::string read() const {
    std::ifstream in(path_, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof()) throw ChartError("cannot read back the rendered chart " + path_.string());
    return bytes;
  }

 private:
  fs::path path_;
};

PLINT lineStyleCode(LineStyle style) {
  switch (style) {
    case LineStyle::Dashed: return 3;  // PLplot's pllsty presets: long dashes
    case LineStyle::Dotted: return 2;  // short dashes, short gaps
    default: return 1;                 // continuous
  }
}

const char* markerGlyph(Marker marker) {
  switch (marker) {
    case Marker::Circle: return "●";
    case Marker::Square: return "■";
    case Marker::Triangle: return "▲";
    case Marker::Diamond: return "◆";
    default: return "";
  }
}

int colourIndex(const Series& s, std::size_t position) {
  const int c = s.style.colour ? *s.style.colour : static_cast<int>(position);
  const int n = static_cast<int>(kSeriesColours.size());
  return ((c % n) + n) % n;
}

void checkChart(const Chart& chart) {
  if (chart.series.empty()) throw ChartError("chart '" + chart.title + "': no series");
  bool any = false;
  for (const auto& s : chart.series) {
    if (s.x.size() != s.y.size()) {
      throw ChartError("chart '" + chart.title + "', series '" + s.label + "': x and y differ in length");
    }
    for (std::size_t i = 0; i < s.x.size(); ++i) any = any || (finite(s.x[i]) && finite(s.y[i]));
  }
  if (!any) throw ChartError("chart '" + chart.title + "': no finite point to draw");
}

Range widen(Range r) {
  if (r.max > r.min) return r;
  const double half = r.min == 0.0 ? 1.0 : 0.05 * std::fabs(r.min);
  return {r.min - half, r.max + half};
}

// Runs of consecutive finite points, drawn as separate polylines.
template <typename F>
void forEachRun(const Series& s, F&& draw) {
  std::vector<PLFLT> xs;
  std::vector<PLFLT> ys;
  const auto flush = [&] {
    if (!xs.empty()) draw(xs, ys);
    xs.clear();
    ys.clear();
  };
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (finite(s.x[i]) && finite(s.y[i])) {
      xs.push_back(s.x[i]);
      ys.push_back(s.y[i]);
    } else {
      flush();
    }
  }
  flush();
}

void draw(plstream& pls, const Chart& chart) {
  const PlotWindow w = plotWindow(chart);
  pls.adv(0);
  pls.vpor(kViewport[0], kViewport[1], kViewport[2], kViewport[3]);
  pls.wind(w.x.min, w.x.max, w.y.min, w.y.max);

  LabelData labels{tickFormat(w.x, 8.0), tickFormat(w.y, 6.0)};
  // Wide x labels ("10000") need fewer ticks: about 11 px a character plus a gap.
  const double plotWidth = kChartWidth * (kViewport[1] - kViewport[0]);
  for (int guard = 0; guard < 8; ++guard) {
    const double room = static_cast<double>(widestTick(w.x, labels.x)) * 11.0 + 20.0;
    if ((w.x.max - w.x.min) / labels.x.step <= plotWidth / room) break;
    labels.x = tickFormatWithStep(w.x, largerStep(labels.x.step));
  }
  pls.slabelfunc(labelCallback, &labels);

  pls.schr(0.0, 1.0);
  pls.width(1.0);
  pls.lsty(1);
  pls.col0(kGridSlot);
  pls.box("g", labels.x.step, 0, "g", labels.y.step, 0);
  if (w.y.min < 0.0 && w.y.max > 0.0) {  // the zero line, where the data cross it
    pls.col0(kAxisSlot);
    pls.join(w.x.min, 0.0, w.x.max, 0.0);
  }

  for (std::size_t i = 0; i < chart.series.size(); ++i) {
    const Series& s = chart.series[i];
    pls.col0(kFirstSeriesSlot + colourIndex(s, i));
    pls.width(s.style.width);
    pls.lsty(lineStyleCode(s.style.line));
    if (s.style.stems) {
      for (std::size_t k = 0; k < s.x.size(); ++k) {
        if (finite(s.x[k]) && finite(s.y[k])) pls.join(s.x[k], 0.0, s.x[k], s.y[k]);
      }
    } else if (s.style.line != LineStyle::None) {
      forEachRun(s, [&](std::vector<PLFLT>& xs, std::vector<PLFLT>& ys) {
        pls.line(static_cast<PLINT>(xs.size()), xs.data(), ys.data());
      });
    }
    pls.lsty(1);
    if (s.style.marker != Marker::None) {
      pls.schr(0.0, 0.7);
      forEachRun(s, [&](std::vector<PLFLT>& xs, std::vector<PLFLT>& ys) {
        pls.string(static_cast<PLINT>(xs.size()), xs.data(), ys.data(), markerGlyph(s.style.marker));
      });
      pls.schr(0.0, 1.0);
    }
  }

  // Frame, ticks and labels over the curves.
  pls.width(1.0);
  pls.col0(kAxisSlot);
  pls.box("bcnsto", labels.x.step, 0, "bcnstvo", labels.y.step, 0);
  pls.slabelfunc(nullptr, nullptr);
  pls.schr(0.0, 1.05);
  pls.mtex("b", 3.0, 0.5, 0.5, axisText(chart.x, labels.x).c_str());
  const double yTitleOffset = 1.8 + 0.85 * static_cast<double>(widestTick(w.y, labels.y));
  pls.mtex("l", yTitleOffset, 0.5, 0.5, axisText(chart.y, labels.y).c_str());
  pls.schr(0.0, 1.3);
  // Titles centred on the page, not the plot area: long subtitles must not run off the left.
  const double pageCentre = (0.5 - kViewport[0]) / (kViewport[1] - kViewport[0]);
  pls.mtex("t", chart.subtitle.empty() ? 1.5 : 2.6, pageCentre, 0.5, literal(chart.title).c_str());
  if (!chart.subtitle.empty()) {
    pls.schr(0.0, 0.9);
    pls.mtex("t", 1.3, pageCentre, 0.5, literal(chart.subtitle).c_str());
  }
  pls.schr(0.0, 1.0);

  if (!chart.legend) return;
  std::vector<PLINT> opts, textColours, lineColours, lineStyles, symbolColours, symbolNumbers, boxColours,
      boxPatterns;
  std::vector<PLFLT> lineWidths, symbolScales, boxScales, boxWidths;
  std::vector<std::string> labelTexts;
  for (const auto& s : chart.series) labelTexts.push_back(literal(s.label));
  std::vector<const char*> texts, symbols;
  for (std::size_t i = 0; i < chart.series.size(); ++i) {
    const Series& s = chart.series[i];
    if (s.label.empty()) continue;
    const PLINT slot = kFirstSeriesSlot + colourIndex(s, i);
    PLINT opt = 0;
    if (s.style.line != LineStyle::None || s.style.stems) opt |= PL_LEGEND_LINE;
    if (s.style.marker != Marker::None) opt |= PL_LEGEND_SYMBOL;
    if (opt == 0) opt = PL_LEGEND_LINE;
    opts.push_back(opt);
    textColours.push_back(kAxisSlot);
    texts.push_back(labelTexts[i].c_str());
    lineColours.push_back(slot);
    lineStyles.push_back(s.style.stems ? 1 : lineStyleCode(s.style.line));
    lineWidths.push_back(s.style.width);
    symbolColours.push_back(slot);
    symbolScales.push_back(0.7);
    symbolNumbers.push_back(1);
    symbols.push_back(markerGlyph(s.style.marker));
    boxColours.push_back(slot);
    boxPatterns.push_back(0);
    boxScales.push_back(1.0);
    boxWidths.push_back(1.0);
  }
  if (opts.empty()) return;
  PLFLT legendWidth = 0.0;
  PLFLT legendHeight = 0.0;
  pls.legend(&legendWidth, &legendHeight, PL_LEGEND_BACKGROUND, PL_POSITION_RIGHT | PL_POSITION_OUTSIDE,
             0.02, 0.0, 0.07, kBackgroundSlot, kAxisSlot, 1, 0, 0, static_cast<PLINT>(opts.size()), opts.data(), 0.6,
             0.8, 2.0, 0.0, textColours.data(), texts.data(), boxColours.data(), boxPatterns.data(), boxScales.data(),
             boxWidths.data(), lineColours.data(), lineStyles.data(), lineWidths.data(), symbolColours.data(),
             symbolScales.data(), symbolNumbers.data(), symbols.data());
}

std::mutex& plplotMutex() {
  static std::mutex m;
  return m;
}

}  // namespace

PlotWindow plotWindow(const Chart& chart) {
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (const auto& s : chart.series) {
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!(finite(s.x[i]) && finite(s.y[i]))) continue;
      xmin = std::min(xmin, s.x[i]);
      xmax = std::max(xmax, s.x[i]);
      ymin = std::min(ymin, s.y[i]);
      ymax = std::max(ymax, s.y[i]);
      if (s.style.stems) {
        ymin = std::min(ymin, 0.0);
        ymax = std::max(ymax, 0.0);
      }
    }
  }
  if (!finite(xmin)) xmin = xmax = ymin = ymax = 0.0;
  if (chart.x.includeZero) {
    xmin = std::min(xmin, 0.0);
    xmax = std::max(xmax, 0.0);
  }
  if (chart.y.includeZero) {
    ymin = std::min(ymin, 0.0);
    ymax = std::max(ymax, 0.0);
  }
  Range x = widen({xmin, xmax});
  // Markers at the ends of the x range would be cut in half by the frame.
  const bool markers = std::any_of(chart.series.begin(), chart.series.end(),
                                   [](const Series& s) { return s.style.marker != Marker::None; });
  if (markers && x.max > x.min) {
    const double pad = 0.03 * (x.max - x.min);
    if (!(x.min == 0.0 && xmin >= 0.0)) x.min -= pad;
    x.max += pad;
  }
  Range y{ymin, ymax};
  if (y.max > y.min) {
    const double pad = 0.05 * (y.max - y.min);
    if (!(y.min == 0.0 && ymin >= 0.0)) y.min -= pad;
    y.max += pad;
  }
  y = widen(y);
  if (chart.x.min) x.min = *chart.x.min;
  if (chart.x.max) x.max = *chart.x.max;
  if (chart.y.min) y.min = *chart.y.min;
  if (chart.y.max) y.max = *chart.y.max;
  return {widen(x), widen(y)};
}

std::string renderChart(const Chart& chart, ImageFormat format) {
  checkChart(chart);
  const PlotWindow w = plotWindow(chart);
  if (!(finite(w.x.min) && finite(w.x.max) && finite(w.y.min) && finite(w.y.max))) {
    throw ChartError("chart '" + chart.title + "': axis range is not finite");
  }
  return renderWithPlplot(format, [&](plstream& pls) { draw(pls, chart); });
}

std::string renderWithPlplot(ImageFormat format, const std::function<void(plstream&)>& drawPage) {
  const char* device = format == ImageFormat::Png ? "pngcairo" : "svgcairo";
  const std::lock_guard<std::mutex> lock(plplotMutex());
  requireDriver(device);
  TemporaryFile file(format == ImageFormat::Png ? ".png" : ".svg");
  {
    plstream pls;
    pls.sexit(exitHandler);
    pls.sdev(device);
    pls.sfnam(file.path().c_str());
    pls.spage(0.0, 0.0, kChartWidth, kChartHeight, 0, 0);
    std::array<PLINT, kFirstSeriesSlot + kSeriesColours.size()> r{}, g{}, b{};
    const auto set = [&](int slot, Rgb c) {
      r[static_cast<std::size_t>(slot)] = c.r;
      g[static_cast<std::size_t>(slot)] = c.g;
      b[static_cast<std::size_t>(slot)] = c.b;
    };
    set(kBackgroundSlot, kBackgroundColour);
    set(kAxisSlot, kAxisColour);
    set(kGridSlot, kGridColour);
    for (std::size_t i = 0; i < kSeriesColours.size(); ++i) set(kFirstSeriesSlot + static_cast<int>(i), kSeriesColours[i]);
    pls.scmap0(r.data(), g.data(), b.data(), static_cast<PLINT>(r.size()));
    pls.init();
    drawPage(pls);
  }  // ~plstream ends the page and closes the file
  return file.read();
}

bool drawingStopped() { return signals::received(); }

std::vector<OutputFile> chartFiles(const Chart& chart, const fs::path& folder, const std::string& stem) {
  return {{folder / (stem + ".png"), renderChart(chart, ImageFormat::Png)},
          {folder / (stem + ".svg"), renderChart(chart, ImageFormat::Svg)}};
}

void writeChart(const Chart& chart, const fs::path& folder, const std::string& stem) {
  writeFiles(chartFiles(chart, folder, stem));
}

Chart overlay(const std::string& title, const std::string& subtitle, const std::vector<LabelledChart>& designs) {
  if (designs.empty()) throw ChartError("overlay '" + title + "': no design");
  Chart result;
  result.title = title;
  result.subtitle = subtitle;
  result.x = designs.front().chart.x;
  result.y = designs.front().chart.y;
  constexpr std::array<LineStyle, 3> kStyles = {LineStyle::Solid, LineStyle::Dashed, LineStyle::Dotted};
  for (std::size_t d = 0; d < designs.size(); ++d) {
    const Chart& c = designs[d].chart;
    for (std::size_t i = 0; i < c.series.size(); ++i) {
      Series s = c.series[i];
      const bool alone = c.series.size() == 1 || s.label.empty();
      s.label = alone ? designs[d].design : designs[d].design + ": " + s.label;
      s.style.colour = static_cast<int>(d);
      if (s.style.line != LineStyle::None) s.style.line = kStyles[i % kStyles.size()];
      result.series.push_back(std::move(s));
    }
  }
  return result;
}

}  // namespace gearopt::report
