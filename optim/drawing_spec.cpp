#include "optim/drawing_spec.hpp"

#include <cmath>
#include <memory>

namespace gearopt::optim {

DrawingSpec drawingSpec(const Modification& design, const MeshGeometry& geometry, const ToleranceSettings& evaluated,
                        const ToleranceSynthesis& synthesis) {
  DrawingSpec spec;
  spec.synthesis = synthesis;
  for (std::size_t g = 0; g < 2; ++g) {
    const ToothGeometry& tooth = g == 0 ? geometry.pinion : geometry.gear;
    GearDrawing& d = spec.gear[g];
    d.relief = drawingRelief(tooth, design.gear[g]);
    if (const auto* tip = std::get_if<TipRelief>(&design.gear[g])) d.shape = tip->shape;
    d.fitted = d.relief && !std::holds_alternative<TipRelief>(design.gear[g]);
    d.evaluated = evaluated.gear[g];
    d.widest = synthesis.band.gear[g];
    for (int i = 0; i < kChartPoints; ++i) {
      const double roll = tooth.sapRoll + (tooth.tipRoll - tooth.sapRoll) * i / (kChartPoints - 1);
      d.roll.push_back(roll);
      d.diameter.push_back(2.0 * tooth.baseRadius * std::sqrt(1.0 + roll * roll));
    }
    d.envelope = reliefEnvelope(design, synthesis.band, geometry, static_cast<int>(g), d.roll);
  }
  return spec;
}

}  // namespace gearopt::optim
