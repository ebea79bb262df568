#include "optim/profile_fit_support.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <optional>

#include <Eigen/Dense>

#include "models/golden_section.hpp"

namespace gearopt::optim::fitting {

namespace {

// ---- Tip-root shape (Ceres) -------------------------------------------------------------------

// Parameters, normalised: tip start u, tip amount, tip exponent, root start u, root amount,
// root exponent. The tip relief reaches its amount at the chart's last point (u = 1), the root
// relief at its first (u = 0).
using TipRootParameters = std::array<double, 6>;

// One chart point's residual √w·(δ(u) − y): Ceres' curve_fitting.cc pattern, the observation
// held as constants, derivatives by automatic differentiation.
struct TipRootResidual {
  TipRootResidual(double u, double y, double sqrtWeight, double blend)
      : u_(u), y_(y), sqrtWeight_(sqrtWeight), blend_(blend) {}

  template <typename T>
  bool operator()(const T* const p, T* residual) const {
    const T delta = tipRootDeviation(T(u_), p[0], T(1.0), p[1], p[2], p[3], T(0.0), p[4], p[5], blend_);
    residual[0] = sqrtWeight_ * (delta - T(y_));
    return true;
  }

 private:
  const double u_, y_, sqrtWeight_, blend_;
};

double tipRootAt(const TipRootParameters& p, double u, double blend) {
  return tipRootDeviation(u, p[0], 1.0, p[1], p[2], p[3], 0.0, p[4], p[5], blend);
}

struct Solve {
  TipRootParameters p{};
  ceres::Solver::Summary summary;
  bool converged = false;
};

class TipRootFitter {
 public:
  TipRootFitter(const Chart& chart, const ProfileFitOptions& options)
      : chart_(chart), wrapper_(nullptr, ceres::TAKE_OWNERSHIP), problem_(problemOptions()) {
    const std::size_t n = chart.n();
    for (std::size_t i = 0; i < n; ++i) {
      auto* cost = new ceres::AutoDiffCostFunction<TipRootResidual, 1, 6>(
          new TipRootResidual(chart.u[i], chart.y[i], std::sqrt(chart.w[i]), chart.blend));
      problem_.AddResidualBlock(cost, &wrapper_, p_.data());
    }
    // Starts stay inside the profile with at least two points beyond them, so the relief's
    // start and shape are seen by the data; amounts are non-negative.
    lower_ = {0.0, 0.0, options.exponentMin, chart.u[2], 0.0, options.exponentMin};
    upper_ = {chart.u[n - 3], 100.0, options.exponentMax, 1.0, 100.0, options.exponentMax};
    for (int i = 0; i < 6; ++i) {
      problem_.SetParameterLowerBound(p_.data(), i, lower_[static_cast<std::size_t>(i)]);
      problem_.SetParameterUpperBound(p_.data(), i, upper_[static_cast<std::size_t>(i)]);
    }
    solverOptions_.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;  // 6 unknowns: cheapest
    solverOptions_.logging_type = ceres::SILENT;
    solverOptions_.max_num_iterations = options.maxIterations;
    solverOptions_.function_tolerance = 1e-10;
    solverOptions_.gradient_tolerance = 1e-12;
    solverOptions_.parameter_tolerance = 1e-8;
    solverOptions_.num_threads = 1;
  }

  // The multi-start grid: tip starts in the upper part of the chart, root starts in the lower,
  // two exponents (near-linear and near-parabolic); amounts from the chart's end values.
  std::vector<TipRootParameters> startGrid() const {
    const double tipAmount = std::max(chart_.y.back(), 0.05);
    const double rootAmount = std::max(chart_.y.front(), 0.05);
    std::vector<TipRootParameters> grid;
    for (const double tip : {0.55, 0.7, 0.85}) {
      for (const double root : {0.45, 0.3, 0.15}) {
        for (const double exponent : {1.3, 2.2}) {
          grid.push_back(clamp({tip, tipAmount, exponent, root, rootAmount, exponent}));
        }
      }
    }
    return grid;
  }

  void setLoss(const Loss& loss) { wrapper_.Reset(loss.make(), ceres::TAKE_OWNERSHIP); }

  Solve solveFrom(const TipRootParameters& start) {
    p_ = clamp(start);
    Solve s;
    ceres::Solve(solverOptions_, &problem_, &s.summary);
    s.p = p_;
    s.converged = s.summary.termination_type == ceres::CONVERGENCE;
    return s;
  }

  // JᵀΩJ at p: the Jacobian with the loss applied (Triggs' correction, as ceres::Covariance
  // uses), bounds ignored. Inverted in identify(), which also finds what it cannot determine
  // (ceres::Covariance would only fail, logging, on a rank-deficient one).
  Eigen::Matrix<double, 6, 6> information(const TipRootParameters& p) {
    p_ = p;
    ceres::Problem::EvaluateOptions options;
    options.apply_loss_function = true;
    options.num_threads = 1;
    double cost = 0.0;
    ceres::CRSMatrix jacobian;
    Eigen::Matrix<double, 6, 6> h = Eigen::Matrix<double, 6, 6>::Zero();
    if (!problem_.Evaluate(options, &cost, nullptr, nullptr, &jacobian)) return h * kNaN;
    for (int r = 0; r < jacobian.num_rows; ++r) {
      const auto from = static_cast<std::size_t>(jacobian.rows[static_cast<std::size_t>(r)]);
      const auto to = static_cast<std::size_t>(jacobian.rows[static_cast<std::size_t>(r) + 1]);
      for (std::size_t a = from; a < to; ++a) {
        for (std::size_t b = from; b < to; ++b) {
          h(jacobian.cols[a], jacobian.cols[b]) += jacobian.values[a] * jacobian.values[b];
        }
      }
    }
    return h;
  }

 private:
  static ceres::Problem::Options problemOptions() {
    ceres::Problem::Options o;
    o.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;  // the one wrapper, a member
    return o;
  }

  TipRootParameters clamp(TipRootParameters p) const {
    for (std::size_t i = 0; i < 6; ++i) p[i] = std::clamp(p[i], lower_[i], upper_[i]);
    return p;
  }

  const Chart& chart_;
  ceres::LossFunctionWrapper wrapper_;
  ceres::Problem problem_;
  ceres::Solver::Options solverOptions_;
  TipRootParameters p_{};
  TipRootParameters lower_{}, upper_{};
};

// Solves from every start; the lowest converged final cost wins (the lowest of all when none
// converged, flagged by the caller).
Solve bestOf(TipRootFitter& fitter, const std::vector<TipRootParameters>& starts, SolverSummary& tally) {
  Solve best;
  bool haveBest = false;
  for (const auto& start : starts) {
    Solve s = fitter.solveFrom(start);
    ++tally.starts;
    if (s.converged) ++tally.convergedStarts;
    const bool better = !haveBest || (s.converged && !best.converged) ||
                        (s.converged == best.converged && s.summary.final_cost < best.summary.final_cost);
    if (better) {
      best = s;
      haveBest = true;
    }
  }
  return best;
}

constexpr const char* kReliefNames[2] = {"tip relief", "root relief"};
constexpr double kShowsRelief = 2.0;      // amount / σ above which a chart shows a relief
constexpr double kNoDependence = 1e-20;   // a parameter's information relative to the largest
constexpr double kRankTolerance = 1e-12;  // smallest / largest eigenvalue of the scaled information

struct Identified {
  Eigen::Matrix<double, 6, 6> covariance;  // normalised parameters; NaN rows/columns where not identifiable
  std::array<bool, 6> identifiable{};
  std::array<std::string, 6> because;
};

// σ²·H⁻¹ over the parameters flagged in `live` (normalised units, NaN elsewhere); before that,
// drops (with `because`) each parameter that carries a null direction of the information
// scaled to unit diagonal, until none is left.
Eigen::Matrix<double, 6, 6> liveCovariance(const Eigen::Matrix<double, 6, 6>& h, double sigma, std::array<bool, 6>& live,
                                           std::array<std::string, 6>& because) {
  Eigen::Matrix<double, 6, 6> covariance;
  covariance.fill(kNaN);
  while (true) {
    std::vector<Eigen::Index> at;
    for (std::size_t i = 0; i < 6; ++i) {
      if (live[i]) at.push_back(static_cast<Eigen::Index>(i));
    }
    const auto k = static_cast<Eigen::Index>(at.size());
    if (k == 0) return covariance;
    const auto scale = [&](Eigen::Index a) { return std::sqrt(h(at[static_cast<std::size_t>(a)], at[static_cast<std::size_t>(a)])); };
    Eigen::MatrixXd m(k, k);
    for (Eigen::Index a = 0; a < k; ++a) {
      for (Eigen::Index b = 0; b < k; ++b) {
        m(a, b) = h(at[static_cast<std::size_t>(a)], at[static_cast<std::size_t>(b)]) / (scale(a) * scale(b));
      }
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(m);
    if (eigen.eigenvalues()(0) > kRankTolerance * eigen.eigenvalues()(k - 1)) {
      const Eigen::MatrixXd inverse = eigen.eigenvectors() * eigen.eigenvalues().cwiseInverse().asDiagonal() *
                                      eigen.eigenvectors().transpose();
      for (Eigen::Index a = 0; a < k; ++a) {
        for (Eigen::Index b = 0; b < k; ++b) {
          covariance(at[static_cast<std::size_t>(a)], at[static_cast<std::size_t>(b)]) =
              sigma * sigma * inverse(a, b) / (scale(a) * scale(b));
        }
      }
      return covariance;
    }
    Eigen::Index worst = 0;
    eigen.eigenvectors().col(0).cwiseAbs().maxCoeff(&worst);
    const auto i = static_cast<std::size_t>(at[static_cast<std::size_t>(worst)]);
    live[i] = false;
    because[i] = "the chart cannot tell it from the other parameters (rank-deficient Jacobian)";
  }
}

// What the chart determines (see ProfileFit::identifiable) and σ²·H⁻¹ over it; sigma and H in
// the fit's normalised units. A relief whose amount is not above 2 σ of zero (σ from the
// covariance with its start and exponent free, so a spurious relief over a few points of noise
// does not count) shows nothing: its start and exponent are dropped and the rest recomputed.
Identified identify(const Eigen::Matrix<double, 6, 6>& h, const TipRootParameters& p, double sigma) {
  Identified id;
  id.covariance.fill(kNaN);
  id.identifiable.fill(true);
  if (!std::isfinite(sigma) || !h.allFinite()) {
    id.identifiable.fill(false);
    id.because.fill("no residual degrees of freedom to estimate the chart's noise");
    return id;
  }
  const auto showsNothing = [&](std::size_t relief) {
    return std::string(kReliefNames[relief]) + ": no points show it (amount not above 2σ of zero)";
  };
  const double largest = h.diagonal().maxCoeff();
  for (std::size_t i = 0; i < 6; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    if (h(ii, ii) > kNoDependence * largest) continue;
    id.identifiable[i] = false;
    // A relief of amount 0 leaves its start and exponent without any effect on the curve.
    const std::size_t relief = i / 3;
    id.because[i] = i % 3 != 1 && !(p[3 * relief + 1] > 0.0) ? showsNothing(relief) : "no chart point depends on it";
  }
  while (true) {
    id.covariance = liveCovariance(h, sigma, id.identifiable, id.because);
    bool dropped = false;
    for (std::size_t relief = 0; relief < 2; ++relief) {
      const std::size_t start = 3 * relief, amount = 3 * relief + 1, exponent = 3 * relief + 2;
      if (!id.identifiable[amount] || !(id.identifiable[start] || id.identifiable[exponent])) continue;
      const auto a = static_cast<Eigen::Index>(amount);
      if (p[amount] > kShowsRelief * std::sqrt(std::max(0.0, id.covariance(a, a)))) continue;
      for (const std::size_t i : {start, exponent}) {
        id.identifiable[i] = false;
        id.because[i] = showsNothing(relief);
      }
      dropped = true;
    }
    if (!dropped) return id;
  }
}

}  // namespace

// On more than kStartPoints fitted points the grid of starts runs on kStartPoints of them, evenly by
// index (it only has to find the basin), and the fits from its best starts on all the fitted points.
ProfileFit fitTipRoot(const std::vector<ChartPoint>& points, const Chart& c, const Chart& f,
                      const ProfileFitOptions& options) {
  ProfileFit fit;
  fit.shape = FitShape::TipRoot;
  fit.solver.method = "ceres levenberg-marquardt";
  TipRootFitter fitter(f, options);
  const std::size_t n = c.n();
  const bool sampledStarts = f.n() > kStartPoints;
  const Chart startChart = sampledStarts ? subset(f, evenlyByIndex(f.n(), kStartPoints)) : Chart{};
  std::optional<TipRootFitter> startFitter;
  if (sampledStarts) startFitter.emplace(startChart, options);
  // The best of `starts`: on the fitted points, or found on the sample and polished on them.
  const auto bestFrom = [&](const std::vector<TipRootParameters>& starts) {
    if (!sampledStarts) return bestOf(fitter, starts, fit.solver);
    const Solve sampled = bestOf(*startFitter, starts, fit.solver);
    return bestOf(fitter, {sampled.p}, fit.solver);
  };

  // Plain least squares from the grid: the basins, and the residuals for the default loss scale.
  fitter.setLoss(Loss{});
  if (startFitter) startFitter->setLoss(Loss{});
  Solve best = bestFrom(fitter.startGrid());
  Loss loss;
  loss.kind = options.loss;
  if (options.loss != RobustLoss::None) {
    std::vector<double> r(f.n());
    for (std::size_t i = 0; i < f.n(); ++i) r[i] = std::sqrt(f.w[i]) * (tipRootAt(best.p, f.u[i], f.blend) - f.y[i]);
    loss.a = options.lossScale ? *options.lossScale / c.yScale : defaultLossScale(options.loss, r);
    // The robust fit from the grid again (an outlier may have pulled every plain solution into
    // the wrong basin) and from the best plain solution.
    fitter.setLoss(loss);
    if (startFitter) startFitter->setLoss(loss);
    std::vector<TipRootParameters> starts = fitter.startGrid();
    starts.push_back(best.p);
    const TipRootParameters plain = best.p;
    best = bestFrom(starts);
    // On a sample, the plain solution polished with the loss as well: the sample's robust best
    // and it compete on all the fitted points.
    if (sampledStarts) {
      const Solve fromPlain = bestOf(fitter, {plain}, fit.solver);
      if ((fromPlain.converged && !best.converged) ||
          (fromPlain.converged == best.converged && fromPlain.summary.final_cost < best.summary.final_cost)) {
        best = fromPlain;
      }
    }
  }
  fit.converged = best.converged;
  if (!fit.converged) fit.failure = "no start of the tip-root fit converged (" + best.summary.message + ")";

  const double y2 = c.yScale * c.yScale;
  fit.solver.initialCost = best.summary.initial_cost * y2;
  fit.solver.finalCost = best.summary.final_cost * y2;
  fit.solver.iterations = best.summary.num_successful_steps + best.summary.num_unsuccessful_steps;
  fit.solver.termination = ceres::TerminationTypeToString(best.summary.termination_type);

  const auto& p = best.p;
  FittedModification& m = fit.modification;
  m.shape = FittedShape::TipRoot;
  m.blendWidth = options.blendWidth;
  // The end rolls as given (not roll0 + span, which may differ from them in the last bit).
  m.tip = {c.roll0 + p[0] * c.span, options.tipEndRoll.value_or(points.back().roll), p[1] * c.yScale, p[2]};
  m.root = {c.roll0 + p[3] * c.span, options.rootEndRoll.value_or(points.front().roll), p[4] * c.yScale, p[5]};
  fit.curve = fittedDeviation(m);
  fit.effectiveParameters = 6.0;

  std::vector<double> fitted(n);
  for (std::size_t i = 0; i < n; ++i) fitted[i] = tipRootAt(p, c.u[i], c.blend);
  summarise(c, points, loss, fitted, 6.0, fit);
  fit.pointsFitted = f.n();

  // Covariance σ̂²·(JᵀΩJ)⁻¹ over what the chart determines, σ̂ from the robust-weighted
  // residuals (summarise), back in SI through the normalisation's factors.
  fit.parameterNames = fittedParameterNames(m);
  fit.parameterValues = Eigen::VectorXd(6);
  fit.parameterValues << m.tip.startRoll, m.tip.amount, m.tip.exponent, m.root.startRoll, m.root.amount,
      m.root.exponent;
  const Identified id = identify(fitter.information(p), p, fit.noiseSigma / c.yScale);
  const std::array<double, 6> factor = {c.span, c.yScale, 1.0, c.span, c.yScale, 1.0};
  fit.covariance = Eigen::MatrixXd(6, 6);
  fit.identifiable.assign(id.identifiable.begin(), id.identifiable.end());
  fit.unidentifiedBecause.assign(id.because.begin(), id.because.end());
  fit.covarianceAvailable = false;
  for (std::size_t i = 0; i < 6; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    for (std::size_t j = 0; j < 6; ++j) {
      const auto jj = static_cast<Eigen::Index>(j);
      fit.covariance(ii, jj) = id.covariance(ii, jj) * factor[i] * factor[j];
    }
    fit.tipRootSd[i] = id.identifiable[i] ? std::sqrt(std::max(0.0, fit.covariance(ii, ii))) : kNaN;
    fit.covarianceAvailable = fit.covarianceAvailable || id.identifiable[i];
  }
  return fit;
}

}  // namespace gearopt::optim::fitting
