// The drawing spec of a design (issue 20): per gear the tip relief as ISO 21771 states it (shape,
// C_a, d_Ca, L_Ca), the tolerance band it was evaluated on, the widest band that keeps the robust
// statistic under the study's target (optim/tolerance_synthesis.hpp), and the profile-tolerance
// (K-) chart of the relief as made inside that band: the least and the most material removed at
// each diameter of the active profile.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "models/relief_spec.hpp"
#include "optim/tolerance_synthesis.hpp"

namespace gearopt::optim {

struct GearDrawing {
  std::optional<ReliefSummary> relief;  // none: no tip relief on this flank
  ReliefShape shape = ReliefShape::Linear;
  bool fitted = false;                  // a fitted curve's tip relief
  GearTolerance evaluated;              // the band the design was evaluated on (± limits, SI)
  GearTolerance widest;                 // the synthesised band (± limits, SI)
  // The K-chart over the active profile (SAP to tip), at kChartPoints diameters.
  std::vector<double> diameter;  // m
  std::vector<double> roll;      // rad
  ReliefEnvelope envelope;       // nominal, lower, upper (m) at `roll`
};

struct DrawingSpec {
  std::array<GearDrawing, 2> gear;
  ToleranceSynthesis synthesis;  // how the widest band was found (target, λ, statistic)
};

inline constexpr int kChartPoints = 101;

// `design` as drawn, `evaluated` the study's tolerances, `synthesis` its result for the design.
DrawingSpec drawingSpec(const Modification& design, const MeshGeometry& geometry, const ToleranceSettings& evaluated,
                        const ToleranceSynthesis& synthesis);

}  // namespace gearopt::optim
