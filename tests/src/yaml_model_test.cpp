// YAML models: the legacy → YAML → model round trip for the three test cases, si models, defaults,
// and the messages for bad YAML.
#include <gtest/gtest.h>

#include <numbers>

#include "models/errors.hpp"
#include "src/io/model_loader.hpp"
#include "src/io/system_builder.hpp"
#include "src/io/yaml_reader.hpp"
#include "src/io/yaml_writer.hpp"
#include "tests/src/system_compare.hpp"
#include "tests/src/model_problems.hpp"
#include "tests/src/test_support.hpp"

namespace gearopt {
namespace {

using testing::casePath;

using testing::problemsOf;

// A complete english model with every required key (values of Test Case I).
const char* const kMinimal = R"(units: english
cutter: {diametral_pitch: 8, pressure_angle_deg: 20}
pinion: {teeth: 28, youngs_modulus: 30e6, inertia: 0.00594}
gear: {teeth: 28, youngs_modulus: 30e6, inertia: 0.00594}
mesh: {face_width: 0.25}
operating: {torque: 700, rpm_start: 6000}
drive: {motor_inertia: 0.1, load_inertia: 0.124, input_shaft_stiffness: 150000, output_shaft_stiffness: 150000}
)";

class RoundTrip : public ::testing::TestWithParam<const char*> {};

// convert(TEST-n.IN) read back gives the very same GearSystem, bit for bit.
TEST_P(RoundTrip, ConvertedYamlLoadsToTheSameSystem) {
  const std::string legacy = std::string(GetParam()) + ".IN";
  const io::LoadedModel original = io::loadModel(casePath(legacy));
  const std::string yaml = io::writeYamlModel(original.tree, "round trip");
  const GearSystem reread = io::buildGearSystem(io::parseYamlModel(yaml, "converted.yaml"));
  testing::expectSameSystem(reread, original.system);
}

// The checked-in YAML versions of the cases are that conversion.
TEST_P(RoundTrip, CheckedInYamlMatchesTheLegacyFile) {
  const std::string name(GetParam());
  testing::expectSameSystem(io::loadModel(casePath(name + ".yaml")).system,
                            io::loadModel(casePath(name + ".IN")).system);
}

INSTANTIATE_TEST_SUITE_P(TestCases, RoundTrip, ::testing::Values("TEST-1", "TEST-2", "TEST-3"));

TEST(YamlModel, DefaultsOfOptionalKeys) {
  const GearSystem s = io::buildGearSystem(io::parseYamlModel(kMinimal, "m.yaml"));
  EXPECT_EQ(s.name, "");
  EXPECT_EQ(s.hobOffset, 0.0);
  EXPECT_EQ(s.pinion.outsideDiameter, 0.0);  // computed by the geometry
  EXPECT_EQ(s.pinion.cutterAddendum, 1.0);
  EXPECT_EQ(s.pinion.cutterEdgeRadius, 0.4);
  EXPECT_EQ(s.pinion.clearance, 0.25);
  EXPECT_EQ(s.pinion.poisson, 0.3);
  EXPECT_EQ(s.backlash, 0.0);
  EXPECT_FALSE(s.extendedCenterDistance);
  EXPECT_EQ(s.rpmEnd, 6000.0);  // = rpm_start
  EXPECT_EQ(s.lubrication, Lubrication::Buckingham);
  EXPECT_TRUE(s.damping);
  EXPECT_EQ(s.meshDampingRatio, 0.1);
  EXPECT_EQ(s.shaftDampingRatio, 0.02);
  EXPECT_EQ(s.lubricantViscosity, 0.01);  // 10 cP
  EXPECT_FALSE(s.dynamic);
  EXPECT_TRUE(s.contactExtension);
  EXPECT_EQ(s.meshPositions, 121);
  EXPECT_EQ(s.elasticity, Elasticity::Auto);
  EXPECT_EQ(s.foundation, Foundation::Cornell);
  EXPECT_EQ(s.stepsPerMode, 30.0);
  EXPECT_EQ(s.maxPeriods, 20000);
  EXPECT_EQ(s.undampedPeriods, 100);
  EXPECT_EQ(s.modification[0].type, ModificationType::None);
  EXPECT_EQ(s.plots, (std::array<int, 13>{}));
}

// The same gears written in si units (m, Pa, N·m, kg·m², N·m/rad; module in mm) give the same
// model as the english Test Case I, to rounding of the converted inputs.
TEST(YamlModel, SiUnits) {
  const std::string si = R"(name: "Test Case 1, Intermediate relief"
units: si
cutter: {hob_offset: 0, module: 3.175, pressure_angle_deg: 20, teeth: 40}
pinion: {teeth: 28, outside_diameter: 0.0949452, youngs_modulus: 2.0684271879504e11, inertia: 6.71129884424e-4}
gear: {teeth: 28, outside_diameter: 0.0949452, youngs_modulus: 2.0684271879504e11, inertia: 6.71129884424e-4}
mesh: {face_width: 0.00635, backlash: 0.0001778, center_distance_code: 0, center_distance_extension: 0}
operating: {torque: 79.0893803193319, rpm_start: 6000, rpm_end: 6000, rpm_step: 2000, damping: 1}
drive: {motor_inertia: 0.0112984829027617, load_inertia: 0.0140101188, input_shaft_stiffness: 16947.7243541,
        output_shaft_stiffness: 16947.7243541}
solution: {dynamic: true}
modification:
  pinion: {type: linear, start_roll_deg: 24.5, amount: 0.0000254}
  gear: {type: linear, start_roll_deg: 24.5, amount: 0.0000254}
plots: {static_transmission_error: 1, dynamic_and_static_load: 1, device: 3}
)";
  GearSystem english = io::loadModel(casePath("TEST-1.IN")).system;
  GearSystem metric = io::buildGearSystem(io::parseYamlModel(si, "si.yaml"));
  EXPECT_EQ(metric.units, UnitSystem::SI);
  metric.units = english.units;  // the source's unit system is all that may differ
  testing::expectNearSystem(metric, english, 1e-9);
}

// solution.foundation and the bores go through the writer and back unchanged.
TEST(YamlModel, FoundationRoundTrip) {
  std::string text = kMinimal;
  text.replace(text.find("inertia: 0.00594}"), 17, "inertia: 0.00594, bore_diameter: 1.2}");
  text += "solution: {foundation: sainsot}\n";
  const io::ModelTree tree = io::parseYamlModel(text, "f.yaml");
  const GearSystem original = io::buildGearSystem(tree);
  EXPECT_EQ(original.foundation, Foundation::Sainsot);
  EXPECT_DOUBLE_EQ(original.pinion.boreRadius, 0.6 * 0.0254);
  EXPECT_EQ(original.gear.boreRadius, 0.0);
  const GearSystem reread = io::buildGearSystem(io::parseYamlModel(io::writeYamlModel(tree, "round trip"), "w.yaml"));
  testing::expectSameSystem(reread, original);
}

TEST(YamlModel, UnknownKeyNamesTheKnownOnes) {
  const auto problems = problemsOf(std::string(kMinimal) + "solution: {mesh_position: 200}\n");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].rfind("bad.yaml:8: solution.mesh_position = 200: unknown key (expected one of dynamic, "
                              "contact_extension, mesh_positions, elasticity, foundation, steps_per_mode, max_periods, "
                              "undamped_periods, allow_implausible)",
                              0),
            0u)
      << problems[0];
}

TEST(YamlModel, LinesOfValuesInBlockStyle) {
  const std::string yaml = std::string(kMinimal) + "modification:\n  gear:\n    type: linear\n    amount: -0.001\n";
  const auto problems = problemsOf(yaml);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0], "bad.yaml:11: modification.gear.amount = -0.001: out of range (expected a number ≥ 0 in)");
}

TEST(YamlModel, MissingRequiredKeysAreAllReported) {
  const auto problems = problemsOf("cutter: {module: 3}\npinion: {teeth: 28}\n");
  // units; cutter: module in an english-default model, no diametral_pitch, no pressure angle; ...
  ASSERT_GE(problems.size(), 10u);
  EXPECT_EQ(problems[0], "bad.yaml: units = (missing): required (expected english, si or metric)");
  EXPECT_NE(std::find(problems.begin(), problems.end(),
                      "bad.yaml:2: pinion.youngs_modulus = (missing): required (expected a number > 0 psi)"),
            problems.end());
}

TEST(YamlModel, WrongPitchKeyForTheUnitSystem) {
  std::string yaml(kMinimal);
  yaml.replace(yaml.find("diametral_pitch: 8"), 18, "module: 3.175");
  const auto problems = problemsOf(yaml);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0], "bad.yaml:2: cutter.module = 3.175: a module belongs in an si model (expected "
                         "cutter.diametral_pitch in 1/in)");
  EXPECT_EQ(problems[1], "bad.yaml:2: cutter.diametral_pitch = (missing): required (expected a number > 0 1/in)");
}

TEST(YamlModel, DuplicateKey) {
  const auto problems = problemsOf(std::string(kMinimal) + "name: a\nname: b\n");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0], "bad.yaml:9: name = b: given twice (expected each key once; the first is at line 8)");
}

TEST(YamlModel, BothReliefStartsGiven) {
  const auto problems = problemsOf(std::string(kMinimal) +
                                   "modification: {pinion: {type: linear, start_percent: 88, start_roll_deg: 24}}\n");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("modification.pinion.start_roll_deg = 24: given together with start_percent"),
            std::string::npos);
}

TEST(YamlModel, InlinePointsAreCheckedWithTheirLines) {
  const std::string yaml = std::string(kMinimal) +
                           "modification:\n  pinion:\n    type: digitised\n    points:\n      - [5, 0.0004]\n"
                           "      - [4, 0.0003]\n";
  const auto problems = problemsOf(yaml);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0], "bad.yaml:13: modification.pinion.points[1] = [4, 0.0003]: roll angle not above the "
                         "previous point's 5 deg (expected strictly increasing roll angles)");
}

TEST(YamlModel, DigitisedWithoutPoints) {
  const auto problems = problemsOf(std::string(kMinimal) + "modification: {gear: {type: digitised}}\n");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].rfind("bad.yaml:8: modification.gear.points = (missing): required for a digitised", 0), 0u)
      << problems[0];
}

TEST(YamlModel, SyntaxErrorHasItsLine) {
  const auto problems = problemsOf("units: english\npinion: {teeth: 28\n");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].rfind("bad.yaml:", 0), 0u);
  EXPECT_NE(problems[0].find("YAML syntax error"), std::string::npos);
}

TEST(YamlModel, SectionThatIsNotAMap) {
  const auto problems = problemsOf(std::string(kMinimal) + "plots: 3\n");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].rfind("bad.yaml:8: plots = 3: a section must be a map of keys", 0), 0u) << problems[0];
}

}  // namespace
}  // namespace gearopt
