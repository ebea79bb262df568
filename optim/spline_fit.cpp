#include "optim/profile_fit_support.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Dense>

#include "models/golden_section.hpp"

namespace gearopt::optim::fitting {

namespace {

// ---- Smoothing spline (Eigen) -----------------------------------------------------------------

// The natural cubic spline through values v at the knots, as a linear map: fitted = X v, and
// its roughness ∫δ''² du = vᵀ Ω v (Green & Silverman 1994, §2.1: M = S v, ∫δ''² = Mᵀ G M with G
// tridiagonal h/3, h/6).
struct SplineBasis {
  std::vector<double> knots;  // u
  Eigen::MatrixXd X;
  Eigen::MatrixXd omega;
};

// At most kMaxKnots of the increasing values u, evenly by index (at data quantiles).
std::vector<double> chooseKnots(const std::vector<double>& u) {
  if (u.size() <= kMaxKnots) return u;
  std::vector<double> knots;
  for (std::size_t j = 0; j < kMaxKnots; ++j) {
    const double at = static_cast<double>(j) * static_cast<double>(u.size() - 1) / static_cast<double>(kMaxKnots - 1);
    knots.push_back(u[static_cast<std::size_t>(std::lround(at))]);
  }
  return knots;
}

SplineBasis splineBasis(const Chart& c, const std::vector<double>& knots) {
  SplineBasis b;
  if (knots.empty()) {
    b.knots = chooseKnots(c.u);
  } else {
    for (const double k : knots) b.knots.push_back((k - c.roll0) / c.span);
  }
  const auto k = static_cast<Eigen::Index>(b.knots.size());
  const auto n = static_cast<Eigen::Index>(c.n());
  b.X.resize(n, k);
  Eigen::MatrixXd S(k, k);
  for (Eigen::Index j = 0; j < k; ++j) {
    std::vector<double> unit(b.knots.size(), 0.0);
    unit[static_cast<std::size_t>(j)] = 1.0;
    const auto second = naturalSplineSecondDerivatives(b.knots, unit);
    for (Eigen::Index i = 0; i < k; ++i) S(i, j) = second[static_cast<std::size_t>(i)];
    const CubicSplineProfile basis(b.knots, unit);
    for (Eigen::Index i = 0; i < n; ++i) b.X(i, j) = basis.at(c.u[static_cast<std::size_t>(i)]);
  }
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(k, k);
  for (Eigen::Index i = 0; i + 1 < k; ++i) {
    const double h = b.knots[static_cast<std::size_t>(i + 1)] - b.knots[static_cast<std::size_t>(i)];
    G(i, i) += h / 3.0;
    G(i + 1, i + 1) += h / 3.0;
    G(i, i + 1) += h / 6.0;
    G(i + 1, i) += h / 6.0;
  }
  b.omega = S.transpose() * G * S;
  return b;
}

struct SplineSolve {
  Eigen::VectorXd v;
  double rss = 0.0;     // Σ W r²
  double traceH = 0.0;  // effective parameters
  Eigen::MatrixXd inverse;  // (XᵀWX + λΩ)⁻¹
};

// XᵀWX and XᵀWy: what the solves at every λ share (O(n k²) once, not per λ).
struct SplineNormal {
  Eigen::MatrixXd XtWX;
  Eigen::VectorXd XtWy;
};

SplineNormal splineNormal(const SplineBasis& b, const Eigen::VectorXd& y, const Eigen::VectorXd& W) {
  const Eigen::MatrixXd XtW = b.X.transpose() * W.asDiagonal();
  return {XtW * b.X, XtW * y};
}

SplineSolve solveSpline(const SplineBasis& b, const SplineNormal& normal, const Eigen::VectorXd& y,
                        const Eigen::VectorXd& W, double lambda) {
  const Eigen::MatrixXd A = normal.XtWX + lambda * b.omega;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(A);
  SplineSolve s;
  s.v = ldlt.solve(normal.XtWy);
  s.inverse = ldlt.solve(Eigen::MatrixXd::Identity(A.rows(), A.cols()));
  s.traceH = (s.inverse * normal.XtWX).trace();
  const Eigen::VectorXd r = b.X * s.v - y;
  s.rss = (W.array() * r.array().square()).sum();
  return s;
}

SplineSolve solveSpline(const SplineBasis& b, const Eigen::VectorXd& y, const Eigen::VectorXd& W, double lambda) {
  return solveSpline(b, splineNormal(b, y, W), y, W, lambda);
}

// λ minimising GCV(λ) = n·RSS/(n − γ·tr H)² (Craven & Wahba 1979) with γ = 1.4: plain GCV
// (γ = 1) undersmooths small samples, and on TEST-3's pinion chart (values rounded to 1e-5 in)
// it interpolated; γ = 1.4 is the usual remedy (Kim & Gu 2004; mgcv's `gamma`). A log grid over
// 14 decades, then golden-section search within a grid step of the best; λ leaving less than
// one residual degree of freedom is excluded (GCV is 0/0 at interpolation).
double chooseSmoothing(const SplineBasis& b, const Eigen::VectorXd& y, const Eigen::VectorXd& W) {
  constexpr double kGamma = 1.4;
  const double n = static_cast<double>(y.size());
  const SplineNormal normal = splineNormal(b, y, W);
  const auto gcv = [&](double log10Lambda) {
    const SplineSolve s = solveSpline(b, normal, y, W, std::pow(10.0, log10Lambda));
    const double dof = n - kGamma * s.traceH;
    if (!(dof >= 1.0)) return std::numeric_limits<double>::infinity();
    return n * s.rss / (dof * dof);
  };
  constexpr double kLo = -12.0, kHi = 2.0, kStep = 0.25;
  double bestAt = kHi, bestValue = gcv(kHi);
  for (double at = kLo; at < kHi; at += kStep) {
    const double value = gcv(at);
    if (value < bestValue) {
      bestValue = value;
      bestAt = at;
    }
  }
  double lo = std::max(kLo, bestAt - kStep), hi = std::min(kHi, bestAt + kStep);
  const GoldenSectionMinimum refined = goldenSectionMinimum(gcv, lo, hi, 30);
  return std::pow(10.0, refined.value <= bestValue ? refined.x : bestAt);
}

Eigen::VectorXd robustWeights(const SplineBasis& b, const Chart& c, const Eigen::VectorXd& y, const Eigen::VectorXd& v,
                              const Loss& loss) {
  const Eigen::VectorXd r = b.X * v - y;
  Eigen::VectorXd W(r.size());
  for (Eigen::Index i = 0; i < r.size(); ++i) {
    const double w = c.w[static_cast<std::size_t>(i)];
    W(i) = w * loss.weight(w * r(i) * r(i));
  }
  return W;
}

double robustCost(const SplineBasis& b, const Chart& c, const Eigen::VectorXd& y, const Eigen::VectorXd& v,
                  const Loss& loss) {
  const Eigen::VectorXd r = b.X * v - y;
  double cost = 0.0;
  for (Eigen::Index i = 0; i < r.size(); ++i) cost += loss.rho(c.w[static_cast<std::size_t>(i)] * r(i) * r(i));
  return 0.5 * cost;
}

}  // namespace

ProfileFit fitSpline(const std::vector<ChartPoint>& points, const Chart& c, const Chart& f,
                     const ProfileFitOptions& options) {
  ProfileFit fit;
  fit.shape = FitShape::Spline;
  fit.solver.method = "penalised least squares + IRLS";
  const std::vector<double> knotRolls = chooseKnots(options.knots);  // given knots, thinned like the chart's
  const SplineBasis b = splineBasis(f, knotRolls);
  const auto n = static_cast<Eigen::Index>(f.n());
  Eigen::VectorXd y(n), w(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    y(i) = f.y[static_cast<std::size_t>(i)];
    w(i) = f.w[static_cast<std::size_t>(i)];
  }
  double lambda = chooseSmoothing(b, y, w);
  SplineSolve s = solveSpline(b, y, w, lambda);
  Loss loss;
  loss.kind = options.loss;
  fit.solver.starts = 1;
  fit.solver.convergedStarts = 1;
  fit.solver.termination = "CONVERGENCE";
  if (options.loss != RobustLoss::None) {
    std::vector<double> r(static_cast<std::size_t>(n));
    const Eigen::VectorXd res = b.X * s.v - y;
    for (Eigen::Index i = 0; i < n; ++i) r[static_cast<std::size_t>(i)] = std::sqrt(w(i)) * res(i);
    loss.a = options.lossScale ? *options.lossScale / c.yScale : defaultLossScale(options.loss, r);
  }
  fit.solver.initialCost = robustCost(b, f, y, s.v, loss) * c.yScale * c.yScale;
  Eigen::VectorXd W = w;
  if (options.loss != RobustLoss::None) {
    // Iteratively reweighted least squares at the plain fit's λ, then once more at the λ GCV
    // picks with the robust weights.
    bool settled = false;
    for (int pass = 0; pass < 2; ++pass) {
      settled = false;
      for (int it = 0; it < options.maxIterations && !settled; ++it) {
        W = robustWeights(b, f, y, s.v, loss);
        const SplineSolve next = solveSpline(b, y, W, lambda);
        settled = (next.v - s.v).cwiseAbs().maxCoeff() < 1e-10;
        s = next;
        ++fit.solver.iterations;
      }
      if (pass == 0) lambda = chooseSmoothing(b, y, robustWeights(b, f, y, s.v, loss));
    }
    W = robustWeights(b, f, y, s.v, loss);
    s = solveSpline(b, y, W, lambda);
    if (!settled) {
      fit.converged = false;
      fit.solver.termination = "NO_CONVERGENCE";
      fit.solver.convergedStarts = 0;
      fit.failure = "the spline's reweighting did not settle in " + std::to_string(options.maxIterations) + " passes";
    }
  }
  fit.solver.finalCost = robustCost(b, f, y, s.v, loss) * c.yScale * c.yScale;
  fit.smoothing = lambda;
  fit.effectiveParameters = s.traceH;

  FittedModification& m = fit.modification;
  m.shape = FittedShape::Spline;
  m.blendWidth = options.blendWidth;
  for (std::size_t j = 0; j < b.knots.size(); ++j) {
    const double roll = knotRolls.empty() ? c.roll0 + b.knots[j] * c.span : knotRolls[j];
    m.knots.push_back({roll, s.v(static_cast<Eigen::Index>(j)) * c.yScale});
  }
  fit.curve = fittedDeviation(m);

  std::vector<double> fitted;
  if (f.n() == c.n()) {
    const Eigen::VectorXd fittedNormalised = b.X * s.v;
    fitted.assign(fittedNormalised.data(), fittedNormalised.data() + n);
  } else {
    // The spline through the knot values is linear in them: the basis' sum at every chart point.
    const CubicSplineProfile curve(b.knots, std::vector<double>(s.v.data(), s.v.data() + s.v.size()));
    for (const double u : c.u) fitted.push_back(curve.at(u));
  }
  summarise(c, points, loss, fitted, s.traceH, fit);
  fit.pointsFitted = f.n();
  // Bayesian posterior of the knot values (Wahba 1983): σ̂²·(XᵀWX + λΩ)⁻¹, in m². Every knot is
  // determined: where no point is, the curvature penalty sets it.
  const std::size_t k = b.knots.size();
  fit.parameterNames = fittedParameterNames(m);
  fit.parameterValues = Eigen::VectorXd(static_cast<Eigen::Index>(k));
  for (std::size_t j = 0; j < k; ++j) fit.parameterValues(static_cast<Eigen::Index>(j)) = m.knots[j].deviation;
  fit.knotSd.assign(k, kNaN);
  fit.covarianceAvailable = std::isfinite(fit.noiseSigma);
  fit.identifiable.assign(k, fit.covarianceAvailable);
  fit.unidentifiedBecause.assign(
      k, fit.covarianceAvailable ? "" : "no residual degrees of freedom to estimate the chart's noise");
  fit.covariance = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k), kNaN);
  if (fit.covarianceAvailable) {
    fit.covariance = fit.noiseSigma * fit.noiseSigma * 0.5 * (s.inverse + s.inverse.transpose());
    for (std::size_t j = 0; j < k; ++j) {
      const auto jj = static_cast<Eigen::Index>(j);
      fit.knotSd[j] = std::sqrt(std::max(0.0, fit.covariance(jj, jj)));
    }
  }
  return fit;
}

}  // namespace gearopt::optim::fitting
