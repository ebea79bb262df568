// The drawing spec of a flank's tip relief as ISO 21771 states it — the start diameter d_Ca, the
// length L_Ca along the path of contact from the tip and the amount C_a at the tip — for every
// shape that has one: the drawn tip reliefs (linear, parabolic, conventional: reliefSummary) and a
// fitted tip-root curve with a tip relief (its start, where the relief's line meets the involute,
// and its value at the tooth's tip; the fitted blend rounds the corner over ±blend/2).
#pragma once

#include <optional>

#include "models/static_analysis.hpp"

namespace gearopt {

std::optional<ReliefSummary> drawingRelief(const ToothGeometry& tooth, const Deviation& deviation);

}  // namespace gearopt
