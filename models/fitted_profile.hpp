// Smooth deviation curves fitted to profile charts (gearopt fit-profile): tip and root relief of
// free exponent, and a natural cubic spline. Pure math; both are DeviationCurves, so the static
// and dynamic evaluators use them like any other modification.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "models/gear_system.hpp"
#include "models/modification.hpp"

namespace gearopt {

// The C¹ ramp that blends a relief's start, centred on it: 0 for x ≤ −w/2, (x + w/2)²/(2w) on
// [−w/2, w/2], x beyond. Value and slope are continuous at ±w/2, so a linear relief (exponent 1)
// has no kink at its start; beyond w/2 the ramp is x itself, so the relief's line (or power law)
// meets the involute exactly at its start, x = 0. (A ramp that began at the start, x²/(2w) up to
// w and x − w/2 beyond, put that line's corner w/2 later: fitted to a sharp-cornered chart, its
// start came out w/2 early.) Templated so Ceres' Jets differentiate it (the branches compare
// values, not derivatives).
template <typename T>
T blendedRamp(const T& x, double width) {
  if (width <= 0.0) return x > T(0.0) ? x : T(0.0);
  const T shifted = x + T(0.5 * width);
  if (!(shifted > T(0.0))) return T(0.0);
  if (shifted < T(width)) return shifted * shifted / (2.0 * width);
  return x;
}

// One relief term: δ = A·(r(x)/r(x_end))^p with r the blended ramp, x the roll-angle distance
// past the start (ε − ε_s for tip relief, ε_s − ε for root relief) and x_end the same distance
// at the roll angle where the relief reaches its amount A. Zero before the blend (w/2 before the
// start); beyond x_end the power law continues. The ratio is invariant under a common scaling of x, x_end and w, so
// the fitter may evaluate it in normalised roll angles.
template <typename T>
T reliefTerm(const T& x, const T& xEnd, const T& amount, const T& exponent, double width) {
  const T r = blendedRamp(x, width);
  if (!(r > T(0.0))) return T(0.0);  // also keeps log(0) out of the exponent's derivative
  const T rEnd = blendedRamp(xEnd, width);
  if (!(rEnd > T(0.0))) return T(0.0);
  using std::pow;
  return amount * pow(r / rEnd, exponent);
}

// Tip relief rising towards higher roll angles plus root relief rising towards lower ones.
template <typename T>
T tipRootDeviation(const T& roll, const T& tipStart, const T& tipEnd, const T& tipAmount, const T& tipExponent,
                   const T& rootStart, const T& rootEnd, const T& rootAmount, const T& rootExponent,
                   double blendWidth) {
  return reliefTerm(T(roll - tipStart), T(tipEnd - tipStart), tipAmount, tipExponent, blendWidth) +
         reliefTerm(T(rootStart - roll), T(rootStart - rootEnd), rootAmount, rootExponent, blendWidth);
}

// The parametric fitted shape in SI (rad, m).
class TipRootProfile final : public DeviationCurve {
 public:
  TipRootProfile(const FittedRelief& tip, const FittedRelief& root, double blendWidth)
      : tip_(tip), root_(root), blendWidth_(blendWidth) {}
  double at(double roll) const override;

  const FittedRelief& tip() const { return tip_; }
  const FittedRelief& root() const { return root_; }
  double blendWidth() const { return blendWidth_; }

 private:
  FittedRelief tip_;
  FittedRelief root_;
  double blendWidth_;
};

// Second derivatives M of the natural cubic spline through (knots, values) (M = 0 at both
// ends); knots strictly increasing, at least 2.
std::vector<double> naturalSplineSecondDerivatives(const std::vector<double>& knots, const std::vector<double>& values);

// A natural cubic spline through (knot, value) pairs: cubic between knots, C², zero curvature at
// the end knots and linear beyond them (the continuation that keeps C²; the manual's digitised
// profiles extrapolate linearly too). It is the cubic B-spline on these knots with natural end
// conditions, held by its values at the knots so a model file stays readable.
class CubicSplineProfile final : public DeviationCurve {
 public:
  CubicSplineProfile(std::vector<double> knots, std::vector<double> values);
  double at(double roll) const override;

  const std::vector<double>& knots() const { return knots_; }
  const std::vector<double>& values() const { return values_; }

 private:
  std::vector<double> knots_;   // rad, strictly increasing
  std::vector<double> values_;  // m
  std::vector<double> second_;  // d²δ/dε² at the knots
};

// The evaluator's curve for a `fitted` modification spec.
std::shared_ptr<const DeviationCurve> fittedDeviation(const FittedModification& fitted);

// ---- Parameter vectors: sampling a fitted modification's covariance -------------------------
// A robust study draws x ~ N(fittedParameterValues(m), m.covariance.matrix) and evaluates
// withFittedParameters(m, m.covariance.parameters, x). Names are model keys, values SI (rad, m).

// Every parameter the shape has: the six tip-root ones (tip_start_roll_deg, tip_amount,
// tip_exponent, root_start_roll_deg, root_amount, root_exponent; the end roll angles and the
// blend are set by the chart, not fitted) or spline_knots[j] for each knot j.
std::vector<std::string> fittedParameterNames(const FittedModification& m);

// The named parameter's value (SI); nothing when the shape has no such parameter.
std::optional<double> fittedParameterValue(const FittedModification& m, std::string_view name);

// The nominal vector of the stored covariance: the values of m.covariance.parameters (SI).
std::vector<double> fittedParameterValues(const FittedModification& m);

// m with the named parameters set to `values` (SI). A Gaussian draw can leave the model's valid
// domain, so each value is clamped into it: amounts ≥ 0, exponents ≥ 1, a tip start below its
// end roll and a root start above its end roll (by 1e-9 rad), starts inside (0, 90°). Throws
// std::invalid_argument for a name the shape does not have or mismatched sizes.
FittedModification withFittedParameters(FittedModification m, const std::vector<std::string>& names,
                                        const std::vector<double>& values);

}  // namespace gearopt
