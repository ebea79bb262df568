// The report page of `gearopt report`, generated once from a small, quick study (TEST-1, two
// speeds, small budgets, a two-case duty cycle and four tolerance samples: four designs): report.html is one self-contained file (no script, nothing fetched,
// the charts embedded as PNG data: URIs that are byte for byte the PNG files report.md links);
// every embedded chart decodes, is non-blank and shows each design's data where the CSV says;
// and headless Chromium (Debian's `chromium`, installed by scripts/setup.sh) loads the page with
// no console message and every image at a non-zero size. The browser test skips only where the
// chromium package is not available; installed-but-missing is a failure.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <tuple>

#include <png.h>

#include "src/report/chart.hpp"
#include "tests/src/png_image.hpp"
#include "tests/src/test_support.hpp"

namespace gearopt {
namespace {

namespace fs = std::filesystem;
using report::kChartHeight;
using report::kChartWidth;
using report::kSeriesColours;
using report::kViewport;
using report::Rgb;
using testing::readFile;

// Speeds where TEST-1 unmodified, its static optimum and nearby reliefs all settle periodically
// (as tests/optim/report_cli_test.cpp's quick study); three Harris torques, three survey speeds.
const std::string kQuickStudy =
    "torque: 700\n"
    "speed_band: {rpm: [8000, 9000]}\n"
    "design: {shapes: linear}\n"
    "search: {max_evaluations: 400, seed: 2}\n"
    "dynamic_search: {algorithm: cobyla, max_evaluations: 30}\n"
    "report:\n"
    "  speeds: [8000, 9000]\n"
    "  survey: {from: 8000, to: 9000, step: 500}\n"
    "  torque_band: {from_percent: 50, to_percent: 110, points: 3}\n"
    "  harris: {torques: [200, 450, 700]}\n"
    "duty_cycle:\n"
    "  cases:\n"
    "    - {torque: 350, weight: 0.3}\n"
    "    - {torque: 700, weight: 0.7, speeds: {rpm: [8000, 9000]}}\n"
    "tolerances: {both: {amount: 0.0001, start_roll_deg: 0.5}, samples: 4}\n"
    "robust_search: {max_evaluations: 200}\n";

// The seven charts of the page's Charts section, in its order, then the drawing spec's
// profile-tolerance chart at its end; the design keys in colour order.
const std::array<std::string, 7> kCharts = {"profile_modification",     "static_transmission_error",
                                            "harris_map",               "dynamic_factor_speed_survey",
                                            "dynamic_and_static_load",  "robust_ste_distribution",
                                            "robust_dynamic_factor_distribution"};
const std::string kDrawingChart = "profile_tolerance_chart";
const std::array<std::string, 4> kDesigns = {"unmodified", "static_optimum", "dynamic_optimum", "robust_optimum"};

// --- Decoding --------------------------------------------------------------------------------

std::string decodeBase64(const std::string& text) {
  static const std::string kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  unsigned buffer = 0;
  int bits = 0;
  for (const char c : text) {
    if (c == '=') break;
    const auto v = kAlphabet.find(c);
    if (v == std::string::npos) {
      ADD_FAILURE() << "not base64: '" << c << "'";
      return out;
    }
    buffer = (buffer << 6) | static_cast<unsigned>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((buffer >> bits) & 0xffu);
    }
  }
  return out;
}

using testing::decodePng;
using testing::Image;

// Anti-aliased line pixels stay within this of the pure colour at their most covered pixels.
bool isColour(Rgb p, Rgb c) {
  return std::max({std::abs(p.r - c.r), std::abs(p.g - c.g), std::abs(p.b - c.b)}) <= 40;
}

bool colourNear(const Image& image, double px, double py, Rgb colour, int radius = 2) {
  const int cx = static_cast<int>(std::lround(px)), cy = static_cast<int>(std::lround(py));
  for (int y = std::max(0, cy - radius); y <= std::min(image.height - 1, cy + radius); ++y) {
    for (int x = std::max(0, cx - radius); x <= std::min(image.width - 1, cx + radius); ++x) {
      if (isColour(image.at(x, y), colour)) return true;
    }
  }
  return false;
}

// Pixels of `colour` inside the plot area (kViewport), a few pixels in from the frame.
int plotAreaPixels(const Image& image, Rgb colour) {
  const int left = static_cast<int>(kChartWidth * kViewport[0]) + 3;
  const int right = static_cast<int>(kChartWidth * kViewport[1]) - 3;
  const int top = static_cast<int>(kChartHeight * (1.0 - kViewport[3])) + 3;
  const int bottom = static_cast<int>(kChartHeight * (1.0 - kViewport[2])) - 1;
  int n = 0;
  for (int y = top; y <= bottom; ++y) {
    for (int x = left; x <= right; ++x) n += isColour(image.at(x, y), colour) ? 1 : 0;
  }
  return n;
}

// A CSV file as columns by header name.
std::map<std::string, std::vector<double>> readCsv(const fs::path& path) {
  std::istringstream in(readFile(path));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::istringstream h(line); std::getline(h, line, ',');) names.push_back(line);
  std::map<std::string, std::vector<double>> columns;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string cell;
    for (std::size_t i = 0; i < names.size(); ++i) {
      std::getline(row, cell, ',');
      // Text columns (the response type) read as NaN: only the numbers are checked here.
      char* end = nullptr;
      const double value = cell.empty() ? NAN : std::strtod(cell.c_str(), &end);
      columns[names[i]].push_back(cell.empty() || *end != '\0' ? NAN : value);
    }
  }
  return columns;
}

// Each design's points of a chart, from the CSV, lie on pixels of the design's colour, or under a
// curve drawn after it (the designs are drawn in order and may coincide). The window is the one
// the chart layer computes for the same data and axis settings (plotWindow), so this checks the
// picture against the numbers independently of how the report built the chart.
// `window` holds further series of the chart that widen its plot window (percentile bands).
void expectDesignsWhereTheCsvSays(const Image& image, const std::vector<double>& x,
                                  const std::vector<std::vector<double>>& ys, bool includeZeroX, bool includeZeroY,
                                  bool markers, const std::string& what,
                                  const std::vector<std::vector<double>>& window = {}) {
  report::Chart c;
  c.x.includeZero = includeZeroX;
  c.y.includeZero = includeZeroY;
  for (const auto* list : {&ys, &window}) {
    for (const auto& y : *list) {
      report::Series s{"", x, y, {}};
      if (markers) s.style.marker = report::Marker::Circle;
      c.series.push_back(s);
    }
  }
  const report::PlotWindow w = report::plotWindow(c);
  const auto px = [&](double v) {
    return kChartWidth * (kViewport[0] + (v - w.x.min) / (w.x.max - w.x.min) * (kViewport[1] - kViewport[0]));
  };
  const auto py = [&](double v) {
    return kChartHeight * (1.0 - kViewport[2] - (v - w.y.min) / (w.y.max - w.y.min) * (kViewport[3] - kViewport[2]));
  };
  const std::size_t n = ys.size();
  for (std::size_t d = 0; d < n; ++d) {
    int shown = 0, hidden = 0, missing = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (!std::isfinite(ys[d][i])) continue;
      const double X = px(x[i]), Y = py(ys[d][i]);
      if (colourNear(image, X, Y, kSeriesColours[d])) {
        ++shown;
        continue;
      }
      bool covered = false;  // a later design's polyline passes within 3 pixels
      for (std::size_t e = d + 1; e < n && !covered; ++e) {
        for (std::size_t k = 0; k + 1 < x.size() && !covered; ++k) {
          const double ax = px(x[k]), ay = py(ys[e][k]), bx = px(x[k + 1]), by = py(ys[e][k + 1]);
          const double len2 = (bx - ax) * (bx - ax) + (by - ay) * (by - ay);
          const double t = len2 > 0 ? std::clamp(((X - ax) * (bx - ax) + (Y - ay) * (by - ay)) / len2, 0.0, 1.0) : 0.0;
          covered = std::hypot(ax + t * (bx - ax) - X, ay + t * (by - ay) - Y) <= 3.0;
        }
        // Or a later design's marker (a percentile band chart draws markers at each point).
        covered = covered || (markers && colourNear(image, X, Y, kSeriesColours[e], 4));
      }
      ++(covered ? hidden : missing);
    }
    EXPECT_GT(shown, 0) << what << ": " << kDesigns[d] << " not drawn";
    // Allow the odd anti-aliasing miss on a steep stretch, not a misplaced curve.
    EXPECT_LE(missing, static_cast<int>(x.size()) / 50) << what << ": " << kDesigns[d] << ": " << missing
                                                        << " points without its colour (" << shown << " shown, "
                                                        << hidden << " under a later design)";
  }
}

// robust.csv's rows of one quantity: x (torque or rpm) and each design's column `name`, in
// kDesigns order.
struct RobustColumns {
  std::vector<double> x;
  std::vector<std::vector<double>> perDesign;
};
RobustColumns robustColumns(const fs::path& path, const std::string& quantity, const std::string& xColumn,
                            const std::string& name) {
  std::istringstream in(readFile(path));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::istringstream h(line); std::getline(h, line, ',');) names.push_back(line);
  RobustColumns out;
  out.perDesign.assign(kDesigns.size(), {});
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::istringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    cells.resize(names.size());
    std::map<std::string, std::string> byName;
    for (std::size_t i = 0; i < names.size(); ++i) byName[names[i]] = cells[i];
    if (byName["quantity"] != quantity) continue;
    const auto d = static_cast<std::size_t>(std::find(kDesigns.begin(), kDesigns.end(), byName["design"]) - kDesigns.begin());
    if (d == 0) out.x.push_back(std::stod(byName[xColumn]));
    out.perDesign.at(d).push_back(std::stod(byName[name]));
  }
  return out;
}

// --- The report, generated once --------------------------------------------------------------

class ReportPage : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(fs::temp_directory_path() / ("gearopt-ReportPage-" + std::to_string(::getpid())));
    fs::remove_all(*root_);
    fs::create_directories(*root_);
    testing::writeFile(*root_ / "quick.yaml", "model: " + testing::casePath("TEST-1.yaml").string() + "\n" + kQuickStudy);
    const testing::RunResult r = testing::runGearopt({"report", "quick.yaml", "--quiet", "--json", "run.json"}, *root_);
    exitCode_ = r.exitCode;
    err_ = new std::string(r.err);
  }
  static void TearDownTestSuite() {
    std::error_code ignored;
    fs::remove_all(*root_, ignored);
    delete root_;
    delete err_;
  }
  void SetUp() override { ASSERT_EQ(exitCode_, 0) << *err_; }

  static fs::path folder() { return *root_ / "results" / "quick"; }
  static std::string html() { return readFile(folder() / "report.html"); }

  // The embedded PNGs, by the chart file each one is (its alt text names the chart).
  static std::vector<std::string> embeddedImages(const std::string& page) {
    // Found by hand: std::regex recurses per character and overflows the stack on 100 kB matches.
    std::vector<std::string> images;
    const std::string start = "<img src=\"data:image/png;base64,";
    for (auto at = page.find(start); at != std::string::npos; at = page.find(start, at + 1)) {
      const auto begin = at + start.size();
      images.push_back(decodeBase64(page.substr(begin, page.find('"', begin) - begin)));
    }
    return images;
  }

  static fs::path* root_;
  static int exitCode_;
  static std::string* err_;
};

fs::path* ReportPage::root_ = nullptr;
int ReportPage::exitCode_ = -1;
std::string* ReportPage::err_ = nullptr;

TEST_F(ReportPage, HtmlIsOneSelfContainedFile) {
  const std::string page = html();
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  // Nothing is fetched: no script, no stylesheet link, no URL but data: ones; the page's own
  // Content-Security-Policy forbids any other load.
  for (const char* absent : {"<script", "<link", "http://", "https://", "src=\"file:", "url(", "@import", "<iframe"}) {
    EXPECT_EQ(page.find(absent), std::string::npos) << absent;
  }
  EXPECT_NE(page.find("Content-Security-Policy\" content=\"default-src 'none'; img-src data:;"), std::string::npos);
  int sources = 0;
  for (auto at = page.find("src="); at != std::string::npos; at = page.find("src=", at + 1), ++sources) {
    EXPECT_EQ(page.compare(at, 27, "src=\"data:image/png;base64,"), 0) << page.substr(at, 40);
  }
  EXPECT_EQ(sources, 8);
  // The content: the comparison table, the charts, the settings, the inputs and the version.
  for (const std::string& text : std::vector<std::string>{
           "<th></th><th class=\"num\">unmodified</th><th class=\"num\">static optimum</th><th class=\"num\">dynamic "
        "optimum</th><th class=\"num\">robust optimum</th>",
        std::string("ste-ptp, duty cycle (weighted mean), p95 of 4 samples"), std::string("design variables on a bound"),
        std::string("PTP STE per duty-cycle torque"), std::string("dynamic-load-rms"),
        std::string("<h2>Comparison</h2>"), std::string("<h2>Charts</h2>"), std::string("<h2>Settings</h2>"),
        std::string("<h2>Inputs</h2>"), std::string("max dynamic factor over the speed band"),
        std::string("Written by gearopt " GEAROPT_VERSION), std::string("harris: {torques: [200, 450, 700]}"),
        std::string("youngs_modulus: "), std::string("Dynamic tooth load at the band's worst speed"),
        std::string("<h2>Verdict</h2>"), std::string("<h2>Drawing spec: robust optimum</h2>"),
        std::string("start diameter d_Ca"), std::string("Profile tolerance (K-) chart")}) {
    EXPECT_NE(page.find(text), std::string::npos) << text;
  }
  // The same content as Markdown, the charts linked to the PNG files beside it.
  const std::string md = readFile(folder() / "report.md");
  for (const std::string& chart : kCharts) {
    EXPECT_NE(md.find("](" + chart + ".png)"), std::string::npos) << chart;
  }
  // The verdict opens the page, the drawing spec closes it.
  EXPECT_LT(md.find("## Verdict"), md.find("## Comparison"));
  EXPECT_GT(md.find("## Drawing spec"), md.find("## Inputs"));
  EXPECT_NE(md.find("](" + kDrawingChart + ".png)"), std::string::npos);
  for (const char* text : {"| | unmodified | static optimum | dynamic optimum | robust optimum |", "## Charts", "## Settings",
                           "## Inputs", "```yaml\nmodel: "}) {
    EXPECT_NE(md.find(text), std::string::npos) << text;
  }
  const auto json = readFile(*root_ / "run.json");
  EXPECT_NE(json.find("\"design_speed_rpm\": 6000.0"), std::string::npos);  // TEST-1's operating.rpm_start
  EXPECT_NE(json.find("\"report_html\": \"" + (fs::canonical(folder()) / "report.html").string() + "\""),
            std::string::npos);
}

TEST_F(ReportPage, EveryEmbeddedChartIsItsPngFileAndShowsItsData) {
  const std::vector<std::string> images = embeddedImages(html());
  ASSERT_EQ(images.size(), kCharts.size() + 1);
  EXPECT_EQ(images.back(), readFile(folder() / (kDrawingChart + ".png")));
  std::map<std::string, Image> decoded;
  for (std::size_t i = 0; i < kCharts.size(); ++i) {
    const std::string file = readFile(folder() / (kCharts[i] + ".png"));
    EXPECT_EQ(images[i], file) << kCharts[i] << ": the embedded image is not the PNG file report.md links";
    const Image image = decodePng(images[i]);
    ASSERT_EQ(image.width, kChartWidth) << kCharts[i];
    ASSERT_EQ(image.height, kChartHeight) << kCharts[i];
    // Non-blank: each design's colour lies in the plot area (the designs differ in every chart
    // of this study: the dynamic search moved away from the static optimum).
    for (std::size_t d = 0; d < kDesigns.size(); ++d) {
      EXPECT_GT(plotAreaPixels(image, kSeriesColours[d]), 20) << kCharts[i] << ": no " << kDesigns[d] << " curve";
    }
    decoded[kCharts[i]] = image;
  }
  // And the curves lie where the CSV's numbers map, with the axis settings of their charts.
  const auto ste = readCsv(folder() / "ste.csv");
  expectDesignsWhereTheCsvSays(decoded["static_transmission_error"], ste.at("roll_angle_deg"),
                               {ste.at("ste_unmodified_in"), ste.at("ste_static_optimum_in"),
                                ste.at("ste_dynamic_optimum_in"), ste.at("ste_robust_optimum_in")},
                               false, false, false, "STE");
  const auto harris = readCsv(folder() / "harris.csv");
  ASSERT_EQ(harris.at("torque_lbin").size(), 3u);
  expectDesignsWhereTheCsvSays(decoded["harris_map"], harris.at("torque_lbin"),
                               {harris.at("ste_ptp_unmodified_in"), harris.at("ste_ptp_static_optimum_in"),
                                harris.at("ste_ptp_dynamic_optimum_in"), harris.at("ste_ptp_robust_optimum_in")},
                               true, true, true, "Harris map");
  const auto survey = readCsv(folder() / "dynamic_factor.csv");
  // The survey on the common scale: max tooth load / W.
  expectDesignsWhereTheCsvSays(decoded["dynamic_factor_speed_survey"], survey.at("rpm"),
                               {survey.at("dynamic_load_factor_unmodified"), survey.at("dynamic_load_factor_static_optimum"),
                                survey.at("dynamic_load_factor_dynamic_optimum"),
                                survey.at("dynamic_load_factor_robust_optimum")},
                               false, false, true, "speed survey");
  // The robust charts: each design's median where robust.csv says, in a window that also spans its
  // 5th and 95th percentiles and its value as drawn.
  for (const auto& [chart, quantity, xColumn, zero] :
       std::vector<std::tuple<std::string, std::string, std::string, bool>>{
           {"robust_ste_distribution", "ste_ptp_in", "torque_lbin", true},
           {"robust_dynamic_factor_distribution", "dynamic_load_factor", "rpm", false}}) {
    const RobustColumns median = robustColumns(folder() / "robust.csv", quantity, xColumn, "median");
    ASSERT_EQ(median.x.size(), 2u) << chart;  // two duty-cycle cases; two speeds
    std::vector<std::vector<double>> window;
    for (const char* column : {"p5", "p95", "nominal"}) {
      const RobustColumns c = robustColumns(folder() / "robust.csv", quantity, xColumn, column);
      window.insert(window.end(), c.perDesign.begin(), c.perDesign.end());
    }
    expectDesignsWhereTheCsvSays(decoded[chart], median.x, median.perDesign, false, zero, true, chart, window);
  }
}

TEST_F(ReportPage, FailingRunLeavesNoReport) {
  testing::writeFile(*root_ / "bad.yaml", "model: " + testing::casePath("TEST-1.yaml").string() +
                                              "\nreport:\n  speeds: []\n");
  const testing::RunResult bad = testing::runGearopt({"report", "bad.yaml", "--quiet"}, *root_);
  EXPECT_EQ(bad.exitCode, 2) << bad.err;
  testing::writeFile(*root_ / "diverges.yaml", "model: " + testing::casePath("TEST-1.yaml").string() +
                                                   "\ntorque: 1e308\nspeed_band: {rpm: [8000]}\n"
                                                   "search: {max_evaluations: 20}\n");
  const testing::RunResult failed = testing::runGearopt({"report", "diverges.yaml", "--quiet"}, *root_);
  EXPECT_EQ(failed.exitCode, 3) << failed.err;
  EXPECT_FALSE(fs::exists(*root_ / "results" / "bad"));
  EXPECT_FALSE(fs::exists(*root_ / "results" / "diverges"));
}

// --- Headless Chromium -----------------------------------------------------------------------

bool commandSucceeds(const std::string& command) { return std::system((command + " >/dev/null 2>&1").c_str()) == 0; }

// The page the browser opens: report.html in a frame (same folder, file access allowed), and a
// script that, once the frame has loaded, writes what it finds into <pre id="result">, which
// --dump-dom prints: each image's load state, natural and rendered size; what the report fetched.
constexpr const char* kCheckPage = R"(<!DOCTYPE html>
<html><head><meta charset="utf-8"></head><body>
<pre id="result">NOT LOADED</pre>
<iframe id="report" src="report.html" width="1200" height="900"></iframe>
<script>
document.getElementById('report').addEventListener('load', () => {
  const lines = [];
  const doc = document.getElementById('report').contentDocument;
  if (!doc) {
    lines.push('NO ACCESS');
  } else {
    lines.push('TITLE ' + doc.title);
    lines.push('TABLES ' + doc.querySelectorAll('table').length);
    for (const img of doc.images) {
      img.scrollIntoView();
      const box = img.getBoundingClientRect();
      lines.push('IMAGE ' + (img.complete ? 'complete' : 'incomplete') + ' ' + img.naturalWidth + 'x' +
                 img.naturalHeight + ' ' + Math.round(box.width) + 'x' + Math.round(box.height) + ' ' + img.alt);
    }
    const fetched = doc.defaultView.performance.getEntriesByType('resource').map(e => e.name);
    lines.push('FETCHED ' + fetched.length + ' ' + fetched.join(' '));
  }
  document.getElementById('result').textContent = lines.join('\n');
});
</script>
</body></html>
)";

TEST_F(ReportPage, ChromiumLoadsItWithoutErrorsAndEveryImageHasASize) {
  std::string browser;
  for (const char* name : {"chromium", "chromium-browser"}) {
    if (commandSucceeds(std::string("command -v ") + name)) {
      browser = name;
      break;
    }
  }
  if (browser.empty()) {
    // Skip only where Debian's package cannot be had; scripts/setup.sh installs it everywhere else.
    if (commandSucceeds("apt-cache show chromium")) {
      FAIL() << "the chromium package is available but not installed: run scripts/setup.sh (scripts/test.sh does)";
    }
    GTEST_SKIP() << "headless Chromium is not available here: no chromium package in this system's archive";
  }
  const fs::path check = folder() / "check.html";
  testing::writeFile(check, kCheckPage);
  const fs::path profile = *root_ / "chromium-profile";
  const fs::path dom = *root_ / "dom.html", log = *root_ / "chromium.log";
  // tests/browser/chromium.sh: the browser tests' one way of starting Chromium (flags, fresh profile).
  const std::string command =
      "timeout 120 bash " + testing::shellQuote(std::string(GEAROPT_SOURCE_DIR) + "/tests/browser/chromium.sh") + " " +
      testing::shellQuote(profile.string()) +
      " --allow-file-access-from-files --enable-logging=stderr --v=0 --virtual-time-budget=10000 --dump-dom " +
      testing::shellQuote("file://" + fs::absolute(check).string()) + " >" + testing::shellQuote(dom.string()) + " 2>" +
      testing::shellQuote(log.string());
  const int status = std::system(command.c_str());
  ASSERT_EQ(status, 0) << command << "\n" << readFile(log);
  fs::remove(check);

  const std::string page = readFile(dom);
  const auto begin = page.find("<pre id=\"result\">"), end = page.find("</pre>");
  ASSERT_NE(begin, std::string::npos) << page;
  const std::string result = page.substr(begin + 17, end - begin - 17);
  ASSERT_EQ(result.find("NOT LOADED"), std::string::npos) << "the report did not finish loading\n" << readFile(log);
  ASSERT_EQ(result.find("NO ACCESS"), std::string::npos) << result;
  EXPECT_NE(result.find("TITLE Test Case 1"), std::string::npos) << result;
  EXPECT_EQ(result.find("TABLES 0"), std::string::npos) << result;
  const auto fetched = result.find("FETCHED ");
  ASSERT_NE(fetched, std::string::npos) << result;
  EXPECT_EQ(result.substr(fetched), "FETCHED 0 ") << "the report fetched something";
  const std::regex imageLine(R"(IMAGE (\w+) (\d+)x(\d+) (\d+)x(\d+) (.*))");
  int images = 0;
  for (auto it = std::sregex_iterator(result.begin(), result.end(), imageLine); it != std::sregex_iterator(); ++it) {
    ++images;
    const std::smatch& m = *it;
    EXPECT_EQ(m[1].str(), "complete") << m[6];
    EXPECT_EQ(std::stoi(m[2].str()), kChartWidth) << m[6];  // decoded at its full size
    EXPECT_EQ(std::stoi(m[3].str()), kChartHeight) << m[6];
    EXPECT_GT(std::stoi(m[4].str()), 0) << m[6];  // and laid out with a non-zero size
    EXPECT_GT(std::stoi(m[5].str()), 0) << m[6];
  }
  EXPECT_EQ(images, 8) << result;  // the seven charts and the drawing spec's K-chart

  // Errors: the page has no script, so any console message from it (a blocked load, a failed
  // image, a parse problem the browser reports) is an error.
  std::istringstream lines(readFile(log));
  for (std::string line; std::getline(lines, line);) {
    if (line.find(":CONSOLE") != std::string::npos && line.find("report.html") != std::string::npos) {
      ADD_FAILURE() << "console: " << line;
    }
  }
}

}  // namespace
}  // namespace gearopt
