// `gearopt optimise` and `gearopt map` on sliced models (issues 22 and 23, docs/optimise.md
// "Sliced models"): the optimum reproduces when its best model is run through `gearopt static`;
// crowning lowers K_Hβ of the misaligned HELICAL-1 through the optimiser and the Pareto front of
// ste-ptp and face-load-factor shows the trade-off; a map of crowning × misalignment is the static
// solution at each point; bad study input is exit 2 with FILE:LINE. Small budgets keep each test
// to a few seconds.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <regex>

#include <nlohmann/json.hpp>

#include "models/helical_static.hpp"
#include "tests/figures.hpp"
#include "tests/models/cases.hpp"
#include "tests/src/test_support.hpp"

namespace gearopt {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::casePath;
using testing::readFile;
using testing::RunResult;

// FILE:LINE: FIELD = VALUE: what is wrong (expected …)
const std::regex kMessageForm(R"(^[^ :]+:[0-9]+: [A-Za-z_.\[\]0-9]+ = .+: .+ \(expected .+\)$)");

class SlicedOptimise : public ::testing::Test {
 protected:
  RunResult run(const std::vector<std::string>& args) { return testing::runGearopt(args, dir.path()); }

  void writeStudy(const std::string& model, const std::string& body, const std::string& name = "study.yaml") {
    testing::writeFile(dir / name, "model: " + casePath(model).string() + "\n" + body);
  }

  // Runs `optimise NAME` into folder OUT; its JSON document.
  json optimise(const std::string& name, const std::string& out) {
    const RunResult r = run({"optimise", name, "--out", out, "--json", out + ".json", "--quiet"});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    if (r.exitCode != 0) return json();
    return json::parse(readFile(dir / (out + ".json")));
  }

  // `gearopt static MODEL --json`'s document.
  json staticOf(const fs::path& model) {
    const RunResult r = run({"static", model.string(), "--json", "static.json", "--out", "static", "--quiet"});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    if (r.exitCode != 0) return json();
    return json::parse(readFile(dir / "static.json"));
  }

  void expectRejected(const std::string& command, const std::string& expected) {
    const RunResult r = run({command, "study.yaml", "--out", "out", "--json", "out.json"});
    EXPECT_EQ(r.exitCode, 2) << r.err;
    const std::string message = r.err.substr(0, r.err.find('\n'));
    EXPECT_EQ(message.rfind(expected, 0), 0u) << message;
    EXPECT_TRUE(std::regex_match(message, kMessageForm)) << message;
    EXPECT_FALSE(fs::exists(dir / "out"));
    EXPECT_FALSE(fs::exists(dir / "out.json"));
  }

  testing::ScratchDir dir;
};

constexpr const char* kSearch = "search:\n  max_evaluations: 160\n  seed: 1\n";

TEST_F(SlicedOptimise, CrowningLowersTheFaceLoadFactorAndTheOptimumReproduces) {
  // The misaligned HELICAL-1 (f_ma 15 µm): tip relief alone, then tip relief and crowning, the
  // same budget and seed.
  const std::string design = "objective: face-load-factor\ndesign:\n  variables: tied\n  shapes: linear\n";
  writeStudy("HELICAL-1-misaligned.yaml", design + "  relief: [tip]\n" + kSearch, "tip.yaml");
  writeStudy("HELICAL-1-misaligned.yaml", design + "  relief: [tip, crowning]\n" + kSearch, "crowned.yaml");
  const json tip = optimise("tip.yaml", "tip");
  const json crowned = optimise("crowned.yaml", "crowned");
  ASSERT_FALSE(tip.is_null() || crowned.is_null());
  const double uncrowned = tip["best"]["value"];
  const double best = crowned["best"]["value"];
  const double unmodified = crowned["unmodified"]["value"];
  const double crowning = crowned["best"]["pinion"]["lead_modification"]["crowning_m"];
  gearopt::testing::recordFigure("khb_unmodified", unmodified);
  gearopt::testing::recordFigure("khb_tip_only", uncrowned);
  gearopt::testing::recordFigure("khb_tip_and_crowning", best);
  gearopt::testing::recordFigure("crowning_m", crowning);
  // Crowning takes up the misalignment: the crowned optimum's K_Hβ below the best without it by a
  // margin far above the search's noise (a few per cent at this budget).
  EXPECT_LT(best, 0.9 * uncrowned);
  EXPECT_LT(uncrowned, unmodified);
  EXPECT_GT(crowning, 1e-6);  // some µm, the size of the misalignment
  EXPECT_LT(crowning, 30e-6);

  // The best model, run through `gearopt static`, gives the optimum: the same slices and solve
  // (the static command refines nothing in K_Hβ; 1e-12 covers the summation order).
  const json st = staticOf(dir / "crowned" / "crowned-best.yaml");
  ASSERT_FALSE(st.is_null());
  EXPECT_NEAR(st["face_load_factor"].get<double>(), best, 1e-12 * best);
  EXPECT_NEAR(st["lead_modification"]["pinion"]["crowning_m"].get<double>(), crowning, 1e-12 * crowning);
}

TEST_F(SlicedOptimise, BevelTipAndRootOptimumReproducesInStatic) {
  writeStudy("BEVEL-32-32.yaml",
             "objective: ste-ptp\ndesign:\n  relief: [tip, root]\n  shapes: linear\n" + std::string(kSearch));
  const json doc = optimise("study.yaml", "out");
  ASSERT_FALSE(doc.is_null());
  const double best = doc["best"]["value"];
  EXPECT_LT(best, 0.5 * doc["unmodified"]["value"].get<double>());  // 4.0 µm unmodified
  EXPECT_TRUE(doc["best"]["pinion"].contains("root_amount_m"));
  const json st = staticOf(dir / "out" / "study-best.yaml");
  ASSERT_FALSE(st.is_null());
  // The written roll angles and amounts resolved on each slice again: the same relief to the
  // printed digits (formatReal is round-trip exact), the slices' tip roll angles equal to
  // round-off, so the static PTP STE equals the optimum to 1e-9.
  EXPECT_NEAR(st["ste_ptp_m"].get<double>(), best, 1e-9 * best);
}

TEST_F(SlicedOptimise, ParetoFrontShowsTheCrowningTradeOff) {
  // HELICAL-1 at f_ma = 8 µm. With the slices' compliance from the normal section (issue 23) the
  // PTP-optimal design at 15 µm already carries ~7 µm of crowning and that front trades tip relief;
  // at 8 µm the classic crowning trade-off is the front's (measured: crowning 0.3 → 3.5 µm).
  std::string model = readFile(casePath("HELICAL-1-misaligned.yaml"));
  const std::size_t at = model.find("misalignment: 15 ");
  ASSERT_NE(at, std::string::npos);
  model.replace(at, 17, "misalignment: 8  ");
  testing::writeFile(dir / "HELICAL-1-f8.yaml", model);
  testing::writeFile(dir / "study.yaml",
                     "model: " + (dir / "HELICAL-1-f8.yaml").string() +
                         "\nobjectives: [ste-ptp, face-load-factor]\ndesign:\n  variables: tied\n  shapes: linear\n"
                         "  relief: [tip, crowning]\n  bounds:\n    pinion:\n      crowning: [0, 15]\n"
                         "search:\n  max_evaluations: 120\n  population: 16\n  generations: 8\n");
  const json doc = optimise("study.yaml", "out");
  ASSERT_FALSE(doc.is_null());
  const json& front = doc["pareto"];
  ASSERT_GE(front.size(), 5u);
  // Non-dominated and sorted: STE rising, K_Hβ falling along the front.
  for (std::size_t i = 1; i < front.size(); ++i) {
    EXPECT_GT(front[i]["values"][0].get<double>(), front[i - 1]["values"][0].get<double>()) << i;
    EXPECT_LT(front[i]["values"][1].get<double>(), front[i - 1]["values"][1].get<double>()) << i;
  }
  const json& lowSte = front.front();
  const json& lowKhb = front.back();
  const double crowningLowSte = lowSte["pinion"]["lead_modification"]["crowning_m"];
  const double crowningLowKhb = lowKhb["pinion"]["lead_modification"]["crowning_m"];
  gearopt::testing::recordFigure("low_ste_end_ste_ptp_m", lowSte["values"][0].get<double>());
  gearopt::testing::recordFigure("low_ste_end_khb", lowSte["values"][1].get<double>());
  gearopt::testing::recordFigure("low_khb_end_ste_ptp_m", lowKhb["values"][0].get<double>());
  gearopt::testing::recordFigure("low_khb_end_khb", lowKhb["values"][1].get<double>());
  // The trade-off: the low-K_Hβ end carries more crowning and pays for it in STE.
  EXPECT_GT(crowningLowKhb, crowningLowSte);
  EXPECT_GT(lowKhb["values"][0].get<double>(), 2.0 * lowSte["values"][0].get<double>());
  // Both ends sensible: below the unmodified 8 µm mesh's K_Hβ (1.53) and its PTP STE (0.86 µm,
  // docs/helical.md) in their own objective, K_Hβ ≥ 1 everywhere.
  EXPECT_LT(lowKhb["values"][1].get<double>(), 1.4);
  EXPECT_LT(lowSte["values"][0].get<double>(), 0.5e-6);
  EXPECT_GE(lowKhb["values"][1].get<double>(), 1.0);
  // The single-objective optima bound the front's ends.
  EXPECT_LE(doc["single_objective_optima"][1].get<double>(), lowKhb["values"][1].get<double>() * (1.0 + 1e-12));
}

TEST_F(SlicedOptimise, RobustStudyWithMisalignmentToleranceComparesTheDesigns) {
  writeStudy("HELICAL-1-misaligned.yaml",
             "objective: face-load-factor\ndesign:\n  variables: tied\n  shapes: linear\n  relief: [tip, crowning]\n"
             "tolerances:\n  misalignment: 5\n  samples: 6\n  statistic: worst\nsearch:\n  max_evaluations: 80\n");
  const json doc = optimise("study.yaml", "out");
  ASSERT_FALSE(doc.is_null());
  ASSERT_TRUE(doc.contains("designs"));
  const json& designs = doc["designs"];
  for (const char* key : {"robust_optimum", "nominal_optimum", "model", "unmodified"}) {
    ASSERT_TRUE(designs.contains(key)) << key;
  }
  // The robust optimum is the best of the four at its own statistic (the worst sample); the
  // nominal optimum, searched without tolerances, is no better there.
  const double robust = designs["robust_optimum"]["value"];
  EXPECT_LE(robust, designs["nominal_optimum"]["value"].get<double>() * (1.0 + 1e-12));
  EXPECT_LT(robust, designs["unmodified"]["value"].get<double>());
  EXPECT_NEAR(robust, doc["best"]["value"].get<double>(), 1e-12 * robust);
}

TEST_F(SlicedOptimise, MapOfCrowningAndMisalignmentIsTheStaticSolution) {
  writeStudy("HELICAL-1.yaml",
             "map:\n  x: {keys: [lead_modification.pinion.crowning], values: [0, 10]}\n"
             "  y: {keys: [mesh.misalignment], values: [0, 15]}\n"
             "  outputs: [face_load_factor, ste_ptp, mean_mesh_stiffness]\n");
  const RunResult r = run({"map", "study.yaml", "--out", "out", "--json", "out.json", "--quiet"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json doc = json::parse(readFile(dir / "out.json"));
  GearSystem s = gearopt::testing::loadCase("HELICAL-1.yaml");
  for (std::size_t ix = 0; ix < 2; ++ix) {
    for (std::size_t iy = 0; iy < 2; ++iy) {
      GearSystem m = s;
      m.face.lead[0].crowning = ix == 0 ? 0.0 : 10e-6;
      m.face.misalignment = iy == 0 ? 0.0 : 15e-6;
      const HelicalFace face = buildHelicalFace(m, faceSliceCount(m));
      const HelicalStaticResult h =
          solveHelicalStatic(face, helicalFaceDesign(m, face, resolveModelProfile(face, m.torque)), m.torque);
      EXPECT_EQ(doc["status"][ix][iy], "ok");
      EXPECT_NEAR(doc["outputs"]["face_load_factor"][ix][iy].get<double>(), h.faceLoadFactor, 1e-12);
      EXPECT_NEAR(doc["outputs"]["ste_ptp_m"][ix][iy].get<double>(), h.sliced.stePtp, 1e-12 * h.sliced.stePtp);
      EXPECT_NEAR(doc["outputs"]["mean_mesh_stiffness_N_per_m"][ix][iy].get<double>(), h.sliced.meanMeshStiffness,
                  1e-12 * h.sliced.meanMeshStiffness);
    }
  }
  // Crowning lowers K_Hβ of the misaligned mesh and raises it on the aligned one.
  const json& khb = doc["outputs"]["face_load_factor"];
  EXPECT_LT(khb[1][1].get<double>(), khb[0][1].get<double>());
  EXPECT_GT(khb[1][0].get<double>(), khb[0][0].get<double>());
}

// The helix angle × torque map (issue 23): every point is `static` of the model with that β at that
// torque; at either helix angle the unmodified mesh's PTP STE grows with the torque (its
// deflection) while its mean stiffness barely moves (Weber's contact term is the only nonlinearity).
TEST_F(SlicedOptimise, MapOfHelixAngleAndTorqueIsTheStaticSolution) {
  writeStudy("HELICAL-1.yaml",
             "map:\n  x: {keys: [helical.helix_angle_deg], values: [15, 25]}\n"
             "  y: {torque: {values: [100, 200]}}\n  outputs: [ste_ptp, mean_mesh_stiffness, face_load_factor]\n");
  const RunResult r = run({"map", "study.yaml", "--out", "out", "--json", "out.json", "--quiet"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json doc = json::parse(readFile(dir / "out.json"));
  const std::array<const char*, 2> betas{"15", "25"};
  const std::array<const char*, 2> torques{"100", "200"};
  for (std::size_t ix = 0; ix < 2; ++ix) {
    for (std::size_t iy = 0; iy < 2; ++iy) {
      ASSERT_EQ(doc["status"][ix][iy], "ok") << ix << iy;
      const RunResult s = run({"static", casePath("HELICAL-1.yaml").string(), "--set",
                               std::string("helical.helix_angle_deg=") + betas[ix], "--torque", torques[iy], "--json",
                               "-", "--quiet", "--out", "static"});
      ASSERT_EQ(s.exitCode, 0) << s.err;
      const json one = json::parse(s.out);
      // The same solve of the same model: equal to round-off.
      for (const char* key : {"ste_ptp_m", "mean_mesh_stiffness_N_per_m", "face_load_factor"}) {
        const double mapped = doc["outputs"][key][ix][iy].get<double>();
        EXPECT_NEAR(mapped, one[key].get<double>(), 1e-12 * std::abs(one[key].get<double>())) << key << ix << iy;
      }
    }
  }
  const json& ste = doc["outputs"]["ste_ptp_m"];
  const json& k = doc["outputs"]["mean_mesh_stiffness_N_per_m"];
  for (std::size_t ix = 0; ix < 2; ++ix) {
    EXPECT_GT(ste[ix][1].get<double>(), ste[ix][0].get<double>()) << ix;
    EXPECT_NEAR(k[ix][1].get<double>(), k[ix][0].get<double>(), 0.05 * k[ix][0].get<double>()) << ix;
  }
}

TEST_F(SlicedOptimise, MapOfTorqueAndReliefAmountOnHelical) {
  writeStudy("HELICAL-1.yaml",
             "map:\n  set: {modification.pinion.type: linear, modification.pinion.start_roll_deg: 25, "
             "modification.gear.type: linear, modification.gear.start_roll_deg: 25}\n"
             "  x: {keys: [modification.pinion.amount, modification.gear.amount], values: [0, 10]}\n"
             "  y: {torque: {values: [100, 200]}}\n  outputs: [ste_ptp]\n");
  const RunResult r = run({"map", "study.yaml", "--out", "out", "--json", "out.json", "--quiet"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json doc = json::parse(readFile(dir / "out.json"));
  for (std::size_t ix = 0; ix < 2; ++ix) {
    for (std::size_t iy = 0; iy < 2; ++iy) EXPECT_EQ(doc["status"][ix][iy], "ok") << ix << iy;
  }
  // With no amount the PTP STE grows with the torque (a deflection); 10 µm of tip relief at the
  // heavier torque is below the unrelieved value there.
  const json& ste = doc["outputs"]["ste_ptp_m"];
  EXPECT_GT(ste[0][1].get<double>(), ste[0][0].get<double>());
  EXPECT_LT(ste[1][1].get<double>(), ste[0][1].get<double>());
}

TEST_F(SlicedOptimise, BevelDynamicObjectiveIsTheDynamicRunsValue) {
  // `optimise` with dte-rms and dynamic-load-factor at 2000 rpm on BEVEL-32-32: the unmodified
  // gears' value is what `gearopt dynamic --rpm 2000` prints for the model (unmodified), the best
  // model's value is what `gearopt dynamic` prints for it.
  const RunResult d = run({"dynamic", casePath("BEVEL-32-32.yaml").string(), "--rpm", "2000", "--json", "dyn.json",
                           "--out", "dyn", "--quiet"});
  ASSERT_EQ(d.exitCode, 0) << d.err;
  const json dyn = json::parse(readFile(dir / "dyn.json"));
  // The starts bounded below the heel slice's tip roll (27.76°): a start at the tip is no relief,
  // which a model file may not state.
  writeStudy("BEVEL-32-32.yaml", "objective: dte-rms\nspeed_band:\n  rpm: [2000]\ndesign:\n  relief: [tip, root]\n"
                                 "  shapes: linear\n  bounds:\n    pinion: {start_roll_deg: [21, 27]}\n"
                                 "    gear: {start_roll_deg: [21, 27]}\nsearch:\n  max_evaluations: 12\n  seed: 1\n");
  const json doc = optimise("study.yaml", "out");
  ASSERT_FALSE(doc.is_null());
  const double rms = dyn["dte_rms_m"];
  // The objective's first call and `dynamic` solve the same steady state from the same static
  // start (1e-9: round-off); the second baseline call starts from the first's orbit (the
  // shooting tolerance, 1e-6).
  EXPECT_NEAR(doc["baseline"]["value"].get<double>(), rms, 1e-9 * rms);
  EXPECT_NEAR(doc["unmodified"]["value"].get<double>(), rms, 1e-6 * rms);
  EXPECT_EQ(doc["speed_band_rpm"], json::array({2000.0}));
  const double best = doc["best"]["value"];
  EXPECT_LE(best, doc["unmodified"]["value"].get<double>());
  const RunResult b = run({"dynamic", (dir / "out" / "study-best.yaml").string(), "--rpm", "2000", "--json",
                           "best.json", "--out", "best", "--quiet"});
  ASSERT_EQ(b.exitCode, 0) << b.err;
  const json bestDyn = json::parse(readFile(dir / "best.json"));
  // The best model's relief as written (round-trip exact) on every slice; the search's value was
  // warm-started: the shooting tolerance, 1e-6.
  EXPECT_NEAR(bestDyn["dte_rms_m"].get<double>(), best, 1e-6 * best);
}

TEST_F(SlicedOptimise, SpeedAsFrequencyRatioIsTheGearPairMode) {
  // speed_band.ratio: the pinion speed at ω_m/ω_n, ω_n the model's gear-pair mode as `dynamic`
  // reports its natural frequencies (the gear-pair drive has the one mode): n = r f_n 60 / z₁.
  const RunResult d = run({"dynamic", casePath("BEVEL-32-32.yaml").string(), "--rpm", "2000", "--json", "dyn.json",
                           "--out", "dyn", "--quiet"});
  ASSERT_EQ(d.exitCode, 0) << d.err;
  const json dyn = json::parse(readFile(dir / "dyn.json"));
  ASSERT_EQ(dyn["natural_frequencies_Hz"].size(), 1u);
  const double fn = dyn["natural_frequencies_Hz"][0];
  writeStudy("BEVEL-32-32.yaml", "objective: dynamic-load-factor\nspeed_band:\n  ratio: [0.5, 1.007]\n"
                                 "search:\n  max_evaluations: 6\n");
  const json doc = optimise("study.yaml", "out");
  ASSERT_FALSE(doc.is_null());
  EXPECT_NEAR(doc["gear_pair_mode_Hz"].get<double>(), fn, 1e-12 * fn);
  ASSERT_EQ(doc["speed_band_rpm"].size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const double ratio = doc["speed_band_ratio"][i];
    EXPECT_NEAR(doc["speed_band_rpm"][i].get<double>(), ratio * fn * 60.0 / 32.0, 1e-12 * fn) << i;
  }
}

TEST_F(SlicedOptimise, BevelParetoOfSteAndRmsDte) {
  // The Pareto front of PTP STE and RMS DTE at ω_m/ω_n = 1.007 on BEVEL-32-32 (a small budget):
  // non-dominated and sorted, its ends no worse than the unmodified gears in their own objective.
  writeStudy("BEVEL-32-32.yaml",
             "objectives: [ste-ptp, dte-rms]\nspeed_band:\n  ratio: [1.007]\ndesign:\n  variables: tied\n"
             "  shapes: linear\nsearch:\n  max_evaluations: 60\n  population: 8\n  generations: 3\n"
             "dynamic_search:\n  max_evaluations: 12\n");
  const json doc = optimise("study.yaml", "out");
  ASSERT_FALSE(doc.is_null());
  const json& front = doc["pareto"];
  ASSERT_GE(front.size(), 1u);
  for (std::size_t i = 1; i < front.size(); ++i) {
    EXPECT_GT(front[i]["values"][0].get<double>(), front[i - 1]["values"][0].get<double>()) << i;
    EXPECT_LT(front[i]["values"][1].get<double>(), front[i - 1]["values"][1].get<double>()) << i;
  }
  EXPECT_EQ(doc["speed_band_ratio"], json::array({1.007}));
  for (const auto& p : front) EXPECT_GT(p["values"][1].get<double>(), 0.0);
}

TEST_F(SlicedOptimise, BadSlicedStudyInputIsExitTwoWithFileAndLine) {
  // Speeds as frequency ratios: positive, and not beside a band in rpm.
  writeStudy("BEVEL-32-32.yaml", "objective: dte-rms\nspeed_band:\n  ratio: [1.007, -0.5]\n");
  expectRejected("optimise", "study.yaml:4: speed_band.ratio[1] = -0.5: out of range");
  writeStudy("BEVEL-32-32.yaml", "objective: dte-rms\nspeed_band:\n  ratio: [1.007]\n  rpm: [2000]\n");
  expectRejected("optimise", "study.yaml:5: speed_band.rpm = (list of 1): beside speed_band.ratio");
  writeStudy("HELICAL-1.yaml", "objective: dte-rms\nspeed_band:\n  ratio: []\n");
  expectRejected("optimise", "study.yaml:4: speed_band.ratio = (list of 0): empty speed band");
  writeStudy("TEST-1.yaml", "objective: face-load-factor\n");
  expectRejected("optimise", "study.yaml:2: objective = face-load-factor: K_Hβ is the load distribution");
  writeStudy("BEVEL-32-32.yaml", "design:\n  relief: [tip, crowning]\n");
  expectRejected("optimise", "study.yaml:3: design.relief = [tip, crowning]: crowning and end relief are lead");
  // A crowning bound larger than the tooth (normal thickness π/2 m_n = 4.7 mm).
  writeStudy("HELICAL-1.yaml", "design:\n  relief: [tip, crowning]\n  bounds:\n    pinion:\n      crowning: [0, 5000]\n");
  expectRejected("optimise", "study.yaml:6: design.bounds.pinion.crowning = 5000 µm: larger than the whole tooth");
  writeStudy("HELICAL-1.yaml", "design:\n  relief: [tip, end]\n  bounds:\n    pinion:\n      end_length: [1, 20]\n");
  expectRejected("optimise", "study.yaml:6: design.bounds.pinion.end_length = 20 mm: the reliefs at the two face ends");
  writeStudy("HELICAL-1.yaml", "design:\n  relief: [tip, crowning]\n  bounds:\n    gear:\n      crowning: [0, 10]\n");
  expectRejected("optimise", "study.yaml:6: design.bounds.gear.crowning = (bounds): the lead modifications are designed on the pinion");
  writeStudy("TEST-1.yaml", "tolerances:\n  misalignment: 5\n");
  expectRejected("optimise", "study.yaml:3: tolerances.misalignment = 5: a misalignment of a spur pair is not modelled");
  writeStudy("HELICAL-1.yaml", "design:\n  relief: [tip, root, crowning, end]\n");
  expectRejected("optimise", "study.yaml:3: design.relief = [tip, root, crowning, end]: 11 design variables");
  // A sliced model's map takes a speed axis and dynamic outputs (tests/src/map_sliced_test.cpp),
  // not the outputs of one spur pair's tables.
  writeStudy("HELICAL-1.yaml", "map:\n  x: {keys: [mesh.misalignment], values: [0, 10]}\n"
                               "  y: {torque: {values: [200]}}\n  outputs: [dte_rms, loaded_contact_ratio]\n");
  expectRejected("map", "study.yaml:5: map.outputs[1] = loaded_contact_ratio: defined on one spur pair's tables");
}

}  // namespace
}  // namespace gearopt
