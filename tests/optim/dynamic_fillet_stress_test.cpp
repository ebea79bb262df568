// The dynamic-fillet-stress objective (issue 20): the larger of the two gears' max dynamic fillet
// stresses over the band; at a speed far below every resonance the mesh is quasi-static and the
// value is the static max fillet stress. The default dynamic objective is dynamic-load-factor.
#include <gtest/gtest.h>

#include <algorithm>

#include "optim/dynamic_objective.hpp"
#include "tests/models/cases.hpp"

namespace gearopt::optim {
namespace {

TEST(DynamicFilletStress, IsTheLargerGearsStressAndTheStaticOneAtLowSpeed) {
  ASSERT_EQ(parseObjective("dynamic-fillet-stress"), ObjectiveKind::DynamicFilletStress);
  EXPECT_EQ(objectiveName(ObjectiveKind::DynamicFilletStress), "dynamic-fillet-stress");
  EXPECT_TRUE(isDynamic(ObjectiveKind::DynamicFilletStress));
  EXPECT_EQ(kDefaultDynamicObjective, ObjectiveKind::DynamicLoadFactor);
  EXPECT_TRUE(isSelfNormalised(ObjectiveKind::DynamicFactor));
  EXPECT_FALSE(isSelfNormalised(ObjectiveKind::DynamicLoadFactor));

  const GearSystem system = testing::loadCase("TEST-1.yaml");
  const MeshGeometry geometry = buildGeometry(system);
  const MeshTables tables = buildMeshTables(system, geometry);
  const Modification mod = resolveModification(system, tables, system.torque);
  const StaticResult statics = solveStatic(tables, mod, system.torque);
  // 50 rpm: the mesh frequency 23 Hz, a 175th of the gear-pair mode (4040 Hz); its higher
  // harmonics still touch the 182 Hz shaft mode, so the loads sit within the dynamic factor's
  // distance from 1 (1.6 %) of the static ones, and so does the stress.
  DynamicObjective slow(ObjectiveKind::DynamicFilletStress, system, tables, system.torque, {50.0}, 1);
  const double value = slow(mod);
  const DynamicResult& r = slow.lastResults().front();
  EXPECT_EQ(value, std::max(r.maxDynamicFilletStress[0], r.maxDynamicFilletStress[1]));
  const double staticMax = std::max(statics.maxFilletStress[0], statics.maxFilletStress[1]);
  EXPECT_NEAR(value / staticMax, 1.0, std::max(2e-3, std::abs(r.dynamicFactor - 1.0) * 1.5));
  EXPECT_LT(r.dynamicFactor, 1.05);
  // Near the gear-pair resonance the root carries more.
  DynamicObjective resonant(ObjectiveKind::DynamicFilletStress, system, tables, system.torque, {8500.0}, 1);
  EXPECT_GT(resonant(mod), value);
}

}  // namespace
}  // namespace gearopt::optim
