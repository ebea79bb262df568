#include "models/modification.hpp"

#include <algorithm>
#include <cmath>

namespace gearopt {

double TipRelief::at(double roll) const {
  if (roll <= startRoll || amount == 0.0) return 0.0;
  const double u = std::min(1.0, (roll - startRoll) / (tipRoll - startRoll));
  switch (shape) {
    case ReliefShape::Linear: return amount * u;
    case ReliefShape::Parabolic1: return amount * u * u;
    case ReliefShape::Parabolic2: return amount * (1.0 - std::sqrt(1.0 - u));
  }
  return 0.0;
}

double PiecewiseLinearProfile::at(double x) const {
  const std::size_t n = roll.size();
  if (n == 0) return 0.0;
  if (n == 1) return deviation[0];
  // Segment containing x, or the end segment for extrapolation.
  std::size_t i = static_cast<std::size_t>(std::upper_bound(roll.begin(), roll.end(), x) - roll.begin());
  i = std::clamp<std::size_t>(i, 1, n - 1);
  const double f = (x - roll[i - 1]) / (roll[i] - roll[i - 1]);
  return deviation[i - 1] + f * (deviation[i] - deviation[i - 1]);
}

double deviationAt(const Deviation& d, double roll) {
  struct Visitor {
    double roll;
    double operator()(const NoDeviation&) const { return 0.0; }
    double operator()(const TipRelief& t) const { return t.at(roll); }
    double operator()(const PiecewiseLinearProfile& p) const { return p.at(roll); }
    double operator()(const std::shared_ptr<const DeviationCurve>& c) const { return c ? c->at(roll) : 0.0; }
  };
  return std::visit(Visitor{roll}, d);
}

std::string_view modificationTypeName(ModificationType type) {
  switch (type) {
    case ModificationType::None: return "none";
    case ModificationType::Conventional: return "conventional";
    case ModificationType::Linear: return "linear";
    case ModificationType::Parabolic1: return "parabolic1";
    case ModificationType::Parabolic2: return "parabolic2";
    case ModificationType::Digitised: return "digitised";
    case ModificationType::Fitted: return "fitted";
  }
  return "none";
}

}  // namespace gearopt
