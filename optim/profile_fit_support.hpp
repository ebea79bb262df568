// What the two profile fits share (optim/tip_root_fit.cpp with Ceres, optim/spline_fit.cpp with
// Eigen; optim/profile_fit.cpp chooses between them): the chart in normalised coordinates, the
// robust loss, the residual summary. Internal to optim/.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include <ceres/ceres.h>

#include "optim/profile_fit.hpp"

namespace gearopt::optim::fitting {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kDownWeighted = 0.5;  // robust weight below which a point counts as down-weighted
inline constexpr std::size_t kMaxKnots = 40;  // spline knots at most; beyond, at data quantiles
// The starts of the tip-root fit run on at most this many points of a larger chart (evenly by
// index): at 2000 points the grid's 37 solves take about a second, and the basin they find is the
// full chart's (docs/fit-profile.md "Large charts").
inline constexpr std::size_t kStartPoints = 2000;

// The chart in the fit's own coordinates: u = (ε − ε_first)/span in [0, 1], deviation over its
// largest magnitude, weights of mean 1. Ceres' tolerances are absolute in places (gradient), so
// residuals of a few micrometres in metres would stop it early; these are all of order 1.
struct Chart {
  std::vector<double> u, y, w;
  double roll0 = 0.0, span = 1.0, yScale = 1.0;
  double blend = 0.0;  // blend width in u
  std::size_t n() const { return u.size(); }
};

Chart normalise(const std::vector<ChartPoint>& points, const ProfileFitOptions& options);

// `m` of the chart's points evenly by index, the first and the last among them (all if m ≥ n):
// the points are in increasing roll angle, so these spread over the whole profile.
std::vector<std::size_t> evenlyByIndex(std::size_t n, std::size_t m);
// The chart of the points `at` of `c`.
Chart subset(const Chart& c, const std::vector<std::size_t>& at);

// ρ(s), s = r², and its weight ρ'(s), in Ceres' convention; scale a in normalised units.
struct Loss {
  RobustLoss kind = RobustLoss::None;
  double a = 1.0;

  double rho(double s) const {
    switch (kind) {
      case RobustLoss::Huber: return s <= a * a ? s : 2.0 * a * std::sqrt(s) - a * a;
      case RobustLoss::Cauchy: return a * a * std::log1p(s / (a * a));
      case RobustLoss::None: return s;
    }
    return s;
  }
  double weight(double s) const {
    switch (kind) {
      case RobustLoss::Huber: return s <= a * a ? 1.0 : a / std::sqrt(s);
      case RobustLoss::Cauchy: return 1.0 / (1.0 + s / (a * a));
      case RobustLoss::None: return 1.0;
    }
    return 1.0;
  }
  ceres::LossFunction* make() const {
    switch (kind) {
      case RobustLoss::Huber: return new ceres::HuberLoss(a);
      case RobustLoss::Cauchy: return new ceres::CauchyLoss(a);
      case RobustLoss::None: return nullptr;
    }
    return nullptr;
  }
};

double median(std::vector<double> v);

// The default loss scale: tuning constant × 1.4826 × median |r| of the plain fit (normalised).
double defaultLossScale(RobustLoss kind, const std::vector<double>& weightedResiduals);

// Residual summaries shared by both shapes. `r` are the normalised weighted residuals
// √w·(fitted − chart); k the (effective) parameter count.
void summarise(const Chart& c, const std::vector<ChartPoint>& points, const Loss& loss,
               const std::vector<double>& fittedNormalised, double k, ProfileFit& fit);

// The two shapes' fits of the normalised chart `c` of `points`: `c` holds every chart point (the
// residuals and their statistics), `f` the points fitted (all of them, or kMaxFitPoints evenly by
// index).
ProfileFit fitTipRoot(const std::vector<ChartPoint>& points, const Chart& c, const Chart& f,
                      const ProfileFitOptions& options);
ProfileFit fitSpline(const std::vector<ChartPoint>& points, const Chart& c, const Chart& f,
                     const ProfileFitOptions& options);

}  // namespace gearopt::optim::fitting
