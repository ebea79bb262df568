// The DANST-PC 50-line reader: the manual's three test cases in SI after conversion, the format's
// lexical rules, and the messages for bad files.
#include <gtest/gtest.h>

#include <numbers>

#include "models/errors.hpp"
#include "src/io/legacy_reader.hpp"
#include "src/io/model_loader.hpp"
#include "src/io/system_builder.hpp"
#include "tests/src/system_compare.hpp"
#include "tests/src/test_support.hpp"

namespace gearopt {
namespace {

using testing::casePath;
using testing::readFile;
using testing::replaceLine;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kInch = 0.0254;
// N·m per lb·in (= 0.112984829027617), also kg·m² per lb·in·s²: the exact definitions.
constexpr double kLbIn = 4.4482216152605 * kInch;

// All problems of a legacy text, as the user would see them.
std::vector<std::string> problemsOf(const std::string& text) {
  try {
    io::buildGearSystem(io::parseLegacyModel(text, "bad.IN"));
  } catch (const InputError& error) {
    return error.messages();
  }
  ADD_FAILURE() << "the model was accepted";
  return {};
}

std::string test1() { return readFile(casePath("TEST-1.IN")); }

// Test Case I as printed in the manual (Table 2 and the listing); values converted with the exact
// definitions of the inch and the pound-force.
TEST(LegacyReader, TestCase1InSI) {
  const GearSystem s = io::loadModel(casePath("TEST-1.IN")).system;
  EXPECT_EQ(s.name, "Test Case 1, Intermediate relief");
  EXPECT_EQ(s.units, UnitSystem::English);
  EXPECT_DOUBLE_EQ(s.module, 0.003175);
  EXPECT_DOUBLE_EQ(s.pressureAngle, 20.0 * kDeg);
  EXPECT_FALSE(s.hobOffsetUsed);
  EXPECT_EQ(s.hobOffset, 0.0);
  EXPECT_EQ(s.cutterTeeth, 40);
  for (const GearSpec* g : {&s.pinion, &s.gear}) {
    EXPECT_EQ(g->teeth, 28);
    EXPECT_DOUBLE_EQ(g->outsideDiameter, 3.738 * kInch);
    EXPECT_DOUBLE_EQ(g->cutterAddendum, 1.0);
    EXPECT_DOUBLE_EQ(g->cutterEdgeRadius, 0.4);
    EXPECT_DOUBLE_EQ(g->clearance, 0.25);
    EXPECT_NEAR(g->youngsModulus, 2.06843e11, 1e6);  // 30e6 psi
    EXPECT_DOUBLE_EQ(g->poisson, 0.3);
    EXPECT_DOUBLE_EQ(g->inertia, 0.00594 * kLbIn);
    EXPECT_EQ(g->boreRadius, 0.0);
  }
  EXPECT_DOUBLE_EQ(s.faceWidth, 0.00635);
  EXPECT_DOUBLE_EQ(s.backlash, 0.007 * kInch);
  EXPECT_FALSE(s.extendedCenterDistance);
  EXPECT_NEAR(s.torque, 79.0894, 5e-5);  // 700 lb·in
  EXPECT_EQ(s.rpmStart, 6000.0);
  EXPECT_EQ(s.rpmEnd, 6000.0);
  EXPECT_EQ(s.rpmStep, 2000.0);
  EXPECT_EQ(s.lubrication, Lubrication::Buckingham);
  EXPECT_TRUE(s.damping);
  EXPECT_DOUBLE_EQ(s.meshDampingRatio, 0.1);
  EXPECT_DOUBLE_EQ(s.shaftDampingRatio, 0.02);  // not in the format: GearOpt's default
  EXPECT_DOUBLE_EQ(s.motorInertia, 0.100 * kLbIn);
  EXPECT_DOUBLE_EQ(s.loadInertia, 0.124 * kLbIn);
  EXPECT_NEAR(s.inputShaftStiffness, 16947.72, 0.01);  // 150000 lb·in/rad
  EXPECT_DOUBLE_EQ(s.outputShaftStiffness, s.inputShaftStiffness);
  EXPECT_TRUE(s.dynamic);
  EXPECT_TRUE(s.contactExtension);
  EXPECT_EQ(s.meshPositions, 121);
  for (const auto& m : s.modification) {
    EXPECT_EQ(m.type, ModificationType::Linear);
    EXPECT_EQ(m.start.kind, ReliefStart::Kind::RollAngle);  // Pmod = -24.5
    EXPECT_DOUBLE_EQ(m.start.value, 24.5 * kDeg);
    EXPECT_DOUBLE_EQ(m.amount, 0.0010 * kInch);
  }
  EXPECT_EQ(s.plots, (std::array<int, 13>{0, 0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(s.plotDevice, 3);
}

TEST(LegacyReader, TestCase2HobOffsetAndPercentStart) {
  const GearSystem s = io::loadModel(casePath("TEST-2.IN")).system;
  EXPECT_TRUE(s.hobOffsetUsed);
  EXPECT_DOUBLE_EQ(s.hobOffset, 0.040 * kInch);
  EXPECT_EQ(s.pinion.teeth, 20);
  EXPECT_EQ(s.gear.teeth, 36);
  EXPECT_DOUBLE_EQ(s.pinion.outsideDiameter, 2.818 * kInch);
  EXPECT_DOUBLE_EQ(s.gear.outsideDiameter, 4.658 * kInch);
  EXPECT_NEAR(s.torque, 500 * kLbIn, 1e-12);
  for (const auto& m : s.modification) {
    EXPECT_EQ(m.start.kind, ReliefStart::Kind::Percent);  // Pmod = 88
    EXPECT_DOUBLE_EQ(m.start.value, 88.0);
    EXPECT_DOUBLE_EQ(m.amount, 0.0008 * kInch);
  }
}

// Test Case III reads its Table 4 profile from TEST-3.MOD beside it.
TEST(LegacyReader, TestCase3DigitisedProfileFromModFile) {
  const GearSystem s = io::loadModel(casePath("TEST-3.IN")).system;
  EXPECT_EQ(s.pinion.teeth, 25);
  EXPECT_EQ(s.gear.teeth, 31);
  EXPECT_DOUBLE_EQ(s.faceWidth, 1.25 * kInch);
  EXPECT_DOUBLE_EQ(s.gear.inertia, 0.0843 * kLbIn);
  EXPECT_EQ(s.rpmStart, 3000.0);
  EXPECT_EQ(s.rpmEnd, 8000.0);
  EXPECT_EQ(s.rpmStep, 100.0);
  const auto& pinion = s.modification[0];
  const auto& gear = s.modification[1];
  EXPECT_EQ(pinion.type, ModificationType::Digitised);
  EXPECT_EQ(gear.type, ModificationType::Digitised);
  ASSERT_EQ(pinion.points.size(), 33u);  // Table 4: 5 to 20 deg, 20.85, 21 to 36 deg
  ASSERT_EQ(gear.points.size(), 27u);    // 8 to 20 deg, 20.85, 21 to 32 deg, 32.5
  EXPECT_DOUBLE_EQ(pinion.points.front().rollAngle, 5.0 * kDeg);
  EXPECT_DOUBLE_EQ(pinion.points.front().deviation, 0.00039 * kInch);
  EXPECT_DOUBLE_EQ(gear.points.back().rollAngle, 32.5 * kDeg);
  EXPECT_DOUBLE_EQ(gear.points.back().deviation, 0.00040 * kInch);
}

// The manual prints its listing with a leading "! Job Identification" comment line.
TEST(LegacyReader, ManualListingWithLeadingCommentLine) {
  const std::string listing = "! Job Identification\n" + test1();
  testing::expectSameSystem(io::buildGearSystem(io::parseLegacyModel(listing, "listing.IN")),
                            io::buildGearSystem(io::parseLegacyModel(test1(), "TEST-1.IN")));
  // Error lines are physical lines: the teeth are on line 10 of this file.
  const auto problems = problemsOf("! Job Identification\n" + replaceLine(test1(), "28        28", "28  x"));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0], "bad.IN:10: gear.teeth (NT) = x: not a number (expected an integer ≥ 5)");
}

TEST(LegacyReader, CommasTabsCrLfAndFortranForms) {
  std::string text = test1();
  text = replaceLine(text, "28        28", "28,28");
  text = replaceLine(text, "3.738     3.738", "3.738 ,\t3.738   ! Outside Diameters");
  text = replaceLine(text, "30.E6     30.E6", "2*30.E+6");      // list-directed repeat
  text = replaceLine(text, "150000.   150000.", "1.5D5, 1.5d5");  // double-precision exponent
  std::string crlf;
  for (const char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  testing::expectSameSystem(io::buildGearSystem(io::parseLegacyModel(crlf, "commas.IN")),
                            io::buildGearSystem(io::parseLegacyModel(test1(), "TEST-1.IN")));
}

TEST(LegacyReader, ExtraValuesAfterTheNeededOnesAreIgnored) {
  const std::string text = replaceLine(test1(), "700.00", "700.00  800.0  ! torque and a stray value");
  EXPECT_NEAR(io::buildGearSystem(io::parseLegacyModel(text, "x.IN")).torque, 79.0894, 5e-5);
}

TEST(LegacyReader, SolutionCodeSignControlsContactExtension) {
  const GearSystem rigid =
      io::buildGearSystem(io::parseLegacyModel(replaceLine(test1(), "2                     ! Solution", "-1"), "x.IN"));
  EXPECT_FALSE(rigid.dynamic);
  EXPECT_FALSE(rigid.contactExtension);
}

TEST(LegacyReader, ExtendedCentreDistanceUsesTheExtensionOnlyWithCode1) {
  std::string text = replaceLine(test1(), "0.00                  ! Center", "0.01");
  EXPECT_FALSE(io::buildGearSystem(io::parseLegacyModel(text, "x.IN")).extendedCenterDistance);
  text = replaceLine(text, "0                     ! Center Distance Code", "1");
  const GearSystem s = io::buildGearSystem(io::parseLegacyModel(text, "x.IN"));
  EXPECT_TRUE(s.extendedCenterDistance);
  EXPECT_DOUBLE_EQ(s.centerDistanceExtension, 0.01 * kInch);
}

TEST(LegacyReader, IntegerFieldsRejectFractions) {
  const auto problems = problemsOf(replaceLine(test1(), "28        28", "28.5      28"));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0], "bad.IN:9: pinion.teeth (NT) = 28.5: not an integer (expected an integer ≥ 5)");
}

TEST(LegacyReader, NonNumericValue) {
  const auto problems = problemsOf(replaceLine(test1(), "30.E6     30.E6", "30.E6  steel"));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0], "bad.IN:17: gear.youngs_modulus (E) = steel: not a number (expected a number > 0 psi)");
}

TEST(LegacyReader, MissingLastLine) {
  const auto problems = problemsOf(testing::removeLine(test1(), 50));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].rfind("bad.IN:50: plots.device (Idevice) = (missing): the file ends after line 49", 0), 0u)
      << problems[0];
}

// A line missing in the middle shifts the spacers: reported once, at the first misplaced spacer.
TEST(LegacyReader, MissingMiddleLineIsFoundAtTheNextSpacer) {
  const auto problems = problemsOf(testing::removeLine(test1(), 21));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].rfind("bad.IN:25: operating.mesh_damping_ratio (psiG) = ===> Inertia and Stiffness Data: "
                              "a spacer line where line 25",
                              0),
            0u)
      << problems[0];
}

TEST(LegacyReader, TooFewValuesOnALine) {
  const auto problems = problemsOf(replaceLine(test1(), "28        28", "28   ! one value only"));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].rfind("bad.IN:9: gear.teeth (NT) = (missing): 1 of 2 values on this line", 0), 0u)
      << problems[0];
}

TEST(LegacyReader, UnknownCodes) {
  std::string text = replaceLine(test1(), "1                     ! Modification Code", "7");
  text = replaceLine(text, "1                     ! Lubrication", "3");
  text = replaceLine(text, "0         0.0", "2   0.0");
  text = replaceLine(text, "2                     ! Solution", "0");
  const auto problems = problemsOf(text);
  ASSERT_EQ(problems.size(), 4u);
  EXPECT_EQ(problems[0].rfind("bad.IN:3: cutter.hob_offset (Icut) = 2: unknown hob offset code", 0), 0u);
  EXPECT_EQ(problems[1].rfind("bad.IN:23: operating.lubrication (Ilube) = 3: unknown lubrication code", 0), 0u);
  EXPECT_EQ(problems[2].rfind("bad.IN:31: solution.dynamic, solution.contact_extension (Isoln) = 0:", 0), 0u);
  EXPECT_EQ(problems[3],
            "bad.IN:32: modification.{pinion,gear}.type (Imod) = 7: unknown modification code (expected -1 "
            "conventional, 0 none, 1 linear, 2 parabolic1, 3 parabolic2 or 4 digitised)");
}

// Every problem of the file in one error, in line order.
TEST(LegacyReader, CollectsAllProblemsInLineOrder) {
  std::string text = replaceLine(test1(), "0.25      0.00700", "-0.25     0.00700");
  text = replaceLine(text, "0.3       0.3", "0.3       0.5");
  text = replaceLine(text, "28        28", "4         28");
  const auto problems = problemsOf(text);
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_EQ(problems[0], "bad.IN:9: pinion.teeth (NT) = 4: out of range (expected an integer ≥ 5)");
  EXPECT_EQ(problems[1], "bad.IN:12: mesh.face_width (FW) = -0.25: out of range (expected a number > 0 in)");
  EXPECT_EQ(problems[2], "bad.IN:18: gear.poisson (Poi) = 0.5: out of range (expected a number 0 ≤ x < 0.5)");
}

TEST(LegacyReader, TitleLongerThan46Characters) {
  const auto problems = problemsOf(replaceLine(test1(), "Test Case 1", std::string(47, 'T')));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].rfind("bad.IN:1: name (title) = TTT", 0), 0u) << problems[0];
}

TEST(LegacyReader, RollAngleStartOutOfRange) {
  const auto problems = problemsOf(replaceLine(test1(), "-24.5     -24.5", "-24.5  -95"));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0],
            "bad.IN:33: modification.gear.start_roll_deg (Pmod) = 95: out of range (expected a number 0 < x < 90 deg)");
}

TEST(LegacyReader, LayoutDetection) {
  EXPECT_TRUE(io::looksLikeLegacy(test1()));
  EXPECT_EQ(io::detectFormat("model.txt", test1()), io::ModelFormat::Legacy);
  EXPECT_EQ(io::detectFormat("TEST-1.yaml", test1()), io::ModelFormat::Yaml);
  EXPECT_EQ(io::detectFormat("model", "units: si\nname: x\n"), io::ModelFormat::Yaml);
}

// --- .MOD files ---------------------------------------------------------------------------------

class DigitisedProfile : public ::testing::Test {
 protected:
  // TEST-3.IN and a .MOD text in a scratch folder; returns the problems of loading them.
  std::vector<std::string> problemsWith(const std::string& mod, const std::string& modName = "T3.MOD") {
    testing::writeFile(dir / "T3.IN", readFile(casePath("TEST-3.IN")));
    testing::writeFile(dir / modName, mod);
    try {
      io::loadModel(dir / "T3.IN");
    } catch (const InputError& error) {
      return error.messages();
    }
    ADD_FAILURE() << "the model was accepted";
    return {};
  }
  std::string mod() const { return readFile(casePath("TEST-3.MOD")); }
  std::string at(int line) const { return (dir / "T3.MOD").string() + ":" + std::to_string(line) + ": "; }
  testing::ScratchDir dir;
};

TEST_F(DigitisedProfile, LowerCaseExtensionIsFound) {
  testing::writeFile(dir / "T3.IN", readFile(casePath("TEST-3.IN")));
  testing::writeFile(dir / "T3.mod", mod());
  EXPECT_EQ(io::loadModel(dir / "T3.IN").system.modification[1].points.size(), 27u);
}

TEST_F(DigitisedProfile, ModOptionReplacesTheSiblingFile) {
  testing::writeFile(dir / "T3.IN", readFile(casePath("TEST-3.IN")));
  testing::writeFile(dir / "other.txt", "2.0\n10 0.001\n20 0.0\n-1 0\n1.0\n10 0\n30 0.001\n-1 0\n");
  io::LoadOptions options;
  options.modFile = dir / "other.txt";
  const GearSystem s = io::loadModel(dir / "T3.IN", options).system;
  ASSERT_EQ(s.modification[0].points.size(), 2u);
  EXPECT_DOUBLE_EQ(s.modification[0].points[0].deviation, 2.0 * 0.001 * kInch);  // scale factor applied
  EXPECT_DOUBLE_EQ(s.modification[1].points[1].rollAngle, 30.0 * kDeg);
}

TEST_F(DigitisedProfile, MissingFile) {
  testing::writeFile(dir / "T3.IN", readFile(casePath("TEST-3.IN")));
  try {
    io::loadModel(dir / "T3.IN");
    FAIL() << "accepted without a profile";
  } catch (const InputError& error) {
    ASSERT_EQ(error.messages().size(), 1u);
    EXPECT_NE(error.messages()[0].find(":32: modification.pinion.type (Imod) = digitised: no digitised profile file"),
              std::string::npos)
        << error.messages()[0];
  }
}

TEST_F(DigitisedProfile, MissingEndMarker) {
  const auto problems = problemsWith(testing::removeLine(mod(), 64));  // the gear's "-1.0 0.0"
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].rfind(at(64) + "modification.gear.points = (27 points): no end marker after the gear's profile",
                              0),
            0u)
      << problems[0];
}

TEST_F(DigitisedProfile, FewerThanTwoPoints) {
  const auto problems = problemsWith("1.0\n5.0 0.0004\n-1 0\n1.0\n8 0.0005\n30 0.0002\n-1 0\n");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0], at(3) + "modification.pinion.points = (1 point): fewer than 2 points (expected at least 2 points)");
}

TEST_F(DigitisedProfile, NonIncreasingRollAngleAndNaN) {
  const auto problems = problemsWith("1.0\n5.0 0.0004\n5.0 0.0003\n6 nan\n-1 0\n1.0\n8 0.0005\n30 0.0002\n-1 0\n");
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0], at(3) + "modification.pinion.points[1] = [5.0, 0.0003]: roll angle not above the previous "
                                 "point's 5 deg (expected strictly increasing roll angles)");
  EXPECT_EQ(problems[1], at(4) + "modification.pinion.points[2] = [6, nan]: not a pair of numbers (expected [roll "
                                 "angle in deg, deviation])");
}

TEST_F(DigitisedProfile, MoreThan121Points) {
  std::string text = "1.0\n";
  for (int i = 0; i < 122; ++i) text += std::to_string(i) + " 0.0\n";
  text += "-1 0\n1.0\n8 0.0005\n30 0.0002\n-1 0\n";
  const auto problems = problemsWith(text);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].rfind(at(123) + "modification.pinion.points[121] = [121, 0.0]: more than 121 points", 0), 0u)
      << problems[0];
}

}  // namespace
}  // namespace gearopt
