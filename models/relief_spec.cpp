#include "models/relief_spec.hpp"

#include <cmath>
#include <memory>

#include "models/fitted_profile.hpp"

namespace gearopt {

std::optional<ReliefSummary> drawingRelief(const ToothGeometry& tooth, const Deviation& deviation) {
  if (std::holds_alternative<TipRelief>(deviation)) return reliefSummary(tooth, deviation);
  const auto* curve = std::get_if<std::shared_ptr<const DeviationCurve>>(&deviation);
  if (!curve || !*curve) return std::nullopt;
  const auto* fitted = dynamic_cast<const TipRootProfile*>(curve->get());
  if (!fitted || !(fitted->tip().amount > 0.0)) return std::nullopt;
  const double start = fitted->tip().startRoll;
  return ReliefSummary{start, 2.0 * tooth.baseRadius * std::sqrt(1.0 + start * start),
                       tooth.baseRadius * (tooth.tipRoll - start), fitted->at(tooth.tipRoll)};
}

}  // namespace gearopt
