// Straight bevel gears as Tredgold slices: the published 32:32 split (issue 22).
#include "models/bevel.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "models/gear_system.hpp"

namespace gearopt {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

BevelPair published() {
  BevelPair p;
  p.pinionTeeth = 32;
  p.gearTeeth = 32;
  p.shaftAngle = 90.0 * kDeg;
  p.outerModule = 6e-3;
  p.faceWidth = 30e-3;
  p.pressureAngle = 20.0 * kDeg;
  p.slices = 3;
  return p;
}

// The published case: 32:32 at 90°, m_e 6 mm, b 30 mm, three slices of 10 mm, all with 45.25
// virtual teeth, tip diameters 273.08 / 252.2 / 231.3 mm, root diameters 247.08 / 228.2 /
// 209.3 mm: within 0.1 mm (the issue's; the published values carry two to three decimals of a mm).
TEST(Tredgold, PublishedSlicesOfThe32To32Pair) {
  const BevelGeometry g = tredgoldSlices(published());
  EXPECT_NEAR(g.pinionPitchAngle, 45.0 * kDeg, 1e-12);
  EXPECT_NEAR(g.gearPitchAngle, 45.0 * kDeg, 1e-12);
  EXPECT_NEAR(g.outerConeDistance, 6e-3 * 32 / (2 * std::sin(45.0 * kDeg)), 1e-15);
  ASSERT_EQ(g.slices.size(), 3u);
  const double tip[3] = {273.08e-3, 252.2e-3, 231.3e-3};
  const double root[3] = {247.08e-3, 228.2e-3, 209.3e-3};
  const double module[3] = {5.7e-3, 5.3e-3, 4.8e-3};  // published, rounded down
  for (std::size_t j = 0; j < 3; ++j) {
    const TredgoldSlice& s = g.slices[j];
    EXPECT_NEAR(s.pinionVirtualTeeth, 45.25, 0.005) << j;  // 32/cos 45° = 45.255
    EXPECT_EQ(s.gearVirtualTeeth, s.pinionVirtualTeeth);
    EXPECT_NEAR(s.faceWidth, 10e-3, 1e-15);
    EXPECT_NEAR(s.pinionTipDiameter, tip[j], 0.1e-3) << j;
    EXPECT_NEAR(s.gearTipDiameter, tip[j], 0.1e-3) << j;
    EXPECT_NEAR(s.pinionRootDiameter, root[j], 0.1e-3) << j;
    EXPECT_NEAR(s.gearRootDiameter, root[j], 0.1e-3) << j;
    EXPECT_GE(s.module, module[j]);            // the published modules are rounded down ...
    EXPECT_LT(s.module, module[j] + 0.1e-3);   // ... to 0.1 mm
  }
  // The slices' pitch radii lie on the pitch cone: r = R sin δ = (m z_v/2) cos δ.
  for (const TredgoldSlice& s : g.slices) {
    EXPECT_NEAR(0.5 * s.module * 32, s.coneDistance * std::sin(g.pinionPitchAngle), 1e-15);
  }
}

TEST(Tredgold, ShaftAngleAndRatioSetThePitchAngles) {
  BevelPair p = published();
  p.gearTeeth = 64;
  const BevelGeometry g = tredgoldSlices(p);
  EXPECT_NEAR(std::tan(g.pinionPitchAngle), 0.5, 1e-12);  // 90°: tan δ₁ = z₁/z₂
  EXPECT_NEAR(g.pinionPitchAngle + g.gearPitchAngle, 90.0 * kDeg, 1e-12);
  EXPECT_NEAR(g.slices[0].gearVirtualTeeth, 64.0 / std::cos(g.gearPitchAngle), 1e-9);
  p.shaftAngle = 60.0 * kDeg;
  const BevelGeometry h = tredgoldSlices(p);
  EXPECT_NEAR(h.pinionPitchAngle + h.gearPitchAngle, 60.0 * kDeg, 1e-12);
  // Both gears' pitch cones share the cone distance: z₁/sin δ₁ = z₂/sin δ₂.
  EXPECT_NEAR(32.0 / std::sin(h.pinionPitchAngle), 64.0 / std::sin(h.gearPitchAngle), 1e-9);
}

TEST(Tredgold, ImpossiblePairsNameTheirKey) {
  BevelPair p = published();
  p.faceWidth = 0.2;
  try {
    tredgoldSlices(p);
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_EQ(e.field(), "bevel.face_width");
  }
  p = published();
  p.slices = 0;
  EXPECT_THROW(tredgoldSlices(p), ModelError);
}

}  // namespace
}  // namespace gearopt
