// The profile fitter on synthetic charts (known tip and root relief plus Gaussian noise), on a
// chart with a mis-digitised point, and the fitted curves' own math.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "models/fitted_profile.hpp"
#include "optim/profile_fit.hpp"
#include "tests/figures.hpp"

namespace gearopt {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The synthetic chart: roll angles 5..36 deg every degree (TEST-3.MOD's spacing and
// range), tip relief from 28 deg reaching 25 µm at 36 deg with exponent 1.8, root relief from
// 14 deg reaching 20 µm at 5 deg with exponent 1.3; noise σ = 2 % of the tip amount.
struct Truth {
  FittedRelief tip{28.0 * kDeg, 36.0 * kDeg, 25e-6, 1.8};
  FittedRelief root{14.0 * kDeg, 5.0 * kDeg, 20e-6, 1.3};
  double blend = 1.0 * kDeg;
  double noise = 0.02 * 25e-6;
  std::array<double, 6> values() const {
    return {tip.startRoll, tip.amount, tip.exponent, root.startRoll, root.amount, root.exponent};
  }
};

std::vector<optim::ChartPoint> syntheticChart(const Truth& t, std::mt19937& rng) {
  const TipRootProfile truth(t.tip, t.root, t.blend);
  std::normal_distribution<double> noise(0.0, t.noise);
  std::vector<optim::ChartPoint> points;
  for (int deg = 5; deg <= 36; ++deg) {
    const double roll = deg * kDeg;
    points.push_back({roll, truth.at(roll) + noise(rng), 1.0});
  }
  return points;
}

std::array<double, 6> estimate(const optim::ProfileFit& f) {
  const auto& m = f.modification;
  return {m.tip.startRoll, m.tip.amount, m.tip.exponent, m.root.startRoll, m.root.amount, m.root.exponent};
}

const char* kNames[6] = {"tip start", "tip amount", "tip exponent", "root start", "root amount", "root exponent"};

TEST(FittedProfile, BlendIsC1AndReachesTheAmount) {
  const FittedRelief tip{0.4, 0.6, 10e-6, 1.0};
  const FittedRelief root{0.2, 0.1, 5e-6, 2.0};
  const TipRootProfile p(tip, root, 0.02);
  EXPECT_DOUBLE_EQ(p.at(0.6), 10e-6);  // amount reached at the end roll, by construction
  EXPECT_DOUBLE_EQ(p.at(0.1), 5e-6);
  EXPECT_EQ(p.at(0.3), 0.0);  // between the starts: the involute
  // Linear relief (exponent 1): the slope just after the start is continuous (no kink), and
  // past the blend the curve is a straight line.
  const double h = 1e-7;
  for (const double at : {0.4, 0.42}) {
    const double left = (p.at(at) - p.at(at - h)) / h;
    const double right = (p.at(at + h) - p.at(at)) / h;
    EXPECT_NEAR(left, right, 1e-6 * 10e-6 / 0.2 + 1e-9) << "slope jump at " << at;
  }
  const double s1 = (p.at(0.5) - p.at(0.45)) / 0.05, s2 = (p.at(0.58) - p.at(0.5)) / 0.08;
  EXPECT_NEAR(s1, s2, 1e-12);
}

TEST(FittedProfile, NaturalSplineInterpolatesAndExtrapolatesLinearly) {
  const std::vector<double> x{0.0, 1.0, 2.5, 3.0, 4.0};
  const std::vector<double> y{1.0, -1.0, 0.5, 2.0, 0.0};
  const CubicSplineProfile s(x, y);
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(s.at(x[i]), y[i], 1e-14);
  // Zero curvature at the ends, so the linear continuation is C²: second differences vanish.
  const double h = 1e-4;
  EXPECT_NEAR((s.at(-1.0 + h) - 2 * s.at(-1.0) + s.at(-1.0 - h)) / (h * h), 0.0, 1e-6);
  EXPECT_NEAR((s.at(5.0 + h) - 2 * s.at(5.0) + s.at(5.0 - h)) / (h * h), 0.0, 1e-6);
  // Slope continuous across the end knots (value continuity is by construction).
  for (const double end : {0.0, 4.0}) {
    const double left = (s.at(end) - s.at(end - h)) / h, right = (s.at(end + h) - s.at(end)) / h;
    EXPECT_NEAR(left, right, 10 * h) << "slope jump at " << end;  // O(h) difference quotients
  }
  // A straight line is reproduced exactly.
  const CubicSplineProfile line(x, {0.0, 2.0, 5.0, 6.0, 8.0});
  EXPECT_NEAR(line.at(1.7), 3.4, 1e-12);
}

// The recovery criteria: every parameter within 3 reported σ of the truth on one noisy
// draw, and the reported σ within a factor 2 of the spread over repeated draws.
TEST(ProfileFit, RecoversKnownTipAndRootRelief) {
  const Truth truth;
  std::mt19937 rng(20240605);  // fixed seed: the test is deterministic
  optim::ProfileFitOptions options;  // the command line's defaults: tip-root, Cauchy, automatic scale
  const auto first = optim::fitProfile(syntheticChart(truth, rng), options).best;
  ASSERT_TRUE(first.converged) << first.failure;
  ASSERT_TRUE(first.covarianceAvailable);
  const auto values = truth.values();
  const auto fitted = estimate(first);
  for (std::size_t i = 0; i < 6; ++i) {
    // 3σ: the criterion; with 6 parameters the chance of a miss at this seed is ~1.6 %.
    EXPECT_LT(std::fabs(fitted[i] - values[i]), 3.0 * first.tipRootSd[i])
        << kNames[i] << ": fitted " << fitted[i] << ", true " << values[i] << ", σ " << first.tipRootSd[i];
  }

  // 60 draws: the sample standard deviation is then known to about ±9 %, well inside the factor 2.
  constexpr int kDraws = 60;
  std::array<double, 6> sum{}, sumSq{}, reported{};
  for (int d = 0; d < kDraws; ++d) {
    const auto fit = optim::fitProfile(syntheticChart(truth, rng), options).best;
    ASSERT_TRUE(fit.converged && fit.covarianceAvailable) << "draw " << d;
    const auto e = estimate(fit);
    for (std::size_t i = 0; i < 6; ++i) {
      sum[i] += e[i];
      sumSq[i] += e[i] * e[i];
      reported[i] += fit.tipRootSd[i] / kDraws;
    }
  }
  double lowest = INFINITY, highest = 0.0;
  for (std::size_t i = 0; i < 6; ++i) {
    const double mean = sum[i] / kDraws;
    const double spread = std::sqrt((sumSq[i] - kDraws * mean * mean) / (kDraws - 1));
    const double ratio = reported[i] / spread;
    EXPECT_GT(ratio, 0.5) << kNames[i] << ": reported σ " << reported[i] << ", spread " << spread;
    EXPECT_LT(ratio, 2.0) << kNames[i] << ": reported σ " << reported[i] << ", spread " << spread;
    lowest = std::min(lowest, ratio);
    highest = std::max(highest, ratio);
  }
  testing::recordFigure("sd_ratio_min", lowest);
  testing::recordFigure("sd_ratio_max", highest);
}

// One point moved by 10 noise σ inside the tip relief (30°, 32° or 34°), on six charts (seeds 7 to
// 12), each fitted without and with a robust loss; the tip amount's shift from the same loss's
// fit of the clean chart. At 32° and 34° the plain least-squares fit moves the amount by 0.4–1.6 σ
// (12 cases): there the default Cauchy loss moves it less than a third of that in every case (its
// influence falls back to zero for a gross error), Huber less than the plain fit in every case and
// by less than half in the median (its influence only stops growing). At 30°, 2° past the relief
// start, the point moves the plain fit's and the robust fits' amounts by less than 0.5 σ (the
// amount is set by the points near the tip; shares of so small a shift say nothing; the plain
// fit's 0.38-0.42 σ since the blend is centred on the start, issue 20, where it was below 0.3 σ). Both losses report the moved point as down-weighted in every case.
TEST(ProfileFit, RobustLossResistsOneMisdigitisedPoint) {
  const Truth truth;
  std::map<optim::RobustLoss, std::vector<double>> shares;
  int nearStart = 0;
  for (unsigned seed = 7; seed <= 12; ++seed) {
    for (const std::size_t bad : {std::size_t{25}, std::size_t{27}, std::size_t{29}}) {  // 30°, 32°, 34°
      std::mt19937 rng(seed);
      const auto clean = syntheticChart(truth, rng);
      auto dirty = clean;
      dirty[bad].deviation += 10.0 * truth.noise;
      optim::ProfileFitOptions plain;
      plain.loss = optim::RobustLoss::None;
      const auto plainClean = optim::fitProfile(clean, plain).best;
      const auto plainDirty = optim::fitProfile(dirty, plain).best;
      ASSERT_TRUE(plainDirty.converged) << seed << " " << bad;
      const double plainShift = std::fabs(plainDirty.modification.tip.amount - plainClean.modification.tip.amount);
      for (const optim::RobustLoss loss : {optim::RobustLoss::Cauchy, optim::RobustLoss::Huber}) {
        SCOPED_TRACE(std::string(optim::robustLossName(loss)) + " seed " + std::to_string(seed) + " point " +
                     std::to_string(bad));
        optim::ProfileFitOptions robust;
        robust.loss = loss;
        const auto robustClean = optim::fitProfile(clean, robust).best;
        const auto robustDirty = optim::fitProfile(dirty, robust).best;
        ASSERT_TRUE(robustDirty.converged);
        const double shift = std::fabs(robustDirty.modification.tip.amount - robustClean.modification.tip.amount);
        if (bad == 25) {
          EXPECT_LT(plainShift, 0.5 * truth.noise);
          EXPECT_LT(shift, 0.5 * truth.noise);
          ++nearStart;
        } else {
          EXPECT_GT(plainShift, 0.3 * truth.noise);
          EXPECT_LT(shift, (loss == optim::RobustLoss::Cauchy ? 1.0 / 3.0 : 1.0) * plainShift);
          shares[loss].push_back(shift / plainShift);
        }
        bool found = false;
        for (const auto& d : robustDirty.downWeighted) found = found || d.index == bad;
        EXPECT_TRUE(found);
      }
    }
  }
  for (auto& [loss, v] : shares) {
    std::sort(v.begin(), v.end());
    const double median = 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
    const std::string name(optim::robustLossName(loss));
    if (loss == optim::RobustLoss::Huber) {
      EXPECT_LT(median, 0.5);
    }
    testing::recordFigure(name + "_median", median);
    testing::recordFigure(name + "_min", v.front());
    testing::recordFigure(name + "_max", v.back());
    testing::recordFigure(name + "_cases", static_cast<double>(v.size()));
  }
  testing::recordFigure("near_start_cases", nearStart);
}

TEST(ProfileFit, SplineFollowsAChartNoParametricShapeFits) {
  // A "high spot" (the manual's example of a user-digitised profile): a bump in mid-profile.
  std::vector<optim::ChartPoint> points;
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.1e-6);
  for (int deg = 5; deg <= 36; ++deg) {
    const double x = (deg - 20.0) / 4.0;
    points.push_back({deg * kDeg, 10e-6 * std::exp(-x * x) + noise(rng), 1.0});
  }
  optim::ProfileFitOptions options;
  options.shape = optim::FitShape::Auto;
  const auto result = optim::fitProfile(points, options);
  ASSERT_EQ(result.candidates.size(), 2u);
  EXPECT_EQ(result.best.shape, optim::FitShape::Spline);  // lower BIC by far: tip-root cannot make a bump
  EXPECT_LT(result.candidates[1].bic, result.candidates[0].bic);
  // Within a tenth of the bump's 10 µm height (the curvature penalty flattens the peak a
  // little), and far closer than the best tip-root curve.
  EXPECT_LT(result.best.rmsResidual, 1e-6);
  EXPECT_LT(result.candidates[1].rmsResidual, result.candidates[0].rmsResidual / 3.0);
  EXPECT_GT(result.best.effectiveParameters, 4.0);
  EXPECT_LT(result.best.effectiveParameters, 31.0);
}

TEST(ProfileFit, RejectsTooFewPoints) {
  std::vector<optim::ChartPoint> points;
  for (int i = 0; i < 5; ++i) points.push_back({(10.0 + i) * kDeg, 1e-6 * i, 1.0});
  EXPECT_THROW(optim::fitProfile(points, {}), std::invalid_argument);
  optim::ProfileFitOptions spline;
  spline.shape = optim::FitShape::Spline;
  EXPECT_NO_THROW(optim::fitProfile(points, spline));
}

// The parameter vector interface a robust study samples through (models/fitted_profile.hpp): the
// stored covariance's names read back their values, and a draw outside the valid domain is
// clamped into it.
TEST(FittedProfile, ParameterVectorsRoundTripAndStayValid) {
  FittedModification m;
  m.tip = {0.5, 0.6, 20e-6, 1.5};
  m.root = {0.25, 0.1, 10e-6, 1.2};
  m.blendWidth = 0.01;
  m.covariance.parameters = {"tip_amount", "root_start_roll_deg", "tip_exponent"};
  EXPECT_EQ(fittedParameterNames(m).size(), 6u);
  const auto values = fittedParameterValues(m);
  ASSERT_EQ(values.size(), 3u);
  EXPECT_EQ(values[0], 20e-6);
  EXPECT_EQ(values[1], 0.25);
  EXPECT_EQ(values[2], 1.5);
  const auto moved = withFittedParameters(m, m.covariance.parameters, {21e-6, 0.3, 1.7});
  EXPECT_EQ(moved.tip.amount, 21e-6);
  EXPECT_EQ(moved.root.startRoll, 0.3);
  EXPECT_EQ(moved.tip.exponent, 1.7);
  EXPECT_EQ(moved.tip.startRoll, 0.5);  // not named: unchanged
  // A Gaussian tail: negative amount, exponent below 1, a tip start past its end.
  const auto clamped = withFittedParameters(m, {"tip_amount", "tip_exponent", "tip_start_roll_deg"}, {-1e-6, 0.7, 0.65});
  EXPECT_EQ(clamped.tip.amount, 0.0);
  EXPECT_EQ(clamped.tip.exponent, 1.0);
  EXPECT_LT(clamped.tip.startRoll, clamped.tip.endRoll);
  EXPECT_THROW(withFittedParameters(m, {"spline_knots[0]"}, {0.0}), std::invalid_argument);

  FittedModification spline;
  spline.shape = FittedShape::Spline;
  spline.knots = {{0.1, 1e-6}, {0.2, 2e-6}, {0.3, 0.0}};
  const auto names = fittedParameterNames(spline);
  ASSERT_EQ(names.size(), 3u);
  EXPECT_EQ(names[2], "spline_knots[2]");
  EXPECT_EQ(withFittedParameters(spline, {"spline_knots[1]"}, {-4e-6}).knots[1].deviation, -4e-6);
  EXPECT_FALSE(fittedParameterValue(spline, "spline_knots[3]").has_value());
}

// A chart with tip relief only (the case): the root relief's start and exponent are
// named as not identifiable, have no σ and stay out of the covariance; the tip's are determined.
TEST(ProfileFit, TipOnlyChartLeavesTheRootUndetermined) {
  Truth truth;
  truth.root.amount = 0.0;
  std::mt19937 rng(31);
  const auto fit = optim::fitProfile(syntheticChart(truth, rng), {}).best;
  ASSERT_TRUE(fit.converged);
  ASSERT_EQ(fit.parameterNames.size(), 6u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(fit.identifiable[i]) << fit.parameterNames[i] << ": " << fit.unidentifiedBecause[i];
    EXPECT_TRUE(std::isfinite(fit.tipRootSd[i]));
  }
  for (const std::size_t i : {3u, 5u}) {
    EXPECT_FALSE(fit.identifiable[i]) << fit.parameterNames[i];
    EXPECT_TRUE(std::isnan(fit.tipRootSd[i]));
    EXPECT_NE(fit.unidentifiedBecause[i].find("no points show it"), std::string::npos) << fit.unidentifiedBecause[i];
  }
  // The amount itself is determined, and small: whatever relief noise alone fits over a few
  // points stays at the noise's scale (σ = 0.5 µm here).
  EXPECT_TRUE(fit.identifiable[4]);
  EXPECT_TRUE(std::isfinite(fit.tipRootSd[4]));
  EXPECT_LT(fit.modification.root.amount, 4.0 * truth.noise);
}

// The several-teeth criterion: four traces whose tip amounts are offset by −3, −1, +1,
// +3 µm from 25 µm (the rest as the synthetic chart, noise σ 0.5 µm each) give the mean 25 µm
// and a tooth-to-tooth spread equal to the offsets' standard deviation (2.582 µm), each within
// its sampling error; the stored covariance is the fit's uncertainty of the mean plus the spread.
TEST(ProfileFit, SeveralTeethGiveTheMeanAndTheSpreadOfTheirOffsets) {
  const Truth truth;
  const std::array<double, 4> offsets = {-3e-6, -1e-6, 1e-6, 3e-6};
  std::mt19937 rng(4);
  std::vector<std::vector<optim::ChartPoint>> traces;
  for (const double offset : offsets) {
    Truth tooth = truth;
    tooth.tip.amount += offset;
    traces.push_back(syntheticChart(tooth, rng));
  }
  const optim::TraceFits fits = optim::fitProfileTraces(traces, {});
  ASSERT_TRUE(fits.converged) << fits.failure;
  ASSERT_EQ(fits.traces.size(), 4u);
  constexpr Eigen::Index kAmount = 1;  // tip_amount
  EXPECT_EQ(fits.parameterNames[kAmount], "tip_amount");
  for (const bool id : fits.identifiable) EXPECT_TRUE(id);

  // Mean: the fit's own uncertainty of the mean, √((1/K²) Σ σ_k²); 3σ.
  const double meanSd = std::sqrt(fits.fitCovariance(kAmount, kAmount));
  EXPECT_NEAR(fits.modification.tip.amount, truth.tip.amount, 3.0 * meanSd);
  EXPECT_EQ(fits.modification.tip.amount, fits.mean(kAmount));
  // Spread: the fitted amounts are offset + e_k, e_k each tooth's fitting error of σ_k; their
  // sample SD differs from the offsets' by at most the SD of the e_k (triangle inequality), which
  // 3 × the mean reported σ_k bounds with room for four draws.
  double sigma = 0.0;
  for (const auto& t : fits.traces) sigma += t.best.tipRootSd[1] / 4.0;
  double offsetMean = 0.0, offsetVar = 0.0;
  for (const double o : offsets) offsetMean += o / 4.0;
  for (const double o : offsets) offsetVar += (o - offsetMean) * (o - offsetMean) / 3.0;
  const double spread = std::sqrt(fits.spread(kAmount, kAmount));
  EXPECT_NEAR(spread, std::sqrt(offsetVar), 3.0 * sigma);
  testing::recordFigure("mean_um", fits.mean(kAmount) * 1e6);
  testing::recordFigure("mean_sd_um", meanSd * 1e6);
  testing::recordFigure("spread_um", spread * 1e6);
  testing::recordFigure("offsets_sd_um", std::sqrt(offsetVar) * 1e6);
  testing::recordFigure("tooth_sd_um", sigma * 1e6);
  // The other parameters do not vary between the teeth: their spread is the fitting noise.
  EXPECT_LT(std::sqrt(fits.spread(4, 4)), 3.0 * fits.traces.front().best.tipRootSd[4]);  // root amount
  EXPECT_EQ(fits.covariance(kAmount, kAmount), fits.fitCovariance(kAmount, kAmount) + fits.spread(kAmount, kAmount));
  // Every tooth's tip relief reaches its amount at the same roll angle, so the amounts compare.
  for (const auto& t : fits.traces) EXPECT_EQ(t.best.modification.tip.endRoll, fits.modification.tip.endRoll);
}

// One trace through the several-teeth path is the single fit, to the bit.
TEST(ProfileFit, OneTraceIsTheSingleFit) {
  const Truth truth;
  std::mt19937 rng(5);
  const auto points = syntheticChart(truth, rng);
  for (const auto shape : {optim::FitShape::TipRoot, optim::FitShape::Spline}) {
    optim::ProfileFitOptions options;
    options.shape = shape;
    const auto single = optim::fitProfile(points, options).best;
    const auto traces = optim::fitProfileTraces({points}, options);
    ASSERT_EQ(traces.parameterNames.size(), single.parameterNames.size());
    for (Eigen::Index i = 0; i < single.parameterValues.size(); ++i) {
      EXPECT_EQ(traces.mean(i), single.parameterValues(i));
      for (Eigen::Index j = 0; j < single.parameterValues.size(); ++j) {
        EXPECT_EQ(traces.covariance(i, j), single.covariance(i, j));
      }
    }
    EXPECT_EQ(traces.spread.norm(), 0.0);
  }
}

// Several teeth with the spline: shared knots, so the knot values average; the covariance over
// them is the posterior of the mean plus the spread, positive definite.
TEST(ProfileFit, SeveralTeethWithTheSplineShareTheirKnots) {
  const Truth truth;
  std::mt19937 rng(6);
  std::vector<std::vector<optim::ChartPoint>> traces;
  for (int k = 0; k < 3; ++k) {
    auto points = syntheticChart(truth, rng);
    // Each tooth traced at slightly different roll angles, as measuring machines do.
    for (auto& p : points) p.roll += 0.1 * k * kDeg;
    traces.push_back(points);
  }
  optim::ProfileFitOptions options;
  options.shape = optim::FitShape::Spline;
  const optim::TraceFits fits = optim::fitProfileTraces(traces, options);
  ASSERT_TRUE(fits.converged);
  const std::size_t knots = fits.modification.knots.size();
  EXPECT_EQ(knots, 40u);  // 96 distinct roll angles, thinned to at most 40
  for (const auto& t : fits.traces) {
    ASSERT_EQ(t.best.modification.knots.size(), knots);
    for (std::size_t j = 0; j < knots; ++j) EXPECT_EQ(t.best.modification.knots[j].rollAngle, fits.modification.knots[j].rollAngle);
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(fits.covariance);
  EXPECT_GT(eigen.eigenvalues().minCoeff(), 0.0);
  // The mean curve follows the truth within the noise (0.5 µm) where the chart has points.
  const TipRootProfile truthCurve(truth.tip, truth.root, truth.blend);
  for (int deg = 6; deg <= 35; ++deg) EXPECT_NEAR(fits.curve->at(deg * kDeg), truthCurve.at(deg * kDeg), 1.5e-6) << deg;
}

}  // namespace
}  // namespace gearopt
