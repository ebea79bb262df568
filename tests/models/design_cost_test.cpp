// What a design costs (models/design_cost.hpp) on the contact-ratio-1.75 pair KB-50-50: a long
// tip relief puts the pair into single contact, which lowers the loaded contact ratio and the mean
// mesh stiffness, moves the gear-pair mode down and raises the fillet stress; the warnings say so.
#include "models/design_cost.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "tests/models/cases.hpp"

namespace gearopt {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Kb {
  GearSystem system = [] {
    GearSystem s = testing::loadCase("KB-50-50.yaml");
    s.pinion.material = {"case-hardened-MQ", 500e6, 1500e6};
    s.gear.material = s.pinion.material;
    return s;
  }();
  MeshGeometry geometry = buildGeometry(system);
  MeshTables tables = buildMeshTables(system, geometry);
};

// Linear relief from the pitch point (tan 20° = 20.854°) to the tip, `amount` m on both gears.
Modification pitchPointRelief(const MeshGeometry& g, double amount) {
  Modification m;
  m.gear[0] = TipRelief{20.854 * kDeg, g.pinion.tipRoll, amount, ReliefShape::Linear};
  m.gear[1] = TipRelief{20.854 * kDeg, g.gear.tipRoll, amount, ReliefShape::Linear};
  return m;
}

DesignCost costOf(const Kb& kb, const Modification& mod, const std::vector<double>& speeds) {
  const double torque = kb.system.torque;
  const StaticResult s = solveStatic(kb.tables, mod, torque);
  const StaticResult unmodified = solveStatic(kb.tables, Modification{}, torque);
  const DynamicMesh mesh = buildDynamicMesh(kb.tables, s, unmodified);
  const DriveTrain drive = buildDriveTrain(kb.system, kb.geometry, s.meanMeshStiffness, torque);
  std::vector<DynamicResult> band;
  for (const double rpm : speeds) band.push_back(solveDynamic(drive, mesh, rpm));
  return designCost(kb.system, kb.tables, s, band, torque);
}

TEST(DesignCost, LongReliefCostsContactRatioStiffnessAndRootStress) {
  const Kb kb;
  const std::vector<double> speeds{1000.0, 4400.0};
  const DesignCost none = costOf(kb, Modification{}, speeds);
  const DesignCost relieved = costOf(kb, pitchPointRelief(kb.geometry, 30e-6), speeds);
  // The design's own modes: those of the drive train with its own mean mesh stiffness.
  const auto f = naturalFrequencies(kb.system, kb.geometry, relieved.meanMeshStiffness);
  ASSERT_EQ(f.size(), relieved.modes.size());
  for (std::size_t i = 0; i < f.size(); ++i) EXPECT_NEAR(relieved.modes[i].frequency / f[i], 1.0, 1e-12);
  EXPECT_NEAR(relieved.resonanceSpeeds.back(), 60.0 * f.back() / 50.0, 1e-9);
  // Single contact: fewer loaded pairs, a softer mesh, a lower gear-pair mode, more root stress.
  EXPECT_LT(relieved.loadedContactRatio, none.loadedContactRatio - 0.2);
  EXPECT_LT(relieved.meanMeshStiffness, none.meanMeshStiffness);
  EXPECT_LT(relieved.modes.back().frequency, none.modes.back().frequency);
  EXPECT_GT(relieved.maxStaticFilletStress[0], none.maxStaticFilletStress[0] * (1.0 + kFilletStressRiseShare));
  EXPECT_GT(relieved.maxStaticToothLoad, none.maxStaticToothLoad);
  EXPECT_LT(relieved.staticSafety.bending[0], none.staticSafety.bending[0]);
  std::printf("KB-50-50 unmodified / relieved 30 um from the pitch point: loaded CR %.3f / %.3f, k %.4g / %.4g N/m, "
              "gear-pair mode %.1f / %.1f Hz, static root stress %.1f / %.1f MPa, sigma_H %.1f / %.1f MPa\n",
              none.loadedContactRatio, relieved.loadedContactRatio, none.meanMeshStiffness, relieved.meanMeshStiffness,
              none.modes.back().frequency, relieved.modes.back().frequency, none.maxStaticFilletStress[0] / 1e6,
              relieved.maxStaticFilletStress[0] / 1e6, none.staticContact.max / 1e6, relieved.staticContact.max / 1e6);
  EXPECT_NEAR(relieved.maxDynamicLoadFactor, relieved.maxDynamicToothLoad / relieved.transmittedLoad, 1e-15);
  EXPECT_TRUE(relieved.maxDynamicToothLoadRpm == 1000.0 || relieved.maxDynamicToothLoadRpm == 4400.0);
  EXPECT_GT(relieved.maxDynamicContactStress, 0.0);
  EXPECT_TRUE(std::isfinite(relieved.dynamicSafety.contact[1]));
  // The warnings: the root stress rise, named per gear with its share.
  const auto warnings = costWarnings(none, relieved, 50, 500.0, 4400.0);
  const auto rise = std::find_if(warnings.begin(), warnings.end(), [](const CostWarning& w) {
    return w.kind == CostWarningKind::FilletStressRise && !w.dynamic && w.gear == 0;
  });
  ASSERT_NE(rise, warnings.end());
  EXPECT_NEAR(rise->share, relieved.maxStaticFilletStress[0] / none.maxStaticFilletStress[0] - 1.0, 1e-12);
  EXPECT_TRUE(costWarnings(none, none, 50, 500.0, 4400.0).empty());
}

TEST(DesignCost, ResonanceMovingIntoTheBandIsWarned) {
  const Kb kb;
  const DesignCost none = costOf(kb, Modification{}, {});
  const DesignCost relieved = costOf(kb, pitchPointRelief(kb.geometry, 30e-6), {});
  // A band that ends between the relieved and the unmodified gear-pair resonances (h = 1).
  const double lower = relieved.resonanceSpeeds.back(), upper = none.resonanceSpeeds.back();
  ASSERT_LT(lower, upper);
  const auto warnings = costWarnings(none, relieved, 50, 500.0, 0.5 * (lower + upper));
  const auto moved = std::find_if(warnings.begin(), warnings.end(), [](const CostWarning& w) {
    return w.kind == CostWarningKind::ResonanceInBand && w.harmonic == 1 && w.modeKind == ModeKind::GearPair;
  });
  ASSERT_NE(moved, warnings.end());
  EXPECT_NEAR(moved->after, lower, 1e-9);
  EXPECT_NEAR(moved->before, upper, 1e-9);
}

}  // namespace
}  // namespace gearopt
