// `gearopt static` on sliced models (issues 22 and 23, docs/helical.md, docs/bevel.md): the face
// adds nothing to the physics (the command's figures are models/helical_static's and
// models/bevel_mesh's), β = 0 on slices is the spur, the line loads carry the transmitted load,
// the bevel's load shares sum to one, the line-load contour is drawn, bad input is exit 2 with
// FILE:LINE and nothing written. Every child has a hard time limit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "models/bevel_mesh.hpp"
#include "models/helical_static.hpp"
#include "src/analysis/static.hpp"
#include "src/io/model_loader.hpp"
#include "src/io/numbers.hpp"
#include "tests/figures.hpp"
#include "tests/src/child_process.hpp"
#include "tests/src/test_support.hpp"

namespace gearopt {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using testing::casePath;
using testing::ChildOptions;
using testing::readFile;
using testing::runChild;
using testing::ScratchDir;

// A static run of a sliced model takes well under a second; the limit is for a loaded machine
// under the sanitizers.
ChildOptions limited() {
  ChildOptions o;
  o.limit = std::chrono::milliseconds(60000);
  return o;
}

double relative(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

// Runs `static MODEL` writing the JSON to out.json in `dir`; the parsed document.
json runStatic(const ScratchDir& dir, const std::vector<std::string>& extra) {
  std::vector<std::string> args = {"static"};
  args.insert(args.end(), extra.begin(), extra.end());
  args.insert(args.end(), {"--json", "out.json", "--out", "out", "--quiet"});
  const testing::ChildResult r = runChild(args, dir.path(), limited());
  EXPECT_EQ(r.exitCode, 0) << r.err;
  if (r.exitCode != 0) return json();
  return json::parse(readFile(dir / "out.json"));
}

HelicalStaticResult modelSolution(const GearSystem& s) {
  const HelicalFace face = buildHelicalFace(s, faceSliceCount(s));
  return solveHelicalStatic(face, helicalFaceDesign(s, face, resolveModelProfile(face, s.torque)), s.torque);
}

TEST(SlicedStaticCli, HelicalOneIsTheModelsSolution) {
  ScratchDir dir;
  const json j = runStatic(dir, {casePath("HELICAL-1.yaml").string(), "--plots", "none"});
  ASSERT_FALSE(j.is_null());
  const GearSystem s = io::loadModel(casePath("HELICAL-1.yaml")).system;
  const HelicalStaticResult r = modelSolution(s);
  // The face computes nothing: the same solve, and the JSON writes doubles in round-trip form;
  // 1e-12 leaves room for nothing but a changed computation.
  EXPECT_LE(relative(j.at("face_load_factor").get<double>(), r.faceLoadFactor), 1e-12);
  EXPECT_LE(relative(j.at("ste_ptp_m").get<double>(), r.sliced.stePtp), 1e-12);
  EXPECT_LE(relative(j.at("mean_mesh_stiffness_N_per_m").get<double>(), r.sliced.meanMeshStiffness), 1e-12);
  EXPECT_LE(relative(j.at("peak_line_load_N_per_m").get<double>(), r.peakLineLoad), 1e-12);
  EXPECT_EQ(j.at("slices").get<int>(), kDefaultFaceSlices);
  testing::recordFigure("cli_KHb", j.at("face_load_factor").get<double>());
  testing::recordFigure("cli_ptp_um", j.at("ste_ptp_m").get<double>() * 1e6);
  testing::recordFigure("cli_stiffness_N_per_um", j.at("mean_mesh_stiffness_N_per_m").get<double>() * 1e-6);
  EXPECT_EQ(j.at("face").get<std::string>(), "sliced");
  // ISO 21771 geometry as models/helical computes it.
  const HelicalGeometry h = buildHelicalGeometry(s).helix;
  EXPECT_LE(relative(j.at("helix").at("overlap_ratio").get<double>(), h.overlapRatio), 1e-12);
  EXPECT_LE(relative(j.at("helix").at("total_contact_ratio").get<double>(), h.totalContactRatio), 1e-12);
  // The CSV tables: one STE row per position, one line-load row per position × slice.
  const auto lines = [](const std::string& text) { return std::count(text.begin(), text.end(), '\n'); };
  const auto M = j.at("mesh_positions").get<long>();
  EXPECT_EQ(lines(readFile(dir / "out" / "ste.csv")), M + 1);
  EXPECT_EQ(lines(readFile(dir / "out" / "line_load.csv")), M * kDefaultFaceSlices + 1);
}

TEST(SlicedStaticCli, LineLoadsCarryTheTransmittedLoadAtEveryPosition) {
  ScratchDir dir;
  // Misaligned and crowned: a far from uniform face, K_Hβ well above 1. Without contact extension
  // every contact is on the line of action, each load's arm r_b1, so the loads themselves sum to
  // T/r_b1 (with it, contact beyond the tip has a shorter arm and the balance is of moments: the
  // loads then sum up to 4.7e-4 above T/r_b1 for this model, measured).
  const json j = runStatic(dir, {casePath("HELICAL-1.yaml").string(), "--plots", "none", "--set",
                                 "mesh.misalignment=15", "--set", "lead_modification.pinion.crowning=8", "--set",
                                 "solution.contact_extension=false"});
  ASSERT_FALSE(j.is_null());
  EXPECT_GT(j.at("face_load_factor").get<double>(), 1.3);
  double worst = 0.0;
  const double normalLoad = j.at("torque_Nm").get<double>() / j.at("reference_radius_m").get<double>();
  const auto widths = j.at("slice_width_m").get<std::vector<double>>();
  const auto loads = j.at("line_load_N_per_m").get<std::vector<std::vector<double>>>();
  ASSERT_EQ(loads.size(), j.at("mesh_positions").get<std::size_t>());
  for (std::size_t k = 0; k < loads.size(); ++k) {
    ASSERT_EQ(loads[k].size(), widths.size());
    double total = 0.0;
    for (std::size_t n = 0; n < widths.size(); ++n) total += loads[k][n] * widths[n];
    // The slices' loads balance T/r_b1 in the solve (no friction, no contact extension: every arm
    // is the base radius); 48-term sums of round-trip doubles: ~1e-15, 1e-11 is far below any physics.
    EXPECT_LE(relative(total, normalLoad), 1e-11) << "position " << k;
    worst = std::max(worst, relative(total, normalLoad));
  }
  testing::recordFigure("worst_relative_imbalance", worst);
  testing::recordFigure("misaligned_crowned_KHb", j.at("face_load_factor").get<double>());
}

TEST(SlicedStaticCli, SpurFaceOnSlicesIsTheSpurStaticOutput) {
  // β = 0 through the command's computation: the spur model solved as N slices of b/N
  // (runHelicalStatic) against the spur solution of runStatic, modified (TEST-1's relief) and not.
  for (const std::string file : {"TEST-1.yaml", "SI-27-35.yaml"}) {
    for (const int N : {3, 8}) {
      SCOPED_TRACE(file + ", N = " + std::to_string(N));
      io::LoadedModel model = io::loadModel(casePath(file));
      model.system.face.slices = N;
      const analysis::StaticRequest request;
      const analysis::StaticRun spur = analysis::runStatic(model, request);
      ASSERT_FALSE(spur.helical.has_value());
      const analysis::StaticRun sliced = analysis::runHelicalStatic(model, request);
      ASSERT_TRUE(sliced.helical.has_value());
      const json a = analysis::staticOutputs(model, casePath(file), spur, request, {}, {}).document;
      const json b = analysis::slicedStaticJson(file, model.system, sliced);
      // N slices of one spur pair: the slice core's identity to rounding of N-term sums
      // (tests/models/helical_static_test.cpp), amplified in the PTP (a difference of two STEs).
      constexpr double tolerance = 1e-12;
      EXPECT_LE(relative(b.at("ste_ptp_m").get<double>(), a.at("ste_ptp_m").get<double>()), tolerance);
      EXPECT_LE(relative(b.at("mean_mesh_stiffness_N_per_m").get<double>(),
                         a.at("mean_mesh_stiffness_N_per_m").get<double>()),
                tolerance);
      const auto steA = a.at("ste_m").get<std::vector<double>>(), steB = b.at("ste_m").get<std::vector<double>>();
      ASSERT_EQ(steA.size(), steB.size());
      for (std::size_t k = 0; k < steA.size(); ++k) EXPECT_LE(relative(steB[k], steA[k]), tolerance) << k;
      const auto rollA = a.at("roll_angle_deg").get<std::vector<double>>();
      const auto rollB = b.at("roll_angle_deg").get<std::vector<double>>();
      for (std::size_t k = 0; k < rollA.size(); ++k) EXPECT_NEAR(rollB[k], rollA[k], 1e-12 * std::abs(rollA[k]) + 1e-15);
      // A uniform face: K_Hβ = 1 to rounding.
      EXPECT_NEAR(b.at("face_load_factor").get<double>(), 1.0, 1e-13);
    }
  }
}

TEST(SlicedStaticCli, BevelSliceSharesSumToOneAndAreTheModels) {
  ScratchDir dir;
  const json j = runStatic(dir, {casePath("BEVEL-32-32.yaml").string(), "--plots", "static_transmission_error"});
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j.at("face").get<std::string>(), "bevel");
  const GearSystem s = io::loadModel(casePath("BEVEL-32-32.yaml")).system;
  SliceTableCache cache;
  const BevelMesh mesh = buildBevelMesh(s, cache);
  const BevelStaticResult r = solveBevelStatic(mesh, bevelModifications(s, mesh), s.torque);
  const json& slices = j.at("slices");
  ASSERT_EQ(slices.size(), 3u);
  double sum = 0.0;
  for (std::size_t n = 0; n < 3; ++n) {
    const double share = slices[n].at("load_share").get<double>();
    sum += share;
    // Round-trip doubles of the same solve.
    EXPECT_LE(relative(share, r.sliced.slices[n].meanLoadShare), 1e-12) << n;
    EXPECT_LE(relative(slices[n].at("mean_mesh_stiffness_N_per_m").get<double>(), r.sliced.slices[n].meanMeshStiffness),
              1e-12);
  }
  testing::recordFigure("share_heel", slices[0].at("load_share").get<double>());
  testing::recordFigure("share_middle", slices[1].at("load_share").get<double>());
  testing::recordFigure("share_toe", slices[2].at("load_share").get<double>());
  testing::recordFigure("share_sum_minus_one", sum - 1.0);
  // The shares are fractions of one torque balance: one to the rounding of 3-term sums.
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_LE(relative(j.at("ste_ptp_m").get<double>(), r.sliced.stePtp), 1e-12);
  EXPECT_LE(relative(j.at("mean_mesh_stiffness_N_per_m").get<double>(), r.sliced.meanMeshStiffness), 1e-12);
  // The STE chart with the total and the three slices.
  const std::string svg = readFile(dir / "out" / "static_transmission_error.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_GT(fs::file_size(dir / "out" / "static_transmission_error.png"), 1000u);
  EXPECT_TRUE(fs::exists(dir / "out" / "slices.csv"));
}

TEST(SlicedStaticCli, LineLoadContourIsWritten) {
  ScratchDir dir;
  const json j = runStatic(dir, {casePath("HELICAL-1.yaml").string(), "--plots", "static_tooth_load", "--set",
                                 "mesh.slices=12"});
  ASSERT_FALSE(j.is_null());
  const std::string png = readFile(dir / "out" / "line_load_contour.png");
  ASSERT_GT(png.size(), 8000u);  // a 1000 × 600 shaded map with a colour bar, not an empty page
  EXPECT_EQ(png.substr(1, 3), "PNG");
  const std::string svg = readFile(dir / "out" / "line_load_contour.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_GT(svg.size(), 20000u);  // the shades' paths
}

// Runs static on `text` as bad.yaml: exit 2, `message` (FILE:LINE, key, value), nothing written.
void expectRefused(const std::string& text, const std::string& message) {
  ScratchDir dir;
  testing::writeFile(dir / "bad.yaml", text);
  const testing::ChildResult r = runChild({"static", "bad.yaml", "--out", "out", "--quiet"}, dir.path(), limited());
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// HELICAL-1 with the first line starting with `prefix` replaced.
std::string helicalWith(const std::string& prefix, const std::string& replacement) {
  return testing::replaceLine(readFile(casePath("HELICAL-1.yaml")), prefix, replacement);
}

TEST(SlicedStaticCli, BadSlicedInputIsExitTwoWithFileAndLine) {
  expectRefused(helicalWith("  helix_angle_deg:", "  helix_angle_deg: 95"), "bad.yaml:16: helical.helix_angle_deg = 95");
  expectRefused(helicalWith("  face_width:", "  face_width: 30\n  slices: 0"), "bad.yaml:32: mesh.slices = 0");
  // A crowning that takes more than the whole tooth (normal tooth thickness 4.71 mm), at its line.
  const std::string helical = readFile(casePath("HELICAL-1.yaml"));
  const auto lines = std::count(helical.begin(), helical.end(), '\n');
  expectRefused(helical + "lead_modification:\n  pinion:\n    crowning: 5000\n",
                "bad.yaml:" + std::to_string(lines + 3) + ": lead_modification.pinion.crowning = 5000");
  // --samples is a spur study: refused before any output, not ignored.
  ScratchDir dir;
  const testing::ChildResult r =
      runChild({"static", casePath("HELICAL-1.yaml").string(), "--samples", "5", "--out", "out", "--quiet"}, dir.path(),
               limited());
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("--samples 5: the spread over a fitted covariance is for spur models"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// The load check on a sliced model speaks of the torque the user gave, not of a slice's share
// (HELICAL-1's 48 slices each carry T/48; a bevel slice its share of T/cos δ₁): the limit the
// message offers is on the whole torque, so a torque a little under it passes and one a little
// over it is refused. The message itself is the static check's; --torque and the model's own
// torque give the same.
TEST(SlicedStaticCli, ImplausibleTorqueIsNamedAndLimitedOnTheWholeFace) {
  ScratchDir dir;
  auto refusal = [&](const std::string& model, const std::vector<std::string>& how) {
    std::vector<std::string> args = {"static", casePath(model).string()};
    args.insert(args.end(), how.begin(), how.end());
    args.insert(args.end(), {"--out", "out", "--quiet"});
    return runChild(args, dir.path(), limited());
  };
  // The limit the message offers, N·m: "a torque below about X N·m".
  auto offered = [](const std::string& err) {
    const std::string head = "a torque below about ";
    const auto at = err.find(head);
    if (at == std::string::npos) return 0.0;
    return std::stod(err.substr(at + head.size()));
  };
  for (const std::string model : {"HELICAL-1.yaml", "BEVEL-32-32.yaml"}) {
    SCOPED_TRACE(model);
    const testing::ChildResult far = refusal(model, {"--torque", "1e6"});
    ASSERT_EQ(far.exitCode, 2) << far.err;
    EXPECT_NE(far.err.find("under the torque 1e6 N·m"), std::string::npos) << far.err;
    // From 1e6 the offered limit is extrapolated linearly (the Weber term grows only
    // logarithmically); asked again just above it, the offer is the limit to about 1 %.
    const double first = offered(far.err);
    ASSERT_GT(first, 0.0) << far.err;
    const testing::ChildResult near = refusal(model, {"--torque", io::formatNumber(1.2 * first)});
    const double limit = near.exitCode == 2 ? offered(near.err) : first;
    ASSERT_GT(limit, 0.0) << near.err;
    testing::recordFigure(model == "HELICAL-1.yaml" ? "helical_limit_torque_Nm" : "bevel_limit_torque_Nm", limit);
    // 5 % either side: the offer is linear in the load, the deflection not quite (Weber's log).
    EXPECT_EQ(refusal(model, {"--torque", io::formatNumber(0.95 * limit)}).exitCode, 0);
    fs::remove_all(dir / "out");
    const testing::ChildResult over = refusal(model, {"--set", "operating.torque=" + io::formatNumber(1.05 * limit)});
    EXPECT_EQ(over.exitCode, 2) << over.err;
    EXPECT_NE(over.err.find("operating.torque"), std::string::npos) << over.err;
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
}

}  // namespace
}  // namespace gearopt
