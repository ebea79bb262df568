// The chart layer draws what it is given where it belongs: charts of known curves are rendered,
// the PNG decoded (libpng) and each curve's colour looked for where its points map to; the SVG is
// parsed (expat) and its series paths mapped back onto the curves. Plot selection through the real
// binary: legacy codes 0 and 2 draw no picture, 1 and 3 do, --plots overrides, the CSV is always
// written, and a failing run leaves no picture behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>

#include <expat.h>
#include <png.h>

#include "models/dynamic_analysis.hpp"
#include "models/geometry.hpp"
#include "models/errors.hpp"
#include "src/io/model_loader.hpp"
#include "src/report/chart.hpp"
#include "src/report/plots.hpp"
#include "tests/src/png_image.hpp"
#include "tests/src/test_support.hpp"

namespace gearopt {
namespace {

namespace fs = std::filesystem;
using report::Chart;
using report::kChartHeight;
using report::kChartWidth;
using report::kSeriesColours;
using report::kViewport;
using report::Rgb;
using report::Series;
using testing::runGearopt;
using testing::ScratchDir;

using testing::decodePng;
using testing::Image;

int distance(Rgb a, Rgb b) {
  return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
}

// A line pixel drawn with anti-aliasing is the colour blended with its surroundings; its most
// covered pixels stay within this of the pure colour.
constexpr int kColourTolerance = 40;
bool isColour(Rgb pixel, Rgb colour) { return distance(pixel, colour) <= kColourTolerance; }

// Where data point (x, y) lies on the page, from the layout constants of chart.hpp (PNG pixels,
// origin top left; the same numbers are SVG user units).
struct Mapping {
  double x0, x1, y0, y1;  // data window
  double px(double x) const { return kChartWidth * (kViewport[0] + (x - x0) / (x1 - x0) * (kViewport[1] - kViewport[0])); }
  double py(double y) const {
    return kChartHeight * (1.0 - kViewport[2] - (y - y0) / (y1 - y0) * (kViewport[3] - kViewport[2]));
  }
  double dataX(double px) const {
    return x0 + (px / kChartWidth - kViewport[0]) / (kViewport[1] - kViewport[0]) * (x1 - x0);
  }
  double dataY(double py) const {
    return y0 + ((1.0 - py / kChartHeight) - kViewport[2]) / (kViewport[3] - kViewport[2]) * (y1 - y0);
  }
};

// True if a pixel of `colour` lies within `radius` pixels of (px, py).
bool colourNear(const Image& image, double px, double py, Rgb colour, int radius = 2) {
  const int cx = static_cast<int>(std::lround(px));
  const int cy = static_cast<int>(std::lround(py));
  for (int y = std::max(0, cy - radius); y <= std::min(image.height - 1, cy + radius); ++y) {
    for (int x = std::max(0, cx - radius); x <= std::min(image.width - 1, cx + radius); ++x) {
      if (isColour(image.at(x, y), colour)) return true;
    }
  }
  return false;
}

Series curve(const std::string& label, double x0, double x1, int n, double (*f)(double)) {
  Series s;
  s.label = label;
  for (int i = 0; i <= n; ++i) {
    const double x = x0 + (x1 - x0) * i / n;
    s.x.push_back(x);
    s.y.push_back(f(x));
  }
  return s;
}

double line(double x) { return 10.0 * x; }
double parabola(double x) { return x * x; }

// y = 10 x and y = x² over x ∈ [0, 10], on a window fixed to [0, 10] × [0, 100].
Chart knownCurves() {
  Chart c;
  c.title = "Known curves";
  c.subtitle = "a straight line and a parabola";
  c.x = {"x", "mm", 0.0, 10.0, false};
  c.y = {"y", "N", 0.0, 100.0, false};
  c.series.push_back(curve("line", 0.0, 10.0, 50, line));
  c.series.push_back(curve("parabola", 0.0, 10.0, 200, parabola));
  return c;
}

// Distance in pixels from (px, py) to the polyline of f over [x0, x1] on the page.
double pixelDistanceToCurve(const Mapping& m, double px, double py, double (*f)(double), double x0, double x1) {
  double best = INFINITY;
  constexpr int kSteps = 2000;
  for (int i = 0; i <= kSteps; ++i) {
    const double x = x0 + (x1 - x0) * i / kSteps;
    const double y = f(x);
    if (y > m.y1 || y < m.y0) continue;
    best = std::min(best, std::hypot(m.px(x) - px, m.py(y) - py));
  }
  return best;
}

TEST(ChartPng, CurvesAreDrawnWhereTheirPointsMap) {
  const Chart chart = knownCurves();
  const Image image = decodePng(report::renderChart(chart, report::ImageFormat::Png));
  ASSERT_EQ(image.width, kChartWidth);
  ASSERT_EQ(image.height, kChartHeight);
  const Mapping m{0.0, 10.0, 0.0, 100.0};
  // Known points of each curve carry its colour (away from the frame, drawn over the curves)...
  for (double x = 0.25; x < 10.0; x += 0.25) {
    if (line(x) > 2.0 && line(x) < 98.0) {
      EXPECT_TRUE(colourNear(image, m.px(x), m.py(line(x)), kSeriesColours[0])) << "line at x = " << x;
    }
    if (parabola(x) > 2.0 && parabola(x) < 98.0) {
      EXPECT_TRUE(colourNear(image, m.px(x), m.py(parabola(x)), kSeriesColours[1])) << "parabola at x = " << x;
    }
  }
  // ... and the other curve's colour is absent there, where the curves are apart.
  for (const double x : {1.0, 2.0, 3.0, 4.0, 6.0, 7.0, 8.0}) {
    EXPECT_FALSE(colourNear(image, m.px(x), m.py(line(x)), kSeriesColours[1])) << "x = " << x;
    EXPECT_FALSE(colourNear(image, m.px(x), m.py(parabola(x)), kSeriesColours[0])) << "x = " << x;
  }
}

TEST(ChartPng, EveryCurvePixelInThePlotAreaLiesOnItsCurve) {
  const Image image = decodePng(report::renderChart(knownCurves(), report::ImageFormat::Png));
  const Mapping m{0.0, 10.0, 0.0, 100.0};
  const int left = static_cast<int>(kChartWidth * kViewport[0]);
  const int right = static_cast<int>(kChartWidth * kViewport[1]);
  const int top = static_cast<int>(kChartHeight * (1.0 - kViewport[3]));
  const int bottom = static_cast<int>(kChartHeight * (1.0 - kViewport[2]));
  int linePixels = 0, parabolaPixels = 0;
  for (int y = top; y <= bottom; ++y) {
    for (int x = left; x <= right; ++x) {
      const Rgb p = image.at(x, y);
      if (isColour(p, kSeriesColours[0])) {
        ++linePixels;
        EXPECT_LE(pixelDistanceToCurve(m, x, y, line, 0.0, 10.0), 2.5) << "line pixel at " << x << "," << y;
      } else if (isColour(p, kSeriesColours[1])) {
        ++parabolaPixels;
        EXPECT_LE(pixelDistanceToCurve(m, x, y, parabola, 0.0, 10.0), 2.5) << "parabola pixel at " << x << "," << y;
      }
    }
  }
  // The line crosses the plot area diagonally: hundreds of pixels, not a stray few.
  EXPECT_GT(linePixels, 500);
  EXPECT_GT(parabolaPixels, 500);
}

TEST(ChartPng, LegendShowsEachSeriesColourRightOfThePlotArea) {
  const Image image = decodePng(report::renderChart(knownCurves(), report::ImageFormat::Png));
  for (const Rgb colour : {kSeriesColours[0], kSeriesColours[1]}) {
    bool found = false;
    for (int y = 0; y < image.height && !found; ++y) {
      for (int x = static_cast<int>(kChartWidth * kViewport[1]) + 5; x < image.width && !found; ++x) {
        found = isColour(image.at(x, y), colour);
      }
    }
    EXPECT_TRUE(found) << "legend sample of colour " << int(colour.r) << "," << int(colour.g) << "," << int(colour.b);
  }
}

TEST(ChartPng, NonFiniteValuesBreakTheLine) {
  Chart c;
  c.title = "Gap";
  c.x = {"x", "", 0.0, 10.0, false};
  c.y = {"y", "", 0.0, 10.0, false};
  Series s;
  s.label = "with a gap";
  for (int i = 0; i <= 100; ++i) {
    const double x = 0.1 * i;
    s.x.push_back(x);
    s.y.push_back(x > 4.0 && x < 6.0 ? NAN : 5.0);
  }
  c.series.push_back(s);
  const Image image = decodePng(report::renderChart(c, report::ImageFormat::Png));
  const Mapping m{0.0, 10.0, 0.0, 10.0};
  EXPECT_TRUE(colourNear(image, m.px(2.0), m.py(5.0), kSeriesColours[0]));
  EXPECT_TRUE(colourNear(image, m.px(8.0), m.py(5.0), kSeriesColours[0]));
  for (double x = 4.3; x < 5.8; x += 0.1) EXPECT_FALSE(colourNear(image, m.px(x), m.py(5.0), kSeriesColours[0])) << x;
}

TEST(ChartPng, ExplicitColourAndStems) {
  Chart c;
  c.title = "Stems";
  c.x = {"harmonic", "", 0.0, 6.0, false};
  c.y = {"amplitude", "", 0.0, 5.0, false};
  Series s;
  s.label = "spectrum";
  s.x = {1, 2, 3, 4, 5};
  s.y = {4, 3, 2, 1, 0.5};
  s.style.stems = true;
  s.style.colour = 5;
  c.series.push_back(s);
  const Image image = decodePng(report::renderChart(c, report::ImageFormat::Png));
  const Mapping m{0.0, 6.0, 0.0, 5.0};
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    // Along each stem, from the axis to the point; not between the stems.
    for (double f : {0.2, 0.5, 0.9}) EXPECT_TRUE(colourNear(image, m.px(s.x[i]), m.py(f * s.y[i]), kSeriesColours[5]));
    EXPECT_FALSE(colourNear(image, m.px(s.x[i] + 0.5), m.py(0.5 * s.y[i]), kSeriesColours[5]));
  }
}

TEST(ChartWindow, DataRangeWithPaddingAndZero) {
  Chart c;
  c.series.push_back({"a", {2.0, 4.0, 6.0}, {10.0, 30.0, 20.0}, {}});
  auto w = report::plotWindow(c);
  EXPECT_DOUBLE_EQ(w.x.min, 2.0);
  EXPECT_DOUBLE_EQ(w.x.max, 6.0);
  EXPECT_DOUBLE_EQ(w.y.min, 9.0);  // 5 % of the 20 span below and above
  EXPECT_DOUBLE_EQ(w.y.max, 31.0);
  c.y.includeZero = true;
  w = report::plotWindow(c);
  EXPECT_DOUBLE_EQ(w.y.min, 0.0);  // non-negative data from zero: no padding below
  EXPECT_DOUBLE_EQ(w.y.max, 31.5);
  c.y.max = 50.0;
  EXPECT_DOUBLE_EQ(report::plotWindow(c).y.max, 50.0);
  c.series[0].style.marker = report::Marker::Square;  // markers keep clear of the frame
  w = report::plotWindow(c);
  EXPECT_DOUBLE_EQ(w.x.min, 2.0 - 0.12);
  EXPECT_DOUBLE_EQ(w.x.max, 6.0 + 0.12);
  Chart flat;
  flat.series.push_back({"flat", {0.0, 1.0}, {0.0, 0.0}, {}});
  w = report::plotWindow(flat);
  EXPECT_LT(w.y.min, 0.0);
  EXPECT_GT(w.y.max, 0.0);
}

TEST(ChartPng, DataWindowMapsLikeAFixedOne) {
  Chart c;
  c.title = "From the data";
  c.series.push_back(curve("line", 2.0, 6.0, 40, line));
  const auto w = report::plotWindow(c);
  const Mapping m{w.x.min, w.x.max, w.y.min, w.y.max};
  const Image image = decodePng(report::renderChart(c, report::ImageFormat::Png));
  for (double x = 2.2; x < 6.0; x += 0.2) EXPECT_TRUE(colourNear(image, m.px(x), m.py(line(x)), kSeriesColours[0])) << x;
}

TEST(ChartErrors, NothingToDrawIsAnError) {
  Chart empty;
  EXPECT_THROW(report::renderChart(empty, report::ImageFormat::Png), report::ChartError);
  Chart uneven;
  uneven.series.push_back({"a", {1.0, 2.0}, {1.0}, {}});
  EXPECT_THROW(report::renderChart(uneven, report::ImageFormat::Svg), report::ChartError);
  Chart allNan;
  allNan.series.push_back({"a", {1.0, 2.0}, {NAN, NAN}, {}});
  EXPECT_THROW(report::renderChart(allNan, report::ImageFormat::Png), report::ChartError);
}

// --- SVG ---------------------------------------------------------------------------------------

struct SvgPath {
  std::string style;
  std::string d;
  std::string transform;
};
struct SvgDocument {
  bool wellFormed = false;
  std::string error;
  std::string rootName;
  std::vector<SvgPath> paths;
};

SvgDocument parseSvg(const std::string& text) {
  SvgDocument doc;
  XML_Parser parser = XML_ParserCreate("UTF-8");
  XML_SetUserData(parser, &doc);
  XML_SetStartElementHandler(parser, [](void* data, const XML_Char* name, const XML_Char** attributes) {
    auto* d = static_cast<SvgDocument*>(data);
    if (d->rootName.empty()) d->rootName = name;
    if (std::string(name) != "path") return;
    SvgPath path;
    for (int i = 0; attributes[i]; i += 2) {
      const std::string key = attributes[i];
      if (key == "style") path.style = attributes[i + 1];
      if (key == "d") path.d = attributes[i + 1];
      if (key == "transform") path.transform = attributes[i + 1];
      if (key == "stroke") path.style += ";stroke:" + std::string(attributes[i + 1]);
    }
    d->paths.push_back(path);
  });
  doc.wellFormed = XML_Parse(parser, text.data(), static_cast<int>(text.size()), 1) == XML_STATUS_OK;
  if (!doc.wellFormed) doc.error = XML_ErrorString(XML_GetErrorCode(parser));
  XML_ParserFree(parser);
  return doc;
}

// The stroke colour of a path style ("stroke:rgb(0%,44.7%,69.8%)" or "stroke:rgb(0,114,178)").
std::optional<Rgb> strokeColour(const std::string& style) {
  const auto at = style.find("stroke:rgb(");
  if (at == std::string::npos) return std::nullopt;
  std::istringstream in(style.substr(at + 11));
  std::array<double, 3> c{};
  for (int i = 0; i < 3; ++i) {
    in >> c[static_cast<std::size_t>(i)];
    if (in.peek() == '%') {
      in.get();
      c[static_cast<std::size_t>(i)] *= 2.55;
    }
    in.get();  // ',' or ')'
  }
  const auto byte = [](double v) { return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L)); };
  return Rgb{byte(c[0]), byte(c[1]), byte(c[2])};
}

// The vertices of an "M x y L x y ..." path after its "matrix(a,b,c,d,e,f)" transform.
std::vector<std::pair<double, double>> vertices(const SvgPath& path) {
  std::array<double, 6> t{1, 0, 0, 1, 0, 0};
  if (const auto at = path.transform.find("matrix("); at != std::string::npos) {
    std::string numbers = path.transform.substr(at + 7);
    std::replace(numbers.begin(), numbers.end(), ',', ' ');
    std::istringstream in(numbers);
    for (auto& v : t) in >> v;
  }
  std::vector<std::pair<double, double>> points;
  std::istringstream in(path.d);
  std::string token;
  while (in >> token) {
    if (token == "M" || token == "L") continue;
    if (!(std::isdigit(static_cast<unsigned char>(token[0])) || token[0] == '-' || token[0] == '.')) break;  // curves: not ours
    const double x = std::stod(token);
    double y = 0.0;
    in >> y;
    points.emplace_back(t[0] * x + t[2] * y + t[4], t[1] * x + t[3] * y + t[5]);
  }
  return points;
}

TEST(ChartSvg, WellFormedWithEachSeriesOnItsCurve) {
  const std::string svg = report::renderChart(knownCurves(), report::ImageFormat::Svg);
  const SvgDocument doc = parseSvg(svg);
  ASSERT_TRUE(doc.wellFormed) << doc.error;
  EXPECT_EQ(doc.rootName, "svg");
  EXPECT_NE(svg.find("width=\"" + std::to_string(kChartWidth) + "pt\""), std::string::npos);
  const Mapping m{0.0, 10.0, 0.0, 100.0};
  const double plotLeft = kChartWidth * kViewport[0] - 1.0;
  const double plotRight = kChartWidth * kViewport[1] + 1.0;
  struct Expectation {
    Rgb colour;
    double (*f)(double);
    double xmin = INFINITY, xmax = -INFINITY;
    int points = 0;
  };
  std::array<Expectation, 2> series{{{kSeriesColours[0], line}, {kSeriesColours[1], parabola}}};
  for (const auto& path : doc.paths) {
    const auto colour = strokeColour(path.style);
    if (!colour) continue;
    for (auto& s : series) {
      if (distance(*colour, s.colour) > 2) continue;
      for (const auto& [px, py] : vertices(path)) {
        if (px < plotLeft || px > plotRight) continue;  // the legend's sample line
        const double x = m.dataX(px);
        const double y = m.dataY(py);
        EXPECT_NEAR(y, s.f(x), 0.6) << "vertex (" << px << ", " << py << ") → (" << x << ", " << y << ")";
        s.xmin = std::min(s.xmin, x);
        s.xmax = std::max(s.xmax, x);
        ++s.points;
      }
    }
  }
  for (const auto& s : series) {
    EXPECT_GT(s.points, 5);
    EXPECT_NEAR(s.xmin, 0.0, 0.05);
    EXPECT_GT(s.xmax, 9.9);  // the parabola leaves the window at x = 10 too
  }
}

TEST(ChartFiles, PngAndSvgWrittenAtomically) {
  ScratchDir dir;
  report::writeChart(knownCurves(), dir.path() / "charts", "known");
  EXPECT_TRUE(fs::exists(dir / "charts/known.png"));
  EXPECT_TRUE(fs::exists(dir / "charts/known.svg"));
  for (const auto& entry : fs::directory_iterator(dir / "charts")) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
  const std::string png = testing::readFile(dir / "charts/known.png");
  EXPECT_EQ(png.substr(1, 3), "PNG");
}

TEST(ChartOverlay, DesignsGetTheirColourAndSeriesTheirDashes) {
  Chart a = knownCurves();
  Chart b = knownCurves();
  b.series.pop_back();
  const Chart o = report::overlay("Overlay", "two designs", {{"unmodified", a}, {"optimum", b}});
  ASSERT_EQ(o.series.size(), 3u);
  EXPECT_EQ(o.series[0].label, "unmodified: line");
  EXPECT_EQ(o.series[1].label, "unmodified: parabola");
  EXPECT_EQ(o.series[2].label, "optimum");  // its chart has one series
  EXPECT_EQ(o.series[0].style.colour, 0);
  EXPECT_EQ(o.series[1].style.colour, 0);
  EXPECT_EQ(o.series[2].style.colour, 1);
  EXPECT_EQ(o.series[0].style.line, report::LineStyle::Solid);
  EXPECT_EQ(o.series[1].style.line, report::LineStyle::Dashed);
  EXPECT_EQ(o.x.label, "x");
  const Image image = decodePng(report::renderChart(o, report::ImageFormat::Png));
  const Mapping m{0.0, 10.0, 0.0, 100.0};
  // Design 1 drew the line in its colour over design 0's identical line.
  EXPECT_TRUE(colourNear(image, m.px(5.0), m.py(50.0), kSeriesColours[1]));
}

// --- Plot selection ----------------------------------------------------------------------------

TEST(PlotSelection, LegacyCodesOneAndThreeDraw) {
  GearSystem system;
  system.plots = {0, 1, 2, 3, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  const auto s = report::plotSelection(system, std::nullopt);
  EXPECT_FALSE(s.draws("profile_modification"));
  EXPECT_TRUE(s.draws("tooth_deflection"));
  EXPECT_FALSE(s.draws("static_transmission_error"));
  EXPECT_TRUE(s.draws("dynamic_transmission_error"));
  EXPECT_TRUE(s.draws("harris_map"));
  EXPECT_TRUE(s.draws("harris_curves"));
  EXPECT_FALSE(s.draws("no_such_chart"));
}

TEST(PlotSelection, OptionOverridesTheCodes) {
  GearSystem system;
  system.plots.fill(1);
  const auto none = report::plotSelection(system, "none");
  for (const char* name : kPlotNames) EXPECT_FALSE(none.draws(name));
  EXPECT_FALSE(none.draws("harris_map"));
  system.plots.fill(0);
  const auto all = report::plotSelection(system, "all");
  for (const char* name : kPlotNames) EXPECT_TRUE(all.draws(name));
  const auto list = report::plotSelection(system, "static_tooth_load, harris_curves");
  EXPECT_TRUE(list.draws("static_tooth_load"));
  EXPECT_TRUE(list.draws("harris_curves"));
  EXPECT_FALSE(list.draws("harris_map"));
  EXPECT_FALSE(list.draws("static_transmission_error"));
}

TEST(PlotSelection, UnknownNamesAreInputErrors) {
  GearSystem system;
  try {
    report::plotSelection(system, "static_tooth_load,bogus,,");
    FAIL() << "no error";
  } catch (const InputError& error) {
    ASSERT_EQ(error.messages().size(), 3u);
    EXPECT_NE(error.messages()[0].find("unknown chart 'bogus'"), std::string::npos) << error.messages()[0];
    EXPECT_NE(error.messages()[0].find("dynamic_factor_speed_survey"), std::string::npos);
    EXPECT_NE(error.messages()[1].find("empty chart name"), std::string::npos);
  }
}

// --- The DANST charts from real results --------------------------------------------------------

std::set<std::string> filesIn(const fs::path& folder) {
  std::set<std::string> names;
  if (!fs::exists(folder)) return names;
  for (const auto& entry : fs::directory_iterator(folder)) names.insert(entry.path().filename().string());
  return names;
}

std::set<std::string> pictures(const fs::path& folder) {
  std::set<std::string> names;
  for (const auto& name : filesIn(folder)) {
    const auto ext = fs::path(name).extension();
    if (ext == ".png" || ext == ".svg") names.insert(name);
  }
  return names;
}

const std::vector<std::string> kStaticCharts = {"profile_modification", "tooth_deflection", "static_transmission_error",
                                                "static_tooth_load", "static_tooth_stiffness",
                                                "fft_static_transmission_error", "tooth_profile"};

TEST(PlotCommand, StaticCodesZeroAndTwoDrawNoPictureOneAndThreeDo) {
  ScratchDir dir;
  for (const int code : {0, 1, 2, 3}) {
    const fs::path out = dir / ("code" + std::to_string(code));
    const auto run = runGearopt({"static", testing::casePath("TEST-1.yaml").string(), "--quiet", "--out", out.string(),
                                 "--set", "plots.static_transmission_error=" + std::to_string(code)},
                                dir.path());
    ASSERT_EQ(run.exitCode, 0) << run.err;
    EXPECT_TRUE(fs::exists(out / "ste.csv")) << "code " << code;
    const bool drawn = code == 1 || code == 3;
    EXPECT_EQ(fs::exists(out / "static_transmission_error.png"), drawn) << "code " << code;
    EXPECT_EQ(fs::exists(out / "static_transmission_error.svg"), drawn) << "code " << code;
    // TEST-1 asks for no other static chart.
    EXPECT_EQ(pictures(out).size(), drawn ? 2u : 0u) << "code " << code;
  }
}

TEST(PlotCommand, LegacyInputFileCodesSelectToo) {
  ScratchDir dir;
  const auto run = runGearopt({"static", testing::casePath("TEST-1.IN").string(), "--quiet", "--out", "out"}, dir.path());
  ASSERT_EQ(run.exitCode, 0) << run.err;
  EXPECT_EQ(pictures(dir / "out"), (std::set<std::string>{"static_transmission_error.png", "static_transmission_error.svg"}));
}

TEST(PlotCommand, PlotsOptionOverridesTheCodes) {
  ScratchDir dir;
  const std::string model = testing::casePath("TEST-1.yaml").string();
  auto run = runGearopt({"static", model, "--quiet", "--out", "none", "--plots", "none"}, dir.path());
  ASSERT_EQ(run.exitCode, 0) << run.err;
  EXPECT_TRUE(pictures(dir / "none").empty());
  EXPECT_TRUE(fs::exists(dir / "none/ste.csv"));

  run = runGearopt({"static", model, "--quiet", "--out", "all", "--plots", "all"}, dir.path());
  ASSERT_EQ(run.exitCode, 0) << run.err;
  std::set<std::string> expected;
  for (const auto& name : kStaticCharts) expected.insert({name + ".png", name + ".svg"});
  EXPECT_EQ(pictures(dir / "all"), expected);
  for (const auto& name : kStaticCharts) {
    const Image image = decodePng(testing::readFile(dir / "all" / (name + ".png")));
    EXPECT_EQ(image.width, kChartWidth) << name;
    EXPECT_TRUE(parseSvg(testing::readFile(dir / "all" / (name + ".svg"))).wellFormed) << name;
  }

  run = runGearopt({"static", model, "--quiet", "--out", "list", "--plots", "static_tooth_load,profile_modification"},
                   dir.path());
  ASSERT_EQ(run.exitCode, 0) << run.err;
  EXPECT_EQ(pictures(dir / "list"), (std::set<std::string>{"profile_modification.png", "profile_modification.svg",
                                                           "static_tooth_load.png", "static_tooth_load.svg"}));
}

TEST(PlotCommand, FailingRunsLeaveNoPicture) {
  ScratchDir dir;
  const std::string model = testing::casePath("TEST-1.yaml").string();
  auto run = runGearopt({"static", model, "--quiet", "--out", "bad", "--plots", "all", "--set", "pinion.teeth=x"},
                        dir.path());
  EXPECT_EQ(run.exitCode, 2);
  EXPECT_TRUE(filesIn(dir / "bad").empty());
  run = runGearopt({"static", model, "--quiet", "--out", "badname", "--plots", "static_tooth_load,bogus"}, dir.path());
  EXPECT_EQ(run.exitCode, 2);
  EXPECT_NE(run.err.find("--plots static_tooth_load,bogus: unknown chart 'bogus'"), std::string::npos) << run.err;
  EXPECT_TRUE(filesIn(dir / "badname").empty());
  run = runGearopt({"harris", model, "--quiet", "--out", "badtorque", "--torques", "100,-5"}, dir.path());
  EXPECT_EQ(run.exitCode, 2);
  EXPECT_TRUE(filesIn(dir / "badtorque").empty());
}

TEST(PlotCommand, HarrisDrawsTheMapAndTheCurves) {
  ScratchDir dir;
  const std::string model = testing::casePath("TEST-1.yaml").string();
  auto run = runGearopt({"harris", model, "--quiet", "--out", "h", "--torques", "200,700,1000"}, dir.path());
  ASSERT_EQ(run.exitCode, 0) << run.err;
  EXPECT_EQ(pictures(dir / "h"), (std::set<std::string>{"harris_curves.png", "harris_curves.svg", "harris_map.png",
                                                        "harris_map.svg"}));
  EXPECT_TRUE(fs::exists(dir / "h/harris.csv"));
  run = runGearopt({"harris", model, "--quiet", "--out", "n", "--torques", "200,700", "--plots", "none"}, dir.path());
  ASSERT_EQ(run.exitCode, 0) << run.err;
  EXPECT_TRUE(pictures(dir / "n").empty());
  EXPECT_TRUE(fs::exists(dir / "n/harris_curves.csv"));
}

// The harris_map PNG puts its markers where (torque, PTP STE) of the CSV map to.
TEST(PlotCommand, HarrisMapPointsLieWhereTheCsvSays) {
  ScratchDir dir;
  const auto run = runGearopt({"harris", testing::casePath("TEST-1.yaml").string(), "--quiet", "--out", "h",
                               "--torques", "200,500,700,1000", "--plots", "harris_map"},
                              dir.path());
  ASSERT_EQ(run.exitCode, 0) << run.err;
  std::istringstream csv(testing::readFile(dir / "h/harris.csv"));
  std::string row;
  std::getline(csv, row);  // header
  Chart c;
  Series s;
  while (std::getline(csv, row)) {
    const auto comma = row.find(',');
    s.x.push_back(std::stod(row.substr(0, comma)));
    s.y.push_back(std::stod(row.substr(comma + 1)));
  }
  ASSERT_EQ(s.x.size(), 4u);
  c.x.includeZero = c.y.includeZero = true;
  s.style.marker = report::Marker::Circle;
  c.series.push_back(s);
  const auto w = report::plotWindow(c);  // the same rule the command's chart used
  const Mapping m{w.x.min, w.x.max, w.y.min, w.y.max};
  const Image image = decodePng(testing::readFile(dir / "h/harris_map.png"));
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    EXPECT_TRUE(colourNear(image, m.px(s.x[i]), m.py(s.y[i]), kSeriesColours[0], 3)) << s.x[i] << " lb·in";
  }
}

// --- Chart functions on real results (TEST-1) ---------------------------------------------------

double largest(const std::vector<double>& v) {
  double m = -INFINITY;
  for (const double x : v) {
    if (std::isfinite(x)) m = std::max(m, x);
  }
  return m;
}

bool ascendingWhereFinite(const std::vector<double>& v) {
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (!(v[i] > v[i - 1])) return false;
  }
  return true;
}

// Every finite point of every series of `chart` is drawn in its colour, where plotWindow() maps it.
void expectSeriesDrawn(const Chart& chart, const std::string& name) {
  const Image image = decodePng(report::renderChart(chart, report::ImageFormat::Png));
  const auto w = report::plotWindow(chart);
  const Mapping m{w.x.min, w.x.max, w.y.min, w.y.max};
  for (std::size_t i = 0; i < chart.series.size(); ++i) {
    const Series& s = chart.series[i];
    const Rgb colour = kSeriesColours[static_cast<std::size_t>(s.style.colour.value_or(static_cast<int>(i)))];
    int checked = 0, found = 0;
    const std::size_t stride = std::max<std::size_t>(1, s.x.size() / 25);
    for (std::size_t k = 0; k < s.x.size(); k += stride) {
      if (!std::isfinite(s.y[k])) continue;
      const double px = m.px(s.x[k]), py = m.py(s.y[k]);
      // Away from the frame and the legend: there the frame or another series may cover the curve.
      if (px < kChartWidth * kViewport[0] + 4 || px > kChartWidth * kViewport[1] - 4 ||
          py < kChartHeight * (1 - kViewport[3]) + 4 || py > kChartHeight * (1 - kViewport[2]) - 4) {
        continue;
      }
      ++checked;
      found += colourNear(image, px, py, colour, 3) ? 1 : 0;
    }
    // Later series may cover earlier ones where they coincide (static under dynamic load): most
    // points, not all, must show.
    EXPECT_GE(found, checked * 6 / 10) << name << ", series '" << s.label << "': " << found << " of " << checked;
  }
}

struct Test1 {
  io::LoadedModel model = io::loadModel(testing::casePath("TEST-1.yaml"));
  const GearSystem& system = model.system;
  DynamicWorkspace workspace = buildDynamicWorkspace(system, system.torque);
};

TEST(DanstCharts, StaticChartsShowTheStaticResult) {
  const Test1 t;
  const StaticResult& r = t.workspace.modified;
  const UnitSystem units = t.system.units;
  constexpr double kLbPerN = 1.0 / 4.4482216152605;
  const Chart load = report::staticToothLoadChart(t.workspace.tables, r, units, "TEST-1");
  ASSERT_EQ(load.series.size(), 2u);
  EXPECT_TRUE(ascendingWhereFinite(load.series[0].x)) << "one tooth's path runs forward in roll angle";
  EXPECT_NEAR(largest(load.series[0].y), largest(r.pairLoad) * kLbPerN, 1e-9);
  EXPECT_NEAR(load.series[1].y[0], r.transmittedLoad * kLbPerN, 1e-9);
  EXPECT_EQ(load.y.unit, "lb");
  EXPECT_EQ(load.x.unit, "deg");
  const Chart ste = report::staticTransmissionErrorChart(r, units, "TEST-1");
  ASSERT_EQ(ste.series[0].x.size(), static_cast<std::size_t>(r.positions));
  EXPECT_NEAR(ste.series[0].x[0], r.rollAngle[0] * 180.0 / M_PI, 1e-12);
  EXPECT_NEAR(ste.series[0].y[5], r.ste[5] / 0.0254, 1e-15);
  EXPECT_EQ(ste.y.unit, "in");
  const Chart profile = report::profileModificationChart(t.workspace.tables.geometry, t.workspace.modification, units, "");
  EXPECT_NEAR(largest(profile.series[0].y), 0.001, 1e-9);  // TEST-1: 0.0010 in at the pinion tip
  for (const Chart& c : {load, ste, profile, report::toothDeflectionChart(t.workspace.tables, r, units, ""),
                         report::staticToothStiffnessChart(t.workspace.tables, r, units, ""),
                         report::steSpectrumChart(r, units, "")}) {
    expectSeriesDrawn(c, c.title);
  }
}

TEST(DanstCharts, DynamicAndSweepChartsShowTheirResults) {
  const Test1 t;
  const DynamicResult r = solveDynamic(t.workspace.drive, t.workspace.mesh, 6000.0);
  ASSERT_TRUE(r.converged);
  const UnitSystem units = t.system.units;
  const auto& tables = t.workspace.tables;
  const Chart load = report::dynamicToothLoadChart(tables, r, units, "");
  constexpr double kLbPerN = 1.0 / 4.4482216152605;
  EXPECT_NEAR(largest(load.series[1].y), largest(r.staticLoad) * kLbPerN, 1e-9);
  EXPECT_NEAR(largest(load.series[0].y), largest(r.dynamicLoad) * kLbPerN, 1e-9);
  const std::vector<double> rpms = {3000, 4000, 5000, 6000, 7000, 8000};
  const std::vector<DynamicResult> sweep = sweepDynamic(t.workspace.drive, t.workspace.mesh, rpms);
  const Chart survey = report::speedSurveyChart(sweep, units, "");
  ASSERT_EQ(survey.series[0].x, rpms);
  for (std::size_t i = 0; i < rpms.size(); ++i) EXPECT_EQ(survey.series[0].y[i], sweep[i].dynamicFactor);
  // --factor applied: max dynamic tooth load / W.
  const Chart applied = report::speedSurveyChart(sweep, units, "", report::SurveyFactor::Applied);
  for (std::size_t i = 0; i < rpms.size(); ++i) EXPECT_EQ(applied.series[0].y[i], sweep[i].dynamicLoadFactor);
  for (const Chart& c : {load, survey, report::dynamicTransmissionErrorChart(r, units, ""),
                         report::dynamicLoadSpectrumChart(r, units, ""), report::steSpectrumChart(r, units, ""),
                         report::frictionCoefficientChart(tables, r, units, ""), report::frictionTorqueChart(r, units, ""),
                         report::dynamicStressChart(tables, r, units, "")}) {
    expectSeriesDrawn(c, c.title);
  }

  // What the dynamic and sweep commands will write, by name.
  ScratchDir dir;
  const auto all = report::plotSelection(t.system, "all");
  const report::DynamicReport dynamicReport{"TEST-1.yaml", t.system, t.system.torque, r, t.workspace.drive};
  std::set<std::string> names;
  for (const auto& f : report::dynamicChartFiles(dynamicReport, tables, all, dir.path())) {
    names.insert(f.path.filename().string());
    if (f.path.extension() == ".svg") {
      EXPECT_TRUE(parseSvg(f.content).wellFormed) << f.path;
    } else {
      EXPECT_EQ(decodePng(f.content).width, kChartWidth) << f.path;
    }
  }
  std::set<std::string> expected;
  for (const char* n : {"dynamic_transmission_error", "dynamic_and_static_load", "fft_static_transmission_error",
                        "fft_dynamic_load", "friction_coefficient", "friction_torque", "dynamic_stress"}) {
    expected.insert({std::string(n) + ".png", std::string(n) + ".svg"});
  }
  EXPECT_EQ(names, expected);
  const report::SweepReport sweepReport{"TEST-1.yaml", t.system, t.system.torque, sweep, t.workspace.drive};
  const auto sweepFiles = report::sweepChartFiles(sweepReport, all, dir.path());
  ASSERT_EQ(sweepFiles.size(), 2u);
  EXPECT_EQ(sweepFiles[0].path.filename(), "dynamic_factor_speed_survey.png");
  EXPECT_TRUE(report::sweepChartFiles(sweepReport, report::plotSelection(t.system, "none"), dir.path()).empty());
}

TEST(DanstCharts, HarrisMapOverlaysDesigns) {
  const Test1 t;
  const MeshTables& tables = t.workspace.tables;
  std::vector<StaticResult> relieved, unmodified;
  const Modification none{};
  for (const double torque : {20.0, 50.0, 80.0, 110.0}) {  // N·m
    relieved.push_back(solveStatic(tables, resolveModification(t.system, tables, torque), torque));
    unmodified.push_back(solveStatic(tables, none, torque));
  }
  const Chart map = report::harrisMapChart({{"relieved", relieved}, {"unmodified", unmodified}}, t.system.units, "");
  ASSERT_EQ(map.series.size(), 2u);
  EXPECT_EQ(map.series[1].label, "unmodified");
  EXPECT_NEAR(map.series[1].y[3], unmodified[3].stePtp / 0.0254, 1e-12);
  EXPECT_EQ(map.x.unit, "lb·in");
  expectSeriesDrawn(map, "harris map");
  const Chart family = report::steFamilyChart(relieved, t.system.units, "");
  ASSERT_EQ(family.series.size(), 4u);
  expectSeriesDrawn(family, "STE family");
}

// The tooth_profile chart of a shaper-cut TEST-1 (40 teeth): the shaper's outlines are drawn where
// they map, the hob's dashed beneath show where the fillets differ; geometry.csv holds both.
TEST(DanstCharts, ToothProfileOverlaysTheShaperAndTheHob) {
  io::LoadOptions options;
  options.overrides = {"cutter.type=shaper"};
  const io::LoadedModel model = io::loadModel(testing::casePath("TEST-1.yaml"), options);
  const GearSystem& s = model.system;
  ASSERT_EQ(s.cutterTeeth, 40);
  const MeshGeometry g = buildGeometry(s);
  const std::vector<ToothGeometry> hob = {buildToothGeometry(s, true, CutterType::Hob),
                                          buildToothGeometry(s, false, CutterType::Hob)};
  const Chart c = report::toothProfileChart(g, hob, s.units, "TEST-1");
  ASSERT_EQ(c.series.size(), 4u);
  EXPECT_EQ(c.series[2].label, "pinion, shaper, 40 teeth");
  EXPECT_EQ(c.series[1].label, "gear, hob");
  EXPECT_EQ(c.x.unit, "in");
  // The pinion's drive flank on the left, in inches, from the root circle past the form point.
  ASSERT_GT(c.series[2].x.size(), g.pinion.formIndex);
  EXPECT_NEAR(c.series[2].x[7], -g.pinion.outline[7].h / 0.0254, 1e-12);
  EXPECT_NEAR(c.series[3].y[7], g.gear.outline[7].y / 0.0254, 1e-12);
  EXPECT_LE(c.series[2].y.back(), *c.y.max);

  const Image image = decodePng(report::renderChart(c, report::ImageFormat::Png));
  const auto w = report::plotWindow(c);
  const Mapping m{w.x.min, w.x.max, w.y.min, w.y.max};
  const auto inside = [](double px, double py) {
    return px > kChartWidth * kViewport[0] + 4 && px < kChartWidth * kViewport[1] - 4 &&
           py > kChartHeight * (1 - kViewport[3]) + 4 && py < kChartHeight * (1 - kViewport[2]) - 4;
  };
  // The shaper's outlines (drawn last) show at their points.
  for (std::size_t i = 2; i < 4; ++i) {
    int checked = 0, found = 0;
    for (std::size_t k = 0; k < c.series[i].x.size(); k += 5) {
      const double px = m.px(c.series[i].x[k]), py = m.py(c.series[i].y[k]);
      if (!inside(px, py)) continue;
      ++checked;
      found += colourNear(image, px, py, kSeriesColours[0], 2) ? 1 : 0;
    }
    EXPECT_GE(found, checked * 9 / 10) << c.series[i].label << ": " << found << " of " << checked;
  }
  // The hob's fillet shows where it lies more than 4 pixels from the shaper's outline.
  int apart = 0, shown = 0;
  for (std::size_t i = 0; i < 2; ++i) {
    const Series& h = c.series[i];
    const Series& sh = c.series[i + 2];
    for (std::size_t k = 0; k < h.x.size(); ++k) {
      const double px = m.px(h.x[k]), py = m.py(h.y[k]);
      if (!inside(px, py)) continue;
      // Pixel distance to the shaper's polyline.
      double nearest = INFINITY;
      for (std::size_t j = 1; j < sh.x.size(); ++j) {
        const double ax = m.px(sh.x[j - 1]), ay = m.py(sh.y[j - 1]), bx = m.px(sh.x[j]), by = m.py(sh.y[j]);
        const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
        const double f = len2 > 0 ? std::clamp(((px - ax) * dx + (py - ay) * dy) / len2, 0.0, 1.0) : 0.0;
        nearest = std::min(nearest, std::hypot(px - ax - f * dx, py - ay - f * dy));
      }
      if (nearest < 4.0) continue;
      ++apart;
      // Dashed: a point may fall in a gap between dashes; its neighbourhood holds a dash.
      shown += colourNear(image, px, py, kSeriesColours[1], 4) ? 1 : 0;
    }
  }
  EXPECT_GT(apart, 10) << "the 40-tooth shaper's fillet should differ visibly from the hob's";
  EXPECT_GE(shown, apart * 7 / 10) << shown << " of " << apart;

  // The static command draws it by default for a shaper-cut model and writes both outlines.
  ScratchDir dir;
  const auto run = runGearopt({"static", testing::casePath("TEST-1.yaml").string(), "--quiet", "--out", "o", "--set",
                               "cutter.type=shaper"},
                              dir.path());
  ASSERT_EQ(run.exitCode, 0) << run.err;
  EXPECT_TRUE(fs::exists(dir / "o/tooth_profile.png"));
  EXPECT_TRUE(parseSvg(testing::readFile(dir / "o/tooth_profile.svg")).wellFormed);
  std::istringstream csv(testing::readFile(dir / "o/geometry.csv"));
  std::string row;
  std::getline(csv, row);
  EXPECT_EQ(row, "gear,cutter,y_in,h_in");
  std::map<std::string, std::vector<std::pair<double, double>>> rows;
  while (std::getline(csv, row)) {
    std::istringstream cells(row);
    std::string gear, cutter, y, hh;
    std::getline(cells, gear, ',');
    std::getline(cells, cutter, ',');
    std::getline(cells, y, ',');
    std::getline(cells, hh, ',');
    rows[gear + " " + cutter].emplace_back(std::stod(y), std::stod(hh));
  }
  ASSERT_EQ(rows.size(), 4u);
  ASSERT_EQ(rows["pinion shaper"].size(), g.pinion.outline.size());
  ASSERT_EQ(rows["gear hob"].size(), hob[1].outline.size());
  EXPECT_NEAR(rows["pinion shaper"][3].second * 0.0254, g.pinion.outline[3].h, 1e-15);
  EXPECT_NEAR(rows["gear hob"][3].first * 0.0254, hob[1].outline[3].y, 1e-15);
}

}  // namespace
}  // namespace gearopt
