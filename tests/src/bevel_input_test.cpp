// The bevel block and explicit slices (issue 22): the published 32:32 pair read into SI and its
// Tredgold slices' circles through the reader and the spur geometry, convert and the model
// document writing them back, bad values refused with FILE:LINE and the key.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "models/bevel_mesh.hpp"
#include "models/geometry.hpp"
#include "models/errors.hpp"
#include "src/io/model_document.hpp"
#include "src/io/model_loader.hpp"
#include "src/io/numbers.hpp"
#include "src/io/system_builder.hpp"
#include "src/io/unit_conversion.hpp"
#include "src/io/yaml_reader.hpp"
#include "src/io/yaml_writer.hpp"
#include "src/report/bevel_report.hpp"
#include "tests/src/model_problems.hpp"
#include "tests/src/test_support.hpp"

namespace gearopt {
namespace {

using testing::casePath;
constexpr double kDeg = std::numbers::pi / 180.0;

using testing::problemsOf;

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

// The published pair in short (metric: mm), the bevel block on line 2.
const std::string kBevel = R"(units: metric
bevel: {pinion_teeth: 32, gear_teeth: 32, outer_module: 6, face_width: 30, pressure_angle_deg: 20, outer_normal_backlash: 0.1746}
pinion: {youngs_modulus: 206000, inertia: 1.434e-2}
gear: {youngs_modulus: 206000, inertia: 1.434e-2}
operating: {torque: 317, rpm_start: 1000}
drive: {model: gear-pair}
)";

TEST(BevelInput, PublishedPairReadsIntoSi) {
  const GearSystem s = io::loadModel(casePath("BEVEL-32-32.yaml")).system;
  ASSERT_TRUE(s.bevel.active());
  EXPECT_EQ(s.bevel.pinionTeeth, 32);
  EXPECT_EQ(s.bevel.gearTeeth, 32);
  EXPECT_NEAR(s.bevel.shaftAngle, 90 * kDeg, 1e-15);
  EXPECT_NEAR(s.bevel.outerModule, 6e-3, 1e-18);  // mm → m
  EXPECT_NEAR(s.bevel.faceWidth, 30e-3, 1e-18);
  EXPECT_NEAR(s.bevel.pressureAngle, 20 * kDeg, 1e-15);
  EXPECT_EQ(s.bevel.slices, 3);
  EXPECT_NEAR(s.bevel.outerNormalBacklash, 0.1746e-3, 1e-18);
  EXPECT_EQ(s.torque, 317.0);  // the bevel pinion's torque, not the virtual one
  // The spur fields: the equivalent pair at the mean cone distance over the whole face.
  EXPECT_EQ(s.pinion.teeth, 45);  // 32/cos 45° = 45.25, rounded
  EXPECT_EQ(s.faceWidth, s.bevel.faceWidth);
}

// The issue's test: the three slices' tip and root diameters through the reader and the spur
// geometry of each slice's equivalent pair equal the published 273.08 / 252.2 / 231.3 and
// 247.08 / 228.2 / 209.3 mm within 0.1 mm (the published values carry one or two decimals of a mm).
TEST(BevelInput, PublishedSliceDiametersThroughTheReader) {
  const GearSystem s = io::loadModel(casePath("BEVEL-32-32.yaml")).system;
  SliceTableCache cache;
  const BevelMesh m = buildBevelMesh(s, cache);
  ASSERT_EQ(m.mesh.slices.size(), 3u);
  const double tip[3] = {273.08e-3, 252.2e-3, 231.3e-3};
  const double root[3] = {247.08e-3, 228.2e-3, 209.3e-3};
  for (std::size_t j = 0; j < 3; ++j) {
    const MeshGeometry& g = m.mesh.slices[j]->geometry;
    for (const ToothGeometry* t : {&g.pinion, &g.gear}) {
      EXPECT_NEAR(2.0 * t->outsideRadius, tip[j], 0.1e-3) << "slice " << j;
      EXPECT_NEAR(2.0 * t->rootRadius, root[j], 0.1e-3) << "slice " << j;
    }
    EXPECT_NEAR(g.faceWidth, 10e-3, 1e-15);
    EXPECT_EQ(g.pinion.teeth, 45);
  }
  EXPECT_NEAR(m.torqueFactor, std::sqrt(2.0), 1e-12);  // 1/cos 45°
}

TEST(BevelInput, ExplicitSlicesReproduceAPublishedSplit) {
  // The published split given slice by slice: modules at the slices' mid cone distances.
  const GearSystem n = io::buildGearSystem(io::parseYamlModel(kBevel, "n.yaml"));
  const BevelGeometry equal = tredgoldSlices(n.bevel);
  std::string text = kBevel + "slices:\n  module: [";
  for (std::size_t j = 0; j < 3; ++j) text += (j ? ", " : "") + io::formatReal(equal.slices[j].module * 1e3);
  text += "]\n  face_width: [10, 10, 10]\n";
  const GearSystem s = io::buildGearSystem(io::parseYamlModel(text, "split.yaml"));
  ASSERT_EQ(s.bevel.explicitSlices.size(), 3u);
  const BevelGeometry given = tredgoldSlices(s.bevel);
  for (std::size_t j = 0; j < 3; ++j) {
    // The module written with all its digits: the same cone distance to rounding.
    EXPECT_NEAR(given.slices[j].coneDistance, equal.slices[j].coneDistance, 1e-15);
    EXPECT_NEAR(given.slices[j].pinionTipDiameter, equal.slices[j].pinionTipDiameter, 1e-15);
  }
  // An unequal split: two slices, the heel one wider.
  const GearSystem two = io::buildGearSystem(io::parseYamlModel(
      kBevel + "slices: {module: [5.6, 4.98], face_width: [16, 12]}\n", "two.yaml"));
  EXPECT_EQ(two.bevel.slices, 2);
  EXPECT_NEAR(two.bevel.explicitSlices[0].faceWidth, 16e-3, 1e-18);
  EXPECT_NEAR(two.bevel.explicitSlices[1].module, 4.98e-3, 1e-18);
}

TEST(BevelInput, BadValuesNameTheirLineAndKey) {
  auto problems = problemsOf(kBevel + "mesh: {face_width: 30}\n");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].rfind("bad.yaml:7: mesh.face_width = 30: given together with a bevel block", 0), 0u)
      << problems[0];
  problems = problemsOf(R"(units: metric
bevel: {pinion_teeth: 32, gear_teeth: 3, outer_module: 6, face_width: 30}
pinion: {youngs_modulus: 206000, inertia: 1.434e-2}
gear: {youngs_modulus: 206000, inertia: 1.434e-2}
operating: {torque: 317, rpm_start: 1000}
drive: {model: gear-pair}
)");
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0].rfind("bad.yaml:2: bevel.gear_teeth = 3: out of range (expected an integer ≥ 5)", 0), 0u)
      << problems[0];
  EXPECT_NE(problems[1].find("bevel.pressure_angle_deg = (missing): required"), std::string::npos) << problems[1];
  // A face width not below the outer cone distance (135.8 mm), in the model's mm.
  problems = problemsOf(replaced(kBevel, "face_width: 30", "face_width: 140"));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("bad.yaml:2: bevel.face_width = 140: face width 140 mm is not below the outer cone "
                             "distance 135.8 mm"),
            std::string::npos)
      << problems[0];
  // Explicit slices: the lists must pair up, and each slice lie on the face.
  problems = problemsOf(kBevel + "slices: {module: [5.6, 4.98], face_width: [16]}\n");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("bad.yaml:7: slices.face_width = [16]: 1 widths for 2 modules"), std::string::npos)
      << problems[0];
  problems = problemsOf(kBevel + "slices: {module: [5.9, 4.9], face_width: [18, 12]}\n");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("slices.module[0]"), std::string::npos) << problems[0];
  EXPECT_NE(problems[0].find("does not lie on the face"), std::string::npos) << problems[0];
}

TEST(BevelInput, ConvertAndTheModelDocumentWriteTheBevelBack) {
  const io::ModelTree tree = io::parseYamlModel(kBevel + "slices: {module: [5.6, 4.98], face_width: [16, 12]}\n",
                                                "all.yaml");
  const GearSystem original = io::buildGearSystem(tree);
  for (UnitSystem units : {UnitSystem::English, UnitSystem::SI, UnitSystem::Metric}) {
    const std::string yaml = io::writeYamlModel(io::convertUnits(tree, units), "converted");
    const GearSystem s = io::buildGearSystem(io::parseYamlModel(yaml, "converted.yaml"));
    SCOPED_TRACE(yaml);
    ASSERT_TRUE(s.bevel.active());
    EXPECT_EQ(s.bevel.pinionTeeth, 32);
    // 15 significant digits written at each conversion.
    EXPECT_NEAR(s.bevel.faceWidth, original.bevel.faceWidth, 1e-12 * original.bevel.faceWidth);
    EXPECT_NEAR(s.bevel.outerModule, original.bevel.outerModule, 1e-12 * original.bevel.outerModule);
    EXPECT_NEAR(s.bevel.outerNormalBacklash, original.bevel.outerNormalBacklash, 1e-12 * 1e-4);
    ASSERT_EQ(s.bevel.explicitSlices.size(), 2u);
    EXPECT_NEAR(s.bevel.explicitSlices[0].faceWidth, 16e-3, 1e-12 * 16e-3);
    EXPECT_NEAR(s.bevel.explicitSlices[1].module, 4.98e-3, 1e-12 * 4.98e-3);
  }
  // The model document: the inputs bit for bit, and the slices they give for its reader.
  const nlohmann::ordered_json doc = io::modelDocument(original);
  ASSERT_TRUE(doc.contains("bevel"));
  ASSERT_EQ(doc["bevel"]["tredgold_slices"].size(), 2u);
  EXPECT_EQ(doc["bevel"]["tredgold_slices"][0]["face_width_m"].get<double>(), 16e-3);
  const GearSystem back = io::readModelDocument(nlohmann::json::parse(doc.dump()), "doc.json");
  EXPECT_EQ(back.bevel.pinionTeeth, 32);
  EXPECT_EQ(back.bevel.outerModule, original.bevel.outerModule);
  EXPECT_EQ(back.bevel.outerNormalBacklash, original.bevel.outerNormalBacklash);
  ASSERT_EQ(back.bevel.explicitSlices.size(), 2u);
  EXPECT_EQ(back.bevel.explicitSlices[1].module, original.bevel.explicitSlices[1].module);
  EXPECT_EQ(back.module, original.module);  // the mean spur's, written as it is
  EXPECT_EQ(back.pinion.teeth, original.pinion.teeth);
  EXPECT_NEAR(back.bevel.shaftAngle, original.bevel.shaftAngle, 1e-15);  // through degrees
}

TEST(BevelInput, StaticSlicesJsonOfThePublishedPair) {
  const GearSystem s = io::loadModel(casePath("BEVEL-32-32.yaml")).system;
  SliceTableCache cache;
  const BevelMesh m = buildBevelMesh(s, cache);
  const BevelStaticResult r = solveBevelStatic(m, bevelModifications(s, m), s.torque);
  const nlohmann::ordered_json slices = report::bevelSlicesJson(m, r);
  ASSERT_EQ(slices.size(), 3u);
  const double tip[3] = {273.08e-3, 252.2e-3, 231.3e-3};
  double share = 0.0, stiffness = 0.0;
  for (std::size_t j = 0; j < 3; ++j) {
    const auto& x = slices[j];
    EXPECT_NEAR(x["virtual_teeth"].get<double>(), 45.25, 0.01);
    EXPECT_EQ(x["equivalent_teeth"].get<int>(), 45);
    EXPECT_NEAR(x["tip_diameter_m"].get<double>(), tip[j], 0.1e-3);  // published, 0.1 mm
    EXPECT_EQ(x["face_width_m"].get<double>(), m.geometry.slices[j].faceWidth);
    share += x["load_share"].get<double>();
    stiffness += x["mean_mesh_stiffness_N_per_m"].get<double>();
  }
  EXPECT_NEAR(share, 1.0, 1e-12);                                  // the torque, shared out
  EXPECT_NEAR(stiffness, r.sliced.meanMeshStiffness, 1e-12 * stiffness);  // the parts of the whole
}

TEST(BevelInput, SpurPathsRefuseABevelModel) {
  // The single-mesh machinery would compute the mean spur silently: it refuses instead.
  const GearSystem s = io::loadModel(casePath("BEVEL-32-32.yaml")).system;
  try {
    buildMeshTables(s, buildGeometry(s));
    ADD_FAILURE() << "accepted";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.field(), "bevel.pinion_teeth");
  }
}

}  // namespace
}  // namespace gearopt
