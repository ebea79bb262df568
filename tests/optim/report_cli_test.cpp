// `gearopt report` on real study files: the files it writes, the JSON, the three designs, the
// dynamic optimum never worse over its band than the static optimum, values reproduced by
// `gearopt static` and `sweep` on the written models, and bad studies or numerical failures
// writing nothing. Small budgets and a two-speed band keep it quick.
#include <gtest/gtest.h>

#include <algorithm>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "models/dynamic_analysis.hpp"
#include "src/io/units.hpp"
#include "src/study/study_config.hpp"
#include "tests/src/test_support.hpp"

namespace gearopt {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::casePath;
using testing::readFile;
using testing::RunResult;

const std::regex kMessageForm(R"(^([^ :]+:[0-9]+|--[a-z-]+ \S+): [A-Za-z_.\[\]0-9]+ = .+: .+ \(expected .+\)$)");

std::string firstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

// Speeds where TEST-1 unmodified, its static optimum and nearby reliefs all settle periodically.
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
    "  harris: {torques: [350, 700]}\n";

class ReportCli : public ::testing::Test {
 protected:
  RunResult run(const std::vector<std::string>& args) { return testing::runGearopt(args, dir.path()); }

  void writeStudy(const std::string& body, const std::string& name = "study.yaml") {
    testing::writeFile(dir / name, "model: " + casePath("TEST-1.yaml").string() + "\n" + body);
  }

  void expectRejected(const std::string& expected) {
    const RunResult r = run({"report", "study.yaml", "--out", "out", "--json", "out.json"});
    EXPECT_EQ(r.exitCode, 2) << r.err;
    const std::string message = firstLine(r.err);
    EXPECT_EQ(message.rfind(expected, 0), 0u) << message;
    EXPECT_TRUE(std::regex_match(message, kMessageForm)) << message;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_FALSE(fs::exists(dir / "out"));
    EXPECT_FALSE(fs::exists(dir / "out.json"));
    EXPECT_FALSE(fs::exists(dir / "results"));
  }

  testing::ScratchDir dir;
};

double maxOf(const json& values) {
  double worst = 0.0;
  for (const auto& v : values) worst = std::max(worst, v.get<double>());
  return worst;
}

int csvRows(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n')) - 1;
}

TEST_F(ReportCli, WritesTheThreeDesignsAndTheirCurves) {
  writeStudy(kQuickStudy);
  const RunResult r = run({"report", "study.yaml", "--json", "-"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_NE(r.err.find("static vs dynamic tip-relief optimum"), std::string::npos) << r.err;  // the summary

  const fs::path folder = dir / "results" / "study";
  for (const char* file : {"comparison.csv", "ste.csv", "harris.csv", "dynamic_factor.csv", "report.md",
                           "summary.json", "study-static-optimum.yaml", "study-dynamic-optimum.yaml"}) {
    EXPECT_TRUE(fs::exists(folder / file)) << file;
  }
  EXPECT_EQ(json::parse(readFile(folder / "summary.json")), j);

  for (const char* key : {"study", "model", "torque_Nm", "speed_band_rpm", "table_speeds_rpm", "survey_rpm",
                          "torque_band_Nm", "harris_torques_Nm", "resonance_speeds_rpm", "designs", "static_search",
                          "dynamic_search", "run"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_NEAR(j["torque_Nm"].get<double>(), 700 * io::kNewtonMetresPerPoundInch, 1e-9);
  EXPECT_EQ(j["speed_band_rpm"], json::parse("[8000.0, 9000.0]"));
  EXPECT_EQ(j["survey_rpm"].size(), 3u);
  ASSERT_EQ(j["designs"].size(), 3u);
  for (const char* design : {"unmodified", "static_optimum", "dynamic_optimum"}) {
    const json& d = j["designs"][design];
    for (const char* key : {"pinion", "gear", "ste_ptp_m", "torque_band_ste_ptp_m", "torque_band_worst_ste_ptp_m",
                            "max_dynamic_factor", "band_dynamic_factor", "table_dynamic_factor", "contact_loss",
                            "max_static_fillet_stress_Pa", "max_dynamic_fillet_stress_Pa", "curves"}) {
      EXPECT_TRUE(d.contains(key)) << design << " " << key;
    }
    EXPECT_EQ(d["torque_band_ste_ptp_m"].size(), 3u);
    EXPECT_EQ(d["band_dynamic_factor"].size(), 2u);
    EXPECT_EQ(d["curves"]["survey_dynamic_factor"].size(), 3u);
    EXPECT_EQ(d["curves"]["harris_ste_ptp_m"].size(), 2u);
    EXPECT_DOUBLE_EQ(d["max_dynamic_factor"].get<double>(), maxOf(d["band_dynamic_factor"]));
  }
  const json& none = j["designs"]["unmodified"];
  const json& st = j["designs"]["static_optimum"];
  const json& dy = j["designs"]["dynamic_optimum"];
  EXPECT_EQ(none["pinion"]["shape"], "none");
  EXPECT_EQ(st["pinion"]["shape"], "linear");
  // The static optimum cuts the unmodified PTP STE several times; the dynamic optimum is no worse
  // than its start (the better of the static optimum and the unmodified gears) over the band on
  // its objective, the max dynamic load factor (one scale), by construction.
  EXPECT_LT(st["ste_ptp_m"].get<double>(), none["ste_ptp_m"].get<double>() / 5);
  EXPECT_EQ(j["dynamic_objective"], "dynamic-load-factor");
  EXPECT_EQ(j["dynamic_search"]["objective"], "dynamic-load-factor");
  const std::string start = j["dynamic_search"]["start"];
  const json& from = j["designs"][start];
  EXPECT_LE(dy["max_dynamic_load_factor"].get<double>(),
            std::min(st["max_dynamic_load_factor"].get<double>(), none["max_dynamic_load_factor"].get<double>()) + 1e-6);
  EXPECT_DOUBLE_EQ(j["dynamic_search"]["start_value"].get<double>(), from["max_dynamic_load_factor"].get<double>());
  EXPECT_LE(j["dynamic_search"]["evaluations"].get<int>(), 30);

  // CSV shapes: one row per design, per mesh position, per torque, per survey speed.
  EXPECT_EQ(csvRows(readFile(folder / "comparison.csv")), 3);
  EXPECT_EQ(csvRows(readFile(folder / "ste.csv")), static_cast<int>(st["curves"]["ste_m"].size()));
  EXPECT_EQ(csvRows(readFile(folder / "harris.csv")), 2);
  EXPECT_EQ(csvRows(readFile(folder / "dynamic_factor.csv")), 3);
  EXPECT_EQ(readFile(folder / "harris.csv").rfind("torque_lbin,ste_ptp_unmodified_in,ste_ptp_static_optimum_in", 0), 0u);
  const std::string md = readFile(folder / "report.md");
  for (const char* text : {"| | unmodified | static optimum | dynamic optimum |", "dynamic_factor.csv", "## Settings"}) {
    EXPECT_NE(md.find(text), std::string::npos) << text;
  }

  // `gearopt static` on the static optimum's model reproduces its PTP STE (the YAML keeps 17 digits).
  const RunResult stat = run({"static", (folder / "study-static-optimum.yaml").string(), "--torque", "700", "--json",
                              "-", "--quiet", "--out", "st"});
  ASSERT_EQ(stat.exitCode, 0) << stat.err;
  const double ptp = json::parse(stat.out)["ste_ptp_m"];
  EXPECT_NEAR(ptp, st["ste_ptp_m"].get<double>(), 1e-9 * ptp);
  // `gearopt sweep` on the dynamic optimum's model reproduces its band and survey.
  const RunResult sweep = run({"sweep", (folder / "study-dynamic-optimum.yaml").string(), "--from", "8000", "--to",
                               "9000", "--step", "500", "--torque", "700", "--no-refine", "--json", "-", "--quiet",
                               "--out", "sw"});
  ASSERT_EQ(sweep.exitCode, 0) << sweep.err;
  const json sj = json::parse(sweep.out);
  ASSERT_EQ(sj["dynamic_factor"].size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const double df = sj["dynamic_factor"][i];
    EXPECT_NEAR(df, dy["curves"]["survey_dynamic_factor"][i].get<double>(), 1e-6 * df) << i;
  }
  EXPECT_NEAR(std::max(sj["dynamic_factor"][0].get<double>(), sj["dynamic_factor"][2].get<double>()),
              dy["max_dynamic_factor"].get<double>(), 1e-6);
}

// With a budget of one evaluation the search sees only its start (the better of the static
// optimum and the unmodified gears on the max dynamic load factor): the dynamic optimum is that
// start, and the report says so.
TEST_F(ReportCli, DynamicOptimumFallsBackToTheStaticOptimum) {
  std::string study = kQuickStudy;
  study.replace(study.find("max_evaluations: 30"), 19, "max_evaluations: 1");
  writeStudy(study);
  const RunResult r = run({"report", "study.yaml", "--json", "-", "--quiet"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const json j = json::parse(r.out);
  EXPECT_TRUE(j["dynamic_search"]["kept_start"].get<bool>());
  const std::string start = j["dynamic_search"]["start"];
  const json& st = j["designs"][start];
  const json& dy = j["designs"]["dynamic_optimum"];
  if (start == "static_optimum") {
    EXPECT_EQ(st["pinion"], dy["pinion"]);
    EXPECT_EQ(st["gear"], dy["gear"]);
  } else {
    EXPECT_EQ(dy["pinion"]["shape"], "none");
    EXPECT_TRUE(j["dynamic_search"]["is_unmodified"].get<bool>());
  }
  EXPECT_EQ(st["max_dynamic_load_factor"], dy["max_dynamic_load_factor"]);
  const std::string md = readFile(dir / "results" / "study" / "report.md");
  EXPECT_NE(md.find(std::string("so the dynamic optimum is the ") +
                    (start == "static_optimum" ? "static optimum" : "unmodified gears")),
            std::string::npos)
      << md;
}

// A duty cycle, tolerances and two objectives: the fourth design, the robust optimum, all four on
// the same samples; the tie-break on the plateau; the Pareto front with the designs on it.
TEST_F(ReportCli, RobustOptimumAndParetoFront) {
  writeStudy(kQuickStudy +
             "duty_cycle:\n  cases:\n    - {torque: 350, weight: 0.3}\n"
             "    - {torque: 700, weight: 0.7, speeds: {rpm: [8000, 9000]}}\n"
             "tolerances: {both: {amount: 0.0001, start_roll_deg: 0.5}, samples: 4}\n"
             "robust_search: {max_evaluations: 400}\n"
             "objectives: [ste-ptp, dynamic-load]\n");
  // The quick study's search section gains the NSGA-II settings.
  std::string text = readFile(dir / "study.yaml");
  text.replace(text.find("search: {max_evaluations: 400, seed: 2}"), 39,
               "search: {algorithm: nsga2, population: 8, generations: 2, max_evaluations: 400, seed: 2}");
  testing::writeFile(dir / "study.yaml", text);
  const RunResult r = run({"report", "study.yaml", "--json", "-"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["designs"].size(), 4u);
  ASSERT_TRUE(j["designs"].contains("robust_optimum"));
  const json& robust = j["robust"]["designs"];
  // On the same samples the robust optimum's statistic is the lowest (it is the one minimised).
  const double best = robust["robust_optimum"]["ste"]["value"];
  EXPECT_DOUBLE_EQ(best, j["robust_search"]["value"].get<double>());
  for (const char* design : {"unmodified", "static_optimum", "dynamic_optimum"}) {
    EXPECT_LE(best, robust[design]["ste"]["value"].get<double>()) << design;
    ASSERT_EQ(robust[design]["ste"]["per_case"].size(), 2u);
    ASSERT_EQ(robust[design]["dynamic"]["per_speed"].size(), 2u);
  }
  EXPECT_EQ(robust["unmodified"]["ste"]["statistics"]["sd"].get<double>(), 0.0);
  EXPECT_EQ(j["robust"]["tolerances"]["samples"], 4);
  // The tie-break kept the max dynamic factor within its slack and never above the static optimum.
  const json& tie = j["dynamic_search"]["tie_break"];
  EXPECT_LE(tie["dynamic_load_rms"].get<double>(), tie["start_dynamic_load_rms"].get<double>());
  EXPECT_LE(j["designs"]["dynamic_optimum"]["max_dynamic_load_factor"].get<double>(),
            j["designs"]["static_optimum"]["max_dynamic_load_factor"].get<double>() + 1e-6);
  EXPECT_EQ(j["dynamic_search"]["plateau"]["neighbours"], 8);
  // The Pareto front, non-dominated, with each design's two values.
  const json& front = j["pareto"]["front"];
  ASSERT_GE(front.size(), 2u);
  for (std::size_t i = 1; i < front.size(); ++i) {
    EXPECT_GT(front[i][0].get<double>(), front[i - 1][0].get<double>());
    EXPECT_LT(front[i][1].get<double>(), front[i - 1][1].get<double>());
  }
  EXPECT_EQ(j["pareto"]["designs"].size(), 4u);
  const fs::path folder = dir / "results" / "study";
  for (const char* file : {"robust.csv", "pareto.csv", "study-robust-optimum.yaml", "robust_ste_distribution.png",
                           "robust_dynamic_factor_distribution.png", "pareto_front.png"}) {
    EXPECT_TRUE(fs::exists(folder / file)) << file;
  }
  EXPECT_NE(r.err.find("static vs dynamic vs robust tip-relief optimum"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("robust optimum"), std::string::npos);
}

TEST_F(ReportCli, RejectsBadReportSectionsWritingNothing) {
  writeStudy("report:\n  speed: [8000]\n");
  expectRejected("study.yaml:3: report.speed = (list of 1): unknown key (expected one of speeds, survey,");
  writeStudy("report:\n  speeds: []\n");
  expectRejected("study.yaml:3: report.speeds = (list of 0): empty speed list");
  writeStudy("report:\n  survey: {from: 9000, to: 8000, step: 100}\n");
  expectRejected("study.yaml:3: report.survey.to = 8000: empty speed survey");
  writeStudy("report:\n  torque_band:\n    from_percent: 110\n    to_percent: 50\n");
  expectRejected("study.yaml:5: report.torque_band.to_percent = 50: empty torque band");
  writeStudy("dynamic_search:\n  algorithm: simplex\n");
  expectRejected("study.yaml:3: dynamic_search.algorithm = simplex: unknown algorithm");
  writeStudy("dynamic_search:\n  max_evaluations: 0\n");
  expectRejected("study.yaml:3: dynamic_search.max_evaluations = 0: out of range");
  writeStudy("speed_band: {rpm: []}\n");
  expectRejected("study.yaml:2: speed_band.rpm = (list of 0): empty speed band");
  writeStudy(kQuickStudy);
  const RunResult r = run({"report", "study.yaml", "--max-evals", "0", "--out", "out"});
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_EQ(firstLine(r.err).rfind("--max-evals 0: search.max_evaluations = 0: out of range", 0), 0u) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST_F(ReportCli, NumericalFailureWritesNothing) {
  writeStudy("torque: 1e308\nspeed_band: {rpm: [8000]}\nsearch: {max_evaluations: 20}\n");
  const RunResult r = run({"report", "study.yaml", "--out", "out", "--json", "out.json"});
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_EQ(r.err.rfind("numerical failure: ", 0), 0u) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_FALSE(fs::exists(dir / "out.json"));
}

// The main job's study: TEST-1 at 700 lb·in, a speed band around the gear-pair resonance, the
// report's defaults where it gives none. The resonance speed is the model's: the mesh frequency
// N₁ n/60 at the gear-pair mode of the 4-DOF drive with the mean mesh stiffness of the static
// solution under the manual's relief (the mode itself checked against Holzer's closed form,
// DynamicAnalysis.ModesAreNamedFromTheirClosedFormShapes): 8656 rpm.
TEST(ReportStudy, ShippedStudyCoversTheResonance) {
  const study::Study s =
      study::loadStudy(fs::path(GEAROPT_SOURCE_DIR) / "configs" / "studies" / "TEST-1-report.yaml");
  EXPECT_EQ(s.name, "TEST-1-report");
  EXPECT_NEAR(s.relief.designTorque, 700 * io::kNewtonMetresPerPoundInch, 1e-9);
  const GearSystem& model = s.model.system;
  const DynamicWorkspace w = buildDynamicWorkspace(model, s.relief.designTorque);
  double resonance = 0.0;
  for (const DriveMode& m : w.drive.modes) {
    if (m.kind == ModeKind::GearPair) resonance = 60.0 * m.frequency / model.pinion.teeth;
  }
  ASSERT_GT(resonance, 0.0);
  ASSERT_FALSE(s.speeds.empty());
  EXPECT_LT(s.speeds.front(), resonance);
  EXPECT_GT(s.speeds.back(), resonance);
  EXPECT_EQ(s.report.torqueBand.size(), 7u);
  EXPECT_NEAR(s.report.torqueBand.front(), 350 * io::kNewtonMetresPerPoundInch, 1e-9);
  EXPECT_NEAR(s.report.torqueBand.back(), 770 * io::kNewtonMetresPerPoundInch, 1e-9);
  EXPECT_LT(s.report.dynamicSearch.maxEvaluations, s.relief.search.maxEvaluations);
  EXPECT_FALSE(s.report.surveySpeeds.empty());
  EXPECT_FALSE(s.report.tableSpeeds.empty());
}

// Without a report section: the table speeds and the survey come from the speed band, the torque
// band is 50–110 % of the design torque at 7 points.
TEST(ReportStudy, Defaults) {
  testing::ScratchDir dir;
  testing::writeFile(dir / "s.yaml", "model: " + casePath("TEST-1.yaml").string() +
                                         "\nspeed_band: {from: 7000, to: 10000, step: 250}\n");
  const study::Study s = study::loadStudy(dir / "s.yaml");
  ASSERT_EQ(s.speeds.size(), 13u);
  EXPECT_EQ(s.report.surveySpeeds, s.speeds);
  ASSERT_EQ(s.report.tableSpeeds.size(), 7u);
  EXPECT_EQ(s.report.tableSpeeds.front(), 7000.0);
  EXPECT_EQ(s.report.tableSpeeds[3], 8500.0);
  EXPECT_EQ(s.report.tableSpeeds.back(), 10000.0);
  ASSERT_EQ(s.report.torqueBand.size(), 7u);
  EXPECT_NEAR(s.report.torqueBand.front(), 350 * io::kNewtonMetresPerPoundInch, 1e-9);
  EXPECT_EQ(s.report.dynamicSearch.algorithm.text(), "cobyla");
  EXPECT_EQ(s.report.dynamicSearch.maxEvaluations, 200);
}

}  // namespace
}  // namespace gearopt
