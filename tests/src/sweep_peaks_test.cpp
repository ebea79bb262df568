// The sweep names its peaks (issue 20): on KB-50-50 at 340 N·m the highest peak of the dynamic
// factor, near 1000 rpm, is the gear-pair mode met by the 5th mesh harmonic and the one near
// 850 rpm the 6th — harmonics the STE carries (here 1 … 7 carry at least 1 % of its power), which
// a fixed list of 1 … 4 never named. The JSON lists the harmonics and the peaks, the summary says
// them in words.
#include <gtest/gtest.h>

#include <map>

#include <nlohmann/json.hpp>

#include "tests/src/test_support.hpp"

namespace gearopt {
namespace {

using nlohmann::json;

TEST(SweepPeaks, KbPairPeaksAreTheGearPairModeMetByTheFifthAndSixthHarmonics) {
  testing::ScratchDir dir;
  const auto r = testing::runGearopt({"sweep", testing::casePath("KB-50-50.yaml").string(), "--from", "750", "--to",
                                      "1150", "--step", "50", "--out", "out", "--plots", "none", "--json", "sweep.json"},
                                     dir.path());
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json j = json::parse(testing::readFile(dir / "sweep.json"));
  bool fifth = false, sixth = false;
  for (const json& h : j["ste_harmonics"]) {
    fifth = fifth || h["harmonic"] == 5;
    sixth = sixth || h["harmonic"] == 6;
  }
  ASSERT_TRUE(fifth && sixth) << j["ste_harmonics"];
  std::map<int, double> at;  // harmonic → peak speed
  for (const json& p : j["peaks"]) {
    if (!p["attributed"].get<bool>()) continue;
    EXPECT_EQ(p["mode_kind"], "gear-pair");
    at[p["harmonic"].get<int>()] = p["rpm"].get<double>();
    // The named resonance: 60 f_n/(h N₁) of the model's own gear-pair mode.
    const double f = p["natural_frequency_Hz"];
    EXPECT_NEAR(p["resonance_rpm"].get<double>(), 60.0 * f / (p["harmonic"].get<int>() * 50), 1e-9);
  }
  ASSERT_TRUE(at.count(5) && at.count(6)) << j["peaks"];
  // Within the 6 % attribution band of 60·4273/(5·50) = 1025 rpm and 60·4273/(6·50) = 855 rpm.
  EXPECT_NEAR(at[5], 1025.0, 0.06 * 1025.0);
  EXPECT_NEAR(at[6], 855.0, 0.06 * 855.0);
  EXPECT_NE(r.out.find("met by mesh harmonic 5"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace gearopt
