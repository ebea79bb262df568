#include "models/modification.hpp"

#include <algorithm>
#include <cmath>

namespace gearopt {

namespace {
// A·f(u) for the relief shapes (MODEL.md §2), as TipRelief::at (inline in the header) writes them.
double reliefShape(ReliefShape shape, double amount, double u) {
  switch (shape) {
    case ReliefShape::Linear: return amount * u;
    case ReliefShape::Parabolic1: return amount * u * u;
    case ReliefShape::Parabolic2: return amount * (1.0 - std::sqrt(1.0 - u));
  }
  return amount * u;
}
}  // namespace

double RootRelief::at(double roll) const {
  if (roll >= startRoll || amount == 0.0) return 0.0;
  const double u = std::min(1.0, (startRoll - roll) / (startRoll - formRoll));
  return reliefShape(shape, amount, u);
}

const TipRelief* tipReliefOf(const Deviation& d) {
  if (const auto* t = std::get_if<TipRelief>(&d)) return t;
  if (const auto* p = std::get_if<ProfileRelief>(&d)) return &p->tip;
  return nullptr;
}

TipRelief* tipReliefOf(Deviation& d) {
  if (auto* t = std::get_if<TipRelief>(&d)) return t;
  if (auto* p = std::get_if<ProfileRelief>(&d)) return &p->tip;
  return nullptr;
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
    double operator()(const ProfileRelief& p) const { return p.at(roll); }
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
