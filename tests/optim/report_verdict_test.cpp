// The report on one honest scale (issue 20), on the contact-ratio-1.75 pair KB-50-50: there the
// unmodified gears carry the least dynamic tooth load, so the dynamic optimum, searched on the
// max dynamic load factor (max tooth load / W) from the better of the static optimum and the
// unmodified gears, carries no more than they do, and the verdict says which design carries
// least. The verdict names the lowest of each headline quantity as the table (comparison.csv)
// has it; each design's own natural frequencies are those `gearopt static` gives on the model the
// report writes for it; the page opens with the verdict and ends with the drawing spec.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "tests/src/test_support.hpp"

namespace gearopt {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A quick KB-50-50 study: the published band 500–4400 rpm at 7 speeds, a two-case duty cycle,
// four tolerance samples, small budgets (the figures are the report's, whatever the budgets).
const std::string kStudy = "name: kb\n"
                           "model: " + testing::casePath("KB-50-50.yaml").string() + "\n"
                           "torque: 340\n"
                           "speed_band: {from: 500, to: 4400, step: 650}\n"
                           "search: {max_evaluations: 600, seed: 1}\n"
                           "dynamic_search: {algorithm: cobyla, max_evaluations: 40, seed: 1}\n"
                           "duty_cycle:\n"
                           "  cases:\n"
                           "    - {torque: 272, weight: 0.4}\n"
                           "    - {torque: 340, weight: 0.6, speeds: {from: 500, to: 4400, step: 650}}\n"
                           "tolerances: {both: {amount: 2.5, start_roll_deg: 0.5}, samples: 4}\n"
                           "robust_search: {max_evaluations: 200, seed: 1}\n"
                           "report:\n"
                           "  speeds: [1000, 4400]\n"
                           "  survey: {from: 500, to: 4400, step: 150}\n"
                           "  torque_band: {from_percent: 50, to_percent: 110, points: 3}\n"
                           "  harris: {torques: [170, 340]}\n";

class ReportVerdict : public ::testing::Test {
 protected:
  // One report for the suite, in a folder of its own (ScratchDir needs a running test).
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("gearopt-ReportVerdict-" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    fs::create_directories(*dir_);
    testing::writeFile(*dir_ / "study.yaml", kStudy);
    const auto r = testing::runGearopt({"report", "study.yaml", "--json", "report.json"}, *dir_);
    exitCode_ = r.exitCode;
    err_ = r.err;
  }
  static void TearDownTestSuite() {
    std::error_code ignored;
    fs::remove_all(*dir_, ignored);
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override { ASSERT_EQ(exitCode_, 0) << err_; }
  static json report() { return json::parse(testing::readFile(*dir_ / "report.json")); }
  static fs::path folder() { return *dir_ / "results" / "kb"; }

  // comparison.csv as columns by name, rows in design order.
  static std::map<std::string, std::vector<std::string>> table() {
    std::istringstream in(testing::readFile(folder() / "comparison.csv"));
    std::string line;
    std::getline(in, line);
    std::vector<std::string> names;
    for (std::stringstream h(line); std::getline(h, line, ',');) names.push_back(line);
    std::map<std::string, std::vector<std::string>> columns;
    while (std::getline(in, line)) {
      std::stringstream row(line);
      std::string cell;
      for (std::size_t i = 0; std::getline(row, cell, ',') && i < names.size(); ++i) columns[names[i]].push_back(cell);
    }
    return columns;
  }
  // The design whose `column` (or the larger of two) is the lowest, as the table has it.
  static std::string lowest(const std::map<std::string, std::vector<std::string>>& t, const std::string& a,
                            const std::string& b = "") {
    const auto& designs = t.at("design");
    std::size_t best = 0;
    double value = INFINITY;
    for (std::size_t i = 0; i < designs.size(); ++i) {
      double v = std::stod(t.at(a)[i]);
      if (!b.empty()) v = std::max(v, std::stod(t.at(b)[i]));
      if (v < value) {
        value = v;
        best = i;
      }
    }
    return designs[best];
  }

  static fs::path* dir_;
  static int exitCode_;
  static std::string err_;
};
fs::path* ReportVerdict::dir_ = nullptr;
int ReportVerdict::exitCode_ = -1;
std::string ReportVerdict::err_;

TEST_F(ReportVerdict, DynamicOptimumCarriesNoMoreThanTheUnmodifiedGears) {
  const json j = report();
  EXPECT_EQ(j["dynamic_objective"], "dynamic-load-factor");
  const auto load = [&](const char* design) { return j["designs"][design]["cost"]["max_dynamic_tooth_load_N"].get<double>(); };
  // The premise: on this contact-ratio-1.75 pair the reliefs of the static and robust optima put
  // the pair into single contact and carry more than no relief at all.
  EXPECT_GT(j["designs"]["unmodified"]["cost"]["loaded_contact_ratio"].get<double>(), 1.9);
  EXPECT_LT(load("unmodified"), load("static_optimum"));
  EXPECT_LT(load("unmodified"), load("robust_optimum"));
  // The common scale: the dynamic optimum carries no more than the unmodified gears (1e-6: the
  // steady state's tolerance between the search's warm and the report's cold starts).
  EXPECT_LE(load("dynamic_optimum"), load("unmodified") * (1.0 + 1e-6));
  EXPECT_EQ(j["verdict"]["carries_least"], "unmodified");
  const std::string summary = testing::readFile(folder() / "report.md");
  EXPECT_NE(summary.find("Carries least over the speed band, 500–4400 rpm: the unmodified gears"), std::string::npos)
      << summary.substr(0, 2000);
}

TEST_F(ReportVerdict, VerdictNamesTheLowestOfEachHeadlineQuantityAsTheTableHasIt) {
  const json j = report();
  const auto t = table();
  const json& v = j["verdict"];
  EXPECT_EQ(v["quietest"], lowest(t, "ste_ptp_um"));
  EXPECT_EQ(v["carries_least"], lowest(t, "max_dynamic_tooth_load_N"));
  EXPECT_EQ(v["lowest_root_stress"],
            lowest(t, "max_dynamic_fillet_stress_pinion_MPa", "max_dynamic_fillet_stress_gear_MPa"));
  std::string robust;
  double best = INFINITY;
  for (const auto& [key, d] : j["robust"]["designs"].items()) {
    if (d["ste"]["value"].get<double>() < best) {
      best = d["ste"]["value"].get<double>();
      robust = key;
    }
  }
  EXPECT_EQ(v["robust"], robust);
  // And the verdict's text names each of them by title.
  const std::string text = v["text"];
  for (const char* key : {"quietest", "carries_least", "robust"}) {
    std::string title = v[key].get<std::string>();
    std::replace(title.begin(), title.end(), '_', ' ');
    if (title == "unmodified") title = "unmodified gears";
    EXPECT_NE(text.find("the " + title), std::string::npos) << key << ": " << text;
  }
}

TEST_F(ReportVerdict, EachDesignsModesAreWhatStaticGivesOnItsModel) {
  const json j = report();
  const std::map<std::string, fs::path> models = {{"unmodified", testing::casePath("KB-50-50.yaml")},
                                                  {"static_optimum", folder() / "kb-static-optimum.yaml"},
                                                  {"dynamic_optimum", folder() / "kb-dynamic-optimum.yaml"},
                                                  {"robust_optimum", folder() / "kb-robust-optimum.yaml"}};
  for (const auto& [design, model] : models) {
    SCOPED_TRACE(design);
    const auto r = testing::runGearopt({"static", model.string(), "--torque", "340", "--quiet", "--plots", "none",
                                        "--out", "st-" + design, "--json", "st-" + design + ".json"},
                                       *dir_);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const json st = json::parse(testing::readFile(*dir_ / ("st-" + design + ".json")));
    const json& modes = j["designs"][design]["cost"]["modes"];
    ASSERT_EQ(st["natural_frequencies_Hz"].size(), modes.size());
    for (std::size_t i = 0; i < modes.size(); ++i) {
      // The written model keeps 17 digits of the relief: the same mesh stiffness to rounding.
      const double f = st["natural_frequencies_Hz"][i];
      EXPECT_NEAR(modes[i]["frequency_Hz"].get<double>() / f, 1.0, 1e-9) << i;
    }
    EXPECT_NEAR(j["designs"][design]["cost"]["mean_mesh_stiffness_N_per_m"].get<double>() /
                    st["mean_mesh_stiffness_N_per_m"].get<double>(),
                1.0, 1e-9);
  }
}

TEST_F(ReportVerdict, PageOpensWithTheVerdictAndEndsWithTheDrawingSpec) {
  const std::string md = testing::readFile(folder() / "report.md");
  const auto verdict = md.find("## Verdict"), comparison = md.find("## Comparison"), spec = md.find("## Drawing spec");
  ASSERT_NE(verdict, std::string::npos);
  EXPECT_LT(verdict, comparison);
  ASSERT_NE(spec, std::string::npos);
  EXPECT_EQ(md.find("\n## ", spec + 1), std::string::npos);  // no section after it
  for (const char* text : {"amount at the tip C_a", "start diameter d_Ca", "length from the tip L_Ca",
                           "band evaluated on", "profile_tolerance_chart.png"}) {
    EXPECT_NE(md.find(text, spec), std::string::npos) << text;
  }
  const json j = report();
  const json& d = j["drawing_spec"];
  EXPECT_EQ(d["design"], "robust_optimum");
  EXPECT_EQ(d["pinion"]["k_chart"]["diameter_m"].size(), 101u);
  const std::string csv = testing::readFile(folder() / "drawing_spec.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 101);
}

}  // namespace
}  // namespace gearopt
