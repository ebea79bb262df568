// Sliced meshes for the slice tests and benchmarks (models/slices.hpp).
#pragma once

#include <memory>
#include <vector>

#include "models/slices.hpp"
#include "tests/models/cases.hpp"

namespace gearopt::testing {

// Linear tip relief of `amount` on both gears from each one's first transition point.
inline Modification tipReliefFromTransition(const MeshGeometry& g, double amount) {
  Modification m;
  m.gear[0] = TipRelief{g.pinion.firstTransitionRoll, g.pinion.tipRoll, amount, ReliefShape::Linear};
  m.gear[1] = TipRelief{g.gear.firstTransitionRoll, g.gear.tipRoll, amount, ReliefShape::Linear};
  return m;
}

// The straight bevel pair of issue 22 by Tredgold's back cone: 32:32 teeth, outer module 6 mm,
// face 30 mm in three slices of 10 mm, each the spur pair of 45 virtual teeth (32 / cos 45°) with
// the module at its mid cone distance (5.78, 5.34, 4.89 mm, MODEL.md §9), 20°, steel, 317 N·m;
// the rest of the model from configs/gears/SI-27-35.yaml with Cornell's foundation. `mods` gets
// each slice's relief: 15 µm linear from the first transition points. (The bevel input keys are
// issue 22's.)
inline SlicedMesh tredgoldBevelSlices(SliceTableCache& cache, std::vector<Modification>& mods) {
  GearSystem base = loadCase("SI-27-35.yaml");
  base.foundation = Foundation::Cornell;
  base.pinion.boreRadius = base.gear.boreRadius = 0.0;
  base.pinion.teeth = base.gear.teeth = 45;
  base.faceWidth = 0.030;
  base.torque = 317.0;
  std::vector<std::shared_ptr<const MeshTables>> slices;
  mods.clear();
  for (const double module : {5.78e-3, 5.34e-3, 4.89e-3}) {
    GearSystem s = base;
    s.module = module;
    slices.push_back(cache.tables(sliceSystem(s, 0.010)));
    mods.push_back(tipReliefFromTransition(slices.back()->geometry, 15e-6));
  }
  return buildSlicedMesh(slices);
}

}  // namespace gearopt::testing
