// fit-profile reads the headers measuring software writes (issue 20): units in brackets or
// parentheses ("Diameter [mm]", "Deviation (µm)") and, with --columns, the file's own column names;
// the same points give the same fit whichever way they are named.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <nlohmann/json.hpp>

#include "tests/src/test_support.hpp"

namespace gearopt {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A linear tip relief of 15 µm from 20.854° (d = 150 mm on KB-50-50) to the tip, 12–27°.
struct Row {
  double rollDeg, deviationUm;
};
std::vector<Row> rows() {
  std::vector<Row> r;
  const double start = 20.854, tip = 27.16;
  for (double deg = 12.0; deg <= 27.0 + 1e-9; deg += 0.5) {
    r.push_back({deg, deg <= start ? 0.0 : 15.0 * (deg - start) / (tip - start) + 0.05 * std::sin(deg)});
  }
  return r;
}

std::string chart(const std::string& header, const std::string& extra = "", bool diameter = false) {
  std::string text = header + "\n";
  const double rb = 75.0 * std::cos(20.0 * std::numbers::pi / 180.0);  // KB-50-50, mm
  for (const Row& r : rows()) {
    const double roll = r.rollDeg * std::numbers::pi / 180.0;
    char line[128];
    std::snprintf(line, sizeof line, "%.17g,%.17g%s\n", diameter ? 2.0 * rb * std::sqrt(1.0 + roll * roll) : r.rollDeg,
                  r.deviationUm, extra.c_str());
    text += line;
  }
  return text;
}

class FitColumns : public ::testing::Test {
 protected:
  testing::ScratchDir dir;
  json fit(const std::string& file, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args{"fit-profile", file, "--out", "out-" + file, "--json", file + ".json", "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = testing::runGearopt(args, dir.path());
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return json::parse(testing::readFile(dir / (file + ".json")));
  }
  static double start(const json& j) { return j["gears"]["pinion"]["parameters"]["tip_start_roll_deg"]; }
};

TEST_F(FitColumns, BracketedUnitsAndMappedNamesGiveTheSameFit) {
  testing::writeFile(dir / "plain.csv", chart("roll_angle_deg,deviation_um"));
  testing::writeFile(dir / "brackets.csv", chart("Roll angle [deg],Deviation [µm]"));
  testing::writeFile(dir / "parens.csv", chart("Roll Angle (°),Deviation (μm)"));
  testing::writeFile(dir / "own.csv", chart("Winkel,Abweichung [µm],Bemerkung", ",ok"));
  const json plain = fit("plain.csv");
  for (const json& j : {fit("brackets.csv"), fit("parens.csv"),
                        fit("own.csv", {"--columns", "x=Winkel,y=Abweichung [µm]", "--x", "roll_angle_deg"})}) {
    // The same points: the same fit to the last bit.
    EXPECT_EQ(start(j), start(plain));
    EXPECT_EQ(j["gears"]["pinion"]["parameters"]["tip_amount_m"], plain["gears"]["pinion"]["parameters"]["tip_amount_m"]);
  }
  // A diameter chart with the unit in brackets and the model's base radius: the roll-angle fit to
  // the conversion's rounding (1e-9 of the start).
  testing::writeFile(dir / "diameter.csv", chart("Diameter [mm],Deviation [um]", "", true));
  const json d = fit("diameter.csv", {"--model", testing::casePath("KB-50-50.yaml").string()});
  EXPECT_NEAR(start(d) / start(plain), 1.0, 1e-9);
}

TEST_F(FitColumns, UnknownOrUnmappableColumnsStopWithTheirName) {
  testing::writeFile(dir / "own.csv", chart("Winkel,Abweichung,Bemerkung", ",ok"));
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{}, "own.csv:1: header = Winkel: unknown column"},
      {{"--columns", "x=Winkel,y=Nope", "--x", "roll_angle_deg"},
       "own.csv:1: --columns = y=Nope: no such column in the header"},
      {{"--columns", "x=Winkel,y=Abweichung", "--y", "deviation_um"},
       "own.csv:1: --columns = x=Winkel: the column's abscissa is not known"},
      {{"--columns", "x=Winkel,y=Abweichung", "--x", "roll_angle_deg"},
       "own.csv:1: --columns = y=Abweichung: the column's deviation unit is not known"},
      {{"--columns", "x=Winkel,z=Abweichung"}, "--columns x=Winkel,z=Abweichung: z=Abweichung: unknown role"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args{"fit-profile", "own.csv", "--out", "out", "--json", "out.json"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    SCOPED_TRACE(c.message);
    const auto r = testing::runGearopt(args, dir.path());
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_EQ(r.err.rfind(c.message, 0), 0u) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out"));
    EXPECT_FALSE(fs::exists(dir / "out.json"));
  }
}

}  // namespace
}  // namespace gearopt

namespace gearopt {
namespace {

// `static` prints the ISO 21771 block for a fitted modification too: a fitted linear tip relief
// from tan 20° on KB-50-50's pinion starts at d_Ca = 150 mm (the reference diameter), exactly.
TEST(FittedDrawingSpec, StaticPrintsDcaAndCaForAFittedRelief) {
  testing::ScratchDir dir;
  std::string model = testing::readFile(testing::casePath("KB-50-50.yaml"));
  model += "modification:\n  pinion:\n    type: fitted\n    tip_start_roll_deg: 20.853958\n"
           "    tip_end_roll_deg: 27.16\n    tip_amount: 15\n    tip_exponent: 1\n";
  testing::writeFile(dir / "fitted.yaml", model);
  const auto r = testing::runGearopt({"static", "fitted.yaml", "--plots", "none", "--out", "out"}, dir.path());
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("Tip relief"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("start diameter d_Ca"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("150 mm"), std::string::npos) << r.out;  // 2 r_b √(1 + tan² 20°) = 150 mm
  EXPECT_NE(r.out.find("amount at the tip C_a"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace gearopt
