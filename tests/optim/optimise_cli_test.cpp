// `gearopt optimise` on real study files: config errors (file:line, exit code 2, nothing
// written), numerical failure (exit code 3), the files a run writes, the JSON of docs/contract.md,
// and the best model reproducing the optimum.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <regex>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

#include "models/static_analysis.hpp"
#include "src/io/model_loader.hpp"
#include "src/io/numbers.hpp"
#include "src/io/units.hpp"
#include "tests/figures.hpp"
#include "tests/src/test_support.hpp"

namespace gearopt {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::casePath;
using testing::readFile;
using testing::RunResult;

// FILE:LINE: FIELD = VALUE: what is wrong (expected …), or OPTION VALUE: FIELD = VALUE: …
const std::regex kMessageForm(R"(^([^ :]+:[0-9]+|--[a-z-]+ \S+): [A-Za-z_.\[\]0-9]+ = .+: .+ \(expected .+\)$)");

std::string firstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

class Optimise : public ::testing::Test {
 protected:
  RunResult run(const std::vector<std::string>& args) { return testing::runGearopt(args, dir.path()); }

  // A study on TEST-1 with `body` after the model line; small budgets keep the suite fast.
  void writeStudy(const std::string& body, const std::string& name = "study.yaml") {
    testing::writeFile(dir / name, "model: " + casePath("TEST-1.yaml").string() + "\n" + body);
  }

  void expectRejected(const std::vector<std::string>& args, const std::string& expected) {
    std::vector<std::string> all = args;
    all.insert(all.end(), {"--out", "out", "--json", "out.json"});
    const RunResult r = run(all);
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

TEST_F(Optimise, RejectsUnknownAlgorithm) {
  writeStudy("objective: ste-ptp\nsearch:\n  algorithm: simplex\n");
  expectRejected({"optimise", "study.yaml"}, "study.yaml:4: search.algorithm = simplex: unknown algorithm (expected one of");
  writeStudy("search:\n  algorithm: bobyqa+esch\n");  // the polish must be local
  expectRejected({"optimise", "study.yaml"}, "study.yaml:3: search.algorithm = bobyqa+esch: unknown algorithm");
  writeStudy("");
  expectRejected({"optimise", "study.yaml", "--algorithm", "nope"},
                 "--algorithm nope: search.algorithm = nope: unknown algorithm");
}

TEST_F(Optimise, RejectsUnknownObjective) {
  writeStudy("objective: ste-rms\n");
  expectRejected({"optimise", "study.yaml"}, "study.yaml:2: objective = ste-rms: unknown objective (expected one of ste-ptp, ste-band");
  writeStudy("");
  expectRejected({"optimise", "study.yaml", "--objective", "noise"}, "--objective noise: objective = noise: unknown objective");
}

TEST_F(Optimise, DynamicFactorObjectiveOverASpeedBand) {
  // Tied relief, two speeds around the gear-pair resonance (8656 rpm), a small budget: the
  // result must be no worse than the best of the designs the search was given to compare.
  writeStudy("objective: dynamic-factor\ntorque: 700\nspeed_band: {rpm: [8000, 9000]}\ndesign:\n"
             "  variables: tied\n  shapes: linear\nsearch:\n  algorithm: bobyqa\n  max_evaluations: 30\n");
  const RunResult r = run({"optimise", "study.yaml", "--json", "-", "--quiet"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["objective"], "dynamic-factor");
  const double best = j["best"]["value"];
  EXPECT_GT(best, 1.0);  // a dynamic factor near resonance
  // The best model, run through `sweep` over the same speeds, reproduces the optimum.
  const RunResult sweep = run({"sweep", j["run"]["best_model"].get<std::string>(), "--from", "8000", "--to", "9000",
                               "--step", "1000", "--no-refine", "--json", "-", "--quiet", "--out", "sweep"});
  ASSERT_EQ(sweep.exitCode, 0) << sweep.err;
  const json sj = json::parse(sweep.out);
  double worst = 0.0;
  for (const auto& df : sj["dynamic_factor"]) worst = std::max(worst, df.get<double>());
  EXPECT_NEAR(worst, best, 1e-6 * best);  // the YAML rounds the design to 12 significant digits
}

TEST_F(Optimise, RejectsLowerBoundAboveUpperBound) {
  writeStudy("design:\n  bounds:\n    gear:\n      start_roll_deg: [28, 22]\n");
  expectRejected({"optimise", "study.yaml"},
                 "study.yaml:5: design.bounds.gear.start_roll_deg = [28, 22]: lower bound above upper bound");
  writeStudy("design:\n  bounds:\n    pinion: {amount: [0.002, 0.001]}\n");
  expectRejected({"optimise", "study.yaml"}, "study.yaml:4: design.bounds.pinion.amount = [0.002, 0.001]: lower bound above");
}

TEST_F(Optimise, RejectsEmptyTorqueBand) {
  writeStudy("objective: ste-band\ntorque_band:\n  torques: []\n");
  expectRejected({"optimise", "study.yaml"}, "study.yaml:4: torque_band.torques = (list of 0): empty torque band");
  writeStudy("objective: ste-band\ntorque_band:\n  from: 700\n  to: 350\n");
  expectRejected({"optimise", "study.yaml"}, "study.yaml:5: torque_band.to = 350: empty torque band");
  writeStudy("objective: ste-band\n");
  expectRejected({"optimise", "study.yaml"}, "study.yaml:2: objective = ste-band: needs a torque_band");
}

TEST_F(Optimise, RejectsEmptySpeedBand) {
  writeStudy("speed_band:\n  rpm: []\n");
  expectRejected({"optimise", "study.yaml"}, "study.yaml:3: speed_band.rpm = (list of 0): empty speed band");
}

TEST_F(Optimise, RejectsZeroEvaluationBudget) {
  writeStudy("search:\n  max_evaluations: 0\n");
  expectRejected({"optimise", "study.yaml"}, "study.yaml:3: search.max_evaluations = 0: out of range (expected an integer ≥ 1)");
  writeStudy("");
  expectRejected({"optimise", "study.yaml", "--max-evals", "0"}, "--max-evals 0: search.max_evaluations = 0: out of range");
}

TEST_F(Optimise, RejectsUnknownKey) {
  writeStudy("search:\n  budget: 100\n");
  expectRejected({"optimise", "study.yaml"}, "study.yaml:3: search.budget = 100: unknown key (expected one of algorithm,");
  writeStudy("objectve: ste-ptp\n");
  expectRejected({"optimise", "study.yaml"}, "study.yaml:2: objectve = ste-ptp: unknown key");
}

TEST_F(Optimise, ReportsEveryProblemInLineOrder) {
  writeStudy("search:\n  max_evaluations: 0\n  algorithm: simplex\nobjective: what\n");
  const RunResult r = run({"optimise", "study.yaml"});
  EXPECT_EQ(r.exitCode, 2);
  std::istringstream lines(r.err);
  std::vector<std::string> messages;
  for (std::string line; std::getline(lines, line);) messages.push_back(line);
  ASSERT_EQ(messages.size(), 3u) << r.err;
  EXPECT_EQ(messages[0].rfind("study.yaml:3:", 0), 0u);
  EXPECT_EQ(messages[1].rfind("study.yaml:4:", 0), 0u);
  EXPECT_EQ(messages[2].rfind("study.yaml:5:", 0), 0u);
}

TEST_F(Optimise, ModelProblemsPointAtTheModelFile) {
  testing::writeFile(dir / "bad.yaml", "units: english\n");
  testing::writeFile(dir / "study.yaml", "model: bad.yaml\n");
  const RunResult r = run({"optimise", "study.yaml"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_EQ(firstLine(r.err).rfind("bad.yaml", 0), 0u) << r.err;
  testing::writeFile(dir / "study.yaml", "model: missing.yaml\n");
  EXPECT_EQ(run({"optimise", "study.yaml"}).exitCode, 2);
}

// A torque beyond what doubles can carry through the load sharing makes the objective NaN: a
// numerical failure, exit code 3, a message, and nothing written.
TEST_F(Optimise, NonFiniteObjectiveIsANumericalFailure) {
  writeStudy("torque: 1e308\nsearch: {max_evaluations: 20}\n");
  const RunResult r = run({"optimise", "study.yaml", "--out", "out", "--json", "out.json"});
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_EQ(r.err.rfind("numerical failure: ", 0), 0u) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_FALSE(fs::exists(dir / "out.json"));
}

// The shipped study (small budget): the files, the JSON of docs/contract.md, and the best model,
// which loads and reproduces the optimum PTP STE at 700 lb·in.
TEST_F(Optimise, Test1StudyWritesHistoryModelAndJson) {
  const std::string study = (fs::path(GEAROPT_SOURCE_DIR) / "configs" / "studies" / "TEST-1-static.yaml").string();
  const RunResult r = run({"optimise", study, "--max-evals", "300", "--seed", "3", "--json", "-"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["objective"], "ste-ptp");
  EXPECT_EQ(j["algorithm"], "crs2-lm+bobyqa");
  EXPECT_EQ(j["seed"], 3);
  EXPECT_LE(j["evaluations"].get<int>(), 3 * 300);
  EXPECT_NEAR(j["torque_Nm"].get<double>(), 700 * io::kNewtonMetresPerPoundInch, 1e-9);
  ASSERT_EQ(j["runs"].size(), 3u);
  const double best = j["best"]["value"];
  for (const auto& run : j["runs"]) EXPECT_LE(best, run["value"].get<double>());
  for (const char* gear : {"pinion", "gear"}) {
    EXPECT_TRUE(j["best"][gear].contains("start_roll_deg"));
    EXPECT_TRUE(j["best"][gear].contains("amount_m"));
    EXPECT_TRUE(j["best"][gear].contains("shape"));
  }
  // The baseline is the model's own relief (the manual's), worse than the optimum.
  EXPECT_LT(best, j["baseline"]["value"].get<double>());
  EXPECT_TRUE(j["run"].contains("seconds"));

  const fs::path folder = dir / "results" / "TEST-1-static";
  EXPECT_EQ(fs::path(j["run"]["history_csv"].get<std::string>()), folder / "history.csv");
  EXPECT_EQ(fs::path(j["run"]["best_model"].get<std::string>()), folder / "TEST-1-static-best.yaml");
  EXPECT_EQ(json::parse(readFile(folder / "summary.json")), j);

  // History: one row per evaluation, the running best never increases within a run and ends at
  // that run's value.
  std::istringstream csv(readFile(folder / "history.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("run,shapes,evaluation,stage,value_in,best_in,feasible,pinion_start_roll_deg,pinion_amount_in", 0), 0u);
  int rows = 0;
  std::vector<double> lastBest(3, INFINITY);
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    std::istringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    ASSERT_GE(cells.size(), 11u) << line;
    const auto run = static_cast<std::size_t>(std::stoi(cells[0]));
    const double runBest = std::stod(cells[5]);
    EXPECT_LE(runBest, lastBest[run] * (1 + 1e-12));
    lastBest[run] = runBest;
    ++rows;
  }
  EXPECT_EQ(rows, j["evaluations"].get<int>());
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(lastBest[i] * io::kMetresPerInch, j["runs"][i]["value"].get<double>(), 1e-12);
  }

  // The best model is ready to run and reproduces the optimum.
  const io::LoadedModel model = io::loadModel(folder / "TEST-1-static-best.yaml");
  const MeshTables tables = buildMeshTables(model.system, buildGeometry(model.system));
  const double torque = 700 * io::kNewtonMetresPerPoundInch;
  StaticScratch scratch;
  const double ptp = staticTransmissionErrorPtp(tables, resolveModification(model.system, tables, torque), torque, scratch);
  EXPECT_NEAR(ptp, best, 1e-9 * best);
  EXPECT_EQ(model.system.modification[0].start.kind, ReliefStart::Kind::RollAngle);
  EXPECT_NEAR(model.system.modification[0].start.value * 180 / M_PI, j["best"]["pinion"]["start_roll_deg"].get<double>(),
              1e-9);
  // And `gearopt static` runs it.
  EXPECT_EQ(run({"static", (folder / "TEST-1-static-best.yaml").string(), "--quiet", "--out", "st"}).exitCode, 0);
}

TEST_F(Optimise, SameSeedSameJson) {
  writeStudy("design: {shapes: linear}\nsearch: {algorithm: esch+bobyqa, max_evaluations: 200, seed: 11}\n");
  const RunResult a = run({"optimise", "study.yaml", "--json", "-", "--out", "a"});
  const RunResult b = run({"optimise", "study.yaml", "--json", "-", "--out", "b"});
  ASSERT_EQ(a.exitCode, 0) << a.err;
  ASSERT_EQ(b.exitCode, 0) << b.err;
  json ja = json::parse(a.out), jb = json::parse(b.out);
  ja.erase("run");
  jb.erase("run");
  EXPECT_EQ(ja, jb);
  EXPECT_EQ(readFile(dir / "a" / "history.csv"), readFile(dir / "b" / "history.csv"));
}

TEST_F(Optimise, TiedAndOneGearDesigns) {
  writeStudy("design: {variables: tied, shapes: parabolic2}\nsearch: {max_evaluations: 150}\n");
  RunResult r = run({"optimise", "study.yaml", "--json", "-", "--quiet"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_EQ(j["best"]["pinion"]["start_roll_deg"], j["best"]["gear"]["start_roll_deg"]);
  EXPECT_EQ(j["best"]["pinion"]["amount_m"], j["best"]["gear"]["amount_m"]);
  EXPECT_EQ(j["best"]["gear"]["shape"], "parabolic2");

  writeStudy("design: {variables: pinion, shapes: all}\nsearch: {max_evaluations: 150}\n");
  r = run({"optimise", "study.yaml", "--json", "-", "--quiet"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  j = json::parse(r.out);
  EXPECT_EQ(j["runs"].size(), 3u);
  EXPECT_EQ(j["best"]["gear"]["designed"], false);
  // The gear keeps TEST-1's own relief: linear from 24.5°, 0.0010 in.
  EXPECT_NEAR(j["best"]["gear"]["start_roll_deg"].get<double>(), 24.5, 1e-9);
  EXPECT_NEAR(j["best"]["gear"]["amount_m"].get<double>(), 0.0010 * io::kMetresPerInch, 1e-15);
}

// design.relief: [tip, root] end to end: 8 variables, the JSON and the history carry the root
// relief, the best model writes it (root_start_roll_deg, root_amount), reads back into a
// ProfileRelief and reproduces the optimum; a tolerance study and a Pareto front run with it.
TEST_F(Optimise, TipAndRootReliefStudy) {
  writeStudy("design: {relief: [tip, root], shapes: linear}\nsearch: {max_evaluations: 200}\n");
  RunResult r = run({"optimise", "study.yaml", "--json", "-", "--quiet", "--out", "a"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  json j = json::parse(r.out);
  for (const char* gear : {"pinion", "gear"}) {
    ASSERT_TRUE(j["best"][gear].contains("root_start_roll_deg")) << gear;
    ASSERT_TRUE(j["best"][gear].contains("root_amount_m")) << gear;
  }
  std::istringstream csv(readFile(dir / "a" / "history.csv"));
  std::string header;
  std::getline(csv, header);
  EXPECT_NE(header.find(",gear_root_start_roll_deg,gear_root_amount_in"), std::string::npos) << header;
  const fs::path best = fs::path(j["run"]["best_model"].get<std::string>());
  const io::LoadedModel model = io::loadModel(best);
  const MeshTables tables = buildMeshTables(model.system, buildGeometry(model.system));
  const double torque = 700 * io::kNewtonMetresPerPoundInch;
  const Modification mod = resolveModification(model.system, tables, torque);
  // A root amount of exactly 0 leaves a plain TipRelief; otherwise both reliefs are there.
  if (j["best"]["pinion"]["root_amount_m"].get<double>() > 0.0) {
    EXPECT_TRUE(std::holds_alternative<ProfileRelief>(mod.gear[0]));
  }
  StaticScratch scratch;
  const double value = j["best"]["value"];
  EXPECT_NEAR(staticTransmissionErrorPtp(tables, mod, torque, scratch), value, 1e-9 * value);

  writeStudy("design: {relief: [tip, root], shapes: linear}\nsearch: {max_evaluations: 60}\n"
             "tolerances: {both: {amount: 0.0001, start_roll_deg: 0.5}, samples: 4}\n");
  r = run({"optimise", "study.yaml", "--json", "-", "--quiet", "--out", "b"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  j = json::parse(r.out);
  EXPECT_TRUE(j["designs"]["robust_optimum"]["pinion"].contains("root_amount_m"));

  writeStudy("objectives: [ste-ptp, dynamic-load]\ndesign: {relief: [tip, root], shapes: linear}\n"
             "speed_band: {rpm: [8000]}\nsearch: {population: 8, generations: 2}\n"
             "dynamic_search: {max_evaluations: 6}\n");
  r = run({"optimise", "study.yaml", "--json", "-", "--quiet", "--out", "c"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  j = json::parse(r.out);
  ASSERT_FALSE(j["pareto"].empty());
  EXPECT_TRUE(j["pareto"][0]["pinion"].contains("root_amount_m"));
}

TEST_F(Optimise, RootBoundsNeedRootRelief) {
  writeStudy("design:\n  bounds:\n    pinion: {root_amount: [0, 0.001]}\n");
  expectRejected({"optimise", "study.yaml"}, "study.yaml:4: design.bounds.pinion.root_amount = ");
  writeStudy("design: {relief: [tip, middle]}\n");
  expectRejected({"optimise", "study.yaml"}, "study.yaml:2: design.relief = ");
}

TEST_F(Optimise, TorqueBandObjective) {
  writeStudy(
      "objective: ste-band\ntorque_band: {from_percent: 50, to_percent: 110, points: 4}\n"
      "design: {shapes: linear}\nsearch: {max_evaluations: 150}\n");
  const RunResult r = run({"optimise", "study.yaml", "--json", "-", "--quiet"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json j = json::parse(r.out);
  const auto torques = j["band_torques_Nm"].get<std::vector<double>>();
  ASSERT_EQ(torques.size(), 4u);
  EXPECT_NEAR(torques.front(), 350 * io::kNewtonMetresPerPoundInch, 1e-9);
  EXPECT_NEAR(torques.back(), 770 * io::kNewtonMetresPerPoundInch, 1e-9);
}

// A metric study (model in mm, relief bounds in µm, torque in N·m) is the english study in other
// units: the same SI optimum. The two models equal the SI model to 1e-12 (MetricUnits round trip)
// and a local search's path is continuous in its inputs, so 1e-9 relative in the PTP STE and 1e-6
// in the relief is room for the differing last bits; a unit slip would be off by 25.4 or 1000.
TEST_F(Optimise, MetricStudyFindsTheEnglishOptimum) {
  const std::string design = "design: {variables: tied, shapes: linear, bounds: {pinion: {amount: [LO, HI]}, "
                             "gear: {amount: [LO, HI]}}}\nsearch: {algorithm: bobyqa, max_evaluations: 60}\n";
  const auto withBounds = [&](const std::string& lo, const std::string& hi) {
    std::string text = design;
    for (const auto& [key, value] : {std::pair<std::string, std::string>{"LO", lo}, {"HI", hi}}) {
      for (std::size_t at; (at = text.find(key)) != std::string::npos;) text.replace(at, key.size(), value);
    }
    return text;
  };
  testing::writeFile(dir / "english.yaml", "model: " + casePath("TEST-1.yaml").string() +
                                               "\nobjective: ste-ptp\ntorque: 700\n" + withBounds("0.0002", "0.002"));
  const double torqueNm = 700.0 * 0.0254 * 4.4482216152605;  // lb·in to N·m (exact definitions)
  testing::writeFile(dir / "metric.yaml", "model: " + casePath("TEST-1-metric.yaml").string() +
                                              "\nobjective: ste-ptp\ntorque: " + io::formatNumber(torqueNm) + "\n" +
                                              withBounds("5.08", "50.8"));
  const RunResult english = run({"optimise", "english.yaml", "--quiet", "--json", "e.json", "--out", "e"});
  const RunResult metric = run({"optimise", "metric.yaml", "--quiet", "--json", "m.json", "--out", "m"});
  ASSERT_EQ(english.exitCode, 0) << english.err;
  ASSERT_EQ(metric.exitCode, 0) << metric.err;
  const json e = json::parse(readFile(dir / "e.json")), m = json::parse(readFile(dir / "m.json"));
  EXPECT_DOUBLE_EQ(e["torque_Nm"].get<double>(), m["torque_Nm"].get<double>());
  const double ev = e["best"]["value"].get<double>(), mv = m["best"]["value"].get<double>();
  EXPECT_NEAR(mv, ev, 1e-9 * ev);
  for (const char* gear : {"pinion", "gear"}) {
    const double ea = e["best"][gear]["amount_m"].get<double>(), ma = m["best"][gear]["amount_m"].get<double>();
    EXPECT_NEAR(ma, ea, 1e-6 * ea) << gear;
    EXPECT_NEAR(m["best"][gear]["start_roll_deg"].get<double>(), e["best"][gear]["start_roll_deg"].get<double>(), 1e-6);
  }
  EXPECT_NEAR(m["baseline"]["value"].get<double>(), e["baseline"]["value"].get<double>(),
              1e-12 * e["baseline"]["value"].get<double>());
  // The metric summary states the optimum in µm: the SI value × 1e6, to the five digits printed.
  const RunResult summary = run({"optimise", "metric.yaml", "--out", "m2"});
  ASSERT_EQ(summary.exitCode, 0) << summary.err;
  std::smatch optimum;
  ASSERT_TRUE(std::regex_search(summary.out, optimum, std::regex("optimum ([0-9.]+) µm"))) << summary.out;
  EXPECT_NEAR(std::stod(optimum[1].str()), mv * 1e6, 5e-5 * mv * 1e6) << summary.out;
  testing::recordFigure("value_m", mv);
  testing::recordFigure("value_difference", std::abs(mv / ev - 1.0));
  testing::recordFigure("summary_um", std::stod(optimum[1].str()));
  double relief = 0.0;
  for (const char* gear : {"pinion", "gear"}) {
    const double ea = e["best"][gear]["amount_m"].get<double>(), ma = m["best"][gear]["amount_m"].get<double>();
    relief = std::max(relief, std::abs(ma / ea - 1.0));
  }
  testing::recordFigure("relief_difference", relief);
}

}  // namespace
}  // namespace gearopt
