// The tooth deflections of a helical face by a route independent of the slices' tables (tests of
// models/helical_static.hpp and of optim's default bounds): the virtual spur pair of the normal
// section built from its own geometry, read at the height of a transverse contact, over cos β_b
// (the slices' mapping: docs/helical.md, "Deflections of a helical face").
#pragma once

#include <cmath>

#include "models/helical_static.hpp"

namespace gearopt::testing {

// The normal section of `s` as a spur pair of face width `width`, its tables from its own geometry
// (no mapping), its load check off (the face's is the slices').
inline MeshTables normalSectionTables(const GearSystem& s, double width) {
  GearSystem v = sliceSystem(normalSection(s), width);
  v.face = FaceSpec{};
  v.allowImplausible = true;
  return buildMeshTables(v, buildGeometry(v));
}

// Tooth i's deflection under `load` (N) where the transverse tooth `tooth`'s flank is at roll
// `roll`: the virtual tooth's at the same height over its reference circle, over cos β_b.
inline double normalSectionToothDeflection(const MeshTables& vt, int i, const ToothGeometry& tooth, double roll,
                                           double load, double cosBaseHelix) {
  const ToothGeometry& virt = i == 0 ? vt.geometry.pinion : vt.geometry.gear;
  const double height = tooth.baseRadius * std::sqrt(1.0 + roll * roll) - 0.5 * tooth.teeth * tooth.module;
  const double r = 0.5 * virt.teeth * virt.module + height;
  const double virtualRoll = std::sqrt(r * r / (virt.baseRadius * virt.baseRadius) - 1.0);
  return toothDeflectionAtRoll(vt, i, virtualRoll, load) / cosBaseHelix;
}

// Both teeth's at the transverse contact s (m on the transverse line of action `g`).
inline double normalSectionPairDeflection(const MeshTables& vt, const MeshGeometry& g, double s, double load,
                                          double cosBaseHelix) {
  return normalSectionToothDeflection(vt, 0, g.pinion, g.pinionRoll(s), load, cosBaseHelix) +
         normalSectionToothDeflection(vt, 1, g.gear, g.gearRoll(s), load, cosBaseHelix);
}

// The pitch point's s on the transverse line of action.
inline double pitchPointS(const MeshGeometry& g) { return g.pinion.baseRadius * std::tan(g.operatingPressureAngle); }

}  // namespace gearopt::testing
