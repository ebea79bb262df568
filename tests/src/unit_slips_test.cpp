// The unit slips of a metric (and english) user that used to run silently (issue 20): relief
// amounts far below any manufacturable relief or beyond any tooth deflection, inertias far from
// the gear's own solid disc, backlash and viscosity in the wrong unit. Each stops with exit 2,
// the key, the value in the model's unit and the likely unit, nothing written; the deliberate
// study runs with allow_implausible.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/src/test_support.hpp"

namespace gearopt {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;

struct Slip {
  std::string model;
  std::string set;
  std::string message;  // after "--set KEY=VALUE: "
};

TEST(UnitSlips, ReliefInertiaBacklashAndViscosityStopWithTheLikelyUnit) {
  ScratchDir dir;
  const std::string metric = testing::casePath("TEST-1-metric.yaml").string();
  const std::string kb = testing::casePath("KB-50-50.yaml").string();
  const std::string english = testing::casePath("TEST-1.yaml").string();
  const std::vector<Slip> slips = {
      // mm meant, µm read: C_a 0.015 µm.
      {metric, "modification.pinion.amount=0.015",
       "modification.pinion.amount = 0.015 µm: implausible for a tip relief: far below any manufacturable relief "
       "(0.5 µm and up) (expected about 15 µm; mm entered?)"},
      // An english model given micrometres: 25 in of relief.
      {english, "modification.gear.amount=25",
       "modification.gear.amount = 25 in: implausible for a tip relief of a gear of diametral pitch 8 1/in: above "
       "any tooth deflection (200 modules) (expected about 0.0009843 in; µm entered?)"},
      // kg·mm² meant: a 4 Hz gear-pair mode.
      {kb, "pinion.inertia=7800",
       "pinion.inertia = 7800 kg·m²: implausible for a gear of 50 teeth of module 3 mm: 9.996e5 times its solid "
       "steel disc of the reference diameter and face width (0.007803 kg·m²) (expected about 0.0078 kg·m²; kg·mm² "
       "entered?)"},
      // lb·in² (weight-based) for lb·in·s²: 386 times too much.
      {english, "gear.inertia=2.293",
       "gear.inertia = 2.293 lb·in·s²: implausible for a gear of 28 teeth of diametral pitch 8 1/in: 847.6 times its "
       "solid steel disc of the reference diameter and face width (0.002705 lb·in·s²) (expected about 0.005939 "
       "lb·in·s²; lb·in² entered?)"},
      {kb, "mesh.backlash=100",
       "mesh.backlash = 100 mm: implausible for a gear of module 3 mm: 33.33 modules (expected about 0.1 mm; µm "
       "entered?)"},
      {kb, "operating.lubricant_viscosity_cp=0.01",
       "operating.lubricant_viscosity_cp = 0.01 cP: implausible for a lubricant (expected about 10 cP; Pa·s entered?)"},
  };
  for (const Slip& s : slips) {
    SCOPED_TRACE(s.set);
    const auto run = testing::runGearopt({"static", s.model, "--set", s.set, "--out", "out", "--json", "out/s.json"},
                                         dir.path());
    EXPECT_EQ(run.exitCode, 2) << run.err;
    EXPECT_EQ(run.err, "--set " + s.set + ": " + s.message + "\n");
    EXPECT_FALSE(fs::exists(dir / "out"));  // nothing written
  }
  // The same values on purpose: allow_implausible runs them (exit 0).
  for (const Slip& s : {slips[0], slips[4]}) {
    SCOPED_TRACE(s.set);
    const auto run = testing::runGearopt({"static", s.model, "--set", s.set, "--set", "solution.allow_implausible=true",
                                          "--quiet", "--plots", "none", "--out", "allowed"},
                                         dir.path());
    EXPECT_EQ(run.exitCode, 0) << run.err;
  }
}

TEST(UnitSlips, ModelFileLineIsNamed) {
  // In a file the message names FILE:LINE of the key.
  ScratchDir dir;
  std::string text = testing::readFile(testing::casePath("KB-50-50.yaml"));
  const std::string from = "inertia: 7.803e-3      # kg·m², solid disc of the pitch diameter (see above)";
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "inertia: 7803");
  testing::writeFile(dir / "kb.yaml", text);
  const auto run = testing::runGearopt({"static", "kb.yaml", "--quiet"}, dir.path());
  EXPECT_EQ(run.exitCode, 2) << run.err;
  EXPECT_NE(run.err.find("kb.yaml:18: pinion.inertia = 7803 kg·m²: implausible"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("kg·mm² entered?"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace gearopt
