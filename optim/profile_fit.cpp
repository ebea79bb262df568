#include "optim/profile_fit.hpp"
#include "optim/profile_fit_support.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <stdexcept>

#include <Eigen/Dense>
#include <ceres/ceres.h>
#include <glog/logging.h>

#include "models/golden_section.hpp"

namespace gearopt::optim {

std::optional<FitShape> parseFitShape(std::string_view name) {
  if (name == "tip-root") return FitShape::TipRoot;
  if (name == "spline") return FitShape::Spline;
  if (name == "auto") return FitShape::Auto;
  return std::nullopt;
}

std::string_view fitShapeName(FitShape shape) {
  switch (shape) {
    case FitShape::TipRoot: return "tip-root";
    case FitShape::Spline: return "spline";
    case FitShape::Auto: return "auto";
  }
  return "tip-root";
}

std::optional<RobustLoss> parseRobustLoss(std::string_view name) {
  if (name == "huber") return RobustLoss::Huber;
  if (name == "cauchy") return RobustLoss::Cauchy;
  if (name == "none") return RobustLoss::None;
  return std::nullopt;
}

std::string_view robustLossName(RobustLoss loss) {
  switch (loss) {
    case RobustLoss::Huber: return "huber";
    case RobustLoss::Cauchy: return "cauchy";
    case RobustLoss::None: return "none";
  }
  return "none";
}

int minimumPoints(FitShape shape) { return shape == FitShape::Spline ? 4 : 6; }

std::optional<std::string> ProfileFitOptions::validate() const {
  const auto text = [](double v) { return std::to_string(v); };
  if (lossScale && !(std::isfinite(*lossScale) && *lossScale > 0.0)) {
    return "loss_scale = " + text(*lossScale) + ": not positive (expected a number > 0)";
  }
  if (!(std::isfinite(blendWidth) && blendWidth >= 0.0)) {
    return "blend_width = " + text(blendWidth) + ": negative (expected a number ≥ 0 rad)";
  }
  if (!(std::isfinite(exponentMin) && exponentMin > 0.0)) {
    return "exponent_min = " + text(exponentMin) + ": not positive (expected a number > 0)";
  }
  if (!(std::isfinite(exponentMax) && exponentMax > exponentMin)) {
    return "exponent_max = " + text(exponentMax) + ": not above exponent_min (expected a number > " +
           text(exponentMin) + ")";
  }
  if (maxIterations < 1) return "max_iterations = " + std::to_string(maxIterations) + ": below 1 (expected ≥ 1)";
  if (rootEndRoll.has_value() != tipEndRoll.has_value() ||
      (rootEndRoll && !(std::isfinite(*rootEndRoll) && std::isfinite(*tipEndRoll) && *rootEndRoll < *tipEndRoll))) {
    return "root_end_roll, tip_end_roll: not both given, finite and increasing (expected root end < tip end, rad)";
  }
  if (!knots.empty()) {
    bool increasing = knots.size() >= 2;
    for (std::size_t i = 0; i < knots.size(); ++i) {
      increasing = increasing && std::isfinite(knots[i]) && (i == 0 || knots[i] > knots[i - 1]);
    }
    if (!increasing) return "knots = (" + std::to_string(knots.size()) + "): not strictly increasing (expected ≥ 2 knots)";
  }
  return std::nullopt;
}

namespace fitting {

Chart normalise(const std::vector<ChartPoint>& points, const ProfileFitOptions& options) {
  Chart c;
  const std::size_t n = points.size();
  const double blendWidth = options.blendWidth;
  c.roll0 = options.rootEndRoll.value_or(points.front().roll);
  c.span = options.tipEndRoll.value_or(points.back().roll) - c.roll0;
  double ymax = 0.0, wsum = 0.0;
  for (const auto& p : points) {
    ymax = std::max(ymax, std::fabs(p.deviation));
    wsum += p.weight;
  }
  c.yScale = ymax > 0.0 ? ymax : 1e-6;
  c.blend = blendWidth / c.span;
  for (const auto& p : points) {
    c.u.push_back((p.roll - c.roll0) / c.span);
    c.y.push_back(p.deviation / c.yScale);
    c.w.push_back(p.weight * static_cast<double>(n) / wsum);
  }
  return c;
}

std::vector<std::size_t> evenlyByIndex(std::size_t n, std::size_t m) {
  std::vector<std::size_t> at;
  if (m >= n) {
    for (std::size_t i = 0; i < n; ++i) at.push_back(i);
    return at;
  }
  for (std::size_t j = 0; j < m; ++j) {
    at.push_back(static_cast<std::size_t>(
        std::llround(static_cast<double>(j) * static_cast<double>(n - 1) / static_cast<double>(m - 1))));
  }
  return at;
}

Chart subset(const Chart& c, const std::vector<std::size_t>& at) {
  Chart s = c;
  s.u.clear();
  s.y.clear();
  s.w.clear();
  for (const std::size_t i : at) {
    s.u.push_back(c.u[i]);
    s.y.push_back(c.y[i]);
    s.w.push_back(c.w[i]);
  }
  return s;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

// The default loss scale: tuning constant × 1.4826 × median |r| of the plain fit (normalised).
double defaultLossScale(RobustLoss kind, const std::vector<double>& weightedResiduals) {
  std::vector<double> magnitudes;
  for (const double r : weightedResiduals) magnitudes.push_back(std::fabs(r));
  // A chart fitted exactly still needs a positive scale: 1e-4 of its largest deviation.
  const double sigma = std::max(1.4826 * median(magnitudes), 1e-4);
  return (kind == RobustLoss::Cauchy ? kCauchyTuning : kHuberTuning) * sigma;
}

// Residual summaries shared by both shapes. `r` are the normalised weighted residuals
// √w·(fitted − chart); k the (effective) parameter count.
void summarise(const Chart& c, const std::vector<ChartPoint>& points, const Loss& loss,
               const std::vector<double>& fittedNormalised, double k, ProfileFit& fit) {
  const std::size_t n = c.n();
  fit.fitted.resize(n);
  fit.residuals.resize(n);
  fit.robustWeights.resize(n);
  double sumSq = 0.0, weightedSq = 0.0, robustSq = 0.0, robustWeight = 0.0;
  fit.maxResidual = 0.0;
  fit.downWeighted.clear();
  for (std::size_t i = 0; i < n; ++i) {
    fit.fitted[i] = fittedNormalised[i] * c.yScale;
    fit.residuals[i] = fit.fitted[i] - points[i].deviation;
    sumSq += fit.residuals[i] * fit.residuals[i];
    weightedSq += c.w[i] * fit.residuals[i] * fit.residuals[i];
    if (std::fabs(fit.residuals[i]) > fit.maxResidual) {
      fit.maxResidual = std::fabs(fit.residuals[i]);
      fit.maxResidualIndex = i;
    }
    const double r = std::sqrt(c.w[i]) * (fittedNormalised[i] - c.y[i]);
    const double omega = loss.weight(r * r);
    fit.robustWeights[i] = omega;
    robustSq += omega * r * r;
    robustWeight += omega;
    if (omega < kDownWeighted) fit.downWeighted.push_back({i, fit.residuals[i], omega});
  }
  const double nd = static_cast<double>(n);
  fit.rmsResidual = std::sqrt(sumSq / nd);
  fit.noiseSigma = robustWeight - k > 0.0 ? std::sqrt(robustSq / (robustWeight - k)) * c.yScale : kNaN;
  // An exact fit has no residual variance: floor it so the criterion stays finite.
  const double rss = std::max(weightedSq, 1e-30 * c.yScale * c.yScale * nd);
  fit.bic = nd * std::log(rss / nd) + k * std::log(nd);
  fit.lossScale = loss.kind == RobustLoss::None ? 0.0 : loss.a * c.yScale;
}

}  // namespace fitting

namespace {

using namespace fitting;

void checkPoints(const std::vector<ChartPoint>& points, const ProfileFitOptions& options) {
  const FitShape shape = options.shape;
  const auto need = static_cast<std::size_t>(minimumPoints(shape));
  if (points.size() < need) {
    throw std::invalid_argument(std::to_string(points.size()) + " chart points, fewer than the " +
                                std::string(fitShapeName(shape)) + " shape's " + std::to_string(need));
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (!std::isfinite(p.roll) || !std::isfinite(p.deviation) || !(std::isfinite(p.weight) && p.weight > 0.0)) {
      throw std::invalid_argument("chart point " + std::to_string(i) + " is not finite or has a weight ≤ 0");
    }
    if (i > 0 && !(p.roll > points[i - 1].roll)) {
      throw std::invalid_argument("chart point " + std::to_string(i) + ": roll angles not strictly increasing");
    }
  }
  if (options.rootEndRoll && !(*options.rootEndRoll <= points.front().roll && points.back().roll <= *options.tipEndRoll)) {
    throw std::invalid_argument("chart points outside the given root and tip end roll angles");
  }
}

}  // namespace

ProfileFitResult fitProfile(const std::vector<ChartPoint>& points, const ProfileFitOptions& options) {
  if (const auto problem = options.validate()) throw std::invalid_argument(*problem);
  checkPoints(points, options);
  const Chart chart = normalise(points, options);
  // A chart of more than kMaxFitPoints is fitted on that many of its points, evenly by index; the
  // residuals are every point's.
  const Chart fitted = chart.n() > kMaxFitPoints ? subset(chart, evenlyByIndex(chart.n(), kMaxFitPoints)) : chart;
  ProfileFitResult result;
  if (options.shape == FitShape::TipRoot || options.shape == FitShape::Auto) {
    result.candidates.push_back(fitTipRoot(points, chart, fitted, options));
  }
  if (options.shape == FitShape::Spline || options.shape == FitShape::Auto) {
    result.candidates.push_back(fitSpline(points, chart, fitted, options));
  }
  // Auto: the lowest BIC among the converged fits.
  std::size_t best = 0;
  for (std::size_t i = 1; i < result.candidates.size(); ++i) {
    const auto& a = result.candidates[i];
    const auto& b = result.candidates[best];
    if ((a.converged && !b.converged) || (a.converged == b.converged && a.bic < b.bic)) best = i;
  }
  result.best = result.candidates[best];
  return result;
}

void quietSolverLogging() {
  // Before InitGoogleLogging, glog writes to standard error whatever passes minloglevel.
  FLAGS_minloglevel = google::GLOG_FATAL;
}

}  // namespace gearopt::optim
