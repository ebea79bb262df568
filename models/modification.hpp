// Profile modifications as deviation curves δ(ε) ≥ 0 of a gear's own roll angle (MODEL.md §2).
#pragma once

#include <memory>
#include <variant>
#include <vector>

#include "models/gear_system.hpp"

namespace gearopt {

enum class ReliefShape { Linear, Parabolic1, Parabolic2 };

// Tip relief from startRoll to tipRoll: δ = A·f(u), u = (ε − ε_s)/(ε_tip − ε_s), with f(u) = u,
// u², or 1 − √(1 − u); u is clamped to [0, 1] (no relief below the start, A at and past the tip).
struct TipRelief {
  double startRoll = 0.0;
  double tipRoll = 0.0;
  double amount = 0.0;
  ReliefShape shape = ReliefShape::Linear;
  double at(double roll) const;
};

// Digitised chart: linear interpolation, linear extrapolation beyond the ends (the manual's
// "User-digitized profile").
struct PiecewiseLinearProfile {
  std::vector<double> roll;       // rad, strictly increasing
  std::vector<double> deviation;  // m
  double at(double roll) const;
};

// Any other smooth shape (root relief, fitted curves) implements this.
class DeviationCurve {
 public:
  virtual ~DeviationCurve() = default;
  virtual double at(double roll) const = 0;
};

struct NoDeviation {
  double at(double) const { return 0.0; }
};

using Deviation =
    std::variant<NoDeviation, TipRelief, PiecewiseLinearProfile, std::shared_ptr<const DeviationCurve>>;

double deviationAt(const Deviation& d, double roll);

// The deviations of both flanks, [0] pinion, [1] gear.
struct Modification {
  std::array<Deviation, 2> gear{NoDeviation{}, NoDeviation{}};
};

}  // namespace gearopt
