// Fitting digitised profile charts (deviation from the involute against roll angle) into smooth
// modifications (models/fitted_profile.hpp). Tip-root shape: Ceres, one autodiff residual
// functor per chart point, a robust loss, box bounds, several starts, covariance from
// ceres::Covariance. Spline: a penalised least-squares natural cubic spline, its smoothing chosen
// by generalised cross-validation. No I/O: points arrive in SI, checked by the reader.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "models/fitted_profile.hpp"

namespace gearopt::optim {

struct ChartPoint {
  double roll = 0.0;       // rad, the gear's own roll angle
  double deviation = 0.0;  // m, chart scale factor applied
  double weight = 1.0;     // > 0, relative (normalised to mean 1 inside the fit)
};

enum class FitShape { TipRoot, Spline, Auto };
enum class RobustLoss { Huber, Cauchy, None };

std::optional<FitShape> parseFitShape(std::string_view name);   // tip-root, spline, auto
std::string_view fitShapeName(FitShape shape);
std::optional<RobustLoss> parseRobustLoss(std::string_view name);  // huber, cauchy, none
std::string_view robustLossName(RobustLoss loss);

// The fewest chart points a shape can be fitted to: its parameter count (6 for tip-root: start,
// amount and exponent of each relief; 4 for the spline, a cubic's coefficients). Auto needs the
// tip-root count, as it fits both.
int minimumPoints(FitShape shape);

// Residual scale at which the robust loss gives up 5 % efficiency on Gaussian noise (Huber
// 1.345 σ, Cauchy 2.385 σ): the default loss scale, times a robust σ of a plain fit.
inline constexpr double kHuberTuning = 1.345;
inline constexpr double kCauchyTuning = 2.385;

struct ProfileFitOptions {
  FitShape shape = FitShape::TipRoot;
  // Cauchy by default: its influence falls back to zero for gross errors, which a mis-digitised
  // point is; Huber only bounds it (on synthetic charts a point 10σ off still moved Huber's fit
  // by up to the plain fit's shift, Cauchy's by a fraction; docs/fit-profile.md).
  RobustLoss loss = RobustLoss::Cauchy;
  // m. Default: the tuning constant above times 1.4826 × the median absolute residual of the
  // plain least-squares fit (a robust σ that one outlier cannot inflate).
  std::optional<double> lossScale;
  double blendWidth = 1.0 * 3.14159265358979323846 / 180.0;  // rad, C¹ blend at each relief's start
  double exponentMin = 1.0;  // 1 = linear relief
  double exponentMax = 3.0;  // past cubic a chart cannot tell exponent from start
  int maxIterations = 200;   // per Ceres solve
  // Where the tip relief reaches its amount and the root relief its (rad), which also sets the
  // fit's normalisation. Default: the chart's last and first points. The traces of several teeth
  // share them, so their amounts mean the same (fitProfileTraces); the points must lie between.
  std::optional<double> rootEndRoll, tipEndRoll;
  // Spline knots (rad, strictly increasing, at least 2). Default: the chart's roll angles. Of
  // either, at most 40 are kept (at data quantiles beyond that).
  std::vector<double> knots;

  // The first bad field as "field = value: what (expected …)", or nothing when valid.
  std::optional<std::string> validate() const;
};

// What the solver did, reported like Ceres' Solver::Summary. Costs are ½ Σ ρ(w r²) in m², with
// the weights normalised to mean 1 and ρ the robust loss (ρ(s) = s without one).
struct SolverSummary {
  std::string method;        // "ceres levenberg-marquardt" or "penalised least squares + IRLS"
  double initialCost = 0.0;  // of the best start's initial point (spline: the plain fit's)
  double finalCost = 0.0;
  int iterations = 0;        // of the best start (spline: reweighting passes)
  std::string termination;   // Ceres' TerminationType name, e.g. "CONVERGENCE"
  int starts = 0;            // starts solved (plain and robust passes together)
  int convergedStarts = 0;
};

struct DownWeightedPoint {
  std::size_t index = 0;  // into the chart points
  double residual = 0.0;  // m, fitted − chart
  double weight = 1.0;    // the robust loss's weight ρ'(r²) at the solution, < 0.5
};

struct ProfileFit {
  FitShape shape = FitShape::TipRoot;  // TipRoot or Spline
  FittedModification modification;     // the curve as a model holds it (type fitted), SI
  std::shared_ptr<const DeviationCurve> curve;

  // The fitted parameters by model key (fittedParameterNames: tip_start_roll_deg, tip_amount,
  // tip_exponent, root_start_roll_deg, root_amount, root_exponent; or spline_knots[j]), their
  // values in SI (rad, m) and their covariance in SI: tip-root σ̂²(JᵀΩJ)⁻¹ over the identifiable
  // parameters (conditional on the others held), NaN in the rows and columns of the others;
  // spline the posterior σ̂²(XᵀWX + λΩ)⁻¹ of the knot values.
  std::vector<std::string> parameterNames;
  Eigen::VectorXd parameterValues;
  Eigen::MatrixXd covariance;
  // What the chart determines. Not identifiable: the start and exponent of a relief whose amount
  // is not above 2 σ of zero (no point shows the relief), a parameter no point's residual
  // depends on, one the Jacobian cannot tell from the others (numerical rank), and everything
  // when there are no residual degrees of freedom for σ̂.
  std::vector<bool> identifiable;
  std::vector<std::string> unidentifiedBecause;  // per parameter; empty when identifiable

  // Tip-root: standard deviations of tip start (rad), tip amount (m), tip exponent, root start,
  // root amount, root exponent, in that order; NaN where not identifiable.
  std::array<double, 6> tipRootSd{};
  bool covarianceAvailable = false;  // some parameter has a standard deviation
  // Spline: standard deviations of the knot values (m), the smoothing weight λ (on ∫δ''² in the
  // fit's normalised roll angle and deviation), and the effective parameter count.
  std::vector<double> knotSd;
  double smoothing = 0.0;
  double effectiveParameters = 0.0;  // 6 for tip-root, trace of the hat matrix for the spline

  // The points the solver fitted: all of them, or kMaxFitPoints of a larger chart evenly by index
  // (the residuals below are every point's).
  std::size_t pointsFitted = 0;
  std::vector<double> fitted;     // m, at each chart point
  std::vector<double> residuals;  // m, fitted − chart
  std::vector<double> robustWeights;  // ρ'(r²) of each point at the solution (1 without a loss)
  double rmsResidual = 0.0;       // m, unweighted
  double maxResidual = 0.0;       // m, largest |residual|
  std::size_t maxResidualIndex = 0;
  double noiseSigma = 0.0;  // m, σ̂ = √(Σ ω r² / (Σ ω − k)), ω the robust weights
  double lossScale = 0.0;   // m, 0 for loss none
  // Bayesian information criterion n·ln(Σ w r²/n) + k·ln n (k the effective parameters): auto
  // picks the lowest.
  double bic = 0.0;
  SolverSummary solver;
  std::vector<DownWeightedPoint> downWeighted;
  bool converged = true;
  std::string failure;  // why not, when !converged
};

struct ProfileFitResult {
  ProfileFit best;                     // the requested shape, or auto's choice
  std::vector<ProfileFit> candidates;  // every shape fitted (auto: tip-root, spline)
};

// A chart (one trace) of more points than this is fitted on this many of them, evenly by index:
// a fit of six parameters (or a spline of at most 40 knots) gains nothing measurable from more,
// and the time stays linear in the chart's points (docs/fit-profile.md "Large charts").
inline constexpr std::size_t kMaxFitPoints = 50000;

// Fits one gear's chart. Points must be at least minimumPoints(shape), with strictly increasing
// finite roll angles, finite deviations and positive finite weights; anything else throws
// std::invalid_argument (the readers report it with file and line first).
ProfileFitResult fitProfile(const std::vector<ChartPoint>& points, const ProfileFitOptions& options);

// One gear measured on several teeth: each trace fitted on its own (a robust loss would take the
// scatter between teeth in a pooled fit for outliers), all sharing the end roll angles (the
// extremes over the traces) and the spline knots (the traces' roll angles together), so that
// their parameters mean the same. The gear's modification is the mean of the traces'
// parameters; its covariance is the fit's own uncertainty of that mean, (1/K²) Σ_k C_k, plus the
// tooth-to-tooth spread, the sample covariance S of the K parameter vectors (which holds each
// trace's own fitting noise too, so it errs on the wide side). One trace: exactly fitProfile.
struct TraceFits {
  FitShape shape = FitShape::TipRoot;    // of every trace: the requested shape, or auto's by total BIC
  std::vector<ProfileFitResult> traces;  // per trace; .best has `shape`
  FittedModification modification;      // the mean, as a model holds it (SI)
  std::shared_ptr<const DeviationCurve> curve;
  std::vector<std::string> parameterNames;
  Eigen::VectorXd mean;                  // SI; over the traces where the parameter is identifiable
  Eigen::MatrixXd fitCovariance;         // (1/K²) Σ_k C_k over the identifiable parameters, NaN elsewhere
  Eigen::MatrixXd spread;                // S (K − 1 denominator); zero for one trace
  Eigen::MatrixXd covariance;            // fitCovariance + spread
  std::vector<bool> identifiable;        // in every trace
  std::vector<std::string> unidentifiedBecause;
  bool converged = true;
  std::string failure;
};

TraceFits fitProfileTraces(const std::vector<std::vector<ChartPoint>>& traces, const ProfileFitOptions& options);

// Keeps Ceres' glog messages off the terminal (a rank-deficient problem or a failed linear solve
// logs before GearOpt can say it properly): only fatal ones still reach standard error. Call once
// before fitting, from a program, not a library.
void quietSolverLogging();

}  // namespace gearopt::optim
