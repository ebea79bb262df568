// --set KEY=VALUE on loaded models, in the model's units.
#include <gtest/gtest.h>

#include <numbers>

#include "models/errors.hpp"
#include "src/io/model_loader.hpp"
#include "tests/src/test_support.hpp"

namespace gearopt {
namespace {

using testing::casePath;

GearSystem withSets(const std::string& file, std::vector<std::string> sets) {
  io::LoadOptions options;
  options.overrides = std::move(sets);
  return io::loadModel(casePath(file), options).system;
}

std::vector<std::string> problemsWith(const std::string& file, std::vector<std::string> sets) {
  try {
    withSets(file, std::move(sets));
  } catch (const InputError& error) {
    return error.messages();
  }
  ADD_FAILURE() << "the model was accepted";
  return {};
}

TEST(Overrides, ValuesAreInTheModelsUnits) {
  const GearSystem s = withSets("TEST-1.IN", {"pinion.teeth=30", "operating.torque=500", "mesh.face_width=0.5"});
  EXPECT_EQ(s.pinion.teeth, 30);
  EXPECT_EQ(s.gear.teeth, 28);
  EXPECT_NEAR(s.torque, 500 * 0.112984829027617, 1e-12);
  EXPECT_DOUBLE_EQ(s.faceWidth, 0.5 * 0.0254);
}

TEST(Overrides, AlternativeStartReplacesTheOther) {
  const GearSystem s = withSets("TEST-1.yaml", {"modification.pinion.start_percent=50"});
  EXPECT_EQ(s.modification[0].start.kind, ReliefStart::Kind::Percent);
  EXPECT_DOUBLE_EQ(s.modification[0].start.value, 50.0);
  EXPECT_EQ(s.modification[1].start.kind, ReliefStart::Kind::RollAngle);
}

TEST(Overrides, TypeAndPointsAsYamlList) {
  const GearSystem s =
      withSets("TEST-1.IN", {"modification.gear.type=digitised", "modification.gear.points=[[10, 0.001], [30, 0]]"});
  ASSERT_EQ(s.modification[1].points.size(), 2u);
  EXPECT_DOUBLE_EQ(s.modification[1].points[0].rollAngle, 10.0 * std::numbers::pi / 180.0);
  EXPECT_DOUBLE_EQ(s.modification[1].points[0].deviation, 0.001 * 0.0254);
  EXPECT_EQ(s.modification[0].type, ModificationType::Linear);
}

// The legacy IDC = 0 would ignore an extension; setting one extends the centre distance.
TEST(Overrides, CentreDistanceExtensionOnALegacyModel) {
  const GearSystem s = withSets("TEST-1.IN", {"mesh.center_distance_extension=0.01"});
  EXPECT_TRUE(s.extendedCenterDistance);
  EXPECT_DOUBLE_EQ(s.centerDistanceExtension, 0.01 * 0.0254);
}

TEST(Overrides, UnknownKeyNamesTheOption) {
  const auto problems = problemsWith("TEST-1.yaml", {"pinion.teth=30"});
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].rfind("--set pinion.teth=30: pinion.teth = 30: unknown key (expected one of pinion.teeth, "
                              "pinion.outside_diameter,",
                              0),
            0u)
      << problems[0];
}

TEST(Overrides, BadValueNamesTheOption) {
  const auto problems = problemsWith("TEST-1.IN", {"pinion.teeth=x"});
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0], "--set pinion.teeth=x: pinion.teeth = x: not a number (expected an integer ≥ 5)");
}

TEST(Overrides, MalformedAndUnsettable) {
  const auto problems = problemsWith("TEST-1.yaml", {"pinion.teeth", "units=si"});
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0].rfind("--set pinion.teeth: pinion.teeth = (missing): no '=' in the option", 0), 0u);
  EXPECT_EQ(problems[1].rfind("--set units=si: units = si: the unit system cannot be changed with --set", 0), 0u);
}

// A file problem the option repairs is still reported: the file is what is wrong.
TEST(Overrides, FileProblemsAndOptionProblemsTogether) {
  testing::ScratchDir dir;
  const std::string text =
      testing::replaceLine(testing::readFile(casePath("TEST-1.IN")), "0.25      0.00700", "-1  0.007");
  testing::writeFile(dir / "x.IN", text);
  io::LoadOptions options;
  options.overrides = {"gear.poisson=0.7"};
  try {
    io::loadModel(dir / "x.IN", options);
    FAIL();
  } catch (const InputError& error) {
    ASSERT_EQ(error.messages().size(), 2u);
    EXPECT_NE(error.messages()[0].find("x.IN:12: mesh.face_width (FW) = -1: out of range"), std::string::npos);
    EXPECT_EQ(error.messages()[1],
              "--set gear.poisson=0.7: gear.poisson = 0.7: out of range (expected a number 0 ≤ x < 0.5)");
  }
}

}  // namespace
}  // namespace gearopt
