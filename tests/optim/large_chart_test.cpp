// Profile charts of many points (issue 26: 200 000 rows took 40 s and grew about quadratically):
// the tip-root grid of starts runs on 2000 of the points, the fit on at most kMaxFitPoints, the
// residuals are every point's. The fit must still recover a known relief within its reported
// uncertainty. Timings are in scripts/fit-profile-scaling.sh, not here.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "models/fitted_profile.hpp"
#include "optim/profile_fit.hpp"

namespace gearopt {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A measuring machine's trace: `n` points from 5 to 36 deg, tip relief from 28 deg reaching 25 µm
// at 36 deg (exponent 1.8), root relief from 14 deg reaching 20 µm at 5 deg (exponent 1.3), noise σ
// 0.5 µm (the synthetic chart of profile_fit_test.cpp, sampled densely).
struct Dense {
  FittedRelief tip{28.0 * kDeg, 36.0 * kDeg, 25e-6, 1.8};
  FittedRelief root{14.0 * kDeg, 5.0 * kDeg, 20e-6, 1.3};
  double noise = 0.5e-6;

  std::vector<optim::ChartPoint> chart(std::size_t n, unsigned seed) const {
    const TipRootProfile truth(tip, root, 1.0 * kDeg);
    std::mt19937 rng(seed);
    std::normal_distribution<double> scatter(0.0, noise);
    std::vector<optim::ChartPoint> points;
    for (std::size_t i = 0; i < n; ++i) {
      const double roll = (5.0 + 31.0 * static_cast<double>(i) / static_cast<double>(n - 1)) * kDeg;
      points.push_back({roll, truth.at(roll) + scatter(rng), 1.0});
    }
    return points;
  }
  std::array<double, 6> values() const {
    return {tip.startRoll, tip.amount, tip.exponent, root.startRoll, root.amount, root.exponent};
  }
};

void expectRecovered(const optim::ProfileFit& f, const Dense& truth) {
  ASSERT_TRUE(f.converged) << f.failure;
  const auto& m = f.modification;
  const std::array<double, 6> got = {m.tip.startRoll, m.tip.amount, m.tip.exponent,
                                     m.root.startRoll, m.root.amount, m.root.exponent};
  const auto want = truth.values();
  for (std::size_t i = 0; i < 6; ++i) {
    ASSERT_TRUE(std::isfinite(f.tipRootSd[i])) << i;
    // Within 5 reported standard deviations of the truth (a 1-in-1.7-million miss for a
    // Gaussian estimate), and the deviation itself is small: σ of at most 2 % of the value.
    EXPECT_NEAR(got[i], want[i], 5.0 * f.tipRootSd[i]) << "parameter " << i;
    EXPECT_LT(f.tipRootSd[i], 0.02 * std::fabs(want[i])) << "parameter " << i;
  }
  // The residuals are the noise put in: RMS within 2 % of σ (n ≥ 10 000: the estimate's own spread
  // is below 1 %).
  EXPECT_NEAR(f.rmsResidual, truth.noise, 0.02 * truth.noise);
}

// 10 000 points: the starts on 2000 of them, the fit on all.
TEST(LargeChart, StartsOnASampleTheFitOnEveryPoint) {
  const Dense truth;
  const auto points = truth.chart(10000, 7);
  const optim::ProfileFit f = optim::fitProfile(points, {}).best;
  EXPECT_EQ(f.pointsFitted, 10000u);
  EXPECT_EQ(f.residuals.size(), 10000u);
  expectRecovered(f, truth);
}

// 120 000 points: fitted on 50 000 evenly spaced ones; residuals, RMS and the largest residual
// over all 120 000.
TEST(LargeChart, AChartOfMoreThanTheCapIsFittedOnAnEvenSample) {
  const Dense truth;
  const auto points = truth.chart(120000, 11);
  for (const optim::FitShape shape : {optim::FitShape::TipRoot, optim::FitShape::Spline}) {
    optim::ProfileFitOptions options;
    options.shape = shape;
    const optim::ProfileFit f = optim::fitProfile(points, options).best;
    EXPECT_EQ(f.pointsFitted, optim::kMaxFitPoints);
    ASSERT_EQ(f.residuals.size(), points.size());
    double sumSq = 0.0, largest = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      EXPECT_DOUBLE_EQ(f.residuals[i], f.fitted[i] - points[i].deviation);
      sumSq += f.residuals[i] * f.residuals[i];
      largest = std::max(largest, std::fabs(f.residuals[i]));
    }
    EXPECT_NEAR(f.rmsResidual, std::sqrt(sumSq / static_cast<double>(points.size())), 1e-15);
    EXPECT_EQ(f.maxResidual, largest);
    // A smooth fit leaves the noise: RMS within 3 % of σ (the spline's few extra effective
    // parameters take a little of it).
    EXPECT_NEAR(f.rmsResidual, truth.noise, 0.03 * truth.noise);
    if (shape == optim::FitShape::TipRoot) expectRecovered(f, truth);
  }
}

}  // namespace
}  // namespace gearopt
