// The face-width keys (helical, mesh.misalignment, lead_modification, topography): read into SI,
// written back by convert in any unit system, and impossible values refused with FILE:LINE and
// the key, exit 2, nothing written.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "models/geometry.hpp"
#include "models/errors.hpp"
#include "src/io/model_loader.hpp"
#include "src/io/system_builder.hpp"
#include "src/io/unit_conversion.hpp"
#include "src/io/yaml_reader.hpp"
#include "src/io/yaml_writer.hpp"
#include "tests/src/system_compare.hpp"
#include "tests/src/model_problems.hpp"
#include "tests/src/test_support.hpp"

namespace gearopt {
namespace {

using testing::casePath;
constexpr double kDeg = std::numbers::pi / 180.0;

using testing::problemsOf;

// HELICAL-1 in short (metric: mm, µm), lines 1-7, then the helix (8) and a comment (9); face
// keys follow from line 10.
const std::string kBase = R"(units: metric
cutter: {module: 3, pressure_angle_deg: 20}
pinion: {teeth: 27, youngs_modulus: 206000, inertia: 1.3e-3}
gear: {teeth: 35, youngs_modulus: 206000, inertia: 3.6e-3}
mesh: {face_width: 30, backlash: 0.1}
operating: {torque: 200, rpm_start: 3000}
drive: {motor_inertia: 0.01, load_inertia: 0.02, input_shaft_stiffness: 20000, output_shaft_stiffness: 20000}
)";
const std::string kHelical = kBase + "helical: {helix_angle_deg: 20}\n# face keys below\n";

// The model with f_ma = 15 µm in its mesh section.
std::string misaligned(std::string text) {
  const std::string from = "mesh: {face_width: 30, backlash: 0.1}";
  text.replace(text.find(from), from.size(), "mesh: {face_width: 30, backlash: 0.1, misalignment: 15}");
  return text;
}

TEST(HelicalInput, HelicalOneReadsIntoSi) {
  const GearSystem s = io::loadModel(casePath("HELICAL-1.yaml")).system;
  EXPECT_NEAR(s.face.helix.angle, 20 * kDeg, 1e-15);
  EXPECT_EQ(s.face.helix.hand, HelixHand::Right);
  EXPECT_NEAR(s.module, 3e-3, 1e-18);  // the normal module
  EXPECT_NEAR(s.faceWidth, 30e-3, 1e-18);
  EXPECT_TRUE(s.face.lead[0].empty());
  EXPECT_EQ(s.face.misalignment, 0.0);
}

TEST(HelicalInput, LeadModificationsAndMisalignmentInTheModelsUnits) {
  const GearSystem s = io::buildGearSystem(io::parseYamlModel(misaligned(kHelical) + R"(lead_modification:
  pinion:
    crowning: 12
    end_relief_i: {amount: 20, length: 5, shape: parabolic}
    helix_slope: -4
  gear:
    end_relief_ii: {amount: 8, length: 3}
)", "lead.yaml"));
  const LeadModificationSpec& p = s.face.lead[0];
  EXPECT_NEAR(p.crowning, 12e-6, 1e-18);  // µm → m
  EXPECT_NEAR(p.endI.amount, 20e-6, 1e-18);
  EXPECT_NEAR(p.endI.length, 5e-3, 1e-18);  // mm → m
  EXPECT_EQ(p.endI.shape, EndReliefShape::Parabolic);
  EXPECT_NEAR(p.helixSlope, -4e-6, 1e-18);
  EXPECT_NEAR(s.face.lead[1].endII.amount, 8e-6, 1e-18);
  EXPECT_EQ(s.face.lead[1].endII.shape, EndReliefShape::Linear);
  EXPECT_NEAR(s.face.misalignment, 15e-6, 1e-18);
}

const char* const kTopography = R"(topography:
  gear:
    roll_deg: [15, 25, 35]
    face_position: [-15, 0, 15]
    deviation:
      - [4, 1, 0]
      - [2, 0, 0]
      - [4, 1, 0.5]
    scale: 0.5
)";

TEST(HelicalInput, TopographyGrid) {
  const GearSystem s = io::buildGearSystem(io::parseYamlModel(std::string(kHelical) + kTopography, "topo.yaml"));
  const Topography& t = s.face.topography[1];
  ASSERT_EQ(t.rollAngle.size(), 3u);
  EXPECT_NEAR(t.rollAngle[1], 25 * kDeg, 1e-15);
  EXPECT_NEAR(t.facePosition[0], -15e-3, 1e-18);
  ASSERT_EQ(t.deviation.size(), 9u);
  EXPECT_NEAR(t.deviation[0], 2e-6, 1e-18);  // 4 µm × scale 0.5
  EXPECT_NEAR(t.deviation[8], 0.25e-6, 1e-18);
  EXPECT_TRUE(s.face.topography[0].empty());
}

TEST(HelicalInput, ConvertKeepsEveryFaceKeyInEachUnitSystem) {
  const io::ModelTree tree = io::parseYamlModel(misaligned(kBase) + "helical: {helix_angle_deg: 20, hand: left}\n" +
                                                    kTopography + R"(lead_modification:
  pinion: {crowning: 12, end_relief_ii: {amount: 20, length: 5}}
)", "all.yaml");
  const GearSystem original = io::buildGearSystem(tree);
  for (UnitSystem units : {UnitSystem::English, UnitSystem::SI, UnitSystem::Metric}) {
    const std::string yaml = io::writeYamlModel(io::convertUnits(tree, units), "converted");
    const io::ModelTree converted = io::parseYamlModel(yaml, "converted.yaml");
    EXPECT_EQ(io::buildGearSystem(converted).face.topography[1].deviation.size(), 9u) << yaml;
    // And back to the model's own units: every field to 1e-12 relative (15 significant digits
    // written at each conversion).
    const std::string back = io::writeYamlModel(io::convertUnits(converted, UnitSystem::Metric), "back");
    const GearSystem reread = io::buildGearSystem(io::parseYamlModel(back, "back.yaml"));
    testing::expectNearSystem(reread, original, 1e-12);
    EXPECT_EQ(reread.face.helix.hand, HelixHand::Left);
  }
}

TEST(HelicalInput, NumberOfSlices) {
  const GearSystem plain = io::buildGearSystem(io::parseYamlModel(kHelical, "h.yaml"));
  EXPECT_EQ(plain.face.slices, 48);  // the default, models/helical_static.hpp kDefaultFaceSlices
  std::string text = kHelical;
  const std::string from = "mesh: {face_width: 30, backlash: 0.1}";
  text.replace(text.find(from), from.size(), "mesh: {face_width: 30, backlash: 0.1, slices: 12}");
  EXPECT_EQ(io::buildGearSystem(io::parseYamlModel(text, "h.yaml")).face.slices, 12);
  text.replace(text.find("slices: 12"), 10, "slices: 0");
  const auto problems = problemsOf(text);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].rfind("bad.yaml:5: mesh.slices = 0: out of range", 0), 0u) << problems[0];
}

TEST(HelicalInput, HelixAngleOfNinetyDegreesIsRefused) {
  const auto problems = problemsOf(std::string(kBase) + "helical: {helix_angle_deg: 90}\n");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].rfind("bad.yaml:8: helical.helix_angle_deg = 90: out of range", 0), 0u) << problems[0];
}

TEST(HelicalInput, CrowningLargerThanTheToothIsRefused) {
  // s_n = π/2 m_n = 4.71 mm for m_n 3 mm: a crowning of 5000 µm takes the whole tooth.
  const auto problems = problemsOf(std::string(kHelical) + "lead_modification: {pinion: {crowning: 5000}}\n");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].rfind("bad.yaml:10: lead_modification.pinion.crowning = 5000: the lead modification removes "
                              "5000 µm at a face end: more than the whole tooth (normal tooth thickness 4712 µm)",
                              0),
            0u)
      << problems[0];
}

TEST(HelicalInput, EndReliefsMustFitOnTheFace) {
  auto problems = problemsOf(std::string(kHelical) +
                             "lead_modification:\n  gear:\n    end_relief_i: {amount: 10, length: 20}\n"
                             "    end_relief_ii: {amount: 10, length: 15}\n");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].rfind("bad.yaml:13: lead_modification.gear.end_relief_ii.length = 15: the end reliefs", 0), 0u)
      << problems[0];
  problems = problemsOf(std::string(kHelical) + "lead_modification: {gear: {end_relief_i: {amount: 10}}}\n");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("lead_modification.gear.end_relief_i.length = (missing): required with a non-zero amount"),
            std::string::npos)
      << problems[0];
}

TEST(HelicalInput, TopographyProblemsNameTheirLines) {
  auto problems = problemsOf(std::string(kHelical) + R"(topography:
  pinion:
    roll_deg: [15, 25, 20]
    face_position: [-15, 16]
    deviation: [[1, 2, 3], [1, 2, 3]]
)");
  ASSERT_EQ(problems.size(), 1u);  // the grid's sizes are checked once its axes are valid
  EXPECT_EQ(problems[0].rfind("bad.yaml:12: topography.pinion.roll_deg[2] = 20: not above the previous value 25", 0),
            0u)
      << problems[0];
  problems = problemsOf(std::string(kHelical) + R"(topography:
  pinion:
    roll_deg: [15, 25, 35]
    face_position: [-15, 16]
    deviation: [[1, 2, 3]]
)");
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("topography.pinion.face_position[1] = 16: outside the face"), std::string::npos);
  EXPECT_NE(problems[1].find("topography.pinion.deviation = (1 point): 1 rows, not one per face_position (expected 2 "
                             "rows (one per face_position) of 3 numbers (one per roll_deg) in µm)"),
            std::string::npos)
      << problems[1];
  // A topography is the flank's whole deviation: not with a profile or lead modification.
  problems = problemsOf(std::string(kHelical) + kTopography + "modification: {gear: {type: linear, amount: 10}}\n");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("topography.gear.deviation"), std::string::npos);
  EXPECT_NE(problems[0].find("given together with modification.gear.type"), std::string::npos);
}

TEST(HelicalInput, SpurModelsAreUnchanged) {
  // Every existing key keeps working for β = 0: the default face is a spur face.
  for (const char* file : {"TEST-1.IN", "TEST-1.yaml", "SI-27-35.yaml"}) {
    const GearSystem s = io::loadModel(casePath(file)).system;
    EXPECT_TRUE(s.face.spur()) << file;
  }
}

}  // namespace
}  // namespace gearopt
