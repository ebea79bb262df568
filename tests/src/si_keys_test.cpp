// --set (and the Python module's set=) takes the SI keys the JSON documents return (issue 20):
// modification.pinion.amount_m = 2.54e-5 on a metric model is its amount 25.4 µm, so a relief a
// search returns in metres can be fed back as it is; a suffix that is not the key's unit is an
// unknown key, never a silent reading in the model's units.
#include <gtest/gtest.h>

#include <cstdio>

#include <nlohmann/json.hpp>

#include "tests/src/test_support.hpp"

namespace gearopt {
namespace {

using nlohmann::json;

std::string exact(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

json staticJson(const testing::ScratchDir& dir, const std::string& model, const std::vector<std::string>& sets,
                const std::string& name) {
  std::vector<std::string> args{"static", model, "--quiet", "--plots", "none", "--out", name, "--json", name + ".json"};
  for (const auto& s : sets) {
    args.push_back("--set");
    args.push_back(s);
  }
  const auto r = testing::runGearopt(args, dir.path());
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return json::parse(testing::readFile(dir / (name + ".json")));
}

TEST(SiKeys, SiValuesAreConvertedIntoTheModelsUnits) {
  testing::ScratchDir dir;
  const std::string metric = testing::casePath("TEST-1-metric.yaml").string();  // amounts 25.4 µm
  const json file = staticJson(dir, metric, {"modification.pinion.amount=30", "modification.gear.amount=30"}, "a");
  const json si = staticJson(dir, metric, {"modification.pinion.amount_m=3e-5", "modification.gear.amount_m=3e-5"}, "b");
  EXPECT_EQ(si["ste_ptp_m"], file["ste_ptp_m"]);
  const std::string english = testing::casePath("TEST-1.yaml").string();  // in, psi, lb·in
  const json e1 = staticJson(dir, english, {"operating.torque=500", "pinion.youngs_modulus=29e6"}, "c");
  const json e2 = staticJson(dir, english,
                             {"operating.torque_Nm=" + exact(500 * 0.112984829027617),
                              "pinion.youngs_modulus_Pa=" + exact(29e6 * 6894.757293168361)},
                             "d");
  // The conversion's own rounding (15 significant digits) moves the PTP STE by far less than 1e-9.
  EXPECT_NEAR(e2["ste_ptp_m"].get<double>() / e1["ste_ptp_m"].get<double>(), 1.0, 1e-9);
}

TEST(SiKeys, WrongSuffixOrValueIsRefusedLoudly) {
  testing::ScratchDir dir;
  const std::string metric = testing::casePath("TEST-1-metric.yaml").string();
  for (const auto& [set, phrase] : std::vector<std::pair<std::string, std::string>>{
           {"modification.pinion.amount_Pa=1", "modification.pinion.amount_Pa = 1: unknown key"},
           {"pinion.teeth_m=0.1", "pinion.teeth_m = 0.1: unknown key"},
           {"modification.pinion.amount_m=abc", "modification.pinion.amount_m = abc: not a number"}}) {
    SCOPED_TRACE(set);
    const auto r = testing::runGearopt({"static", metric, "--set", set, "--out", "out"}, dir.path());
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_NE(r.err.find(phrase), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace gearopt
