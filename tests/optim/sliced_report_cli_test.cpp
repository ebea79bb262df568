// `gearopt report` on sliced models (docs/report.md "Sliced models"): a small bevel report (a short
// static search, 11 ratio steps, a 5-step diagram) and a small face report (HELICAL-1 misaligned,
// tip relief + crowning, 4 tolerance samples) write one consistent set — the page with its
// charts, summary.json's blocks, the CSVs, each design's model and its command outputs — whose
// numbers obey the physics: the slices' load shares sum to 1, the static optimum's PTP STE is at
// most the unmodified gears', the up and down sweeps coincide away from the resonance, the mesh
// torque factor is at least 1; and `sweep` on a written design model reproduces its sweeps. Bad
// study input on a sliced model is FILE:LINE, exit 2 and nothing written. The full studies are
// scripts/time-bevel-report.sh's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <regex>

#include <nlohmann/json.hpp>

#include "src/explorer/page.hpp"
#include "src/io/model_loader.hpp"
#include "src/io/numbers.hpp"
#include "src/io/units.hpp"
#include "tests/figures.hpp"
#include "tests/src/output_checks.hpp"
#include "tests/src/test_support.hpp"

namespace gearopt {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::casePath;
using testing::readFile;
using testing::RunResult;

const std::regex kMessageForm(R"(^([^ :]+:[0-9]+|[^ :]+): [A-Za-z_.\[\]0-9]+ = .+: .+ \(expected .+\)$)");

std::string firstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

const std::string kBevelBody =
    "objective: ste-ptp\n"
    "torque: 317\n"
    "design: {variables: both, shapes: linear, relief: [tip, root]}\n"
    "search: {algorithm: crs2-lm+bobyqa, max_evaluations: 300, seed: 1}\n"
    "dynamic_search: {objective: dte-rms, algorithm: crs2-lm+bobyqa, max_evaluations: 60, seed: 1}\n"
    "report:\n"
    "  ratio_sweep: {from: 0.5, to: 1.5, step: 0.1}\n"
    "  design_ratio: 1.0\n"
    "  bifurcation: {from: 0.8, to: 1.2, points: 5, periods: 8}\n";

const std::string kFaceBody =
    "objective: face-load-factor\n"
    "torque: 200\n"
    "duty_cycle: {aggregate: worst, cases: [{torque: 100, weight: 0.3}, {torque: 200, weight: 0.7}]}\n"
    "tolerances: {misalignment: 5, both: {amount: 2}, distribution: uniform, samples: 4, statistic: p95}\n"
    "design: {variables: tied, shapes: linear, relief: [tip, crowning]}\n"
    "search: {algorithm: crs2-lm+bobyqa, max_evaluations: 60, seed: 1}\n";

class SlicedReportCli : public ::testing::Test {
 protected:
  RunResult run(const std::vector<std::string>& args) { return testing::runGearopt(args, dir.path()); }
  void writeStudy(const std::string& model, const std::string& body) {
    testing::writeFile(dir / "study.yaml", "name: s\nmodel: " + casePath(model).string() + "\n" + body);
  }
  void expectRejected(const std::string& expected) {
    const RunResult r = run({"report", "study.yaml", "--out", "out", "--json", "out.json"});
    EXPECT_EQ(r.exitCode, 2) << r.err;
    const std::string message = firstLine(r.err);
    EXPECT_EQ(message.rfind(expected, 0), 0u) << message;
    EXPECT_TRUE(std::regex_match(message, kMessageForm)) << message;
    EXPECT_FALSE(fs::exists(dir / "out"));
    EXPECT_FALSE(fs::exists(dir / "out.json"));
    EXPECT_FALSE(fs::exists(dir / "results"));
  }
  testing::ScratchDir dir;
};

const json& designOf(const json& doc, const std::string& key) {
  for (const auto& d : doc["designs"]) {
    if (d["key"] == key) return d;
  }
  throw std::runtime_error("no design " + key);
}

std::size_t embeddedImages(const std::string& html) {
  std::size_t n = 0;
  for (std::size_t at = html.find("data:image/png"); at != std::string::npos; at = html.find("data:image/png", at + 1)) ++n;
  return n;
}

// The designs embedded in explore.html beside a report (the page's data block): the JSON the page reads.
json exploreData(const fs::path& page) {
  const std::string html = readFile(page);
  const std::string open = "<script type=\"application/json\" id=\"gearopt-data\">";
  const auto from = html.find(open);
  if (from == std::string::npos) throw std::runtime_error("no data block in " + page.string());
  const auto to = html.find("</script>", from);
  return json::parse(html.substr(from + open.size(), to - from - open.size()));  // "<\/" is JSON's "</"
}

// The report's explore.html holds its designs as the report gives them: for each design, each gear's
// tip and root relief (and a face's lead keys) are the values of the design's written model, and
// in SI the numbers of summary.json's design block; the report page lists it. Without the explorer
// built (the lean main job), no page and run.explore_html null.
void expectExplorePageHoldsTheDesigns(const fs::path& out, const json& doc, UnitSystem units) {
  bool built = true;
  try {
    explorer::explorerAssets();
  } catch (const explorer::AssetsMissing&) {
    built = false;
  }
  if (!built) {
    EXPECT_FALSE(fs::exists(out / "explore.html"));
    EXPECT_TRUE(doc["run"]["explore_html"].is_null());
    return;
  }
  ASSERT_TRUE(fs::exists(out / "explore.html"));
  EXPECT_EQ(doc["run"]["explore_html"], fs::absolute(out / "explore.html").lexically_normal().string());
  EXPECT_NE(readFile(out / "report.html").find("<code>explore.html</code>: the relief explorer with these designs"),
            std::string::npos);
  const json data = exploreData(out / "explore.html");
  EXPECT_NE(data["origin"].get<std::string>().find("the report of study study.yaml"), std::string::npos)
      << data["origin"];
  ASSERT_EQ(data["designs"].size(), doc["designs"].size());
  const double deviation = io::siFactor(io::Quantity::Deviation, units);
  for (std::size_t i = 0; i < doc["designs"].size(); ++i) {
    const json& d = doc["designs"][i];
    const json& page = data["designs"][i];
    EXPECT_EQ(page["title"], d["title"]);
    const io::LoadedModel model = io::loadModel(out / d["model_file"].get<std::string>());
    for (int g = 0; g < 2; ++g) {
      const std::string gear = g == 0 ? "pinion" : "gear";
      const json& relief = page["relief"][g];
      const json& report = d["relief"][gear];
      const std::string prefix = "modification." + gear + ".";
      ASSERT_TRUE(relief.is_object()) << d["key"] << " " << gear;
      // The written model's keys, as they read back (the page takes them from it).
      EXPECT_EQ(relief["type"], model.tree.text(prefix + "type").empty() ? "none" : model.tree.text(prefix + "type"));
      if (relief["type"] == "none") continue;
      EXPECT_EQ(relief["start_key"], "start_roll_deg");
      EXPECT_EQ(relief["start"].get<double>(), *io::parseReal(model.tree.text(prefix + "start_roll_deg")));
      EXPECT_EQ(relief["amount"].get<double>(), *io::parseReal(model.tree.text(prefix + "amount")));
      EXPECT_EQ(relief["root_amount"].get<double>(), io::parseReal(model.tree.text(prefix + "root_amount")).value_or(0.0));
      // The report's numbers (SI): the start in degrees exactly (both rad · 180/π, written in the
      // shortest exact form), the amounts to one rounding of the unit conversion.
      EXPECT_EQ(relief["start"].get<double>(), report["start_roll_deg"].get<double>());
      EXPECT_NEAR(relief["amount"].get<double>() * deviation, report["amount_m"].get<double>(),
                  1e-15 * report["amount_m"].get<double>());
      if (report.contains("root_amount_m") && report["root_amount_m"].get<double>() > 0.0) {
        EXPECT_EQ(relief["root_start"].get<double>(), report["root_start_roll_deg"].get<double>());
        EXPECT_EQ(relief["root_start"].get<double>(), *io::parseReal(model.tree.text(prefix + "root_start_roll_deg")));
        EXPECT_NEAR(relief["root_amount"].get<double>() * deviation, report["root_amount_m"].get<double>(),
                    1e-15 * report["root_amount_m"].get<double>());
      } else {
        EXPECT_EQ(relief["root_amount"].get<double>(), 0.0);
      }
      if (report.contains("crowning_m")) {
        const std::string key = "lead_modification." + gear + ".crowning";
        ASSERT_TRUE(page["lead"].contains(key)) << page["lead"];
        EXPECT_EQ(page["lead"][key].get<double>(), *io::parseReal(model.tree.text(key)));
        EXPECT_NEAR(page["lead"][key].get<double>() * deviation, report["crowning_m"].get<double>(),
                    1e-15 * report["crowning_m"].get<double>());
      }
    }
  }
}

TEST_F(SlicedReportCli, BevelReportWritesOneConsistentSetWhoseNumbersObeyThePhysics) {
  writeStudy("BEVEL-32-32.yaml", kBevelBody);
  const RunResult r = run({"report", "study.yaml", "--out", "out", "--json", "out.json", "--quiet"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  ASSERT_TRUE(testing::oneConsistentSet(dir / "out"));
  for (const char* file : {"report.html", "report.md", "summary.json", "designs.csv", "slices.csv", "dte_rms_up_down.png",
                           "dte_rms_up_down.svg", "s-unmodified.yaml", "s-static-optimum.yaml",
                           "static_optimum/static/ste.csv", "static_optimum/sweep/sweep_up.csv",
                           "static_optimum/sweep/sweep_down.csv", "static_optimum/bifurcation/bifurcation.csv",
                           "unmodified/bifurcation/bifurcation.png", "unmodified/bifurcation/bifurcation.svg"}) {
    EXPECT_TRUE(fs::exists(dir / "out" / file)) << file;
  }
  EXPECT_TRUE(fs::exists(dir / "out" / "s-dynamic-optimum.yaml"));
  const json doc = json::parse(readFile(dir / "out.json"));
  EXPECT_EQ(doc, json::parse(readFile(dir / "out" / "summary.json")));
  EXPECT_EQ(doc["face"], "bevel");
  EXPECT_EQ(doc["dimension"], 8);  // tip and root relief, start and amount, on both gears
  EXPECT_FALSE(doc["interrupted"].get<bool>());
  const json& dynamic = designOf(doc, "dynamic_optimum");
  EXPECT_EQ(doc["dynamic_stage"]["objective"], "dte-rms");
  const std::string html = readFile(dir / "out" / "report.html");
  // The combined chart and each design's STE, sweep and bifurcation charts, embedded.
  EXPECT_EQ(embeddedImages(html), 1u + 3u * 3u);

  // explore.html: the three designs with their tip and root relief (a bevel pair: no lead sliders).
  expectExplorePageHoldsTheDesigns(dir / "out", doc, UnitSystem::SI);
  bool anyRoot = false;
  for (const auto& d : doc["designs"]) {
    for (const char* gear : {"pinion", "gear"}) anyRoot = anyRoot || d["relief"][gear].contains("root_amount_m");
  }
  EXPECT_TRUE(anyRoot);  // the study designs root relief: its designs carry it

  const json& none = designOf(doc, "unmodified");
  const json& best = designOf(doc, "static_optimum");
  // The dynamic optimum is the search's best or the better start, on the one objective: never
  // worse than the static optimum or the unmodified gears there.
  const double dynamicValue = dynamic["dynamic_objective_value"].get<double>();
  EXPECT_LE(dynamicValue, best["dynamic_objective_value"].get<double>());
  EXPECT_LE(dynamicValue, none["dynamic_objective_value"].get<double>());
  // `dynamic` on the written dynamic-optimum model at the stage's speed: the objective's RMS DTE
  // (two solves of one orbit from different starts: the steady-state tolerance, ~1e-7, and margin).
  const RunResult one = run({"dynamic", "out/s-dynamic-optimum.yaml", "--rpm",
                             io::formatNumber(doc["dynamic_stage"]["rpm"].get<double>()), "--torque", "317", "--out",
                             "dyn", "--json", "dyn.json", "--quiet"});
  ASSERT_EQ(one.exitCode, 0) << one.err;
  EXPECT_NEAR(json::parse(readFile(dir / "dyn.json"))["dte_rms_m"].get<double>(), dynamicValue, 1e-4 * dynamicValue);
  // The search minimises PTP STE from a box holding the unmodified gears (amounts 0): never worse.
  EXPECT_LE(best["ste_ptp_m"].get<double>(), none["ste_ptp_m"].get<double>());
  testing::recordFigure("unmodified_ste_ptp_um", 1e6 * none["ste_ptp_m"].get<double>());
  testing::recordFigure("static_ste_ptp_um", 1e6 * best["ste_ptp_m"].get<double>());
  double worstShare = 0.0, smallestFactor = 1e300;
  for (const json* d : {&none, &best, &dynamic}) {
    double share = 0.0;
    for (const auto& slice : (*d)["slices"]) share += slice["load_share"].get<double>();
    EXPECT_NEAR(share, 1.0, 1e-9);  // the slices carry the whole torque (the static solution's tolerance)
    worstShare = std::max(worstShare, std::abs(share - 1.0));
    for (const char* direction : {"up", "down"}) {
      smallestFactor = std::min(smallestFactor, (*d)["at_design_ratio"][direction]["dynamic_mesh_torque_factor"].get<double>());
    }
    // The mean dynamic mesh torque balances the applied torque, so its maximum is at least it (the
    // orbit's steady-state tolerance below).
    for (const char* direction : {"up", "down"}) {
      const json& at = (*d)["at_design_ratio"][direction];
      EXPECT_GE(at["dynamic_mesh_torque_factor"].get<double>(), 1.0 - 1e-6);
      EXPECT_GE(at["contact_loss_fraction"].get<double>(), 0.0);
      EXPECT_LE(at["contact_loss_fraction"].get<double>(), 1.0);
      EXPECT_NEAR(at["frequency_ratio"].get<double>(), 1.0, 1e-9);  // the design ratio is a step of the grid
    }
    // Away from the resonance band (ω_m/ω_n ≥ 1.3: above the unmodified gears' softening jump at
    // 0.88–0.93 and below the parametric one near 2) one motion exists: up and down agree to the
    // steady-state tolerance (orbits close to ~1e-7 of the deflection; 1e-4 leaves room).
    const json& up = (*d)["up"];
    const json& down = (*d)["down"];
    ASSERT_EQ(up["frequency_ratio"].size(), 11u);
    ASSERT_EQ(down["frequency_ratio"].size(), 11u);
    int compared = 0;
    for (std::size_t i = 0; i < up["frequency_ratio"].size(); ++i) {
      if (up["frequency_ratio"][i].get<double>() < 1.3 - 1e-9) continue;
      const double a = up["dte_rms_m"][i].get<double>(), b = down["dte_rms_m"][i].get<double>();
      EXPECT_NEAR(a, b, 1e-4 * std::max(a, b)) << "ratio " << up["frequency_ratio"][i];
      ++compared;
    }
    EXPECT_EQ(compared, 3);
  }
  testing::recordFigure("load_share_sum_error", worstShare);
  testing::recordFigure("smallest_mesh_torque_factor", smallestFactor);

  // The same computation as the model commands: `sweep --direction both --ratio` on the written
  // static-optimum model gives the report's sweeps of it, number for number.
  const RunResult sweep = run({"sweep", "out/s-static-optimum.yaml", "--direction", "both", "--ratio", "--from", "0.5",
                               "--to", "1.5", "--step", "0.1", "--torque", "317", "--out", "sw", "--json", "sw.json",
                               "--quiet"});
  ASSERT_EQ(sweep.exitCode, 0) << sweep.err;
  const json sw = json::parse(readFile(dir / "sw.json"));
  EXPECT_EQ(sw["up"]["dte_rms_m"], best["up"]["dte_rms_m"]);
  EXPECT_EQ(sw["down"]["dte_rms_m"], best["down"]["dte_rms_m"]);
  // And `optimise` on the same study finds the same static optimum (the report runs its search).
  const RunResult opt = run({"optimise", "study.yaml", "--out", "opt", "--json", "opt.json", "--quiet"});
  ASSERT_EQ(opt.exitCode, 0) << opt.err;
  const json o = json::parse(readFile(dir / "opt.json"));
  EXPECT_NEAR(o["best"]["value"].get<double>(), best["ste_ptp_m"].get<double>(),
              1e-9 * best["ste_ptp_m"].get<double>());  // the written model's amounts round-trip to ~1e-15
}

TEST_F(SlicedReportCli, FaceReportComparesStaticAndRobustOptimaAndSaysItHasNoDynamicStage) {
  writeStudy("HELICAL-1-misaligned.yaml", kFaceBody);
  const RunResult r = run({"report", "study.yaml", "--out", "out", "--json", "out.json", "--quiet"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  ASSERT_TRUE(testing::oneConsistentSet(dir / "out"));
  for (const char* file : {"report.html", "report.md", "designs.csv", "misalignment.csv",
                           "face_load_factor_misalignment.png", "ste_misalignment.svg", "s-robust-optimum.yaml",
                           "robust_optimum/static/line_load_contour.png", "unmodified/static/line_load.csv"}) {
    EXPECT_TRUE(fs::exists(dir / "out" / file)) << file;
  }
  const json doc = json::parse(readFile(dir / "out.json"));
  EXPECT_EQ(doc["face"], "sliced");
  EXPECT_TRUE(doc["dynamic_stage"].is_null());
  EXPECT_NE(readFile(dir / "out" / "report.html").find("This study has no dynamic stage"), std::string::npos);
  ASSERT_EQ(doc["designs"].size(), 3u);  // unmodified, static optimum, robust optimum
  const json& none = designOf(doc, "unmodified");
  const json& nominal = designOf(doc, "static_optimum");
  const json& robust = designOf(doc, "robust_optimum");
  // explore.html: the designs' tip relief and the pinion's crowning; the unmodified face none.
  expectExplorePageHoldsTheDesigns(dir / "out", doc, UnitSystem::Metric);
  if (fs::exists(dir / "out" / "explore.html")) {
    const json data = exploreData(dir / "out" / "explore.html");
    EXPECT_EQ(data["designs"][0]["lead"]["lead_modification.pinion.crowning"], 0.0);
    EXPECT_TRUE(nominal["relief"]["pinion"].contains("crowning_m"));  // the study designs the crowning
    // The misalignment is the assembly's: every design at the model's 15 µm.
    for (const auto& d : data["designs"]) EXPECT_EQ(d["lead"]["mesh.misalignment"], 15.0);
  }
  for (const json* d : {&none, &nominal, &robust}) {
    EXPECT_GE((*d)["face_load_factor"].get<double>(), 1.0);  // max over the face / its mean
  }
  // The searches minimise their objective from a box holding the unmodified gears: the nominal
  // optimum's nominal value and the robust optimum's statistic are at most the unmodified gears'.
  EXPECT_LE(nominal["objective"]["nominal"].get<double>(), none["objective"]["nominal"].get<double>());
  EXPECT_LE(robust["objective"]["value"].get<double>(), none["objective"]["value"].get<double>());
  // The misalignment sensitivity: the unmodified face loads its end harder the more it is
  // misaligned (K_Hβ rises with f_ma), from 0 to twice the model's 15 µm.
  const json& f = doc["misalignments_m"];
  ASSERT_EQ(f.size(), 9u);
  EXPECT_DOUBLE_EQ(f.back().get<double>(), 2.0 * doc["model_misalignment_m"].get<double>());
  const json& k = none["misalignment"]["face_load_factor"];
  for (std::size_t i = 1; i < k.size(); ++i) EXPECT_GT(k[i].get<double>(), k[i - 1].get<double>()) << i;
  testing::recordFigure("unmodified_khb_aligned", k.front().get<double>());
  testing::recordFigure("unmodified_khb_at_30um", k.back().get<double>());
  testing::recordFigure("static_khb_at_15um", nominal["face_load_factor"].get<double>());
  testing::recordFigure("unmodified_khb_at_15um", none["face_load_factor"].get<double>());
  // At the model's own f_ma (index 4) the sensitivity is the static solution's K_Hβ at the design torque.
  EXPECT_NEAR(k[4].get<double>(), none["face_load_factor"].get<double>(), 1e-9 * none["face_load_factor"].get<double>());
}

TEST_F(SlicedReportCli, ADesignRatioOffTheGridIsRefusedWithItsLine) {
  std::string body = kBevelBody;
  body.replace(body.find("design_ratio: 1.0"), 17, "design_ratio: 1.05");
  writeStudy("BEVEL-32-32.yaml", body);
  expectRejected("study.yaml:10: report.design_ratio = 1.05: not a point of report.ratio_sweep");
}

TEST_F(SlicedReportCli, RatioKeysOnAFaceAreRefusedWithTheirLine) {
  writeStudy("HELICAL-1-misaligned.yaml", kFaceBody + "report:\n  design_ratio: 1.0\n");
  expectRejected("study.yaml:10: report.design_ratio = 1.0: the frequency-ratio sweeps");
}

TEST_F(SlicedReportCli, ABevelReportWithoutItsRatioGridIsRefused) {
  writeStudy("BEVEL-32-32.yaml", kBevelBody.substr(0, kBevelBody.find("report:")));
  expectRejected("study.yaml: report.ratio_sweep = (missing)");
}

}  // namespace
}  // namespace gearopt
