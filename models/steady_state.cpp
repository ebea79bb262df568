// The steady state of the 4-DOF model at one speed (MODEL.md §5): shooting on the one-period map,
// then, if no attracting orbit is found, a transient integrated until every mode has decayed,
// watching the Poincaré samples (the state once per mesh period) for an orbit of k ≤ 8 periods,
// which is then solved by shooting over k periods. What is left is a motion with no short orbit;
// its statistics come from a window integrated after the transient (models/dynamic_analysis.cpp).
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "models/steady_state.hpp"
#include "models/torsional_gauge.hpp"

namespace gearopt {

using detail::Gauge;
using detail::maxAbsDifference;

namespace {

using Vec8 = Eigen::Matrix<double, 8, 1>;
using Mat8 = Eigen::Matrix<double, 8, 8>;

struct ShootResult {
  bool converged = false;
  TorsionalState start;
  double loadTorque = 0.0;
  int periods = 0;
  double floquetMultiplier = std::numeric_limits<double>::quiet_NaN();
  Mat8 jacobian = Mat8::Zero();
  bool haveJacobian = false;
  bool traced = false;  // `trace` holds the period integrated from the converged start (k = 1)
  bool stalled = false; // accepted at a kink of the period map, within kStallFactor × tolerance
};

// How far above the tolerance a stalled Newton iteration is still accepted (see shoot()): its
// residual is reported as the periodicity residual; 100 × 10⁻⁷ of the static mesh deflection
// moves the peak load by some 10⁻⁵ of itself.
constexpr double kStallFactor = 100.0;

// Newton on the k-period map. Unknowns: the start state with q₁ = 0 (7 numbers) and the load
// torque; equations: the state repeats after k periods (7) and the start has no rigid-body
// momentum relative to the nominal speed (1), which pins the neutral mode. The Jacobian comes
// from finite differences or from a neighbouring solution; between fresh ones it is updated by
// Broyden's rank-one rule, and a step that does not halve the residual asks for a fresh one.
class Shooter {
 public:
  Shooter(const TorsionalIntegrator& integ, const Gauge& gauge, double angleScale, double rateScale, double loadTorque,
          int k)
      : integ_(integ),
        gauge_(gauge),
        angleScale_(angleScale),
        rateScale_(rateScale),
        torqueScale_(std::max(std::abs(loadTorque), 1e-12)),
        momentumScale_(gauge.modalInertia() * rateScale),
        k_(k),
        gearPair_(integ.drive().model == DriveModel::GearPair) {}

  // The gear-pair model's motor and load coordinates move with the gears (DriveTrain): their
  // unknowns (0, 2, 3, 6) are not read by unpack() and pack to 0, so each has the equation
  // z_i = 0 (a −1 on the Jacobian's diagonal, a Floquet multiplier 0) and the Newton iteration
  // solves the gear pair's own four unknowns.
  Vec8 pack(const TorsionalState& y, double tl) const {
    Vec8 z;
    z << y.q[0] / angleScale_, y.q[2] / angleScale_, y.q[3] / angleScale_, y.v[0] / rateScale_, y.v[1] / rateScale_,
        y.v[2] / rateScale_, y.v[3] / rateScale_, tl / torqueScale_;
    if (gearPair_) z(0) = z(2) = z(3) = z(6) = 0.0;
    return z;
  }
  void unpack(const Vec8& z, TorsionalState& y, double& tl) const {
    if (gearPair_) {
      y.q = {0.0, 0.0, z(1) * angleScale_, z(1) * angleScale_};
      y.v = {z(4) * rateScale_, z(4) * rateScale_, z(5) * rateScale_, z(5) * rateScale_};
    } else {
      y.q = {z(0) * angleScale_, 0.0, z(1) * angleScale_, z(2) * angleScale_};
      y.v = {z(3) * rateScale_, z(4) * rateScale_, z(5) * rateScale_, z(6) * rateScale_};
    }
    tl = z(7) * torqueScale_;
  }
  Vec8 residual(const Vec8& z, PeriodTrace* trace) {
    TorsionalState y;
    double tl;
    unpack(z, y, tl);
    const double h0 = gauge_.momentum(y);
    for (int p = 0; p < k_; ++p) {
      integ_.period(y, tl, k_ == 1 ? trace : nullptr);
      ++periods_;
    }
    gauge_.normalise(y);
    Vec8 r = pack(y, tl) - z;
    r(7) = h0 / momentumScale_;
    return r;
  }
  int periods() const { return periods_; }

 private:
  const TorsionalIntegrator& integ_;
  const Gauge& gauge_;
  double angleScale_, rateScale_, torqueScale_, momentumScale_;
  int k_;
  bool gearPair_;
  int periods_ = 0;
};

// The largest Floquet multiplier apart from the rigid-body one: the eigenvalues of the k-period
// map's Jacobian (the state block of the Newton Jacobian plus I); one of them is 1, the rigid
// rotation at a slightly different speed.
double floquetMultiplier(const Mat8& J) {
  const Eigen::Matrix<double, 7, 7> monodromy = J.topLeftCorner<7, 7>() + Eigen::Matrix<double, 7, 7>::Identity();
  const Eigen::EigenSolver<Eigen::Matrix<double, 7, 7>> eigen(monodromy, false);
  const auto values = eigen.eigenvalues();
  int rigid = 0;
  for (int i = 1; i < 7; ++i) {
    if (std::abs(values(i) - 1.0) < std::abs(values(rigid) - 1.0)) rigid = i;
  }
  double largest = 0.0;
  for (int i = 0; i < 7; ++i) {
    if (i != rigid) largest = std::max(largest, std::abs(values(i)));
  }
  return largest;
}

ShootResult shoot(const TorsionalIntegrator& integ, const Gauge& gauge, TorsionalState start, double loadTorque,
                  double angleScale, double rateScale, double tolerance, int maxPeriods, int k, const WarmStart* warm,
                  PeriodTrace* trace) {
  ShootResult out;
  Shooter f(integ, gauge, angleScale, rateScale, loadTorque, k);
  // The trial steps' trace: reused by each thread (a period's trace is some 100 kB; allocating
  // it per call would cost more than the period).
  thread_local PeriodTrace trial;
  if (trace) trial.resize(integ.excitation().steps, integ.excitation().pairs);
  gauge.normalise(start);
  Vec8 z = f.pack(start, loadTorque);
  Vec8 r = f.residual(z, trace);
  bool traced = trace != nullptr;
  Mat8 J;
  bool haveJ = false, fresh = false;
  if (warm && warm->haveJacobian) {
    J = Eigen::Map<const Mat8>(warm->jacobian.data());
    haveJ = true;
  }
  const auto freshJacobian = [&](double norm) {
    const double eps = std::clamp(1e-3 * norm, 1e-9, 1e-6);
    for (int c = 0; c < 8; ++c) {
      Vec8 zc = z;
      zc(c) += eps;
      J.col(c) = (f.residual(zc, nullptr) - r) / eps;
    }
    haveJ = fresh = true;
  };
  for (int iteration = 0; iteration < 40 && f.periods() < maxPeriods; ++iteration) {
    const double norm = r.lpNorm<Eigen::Infinity>();
    if (!std::isfinite(norm)) break;
    if (norm <= tolerance) {
      out.converged = true;
      break;
    }
    if (!haveJ) freshJacobian(norm);
    Eigen::FullPivLU<Mat8> lu(J);
    if (!lu.isInvertible()) {
      if (fresh) break;
      haveJ = false;
      continue;
    }
    const Vec8 step = lu.solve(-r);
    double t = 1.0;
    bool accepted = false;
    const bool freshStep = fresh;
    for (int halving = 0; halving < (fresh ? 6 : 1); ++halving, t *= 0.5) {
      const Vec8 zt = z + t * step;
      const Vec8 rt = f.residual(zt, trace ? &trial : nullptr);
      const double nt = rt.lpNorm<Eigen::Infinity>();
      if (std::isfinite(nt) && nt < norm) {
        const Vec8 dz = zt - z;
        // Broyden's update keeps the Jacobian consistent with the step just taken.
        J += ((rt - r) - J * dz) * dz.transpose() / dz.squaredNorm();
        if (nt > 0.5 * norm) haveJ = false;  // slow progress: a fresh Jacobian next
        fresh = false;
        z = zt;
        r = rt;
        if (trace) std::swap(*trace, trial);
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      if (fresh) break;
      haveJ = false;  // the reused Jacobian misled: try again with a fresh one
      continue;
    }
    // A fresh Newton step that had to be cut to a quarter or less has met a kink of the period
    // map (a pair entering contact within a step switches its damping force on): Newton stalls
    // there, so a residual within kStallFactor of the tolerance is accepted as it is.
    if (freshStep && t <= 0.25 && r.lpNorm<Eigen::Infinity>() <= kStallFactor * tolerance) {
      out.stalled = true;
      out.converged = true;
      break;
    }
  }
  if (!out.converged && r.lpNorm<Eigen::Infinity>() <= tolerance) out.converged = true;
  f.unpack(z, out.start, out.loadTorque);
  out.traced = traced && out.converged;
  if (out.converged) {
    // Shooting finds periodic motions whether or not they attract: the motion is the steady
    // state only if every Floquet multiplier but the rigid-body one lies inside the unit circle.
    if (!haveJ) freshJacobian(tolerance);
    out.floquetMultiplier = floquetMultiplier(J);
    // A Jacobian carried over from a neighbour (or updated along the steps since it was fresh)
    // is exact only along those steps; near the stability limit judge on a fresh one.
    const double reference = 0.999;
    if (!fresh && out.floquetMultiplier > reference) {
      freshJacobian(tolerance);
      out.floquetMultiplier = floquetMultiplier(J);
    }
    if (!(out.floquetMultiplier < 1.0)) out.converged = false;
    out.jacobian = J;
    out.haveJacobian = true;
  }
  out.periods = f.periods();
  return out;
}

// The smallest period d dividing k after which an orbit of k periods repeats: shooting over k
// periods also converges to an orbit of fewer (a period-1 orbit is an orbit of 2 periods too),
// which must not be reported as a subharmonic. States are compared on the gauge's relative
// coordinates within 100 × the shooting tolerance (a true subharmonic's points differ by the
// motion's own size).
int minimalPeriod(const TorsionalIntegrator& integ, const Gauge& gauge, const TorsionalState& start, double loadTorque,
                  int k, double angleScale, double rateScale, double tolerance) {
  TorsionalState origin = start;
  gauge.normalise(origin);
  const std::array<double, 7> first = gauge.relative(origin, angleScale, rateScale);
  TorsionalState y = origin;
  for (int d = 1; d < k; ++d) {
    integ.period(y, loadTorque);
    gauge.normalise(y);
    if (k % d != 0) continue;
    if (maxAbsDifference(gauge.relative(y, angleScale, rateScale), first) <= 100.0 * tolerance) return d;
  }
  return k;
}

}  // namespace

std::string responseName(ResponseType type, int orbitPeriods) {
  switch (type) {
    case ResponseType::Periodic: return "periodic";
    case ResponseType::Subharmonic: return "period-" + std::to_string(orbitPeriods);
    case ResponseType::SteadyNonPeriodic: return "steady-non-periodic";
    case ResponseType::Unsettled: return "unsettled";
    case ResponseType::Undamped: return "undamped";
  }
  return "unsettled";
}

SteadyState findSteadyState(const TorsionalIntegrator& integ, const TorsionalState& initial, double deflectionScale,
                            const DynamicOptions& options, PeriodTrace* trace) {
  const DriveTrain& drive = integ.drive();
  const Gauge gauge = detail::gaugeOf(drive);
  // Plain variables, not a structured binding: the orbit lambda below captures them (clang 14,
  // which builds the explorer, does not capture structured bindings).
  const detail::StateScales scales = detail::stateScales(integ, deflectionScale);
  const double angleScale = scales.angle, rateScale = scales.rate;
  const double nominal = integ.nominalLoadTorque();
  SteadyState ss;
  if (!drive.damping) {
    // No damping, no steady state: the last of a set number of periods from the initial state.
    ss.response = ResponseType::Undamped;
    ss.start = initial;
    for (int i = 0; i < drive.undampedPeriods - 1; ++i) integ.period(ss.start, nominal);
    ss.loadTorque = nominal;
    ss.periods = drive.undampedPeriods;  // the reported one included
    ss.orbitPeriods = 1;
    ss.method = SteadyStateMethod::Integration;
    return ss;
  }
  // Only a damped system's periodic motion attracts; without damping shooting still finds orbits
  // (their multipliers on the unit circle, to rounding) but none is the steady state.
  const bool damped = detail::forgetsItsStart(drive);
  const WarmStart* warm = options.warm && options.warm->valid ? options.warm : nullptr;
  const TorsionalState start = warm ? warm->start : initial;
  const double startTorque = warm ? warm->loadTorque : nominal;
  ss.warmStarted = warm != nullptr;
  const auto orbit = [&](const ShootResult& s, int k) {
    if (k > 1) k = minimalPeriod(integ, gauge, s.start, s.loadTorque, k, angleScale, rateScale, options.tolerance);
    ss.response = k == 1 ? ResponseType::Periodic : ResponseType::Subharmonic;
    ss.orbitPeriods = k;
    ss.start = s.start;
    ss.loadTorque = s.loadTorque;
    ss.floquetMultiplier = s.floquetMultiplier;
    ss.method = SteadyStateMethod::Shooting;
    if (k == 1) {
      ss.next.valid = true;
      ss.next.start = s.start;
      ss.next.loadTorque = s.loadTorque;
      ss.next.haveJacobian = s.haveJacobian;
      Eigen::Map<Mat8>(ss.next.jacobian.data()) = s.jacobian;
    } else {
      // The next speed's one-period shooting may start from a point of this orbit, not from its
      // k-period Jacobian.
      ss.next.valid = true;
      ss.next.start = s.start;
      ss.next.loadTorque = s.loadTorque;
    }
  };

  // 1. Shooting on the one-period map.
  ShootResult first;
  if (options.shooting) {
    if (trace) trace->resize(integ.excitation().steps, integ.excitation().pairs);
    first = shoot(integ, gauge, start, startTorque, angleScale, rateScale, options.tolerance, drive.maxPeriods, 1, warm,
                  trace);
    ss.periods = first.periods;
    if (!damped) first.converged = false;
    if (first.converged) {
      orbit(first, 1);
      ss.traced = first.traced;
      return ss;
    }
    if (warm && !options.continuation) {
      // A neighbour's orbit may belong to another branch: try once from the static state. A
      // continuation does not: the motion reached from the previous speed's state is the answer,
      // and the transient below starts there (`initial`).
      const ShootResult cold = shoot(integ, gauge, initial, nominal, angleScale, rateScale, options.tolerance,
                                     std::max(1, drive.maxPeriods - ss.periods), 1, nullptr, trace);
      ss.periods += cold.periods;
      if (cold.converged && damped) {
        orbit(cold, 1);
        ss.traced = cold.traced;
        return ss;
      }
      first = cold;
    }
  }
  ss.traced = false;

  // 2. The transient: whole periods from shooting's best iterate when Newton stalled (closer to
  // the steady state than the static one), from the static state when Newton found an unstable
  // orbit, which integration would otherwise sit on. The load torque follows the mean friction
  // torque period by period.
  const bool unstable = std::isfinite(first.floquetMultiplier) && first.floquetMultiplier >= 1.0;
  // A continuation integrates from the previous speed's state: Newton's iterate may have headed
  // for another of coexisting motions.
  const bool fromShooting = options.shooting && !unstable && !options.continuation &&
                            std::isfinite(first.loadTorque) && std::isfinite(first.start.v[1]);
  TorsionalState y = fromShooting ? first.start : initial;
  double tl = fromShooting ? first.loadTorque : nominal;
  ss.method = SteadyStateMethod::Integration;
  const double periodTime = integ.meshPeriod();
  const double decay = drive.slowestDecayRate;
  const double decayPeriods = decay > 0.0 ? std::ceil(std::log(1e3) / (decay * periodTime)) : 1e9;
  const int budget = std::max(1, drive.maxPeriods - ss.periods);
  // Without shooting (DANST's way) integrate until the end state repeats, up to the budget.
  const int transient =
      options.shooting ? static_cast<int>(std::min<double>(budget, std::max<double>(kMinTransientPeriods, decayPeriods)))
                       : budget;

  struct Sample {
    std::array<double, 7> point;
    TorsionalState state;
    double loadTorque;
  };
  constexpr int kRing = 2 * kMaxOrbitPeriods + 1;
  std::array<Sample, kRing> ring;
  int count = 0;
  std::array<int, kMaxOrbitPeriods + 1> lastTry;
  lastTry.fill(-1000000);
  constexpr int kRetryPeriods = 100;  // before shooting the same k again
  constexpr int kMinPeriods = 10;     // before a repeating end state counts as periodic
  const auto at = [&](int back) -> const Sample& { return ring[static_cast<std::size_t>((count - 1 - back) % kRing)]; };

  gauge.normalise(y);
  ring[0] = {gauge.relative(y, angleScale, rateScale), y, tl};
  count = 1;
  int used = 0;
  while (used < transient) {
    const TorsionalState begin = y;
    const double tlBegin = tl;
    const double frictionMean = integ.period(y, tl);
    ++used;
    tl = nominal + frictionMean / gauge.ratio;
    gauge.normalise(y);
    const std::array<double, 7> now = gauge.relative(y, angleScale, rateScale);
    if (!std::isfinite(now[0]) || !std::isfinite(now[4]) || !std::isfinite(tl)) break;
    ring[static_cast<std::size_t>(count % kRing)] = {now, y, tl};
    ++count;
    const double change = maxAbsDifference(now, at(1).point);
    if (used >= kMinPeriods && change <= options.tolerance && damped) {
      ss.response = ResponseType::Periodic;
      ss.orbitPeriods = 1;
      ss.start = begin;
      gauge.normalise(ss.start);
      ss.loadTorque = tlBegin;
      ss.periods += used;
      ss.transientPeriods = used;
      ss.next = {true, ss.start, ss.loadTorque, false, {}};
      return ss;
    }
    if (count < kRing) continue;
    // Poincaré samples: the smallest k whose samples repeat to 10⁻³ of the motion's size (and
    // clearly better than every k′ < k), then shooting over k periods from the newest sample.
    double size = 0.0;
    for (int b = 1; b < kRing; ++b) size = std::max(size, maxAbsDifference(now, at(b).point));
    std::array<double, kMaxOrbitPeriods + 1> d{};
    for (int k = 1; k <= kMaxOrbitPeriods; ++k) {
      for (int m = 0; m < k; ++m) d[static_cast<std::size_t>(k)] = std::max(d[static_cast<std::size_t>(k)], maxAbsDifference(at(m).point, at(m + k).point));
    }
    // The smallest k whose repetition is as good as the best k's (within a factor 20): an orbit of
    // k periods also repeats after 2k, and a motion close to a period-k orbit repeats after one
    // period only to its own amplitude.
    double best = d[1];
    for (int k = 2; k <= kMaxOrbitPeriods; ++k) best = std::min(best, d[static_cast<std::size_t>(k)]);
    if (!options.shooting) {
      // Integration alone: an orbit of k periods once its samples repeat to the tolerance.
      for (int k = 2; k <= kMaxOrbitPeriods && damped; ++k) {
        if (d[static_cast<std::size_t>(k)] > options.tolerance) continue;
        ss.response = ResponseType::Subharmonic;
        ss.orbitPeriods = k;
        ss.start = at(k).state;
        ss.loadTorque = at(k).loadTorque;
        ss.periods += used;
        ss.transientPeriods = used;
        ss.next = {true, ss.start, ss.loadTorque, false, {}};
        return ss;
      }
      continue;
    }
    for (int k = 1; k <= kMaxOrbitPeriods; ++k) {
      const double dk = d[static_cast<std::size_t>(k)];
      if (!(dk <= 1e-3 * std::max(1.0, size) && dk <= 20.0 * best)) continue;
      if (used - lastTry[static_cast<std::size_t>(k)] < kRetryPeriods) break;
      lastTry[static_cast<std::size_t>(k)] = used;
      const int left = std::max(1, budget - used);
      const ShootResult s = shoot(integ, gauge, at(0).state, at(0).loadTorque, angleScale, rateScale,
                                  options.tolerance, left, k, nullptr, nullptr);
      used += s.periods;
      if (s.converged && damped) {
        orbit(s, k);
        ss.periods += used;
        ss.transientPeriods = used;
        return ss;
      }
      break;
    }
  }
  // 3. No orbit: the statistics of a window from here (the caller integrates it).
  ss.periods += used;
  ss.transientPeriods = used;
  ss.response = ResponseType::Unsettled;  // the window decides between this and SteadyNonPeriodic
  ss.orbitPeriods = 0;
  ss.start = y;
  ss.loadTorque = tl;
  return ss;
}

}  // namespace gearopt
