// Issue 15: every geometry error the code can raise, on english models, names a key the user gave
// (with its DANST-PC name and line) and quotes its values in inches, psi, lb·in and degrees, never
// in SI; unit slips stop with the likely unit; shaper inputs that cannot cut are input errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "models/geometry.hpp"
#include "models/static_analysis.hpp"
#include "models/errors.hpp"
#include "src/io/model_loader.hpp"
#include "src/io/system_builder.hpp"
#include "src/io/yaml_reader.hpp"
#include "src/io/yaml_writer.hpp"
#include "tests/src/system_compare.hpp"
#include "tests/src/test_support.hpp"

namespace gearopt {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;

// The first message of loading and building `file` as the static command does, or "" if it runs.
std::string firstMessage(const fs::path& file, std::vector<std::string> sets = {}) {
  io::LoadOptions options;
  options.overrides = std::move(sets);
  try {
    const io::LoadedModel model = io::loadModel(file, options);
    try {
      const GearSystem& s = model.system;
      const MeshTables t = buildMeshTables(s, buildGeometry(s));
      solveStatic(t, resolveModification(s, t, s.torque), s.torque);
    } catch (const ModelError& error) {
      return io::modelErrorMessage(model.tree, error);
    }
  } catch (const InputError& error) {
    return error.messages().front();
  }
  return "";
}

// A number followed by an SI unit (the english models must not show any).
const std::regex kSiValue(R"([0-9] (m|mm|µm|Pa|kPa|MPa|GPa|N|N·m)(?=[ ,;:)]|$))");
const std::regex kEnglishValue(R"([0-9] (in|psi|lb·in|lb|deg)(?=[ ,;:)]|$))");

struct Case {
  std::string name;
  std::vector<std::pair<std::string, std::string>> lines;  // legacy line prefix → replacement
  std::vector<std::string> sets;
  std::string where;     // "LINE: FIELD (NAME) = VALUE" the message starts with after the file
  std::string phrase;    // what it says
  bool quotesValues;     // it quotes dimensional values (then in english units)
};

class LegacyMessages : public ::testing::Test {
 protected:
  std::string messageOf(const Case& c) {
    std::string text = testing::readFile(testing::casePath("TEST-1.IN"));
    for (const auto& [prefix, replacement] : c.lines) text = testing::replaceLine(text, prefix, replacement);
    const fs::path file = dir / "case.IN";
    testing::writeFile(file, text);
    return firstMessage(file, c.sets);
  }
  ScratchDir dir;
};

// Line prefixes of TEST-1.IN (each value line starts with its numbers).
const std::string kOffset = "0         0.0", kPitch = "8.        20.0", kCutterTeeth = "40 ", kAddendum = "1.00      1.00",
                  kEdge = "0.40      0.40", kTeeth = "28        28", kDiameter = "3.738     3.738",
                  kClearance = "0.25      0.25", kFace = "0.25      0.00700", kCode = "0                     ! Center",
                  kExtension = "0.00 ", kModulus = "30.E6", kTorque = "700.00", kStart = "-24.5";

TEST_F(LegacyMessages, EveryGeometryErrorNamesTheKeyAndLineInInches) {
  const std::vector<Case> cases = {
      {"tip inside the base circle", {{kTeeth, "40 28"}}, {}, ":10: pinion.outside_diameter (OD) = 3.738:",
       "the tip circle (radius 1.869 in) is inside the base circle (2.349 in)", true},
      {"pointed rack", {{kAddendum, "2.0 2.0"}}, {}, ":6: pinion.cutter_addendum (Ac) = 2.0, pinion.clearance (Cs) = 0.25:",
       "the rack tooth is pointed above its tip line", false},
      {"rack tip rounds overlap", {{kAddendum, "1.25 1.25"}}, {}, ":7: pinion.cutter_edge_radius (RCEG) = 0.40:",
       "at most 0.342 times the module (0.04274 in)", true},
      {"tip round above the pitch circle", {{kOffset, "1 0.0625"}, {kAddendum, "0.5 0.5"}, {kClearance, "0.1 0.1"}}, {},
       ":7: pinion.cutter_edge_radius (RCEG) = 0.40:", "the hob's tip round (radius 0.05 in) does not fit", true},
      {"hob withdrawn beyond its tip", {{kOffset, "1 0.1"}, {kAddendum, "0.5 0.5"}, {kClearance, "0.1 0.1"}}, {},
       ":3: cutter.hob_offset (Wcut) = 0.1:", "(expected a hob offset below 0.025 in)", true},
      {"root circle not positive",
       {{kPitch, "8. 10.0"}, {kTeeth, "5 28"}, {kDiameter, "0 3.738"}, {kAddendum, "2.35 1.0"}, {kEdge, "0.2 0.4"}},
       {}, ":6: pinion.cutter_addendum (Ac) = 2.35, pinion.clearance (Cs) = 0.25:", "the root circle radius -0.0125 in",
       true},
      {"pointed tooth", {{kDiameter, "4.2 3.738"}}, {}, ":10: pinion.outside_diameter (OD) = 4.2:",
       "(expected an outside diameter below 3.907 in)", true},
      {"fillet reaches the tip", {{kDiameter, "3.3 3.738"}}, {}, ":10: pinion.outside_diameter (OD) = 3.3:",
       "the fillet reaches the tip", true},
      {"pointed shaper", {{kCutterTeeth, "5"}}, {"cutter.type=shaper"}, ":5: cutter.teeth (NTC) = 5:",
       "the shaper's 5 teeth are pointed below their tip circle (radius 0.4688 in)", true},
      {"shaper tip rounds overlap", {{kCutterTeeth, "8"}}, {"cutter.type=shaper"},
       ":7: pinion.cutter_edge_radius (RCEG) = 0.40:", "(expected at most 0.1085 times the module (0.01356 in)", true},
      {"shaper tip round inside its pitch circle", {{kOffset, "1 0.25"}}, {"cutter.type=shaper"},
       ":7: pinion.cutter_edge_radius (RCEG) = 0.40:", "does not fit outside its generating pitch circle", true},
      {"shaper trims the gear's tip", {{kCutterTeeth, "12"}, {kEdge, "0.1 0.1"}}, {"cutter.type=shaper"},
       ":5: cutter.teeth (NTC) = 12:", "(expected at least 14 cutter teeth)", true},
      {"shaper without teeth", {{kCutterTeeth, "0"}}, {"cutter.type=shaper"}, ":5: cutter.teeth (NTC) = 0:",
       "a shaper cutter needs its number of teeth", false},
      {"centre distance below the base circles", {{kCode, "1"}, {kExtension, "-0.3"}}, {},
       ":15: mesh.center_distance_extension (CDd) = -0.3:", "the centre distance 3.2 in is not longer", true},
      {"gear tip inside the pinion's base circle", {{kTeeth, "10 28"}, {kDiameter, "0 0"}}, {},
       ":10: gear.outside_diameter (OD) = 0:", "(expected an outside diameter of at most 3.668 in)", true},
      {"pinion tip inside the gear's base circle", {{kTeeth, "28 10"}, {kDiameter, "0 0"}}, {},
       ":10: pinion.outside_diameter (OD) = 0:", "the pinion's tip (radius 1.875 in) passes inside", true},
      {"contact ratio below 1", {{kDiameter, "3.56 3.56"}}, {},
       ":10: pinion.outside_diameter (OD) = 3.56, gear.outside_diameter (OD) = 3.56: mesh.contact_ratio:",
       "is below 1: the teeth lose contact", false},
      {"contact ratio above 3",
       {{kPitch, "8. 12.0"}, {kTeeth, "100 100"}, {kDiameter, "0 0"}, {kAddendum, "1.5 1.5"}, {kEdge, "0.2 0.2"}}, {},
       ":10: pinion.outside_diameter (OD) = 0, gear.outside_diameter (OD) = 0: mesh.contact_ratio:", "is above 3",
       false},
      {"gear tip below the pinion's form point", {{kTeeth, "15 28"}, {kDiameter, "0 0"}}, {},
       ":10: gear.outside_diameter (OD) = 0:", "start of active profile at roll 1.198 deg", true},
      {"pinion tip below the gear's form point", {{kTeeth, "28 15"}, {kDiameter, "0 0"}}, {},
       ":10: pinion.outside_diameter (OD) = 0:", "(expected an outside diameter of at most 3.749 in)", true},
      {"relief beyond the tip", {{kStart, "-35.0 -24.5"}}, {}, ":33: modification.pinion.start_roll_deg (Pmod) = 35.0:",
       "relief starts at roll 35 deg, at or beyond the tip roll angle 30.95 deg", true},
      {"torque bends the teeth", {{kTorque, "7.0E6"}}, {}, ":20: operating.torque (AT) = 7.0E6:",
       "more than a tenth of the module (0.0125 in)", true},
      {"implausible Young's modulus", {{kModulus, "30. 30.E6"}}, {}, ":17: pinion.youngs_modulus (E) = 30. psi:",
       "(expected about 3e7 psi; Msi entered?)", true},
      {"implausible face width", {{kFace, "6.35 0.007"}}, {}, ":12: mesh.face_width (FW) = 6.35 in:",
       "(expected about 0.25 in; mm entered?)", true},
      {"implausible diametral pitch", {{kPitch, "3.175 20.0"}}, {}, ":4: cutter.diametral_pitch (DP) = 3.175 1/in:",
       "(expected about 8 1/in; a module in mm entered?)", false},
      {"implausible hob offset", {{kOffset, "1 1.0"}}, {}, ":3: cutter.hob_offset (Wcut) = 1.0 in:",
       "(expected about 0.03937 in; mm entered?)", true},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string message = messageOf(c);
    const std::string file = (dir / "case.IN").string();
    ASSERT_EQ(message.rfind(file + c.where, 0), 0u) << message;
    EXPECT_NE(message.find(c.phrase), std::string::npos) << message;
    EXPECT_FALSE(std::regex_search(message, kSiValue)) << message;
    if (c.quotesValues) {
      EXPECT_TRUE(std::regex_search(message, kEnglishValue)) << message;
    }
    EXPECT_EQ(message.find("(default"), std::string::npos) << message;  // never a default the user did not set
  }
}

// Errors the input checks keep from the physics (a module, pressure angle or face width out of
// range; a shaper without teeth): raised by a program that fills GearSystem itself, they read as
// well against an english model.
TEST(GeometryGuards, MessagesNameTheKeyInTheModelsUnits) {
  const io::LoadedModel model = io::loadModel(testing::casePath("TEST-1.IN"));
  const std::string file = testing::casePath("TEST-1.IN").string();
  struct Guard {
    void (*edit)(GearSystem&);
    std::string start;
    std::string phrase;
  };
  const std::vector<Guard> guards = {
      {[](GearSystem& s) { s.module = -0.001; }, file + ":4: cutter.diametral_pitch (DP) = 8.:", "-0.03937 in"},
      {[](GearSystem& s) { s.pressureAngle = 1.0; }, file + ":4: cutter.pressure_angle_deg (PhiDc) = 20.0:",
       "57.3 deg is outside"},
      {[](GearSystem& s) { s.faceWidth = -0.0254; }, file + ":12: mesh.face_width (FW) = 0.25:", "-1 in"},
      {[](GearSystem& s) {
         s.cutterType = CutterType::Shaper;
         s.cutterTeeth = 0;
       },
       file + ":5: cutter.teeth (NTC) = 40:", "a shaper needs its number of teeth"},
  };
  for (const Guard& g : guards) {
    GearSystem s = model.system;
    g.edit(s);
    try {
      buildGeometry(s);
      ADD_FAILURE() << g.start << " accepted";
    } catch (const ModelError& error) {
      const std::string message = io::modelErrorMessage(model.tree, error);
      EXPECT_EQ(message.rfind(g.start, 0), 0u) << message;
      EXPECT_NE(message.find(g.phrase), std::string::npos) << message;
      EXPECT_FALSE(std::regex_search(message, kSiValue)) << message;
    }
  }
}

// --- The four unit slips of the issue, on an si model, through the binary -----------------------

const char* const kSiModel = R"(units: si
cutter: {module: 3.175, pressure_angle_deg: 20}
pinion: {teeth: 28, outside_diameter: 0.0949452, youngs_modulus: 206.8e9, inertia: 0.000671}
gear: {teeth: 28, outside_diameter: 0.0949452, youngs_modulus: 206.8e9, inertia: 0.000671}
mesh: {face_width: 0.00635, backlash: 0.0001778}
operating: {torque: 79.09, rpm_start: 6000}
drive: {motor_inertia: 0.0113, load_inertia: 0.014, input_shaft_stiffness: 16948, output_shaft_stiffness: 16948}
)";

TEST(UnitSlips, StopWithTheFieldAndTheLikelyUnit) {
  ScratchDir dir;
  testing::writeFile(dir / "si.yaml", kSiModel);
  struct Slip {
    std::string set;
    std::string message;
  };
  const std::vector<Slip> slips = {
      {"pinion.youngs_modulus=206",
       "pinion.youngs_modulus = 206 Pa: implausible for a gear material (expected about 2.06e11 Pa; GPa entered?)"},
      {"mesh.face_width=20",
       "mesh.face_width = 20 m: implausible for a gear of module 3.175 mm: 6299 modules wide (expected about 0.02 m; mm "
       "entered?)"},
      {"cutter.hob_offset=0.625",
       "cutter.hob_offset = 0.625 m: implausible for a gear of module 3.175 mm: a shift of 196.9 modules (expected about "
       "0.000625 m; mm entered?)"},
      {"cutter.module=0.0025",
       "cutter.module = 0.0025 mm: implausible for a gear module: the outside diameters imply module 3.165 mm "
       "(expected about 2.5 mm; m entered?)"},
  };
  for (const Slip& s : slips) {
    SCOPED_TRACE(s.set);
    const auto run = testing::runGearopt({"static", "si.yaml", "--set", s.set, "--out", "out", "--json", "out/s.json"},
                                         dir.path());
    EXPECT_EQ(run.exitCode, 2) << run.err;
    EXPECT_EQ(run.err, "--set " + s.set + ": " + s.message + "\n");
    EXPECT_FALSE(fs::exists(dir / "out"));  // nothing written
  }
  // Both diameters in millimetres: the diameters are blamed, not the module.
  {
    const auto run = testing::runGearopt({"static", "si.yaml", "--set", "pinion.outside_diameter=94.9452", "--set",
                                          "gear.outside_diameter=94.9452", "--out", "out"},
                                         dir.path());
    EXPECT_EQ(run.exitCode, 2);
    EXPECT_EQ(run.err.rfind("--set pinion.outside_diameter=94.9452: pinion.outside_diameter = 94.9452 m: implausible for "
                            "28 teeth of module 3.175 mm: it implies module 3165 mm (expected about 0.09495 m; mm "
                            "entered?)",
                            0),
              0u)
        << run.err;
    EXPECT_NE(run.err.find("gear.outside_diameter = 94.9452 m"), std::string::npos) << run.err;
  }
  // A deliberate study runs the first two. The other two are no gear at all: the geometry refuses
  // them, naming the key that was set, never a default edge radius.
  // (Both gears soft: one gear a billion times softer than the other defeats the load-sharing
  // solver, a numerical failure.)
  for (const auto& [set, code] : std::vector<std::pair<std::string, int>>{
           {"pinion.youngs_modulus=206", 0}, {"mesh.face_width=20", 0}, {"cutter.hob_offset=0.625", 2},
           {"cutter.module=0.0025", 2}}) {
    SCOPED_TRACE(set);
    const auto run = testing::runGearopt(
        {"static", "si.yaml", "--set", set, "--set", "gear.youngs_modulus=" + std::string(set.rfind("pinion.", 0) == 0 ? "206" : "206.8e9"),
         "--set", "solution.allow_implausible=true", "--quiet", "--plots", "none", "--out", "allowed"},
        dir.path());
    EXPECT_EQ(run.exitCode, code) << run.err;
    EXPECT_EQ(run.err.find("cutter_edge_radius"), std::string::npos) << run.err;
    EXPECT_EQ(run.err.find("(default"), std::string::npos) << run.err;
  }
}

// --- Shaper inputs that cannot cut ---------------------------------------------------------------

const char* const kEnglishModel = R"(units: english
cutter: {diametral_pitch: 8, pressure_angle_deg: 20CUTTER}
pinion: {teeth: 28, outside_diameter: 3.738, youngs_modulus: 30e6, inertia: 0.00594PINION}
gear: {teeth: 28, outside_diameter: 3.738, youngs_modulus: 30e6, inertia: 0.00594GEAR}
mesh: {face_width: 0.25MESH}
operating: {torque: 700, rpm_start: 6000}
drive: {motor_inertia: 0.1, load_inertia: 0.124, input_shaft_stiffness: 150000, output_shaft_stiffness: 150000}
)";

std::string englishModel(const std::string& cutter, const std::string& pinion = "", const std::string& gear = "",
                         const std::string& mesh = ", backlash: 0.007") {
  std::string text(kEnglishModel);
  text.replace(text.find("CUTTER"), 6, cutter);
  text.replace(text.find("PINION"), 6, pinion);
  text.replace(text.find("GEAR"), 4, gear);
  text.replace(text.find("MESH"), 4, mesh);
  return text;
}

TEST(ShaperInput, CannotCutIsAnInputErrorWithNothingWritten) {
  ScratchDir dir;
  struct Bad {
    std::string cutter, radius;
    std::string message;
  };
  const std::vector<Bad> bad = {
      {", type: shaper, teeth: 0", "",
       "m.yaml:2: cutter.teeth = 0: a shaper cutter needs its number of teeth (expected an integer ≥ 5 with cutter.type "
       "shaper)"},
      {", type: shaper", "",
       "m.yaml:2: cutter.type = shaper: the shaper's number of teeth is not given (expected cutter.teeth, an integer ≥ "
       "5, with cutter.type shaper)"},
      {", type: shaper, teeth: 12", ", cutter_edge_radius: 0.1",
       "m.yaml:2: cutter.teeth = 12: a 12-tooth shaper cannot cut this gear: the gear's tip (radius 1.869 in) passes the "
       "shaper's interference point, where the shaper's flank below its base circle would cut it (expected at least 14 "
       "cutter teeth)"},
      {", type: shaper, teeth: 40, profile_shift: -1.5", "",
       "m.yaml:2: cutter.profile_shift = -1.5: the gear's and the shaper's profile shifts add to -1.5 modules: they "
       "cannot mesh (expected a shaper profile shift above -1.392 modules)"},
  };
  for (const Bad& b : bad) {
    SCOPED_TRACE(b.cutter);
    testing::writeFile(dir / "m.yaml", englishModel(b.cutter, b.radius, b.radius));
    const auto run = testing::runGearopt({"static", "m.yaml", "--out", "out", "--json", "out/s.json"}, dir.path());
    EXPECT_EQ(run.exitCode, 2);
    EXPECT_EQ(run.err, b.message + "\n");
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
  // Fourteen teeth clear the gear's tip: it runs.
  testing::writeFile(dir / "m.yaml",
                     englishModel(", type: shaper, teeth: 14", ", cutter_edge_radius: 0.1", ", cutter_edge_radius: 0.1"));
  EXPECT_EQ(testing::runGearopt({"static", "m.yaml", "--quiet", "--out", "ok"}, dir.path()).exitCode, 0);
}

// --- The keys that state the hob position and the centre distance -------------------------------

std::vector<std::string> problemsOf(const std::string& yaml) {
  try {
    io::buildGearSystem(io::parseYamlModel(yaml, "m.yaml"));
  } catch (const InputError& error) {
    return error.messages();
  }
  return {};
}

TEST(ShiftKeys, HobOffsetAndProfileShiftsExcludeEachOther) {
  const auto both = problemsOf(englishModel(", hob_offset: 0.03125", ", profile_shift: 0.25"));
  ASSERT_EQ(both.size(), 1u);
  EXPECT_EQ(both[0].rfind("m.yaml:3: pinion.profile_shift = 0.25: given together with a non-zero cutter.hob_offset", 0),
            0u)
      << both[0];
  // A hob offset of 0 (DANST-PC's Icut = 0) leaves the shifts free.
  const GearSystem free = io::buildGearSystem(
      io::parseYamlModel(englishModel(", hob_offset: 0", ", profile_shift: 0.25", ", profile_shift: 0.1"), "m.yaml"));
  EXPECT_EQ(free.pinion.profileShift, 0.25);
  EXPECT_EQ(free.gear.profileShift, 0.1);
  // The backlash follows from a given centre distance: not both.
  const auto distance = problemsOf(englishModel("", "", "", ", backlash: 0.007, center_distance: 3.51"));
  ASSERT_EQ(distance.size(), 1u);
  EXPECT_EQ(distance[0].rfind("m.yaml:5: mesh.center_distance = 3.51: given together with mesh.backlash", 0), 0u)
      << distance[0];
}

TEST(ShiftKeys, CentreDistanceOnALegacyFileReplacesItsBacklash) {
  ScratchDir dir;
  const auto run = testing::runGearopt({"static", testing::casePath("TEST-1.IN").string(), "--set",
                                        "mesh.center_distance=3.51", "--json", "-", "--plots", "none", "--out", "o"},
                                       dir.path());
  ASSERT_EQ(run.exitCode, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  const auto& g = j.at("geometry");
  EXPECT_DOUBLE_EQ(g.at("center_distance_m").get<double>(), 3.51 * 0.0254);
  EXPECT_TRUE(g.at("backlash_from_center_distance").get<bool>());
  // j_t = 2 C (inv α' − inv φ) at the standard tight mesh (x1 + x2 = 0).
  const double c = 3.51 * 0.0254, rb = 2 * 1.75 * 0.0254 * std::cos(20 * M_PI / 180);
  const double a = std::acos(rb / c), phi = 20 * M_PI / 180;
  EXPECT_NEAR(g.at("backlash_m").get<double>(), 2 * c * ((std::tan(a) - a) - (std::tan(phi) - phi)), 1e-12);
  EXPECT_NE(run.err.find("(left by the teeth at the given centre distance)"), std::string::npos) << run.err;
}

// The mesh's own failures from the shifts and the centre distance, on an english YAML model.
TEST(ShiftKeys, MeshFailuresNameTheKeysInInches) {
  ScratchDir dir;
  testing::writeFile(dir / "m.yaml", englishModel("", ", profile_shift: -0.6", ", profile_shift: -0.6"));
  EXPECT_EQ(firstMessage(dir / "m.yaml"),
            (dir / "m.yaml").string() +
                ":3: pinion.profile_shift = -0.6, gear.profile_shift = -0.6: the profile shifts add to -1.2 modules: "
                "below -1.147 no centre distance lets the teeth mesh (expected profile shifts adding to more than -1.147 "
                "modules)");
  testing::writeFile(dir / "m.yaml", englishModel("", "", "", ", center_distance: 3.49"));
  EXPECT_EQ(firstMessage(dir / "m.yaml"),
            (dir / "m.yaml").string() +
                ":5: mesh.center_distance = 3.49: the centre distance is shorter than the tight-mesh centre distance 3.5 "
                "in of these gears: the teeth would interfere (expected a centre distance of at least 3.5 in)");
}

// Issue 15: a message never blames a default the user did not set. At 25° the rack's default tip
// (Ac + Cs = 1.25) cannot carry the default 0.4 module round: the pressure angle is the input given.
TEST(ShiftKeys, DefaultsAreNeverBlamed) {
  ScratchDir dir;
  std::string text = englishModel("");
  text.replace(text.find("pressure_angle_deg: 20"), 22, "pressure_angle_deg: 25");
  testing::writeFile(dir / "m.yaml", text);
  const std::string message = firstMessage(dir / "m.yaml");
  EXPECT_EQ(message.rfind((dir / "m.yaml").string() + ":2: cutter.pressure_angle_deg = 25: the rack's tip", 0), 0u)
      << message;
  EXPECT_NE(message.find("(expected a pressure angle of at most 22.52 deg for this edge radius)"), std::string::npos) << message;
  EXPECT_EQ(message.find("(default"), std::string::npos) << message;
}

// A torque option that bends the teeth like rubber names the option, in lb·in.
TEST(ShiftKeys, TorqueOptionThatBendsTheTeethIsAnInputError) {
  ScratchDir dir;
  const auto run =
      testing::runGearopt({"static", testing::casePath("TEST-1.IN").string(), "--torque", "7e6", "--out", "o"}, dir.path());
  EXPECT_EQ(run.exitCode, 2);
  EXPECT_EQ(run.err.rfind("--torque 7e+06: torque = 7e+06 lb·in: implausible for gears of this module: one tooth pair "
                          "carrying the torque 7e6 lb·in at the pitch point deflects ",
                          0),
            0u)
      << run.err;
  EXPECT_FALSE(std::regex_search(run.err, kSiValue)) << run.err;
  EXPECT_FALSE(fs::exists(dir / "o"));
  const auto harris = testing::runGearopt(
      {"harris", testing::casePath("TEST-1.IN").string(), "--torques", "700,7e6", "--out", "h"}, dir.path());
  EXPECT_EQ(harris.exitCode, 2);
  EXPECT_EQ(harris.err.rfind("--torques 7e+06: torque = 7e+06 lb·in: implausible", 0), 0u) << harris.err;
  // dynamic and sweep take the same check before their solutions: exit 2, nothing written.
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"dynamic", testing::casePath("TEST-1.IN").string(), "--torque", "7e6", "--out", "d"},
        std::vector<std::string>{"sweep", testing::casePath("TEST-1.IN").string(), "--torque", "7e6", "--from", "5000",
                                 "--to", "6000", "--step", "500", "--out", "d"}}) {
    const auto r = testing::runGearopt(args, dir.path());
    EXPECT_EQ(r.exitCode, 2) << args[0];
    EXPECT_EQ(r.err.rfind("--torque 7e+06: torque = 7e+06 lb·in: implausible for gears of this module", 0), 0u)
        << r.err;
    EXPECT_FALSE(fs::exists(dir / "d")) << args[0];
  }
}

// The summary states the cutter and both gears' shifts; the JSON carries them.
TEST(ShiftKeys, SummaryAndJsonStateBothShifts) {
  ScratchDir dir;
  testing::writeFile(dir / "m.yaml", englishModel(", type: shaper, teeth: 40", ", profile_shift: 0.3", ", profile_shift: 0.1",
                                                  ", backlash: 0.007"));
  const auto run = testing::runGearopt({"static", "m.yaml", "--json", "-", "--plots", "none", "--out", "o"}, dir.path());
  ASSERT_EQ(run.exitCode, 0) << run.err;
  EXPECT_TRUE(std::regex_search(run.err, std::regex(R"(\n  cutter +shaper, 40 teeth, x0 = 0\n)"))) << run.err;
  EXPECT_TRUE(std::regex_search(run.err, std::regex(R"(\n  profile shift x +0\.3 modules +0\.1 modules\n)"))) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  // No centre distance given: the tight mesh of x1 + x2 = 0.4.
  EXPECT_EQ(j.at("geometry").at("center_distance_m"), j.at("geometry").at("tight_center_distance_m"));
  EXPECT_GT(j.at("geometry").at("center_distance_m").get<double>(), 3.5 * 0.0254);
  EXPECT_EQ(j.at("geometry").at("pinion").at("profile_shift").get<double>(), 0.3);
  EXPECT_EQ(j.at("geometry").at("gear").at("profile_shift").get<double>(), 0.1);
  EXPECT_EQ(j.at("geometry").at("cutter").at("type"), "shaper");
}

// convert writes the new keys and reads them back bit for bit.
TEST(ShiftKeys, ConvertRoundTripsTheNewKeys) {
  const std::string yaml = englishModel(", type: shaper, teeth: 36, profile_shift: 0.05", ", profile_shift: 0.3",
                                        ", profile_shift: -0.1", ", center_distance: 3.53") +
                           "solution: {allow_implausible: true}\n";
  const io::ModelTree tree = io::parseYamlModel(yaml, "m.yaml");
  const GearSystem original = io::buildGearSystem(tree);
  EXPECT_EQ(original.cutterType, CutterType::Shaper);
  EXPECT_EQ(original.cutterTeeth, 36);
  EXPECT_TRUE(original.allowImplausible);
  const std::string written = io::writeYamlModel(tree, "round trip");
  for (const char* key : {"type: shaper", "profile_shift: 0.05", "profile_shift: 0.3", "center_distance: 3.53",
                          "allow_implausible: true"}) {
    EXPECT_NE(written.find(key), std::string::npos) << key << "\n" << written;
  }
  testing::expectSameSystem(io::buildGearSystem(io::parseYamlModel(written, "converted.yaml")), original);
}

}  // namespace
}  // namespace gearopt
