// The fitted relief start is unbiased (issue 20): a chart of a sharp-cornered linear tip relief
// that starts at d = 150 mm on the KB-50-50 pinion (roll angle tan 20° = 20.854°) comes back with
// its start where the corner is, within one reported σ, not w/2 early (a blend that began at the
// start put the fitted start at 20.35° ± 0.07°).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "optim/profile_fit.hpp"

namespace gearopt {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The pinion of KB-50-50: base radius 75 cos 20° mm, tip at d = 156 mm: roll tan α_a = 27.16°.
struct Corner {
  double start = std::sqrt(75.0 * 75.0 / std::pow(75.0 * std::cos(20.0 * kDeg), 2) - 1.0);  // = tan 20°
  double tip = std::sqrt(78.0 * 78.0 / std::pow(75.0 * std::cos(20.0 * kDeg), 2) - 1.0);
  double amount = 15e-6;  // at the tip, m
  double noise = 0.3e-6;  // σ, 2 % of the amount
  double at(double roll) const { return roll <= start ? 0.0 : amount * (roll - start) / (tip - start); }
};

std::vector<optim::ChartPoint> chart(const Corner& c, std::mt19937* rng) {
  std::normal_distribution<double> noise(0.0, c.noise);
  std::vector<optim::ChartPoint> points;
  for (double deg = 12.0; deg <= c.tip / kDeg + 1e-9; deg += 0.5) {
    const double roll = deg * kDeg;
    points.push_back({roll, c.at(roll) + (rng ? noise(*rng) : 0.0), 1.0});
  }
  return points;
}

TEST(ProfileFitStart, SharpCornerStartIsUnbiased) {
  const Corner c;
  ASSERT_NEAR(c.start / kDeg, 20.854, 1e-3);  // tan 20° rad
  optim::ProfileFitOptions options;  // tip-root, Cauchy, 1° blend: the command line's defaults
  options.rootEndRoll = 12.0 * kDeg;  // the chart's first point
  options.tipEndRoll = c.tip;          // the relief reaches C_a at the tip
  std::mt19937 rng(150);  // fixed seed
  constexpr int kDraws = 24;
  double sum = 0.0, reported = 0.0;
  for (int d = 0; d < kDraws; ++d) {
    const auto fit = optim::fitProfile(chart(c, &rng), options).best;
    ASSERT_TRUE(fit.converged) << fit.failure;
    ASSERT_TRUE(std::isfinite(fit.tipRootSd[0])) << "draw " << d;
    sum += fit.modification.tip.startRoll;
    reported += fit.tipRootSd[0] / kDraws;
  }
  const double bias = sum / kDraws - c.start;
  std::printf("start bias %.4f deg, reported sigma %.4f deg\n", bias / kDeg, reported / kDeg);
  // The criterion: the mean start of 24 noisy charts within one reported σ of the corner
  // (the mean of 24 draws itself scatters by σ/√24 ≈ 0.2 σ).
  EXPECT_LT(std::fabs(bias), reported);
}

}  // namespace
}  // namespace gearopt
