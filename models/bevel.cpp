#include "models/bevel.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "models/gear_system.hpp"

namespace gearopt {

BevelGeometry tredgoldSlices(const BevelPair& p) {
  constexpr double kPi = std::numbers::pi;
  if (p.pinionTeeth < 5) throw ModelError("bevel.pinion_teeth", "fewer than 5 teeth", {}, {{{"bevel.pinion_teeth"}, "at least 5", {}}});
  if (p.gearTeeth < 5) throw ModelError("bevel.gear_teeth", "fewer than 5 teeth", {}, {{{"bevel.gear_teeth"}, "at least 5", {}}});
  if (!(p.shaftAngle > 0.0 && p.shaftAngle < kPi)) {
    throw ModelError("bevel.shaft_angle_deg", "shaft angle {0} outside 0° to 180°", {angleValue(p.shaftAngle)},
                     {{{"bevel.shaft_angle_deg"}, "an angle between 0° and 180°", {}}});
  }
  if (p.slices < 1) throw ModelError("bevel.slices", "no slices", {}, {{{"bevel.slices"}, "at least 1", {}}});
  BevelGeometry g;
  const double z1 = p.pinionTeeth, z2 = p.gearTeeth;
  g.pinionPitchAngle = std::atan2(std::sin(p.shaftAngle), z2 / z1 + std::cos(p.shaftAngle));
  g.gearPitchAngle = p.shaftAngle - g.pinionPitchAngle;
  g.outerConeDistance = p.outerModule * z1 / (2.0 * std::sin(g.pinionPitchAngle));
  if (!(p.faceWidth > 0.0 && p.faceWidth < g.outerConeDistance)) {
    throw ModelError("bevel.face_width", "face width {0} is not below the outer cone distance {1}",
                     {lengthValue(p.faceWidth), lengthValue(g.outerConeDistance)},
                     {{{"bevel.face_width"}, "a face width below {0} (a third of it is usual)",
                       {lengthValue(g.outerConeDistance)}}});
  }
  const double zv1 = z1 / std::cos(g.pinionPitchAngle), zv2 = z2 / std::cos(g.gearPitchAngle);
  const double x1 = p.pinionProfileShift, x2 = -p.pinionProfileShift;
  const double backlashAtHeel = p.outerNormalBacklash / std::cos(p.pressureAngle);
  std::vector<BevelSliceSpec> split = p.explicitSlices;
  if (split.empty()) {
    for (int j = 0; j < p.slices; ++j) {
      const double width = p.faceWidth / p.slices;
      split.push_back({p.outerModule * (g.outerConeDistance - width * (j + 0.5)) / g.outerConeDistance, width});
    }
  }
  const double innerEnd = g.outerConeDistance - p.faceWidth;
  for (std::size_t j = 0; j < split.size(); ++j) {
    const BevelSliceSpec& given = split[j];
    TredgoldSlice s;
    s.coneDistance = g.outerConeDistance * given.module / p.outerModule;
    s.module = given.module;
    s.faceWidth = given.faceWidth;
    const std::string key = "slices.module[" + std::to_string(j) + "]";
    if (!(given.module > 0.0 && given.faceWidth > 0.0) || s.coneDistance + 0.5 * given.faceWidth > g.outerConeDistance * (1.0 + 1e-9) ||
        s.coneDistance - 0.5 * given.faceWidth < innerEnd * (1.0 - 1e-9)) {
      throw ModelError(key, "slice {0} (module {1}, width {2}) does not lie on the face, cone distances {3} to {4}",
                       {plainValue(static_cast<double>(j)), lengthValue(given.module), lengthValue(given.faceWidth),
                        lengthValue(innerEnd), lengthValue(g.outerConeDistance)},
                       {{{key, "slices.face_width[" + std::to_string(j) + "]"},
                         "a module m and width w with R_e m/m_e ± w/2 inside the face", {}}});
    }
    s.pinionVirtualTeeth = zv1;
    s.gearVirtualTeeth = zv2;
    s.pinionTipDiameter = s.module * (zv1 + 2.0 * (p.addendum + x1));
    s.gearTipDiameter = s.module * (zv2 + 2.0 * (p.addendum + x2));
    s.pinionRootDiameter = s.module * (zv1 - 2.0 * (p.addendum + p.clearance - x1));
    s.gearRootDiameter = s.module * (zv2 - 2.0 * (p.addendum + p.clearance - x2));
    s.backlash = backlashAtHeel * s.coneDistance / g.outerConeDistance;
    g.slices.push_back(s);
  }
  return g;
}

GearSystem bevelEquivalentSpur(const GearSystem& system, const BevelGeometry& g, double module, double width,
                               double backlash) {
  const BevelPair& p = system.bevel;
  const double zv1 = p.pinionTeeth / std::cos(g.pinionPitchAngle);
  const double zv2 = p.gearTeeth / std::cos(g.gearPitchAngle);
  const int z1 = static_cast<int>(std::lround(zv1)), z2 = static_cast<int>(std::lround(zv2));
  // m/m′: the bevel's proportions, in lengths of m, in modules of m′.
  const double scale = static_cast<double>(z1 + z2) / (zv1 + zv2);
  GearSystem s = system;
  s.bevel = BevelPair{};
  s.cutterType = CutterType::Hob;
  s.hobOffset = 0.0;
  s.hobOffsetUsed = false;
  s.module = module / scale;
  s.pressureAngle = p.pressureAngle;
  s.cutterProfileShift = 0.0;
  s.cutterTeeth = 0;
  const double shift[2] = {p.pinionProfileShift, -p.pinionProfileShift};
  const int teeth[2] = {z1, z2};
  GearSpec* gears[2] = {&s.pinion, &s.gear};
  for (int i = 0; i < 2; ++i) {
    GearSpec& gear = *gears[i];
    gear.teeth = teeth[i];
    gear.outsideDiameter = 0.0;  // from the addendum and the shift
    gear.cutterAddendum = p.addendum * scale;
    gear.clearance = p.clearance * scale;
    gear.cutterEdgeRadius = p.edgeRadius * scale;
    gear.profileShift = shift[i] * scale;
  }
  s.faceWidth = width;
  s.backlash = backlash;
  s.extendedCenterDistance = false;
  s.centerDistanceExtension = 0.0;
  s.centerDistance = 0.0;
  s.torque = system.torque / std::cos(g.pinionPitchAngle);
  return s;
}

GearSystem bevelMeanSpur(const GearSystem& system, const BevelGeometry& g) {
  const BevelPair& p = system.bevel;
  const double mean = g.outerConeDistance - 0.5 * p.faceWidth;
  const double backlash = p.outerNormalBacklash / std::cos(p.pressureAngle) * mean / g.outerConeDistance;
  return bevelEquivalentSpur(system, g, p.outerModule * mean / g.outerConeDistance, p.faceWidth, backlash);
}

void requireNoBevel(const BevelPair& pair) {
  if (!pair.active()) return;
  throw ModelError("bevel.pinion_teeth",
                   "a straight bevel pair is solved on its Tredgold slices, which this computation does not use yet",
                   {}, {{{"bevel.pinion_teeth"}, "a spur model, or the bevel static solution (models/bevel_mesh.hpp)", {}}});
}

}  // namespace gearopt
