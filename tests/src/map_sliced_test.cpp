// gearopt map on sliced models (issue 22): a bevel pair's and a helical face's dynamic outputs over
// a speed, torque or keys axis are the dynamic solutions `gearopt sweep --no-refine` and `gearopt
// dynamic` give for each point's model (the one dynamic setup, analysis::dynamicSetup); the bevel
// map's RMS DTE peaks at its gear-pair mode and its dynamic factor tends to 1 at low speed;
// spur-only outputs are refused with FILE:LINE, exit 2, nothing written.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/figures.hpp"
#include "tests/src/test_support.hpp"

namespace gearopt {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Every output of the dynamic solution, and their keys in the dynamic and sweep documents.
const std::string kDynamicOutputs =
    "[dynamic_load_factor, dynamic_factor, dynamic_mesh_torque_factor, contact_loss_fraction, max_dynamic_load, "
    "dte_rms, dte_ptp, contact_loss, mesh_efficiency, ste_ptp, max_static_load]";
const std::vector<std::string> kKeys = {"dynamic_load_factor", "dynamic_factor",  "dynamic_mesh_torque_factor",
                                        "contact_loss_fraction", "max_dynamic_load_N", "dte_rms_m",
                                        "dte_ptp_m",            "contact_loss",    "mesh_efficiency",
                                        "ste_ptp_m",            "max_static_load_N"};

// A tip relief on both gears from 40 % of the active profile (the amount is the x axis).
const std::vector<std::string> kRelief = {"modification.pinion.type=linear", "modification.gear.type=linear",
                                          "modification.pinion.start_percent=40", "modification.gear.start_percent=40"};
const std::string kReliefSet =
    "  set: {modification.pinion.type: linear, modification.gear.type: linear, "
    "modification.pinion.start_percent: 40, modification.gear.start_percent: 40}\n";

json runMap(const testing::ScratchDir& dir, const std::string& study, const std::string& threads = "2") {
  testing::writeFile(dir / "study.yaml", study);
  const testing::RunResult r = testing::runGearopt(
      {"map", "study.yaml", "--out", "out", "--json", "-", "--quiet", "--plots", "none", "--threads", threads}, dir.path());
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return json::parse(r.out);
}

json runJson(const testing::ScratchDir& dir, std::vector<std::string> args, const std::vector<std::string>& sets) {
  for (const auto& s : sets) args.insert(args.end(), {"--set", s});
  args.insert(args.end(), {"--json", "-", "--plots", "none", "--out", "other"});
  const testing::RunResult r = testing::runGearopt(args, dir.path());
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return json::parse(r.out);
}

// A map value (null for NaN) as a double.
double number(const json& v) { return v.is_boolean() ? (v.get<bool>() ? 1.0 : 0.0) : v.get<double>(); }

// The map's point (ix, iy) against a dynamic document: bit for bit (`tolerance` 0) or to a
// relative tolerance.
// The largest relative difference expectPoint met at a tolerance (the warm-started points).
double gLargestDeviation = 0.0;

void expectPoint(const json& map, std::size_t ix, std::size_t iy, const json& dynamic, double tolerance,
                 const std::string& what) {
  EXPECT_EQ(map["status"][ix][iy], "ok") << what;
  for (const auto& key : kKeys) {
    const double m = number(map["outputs"][key][ix][iy]), d = number(dynamic[key]);
    if (d != 0.0) gLargestDeviation = std::max(gLargestDeviation, std::abs(m - d) / std::abs(d));
    if (tolerance == 0.0) {
      EXPECT_EQ(m, d) << what << " " << key;
    } else {
      EXPECT_NEAR(m, d, tolerance * std::max(std::abs(d), 1e-300)) << what << " " << key;
    }
  }
}

// Row ix of a speed map against `sweep --no-refine` of that x: every column bit for bit.
void expectRowIsTheSweep(const json& map, std::size_t ix, const json& sweep) {
  ASSERT_EQ(sweep["rpm"].size(), map["y"].size());
  for (std::size_t iy = 0; iy < map["y"].size(); ++iy) {
    EXPECT_EQ(sweep["rpm"][iy].get<double>(), map["y"][iy].get<double>());  // a bevel pair's: the pinion's
    for (const auto& key : kKeys) {
      if (key == "ste_ptp_m") continue;  // not a sweep column; checked against dynamic
      EXPECT_EQ(number(map["outputs"][key][ix][iy]), number(sweep[key][iy])) << ix << " " << iy << " " << key;
    }
  }
}

// A bevel map of a tip relief amount × speed: each row is `gearopt sweep --no-refine` of that
// relief (the same chunk of warm-started speeds at the virtual pinions' speed), bit for bit; its
// first speed is `gearopt dynamic` at that speed, bit for bit, and the warm-started ones equal
// `dynamic`'s fresh solution to the shooting's tolerance; the thread count changes nothing.
TEST(MapSliced, BevelReliefBySpeedRowsAreSweepsAndPointsAreDynamicSolutions) {
  testing::ScratchDir dir;
  const std::string model = testing::casePath("BEVEL-32-32.yaml").string();
  const std::string study = "name: b\nmodel: " + model + "\nmap:\n" + kReliefSet +
                            "  x: {keys: [modification.pinion.amount, modification.gear.amount], values: [0, 1.0e-5]}\n"
                            "  y: {speed: {values: [1000, 2000, 3000]}}\n  outputs: " + kDynamicOutputs + "\n";
  json m = runMap(dir, study);
  json one = runMap(dir, study, "1");
  m.erase("run");
  one.erase("run");
  EXPECT_EQ(m.dump(), one.dump());  // the thread count changes nothing
  ASSERT_EQ(m["y"].size(), 3u);
  const std::vector<std::string> amounts = {"0", "1e-05"};
  const std::vector<std::string> speeds = {"1000", "2000", "3000"};
  for (std::size_t ix = 0; ix < 2; ++ix) {
    std::vector<std::string> sets = kRelief;
    sets.insert(sets.end(), {"modification.pinion.amount=" + amounts[ix], "modification.gear.amount=" + amounts[ix]});
    expectRowIsTheSweep(
        m, ix, runJson(dir, {"sweep", model, "--from", "1000", "--to", "3000", "--step", "1000", "--no-refine"}, sets));
    for (std::size_t iy = 0; iy < 3; ++iy) {
      const json d = runJson(dir, {"dynamic", model, "--rpm", speeds[iy]}, sets);
      // The first speed of a chunk starts from the static state as `dynamic` does: bit for bit.
      // The others start from their predecessor's orbit: the same periodic orbit, converged to
      // the shooting's periodicity residual (~1e-8 scaled), so 1e-6 relative.
      expectPoint(m, ix, iy, d, iy == 0 ? 0.0 : 1e-6, "x " + amounts[ix] + " at " + speeds[iy] + " rpm");
    }
  }
  testing::recordFigure("warm_start_deviation", gLargestDeviation);
  // The relief changes the response (the axis reaches the model).
  EXPECT_NE(m["outputs"]["dte_rms_m"][0][0].get<double>(), m["outputs"]["dte_rms_m"][1][0].get<double>());
}

// A bevel map of relief × torque at map.rpm: every point is `gearopt dynamic --torque T --rpm R`
// of its model bit for bit (the same setup at T/cos δ₁ on the virtual pinions), and its mean
// mesh stiffness `gearopt static --torque T`'s.
TEST(MapSliced, BevelReliefByTorquePointsAreDynamicAndStaticSolutions) {
  testing::ScratchDir dir;
  const std::string model = testing::casePath("BEVEL-32-32.yaml").string();
  const json m = runMap(dir, "name: b\nmodel: " + model + "\nmap:\n" + kReliefSet +
                                 "  x: {keys: [modification.pinion.amount, modification.gear.amount], values: [0, 1.0e-5]}\n"
                                 "  y: {torque: {values: [200, 400]}}\n  rpm: 2000\n  outputs: [" +
                                 kDynamicOutputs.substr(1, kDynamicOutputs.size() - 2) + ", mean_mesh_stiffness]\n");
  const std::vector<std::string> amounts = {"0", "1e-05"}, torques = {"200", "400"};
  for (std::size_t ix = 0; ix < 2; ++ix) {
    std::vector<std::string> sets = kRelief;
    sets.insert(sets.end(), {"modification.pinion.amount=" + amounts[ix], "modification.gear.amount=" + amounts[ix]});
    for (std::size_t iy = 0; iy < 2; ++iy) {
      const json d = runJson(dir, {"dynamic", model, "--rpm", "2000", "--torque", torques[iy]}, sets);
      expectPoint(m, ix, iy, d, 0.0, "x " + amounts[ix] + " at " + torques[iy] + " N·m");
      const json s = runJson(dir, {"static", model, "--torque", torques[iy]}, sets);
      EXPECT_EQ(m["outputs"]["mean_mesh_stiffness_N_per_m"][ix][iy].get<double>(),
                s["mean_mesh_stiffness_N_per_m"].get<double>());
      EXPECT_EQ(m["outputs"]["ste_ptp_m"][ix][iy].get<double>(), s["ste_ptp_m"].get<double>());  // the same static solution
    }
  }
}

// The physics of a bevel speed map: the RMS DTE peaks near the gear-pair mode (the resonance
// speed `dynamic` reports in the bevel pinion's speed — a map solved at the wrong speed, e.g. the
// virtual pinions' z′₁/z₁ = 1.41 times it, would put the peak 41 % away), and the dynamic factor
// falls towards 1 as the speed falls.
TEST(MapSliced, BevelDteRmsPeaksAtTheGearPairModeAndTheDynamicFactorTendsToOne) {
  testing::ScratchDir dir;
  const std::string model = testing::casePath("BEVEL-32-32.yaml").string();
  const json m = runMap(dir, "name: b\nmodel: " + model +
                                 "\nmap:\n  x: {keys: [bevel.outer_normal_backlash], values: [0.0001746]}\n"
                                 "  y: {speed: {values: [20, 50, 100, 5000, 6200, 7000, 7400, 7737, 8100, 8500, 9300, 10500]}}\n"
                                 "  outputs: [dynamic_factor, dte_rms]\n");
  const json d = runJson(dir, {"dynamic", model}, {});
  // The gear-pair mode's primary resonance speed (mesh frequency = the mode), the bevel pinion's.
  double resonance = 0.0;
  for (const auto& f : d["modes"]) {
    if (f["kind"] == "gear-pair") resonance = f["harmonic_resonance_speeds_rpm"][0].get<double>();
  }
  ASSERT_GT(resonance, 0.0);
  const auto& y = m["y"];
  const auto& dte = m["outputs"]["dte_rms_m"][0];
  std::size_t peak = 3;
  for (std::size_t i = 3; i < y.size(); ++i) {
    ASSERT_EQ(m["status"][0][i], "ok") << i;
    if (dte[i].get<double>() > dte[peak].get<double>()) peak = i;
  }
  // Within 10 % of the linear mode: the contact loss near resonance softens the mesh, and the
  // peak sits a few per cent below the mode (7400 of 7737 rpm here).
  EXPECT_NEAR(y[peak].get<double>(), resonance, 0.10 * resonance);
  testing::recordFigure("peak_rpm", y[peak].get<double>());
  testing::recordFigure("resonance_rpm", resonance);
  testing::recordFigure("peak_dte_rms_um", dte[peak].get<double>() * 1e6);
  // A resonance, not a ripple: twice the response at 0.65 and 1.36 times the mode.
  EXPECT_GT(dte[peak].get<double>(), 2.0 * dte[3].get<double>());
  EXPECT_GT(dte[peak].get<double>(), 2.0 * dte[y.size() - 1].get<double>());
  // Quasi-static: at 20 rpm (ω_m/ω_n = 0.003) within 3 % of 1 — the mesh stiffness's steps still
  // ring the gear-pair mode a little each mesh period — and falling with the speed.
  const auto& df = m["outputs"]["dynamic_factor"][0];
  EXPECT_NEAR(df[0].get<double>(), 1.0, 0.03);
  testing::recordFigure("dynamic_factor_20rpm", df[0].get<double>());
  EXPECT_LT(df[0].get<double>(), df[1].get<double>());
  EXPECT_LT(df[1].get<double>(), df[2].get<double>());
}

// A helical face (HELICAL-1 on 8 slices) over crowning × speed: rows are the sweeps, points the
// dynamic solutions as for the bevel pair; over crowning × misalignment at map.rpm, each point is
// `gearopt dynamic`'s, with K_Hβ and the mean mesh stiffness `gearopt static`'s.
TEST(MapSliced, HelicalCrowningBySpeedAndByMisalignmentAreTheModelsSolutions) {
  testing::ScratchDir dir;
  const std::string model = testing::casePath("HELICAL-1.yaml").string();
  const json m = runMap(dir, "name: h\nmodel: " + model +
                                 "\nmap:\n  set: {mesh.slices: 8}\n"
                                 "  x: {keys: [lead_modification.pinion.crowning], values: [0, 10]}\n"
                                 "  y: {speed: {values: [3000, 6300]}}\n  outputs: " + kDynamicOutputs + "\n");
  const std::vector<std::string> crownings = {"0", "10"}, speeds = {"3000", "6300"};
  for (std::size_t ix = 0; ix < 2; ++ix) {
    const std::vector<std::string> sets = {"mesh.slices=8", "lead_modification.pinion.crowning=" + crownings[ix]};
    expectRowIsTheSweep(
        m, ix, runJson(dir, {"sweep", model, "--from", "3000", "--to", "6300", "--step", "3300", "--no-refine"}, sets));
    for (std::size_t iy = 0; iy < 2; ++iy) {
      const json d = runJson(dir, {"dynamic", model, "--rpm", speeds[iy]}, sets);
      // As for the bevel pair: the first speed bit for bit, the warm-started one to 1e-6.
      expectPoint(m, ix, iy, d, iy == 0 ? 0.0 : 1e-6, "crowning " + crownings[ix] + " at " + speeds[iy] + " rpm");
    }
  }
  // Crowning × misalignment at 3000 rpm.
  const json k = runMap(dir, "name: h\nmodel: " + model +
                                 "\nmap:\n  set: {mesh.slices: 8}\n"
                                 "  x: {keys: [lead_modification.pinion.crowning], values: [10]}\n"
                                 "  y: {keys: [mesh.misalignment], values: [0, 15]}\n  rpm: 3000\n  outputs: [" +
                                 kDynamicOutputs.substr(1, kDynamicOutputs.size() - 2) +
                                 ", face_load_factor, mean_mesh_stiffness]\n");
  const std::vector<std::string> misalignments = {"0", "15"};
  for (std::size_t iy = 0; iy < 2; ++iy) {
    const std::vector<std::string> sets = {"mesh.slices=8", "lead_modification.pinion.crowning=10",
                                           "mesh.misalignment=" + misalignments[iy]};
    expectPoint(k, 0, iy, runJson(dir, {"dynamic", model, "--rpm", "3000"}, sets), 0.0, "f_ma " + misalignments[iy]);
    const json s = runJson(dir, {"static", model}, sets);
    EXPECT_EQ(k["outputs"]["face_load_factor"][0][iy].get<double>(), s["face_load_factor"].get<double>());
    EXPECT_EQ(k["outputs"]["mean_mesh_stiffness_N_per_m"][0][iy].get<double>(), s["mean_mesh_stiffness_N_per_m"].get<double>());
    EXPECT_EQ(k["outputs"]["ste_ptp_m"][0][iy].get<double>(), s["ste_ptp_m"].get<double>());
  }
  // The misalignment loads one end of the face: K_Hβ rises.
  EXPECT_GT(k["outputs"]["face_load_factor"][0][1].get<double>(), k["outputs"]["face_load_factor"][0][0].get<double>());
}

void expectRefused(const std::string& study, const std::string& message) {
  testing::ScratchDir dir;
  testing::writeFile(dir / "study.yaml", study);
  const testing::RunResult r = testing::runGearopt({"map", "study.yaml", "--out", "out", "--json", "out.json"}, dir.path());
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(expected"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_FALSE(fs::exists(dir / "out.json"));
}

// Outputs whose definition is spur-only (one pair's tables) are refused on sliced models, each
// naming its key and line; K_Hβ on a bevel pair (no face of slices); a sliced static map's
// max_static_load (given by the dynamic solution).
TEST(MapSliced, SpurOnlyOutputsAreRefusedWithFileLine) {
  const std::string bevel = "name: b\nmodel: " + testing::casePath("BEVEL-32-32.yaml").string() +
                            "\nmap:\n  x: {keys: [bevel.outer_normal_backlash], values: [0.0001746]}\n";
  const std::string helical = "name: h\nmodel: " + testing::casePath("HELICAL-1.yaml").string() +
                              "\nmap:\n  x: {keys: [mesh.misalignment], values: [0, 10]}\n";
  expectRefused(bevel + "  y: {torque: {values: [317]}}\n  outputs: [dte_rms,\n    max_pinion_fillet_stress]\n",
                "study.yaml:7: map.outputs[1] = max_pinion_fillet_stress: defined on one spur pair's tables");
  expectRefused(bevel + "  y: {torque: {values: [317]}}\n  outputs: [dynamic_factor, face_load_factor]\n",
                "study.yaml:6: map.outputs[1] = face_load_factor: K_Hβ is the load distribution over a face of slices");
  expectRefused(helical + "  y: {torque: {values: [200]}}\n  outputs: [ste_ptp, loaded_contact_ratio]\n",
                "study.yaml:6: map.outputs[1] = loaded_contact_ratio: defined on one spur pair's tables");
  expectRefused(helical + "  y: {torque: {values: [200]}}\n  outputs: [max_static_load]\n",
                "study.yaml:6: map.outputs[0] = max_static_load: the largest static load on one slice's tooth pair");
  expectRefused(helical + "  y: {speed: {values: [3000]}}\n  outputs: [dte_rms]\n  x_label: contact_ratio\n",
                "study.yaml:7: map.x_label = contact_ratio: not derived for a face of slices");
}

}  // namespace
}  // namespace gearopt
