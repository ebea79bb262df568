// The mesh over one cycle as the dynamic model sees it, the excitation at the integrator's
// instants, and the Runge–Kutta–Nyström integrator with its dense output (MODEL.md §5).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "models/torsional_integrator.hpp"
#include "models/friction.hpp"

namespace gearopt {

namespace {
constexpr double kPi = std::numbers::pi;
}  // namespace

DynamicMesh buildDynamicMesh(const MeshTables& t, const StaticResult& modified, const StaticResult& unmodified) {
  const int M = t.positions, P = t.pairs;
  if (P > kMaxDynamicPairs) throw ModelError("mesh.contact_ratio", "too many tooth pairs for the dynamic model");
  DynamicMesh m;
  m.positions = M;
  m.pairs = P;
  m.torque = modified.torque;
  m.transmittedLoad = modified.transmittedLoad;
  m.meanMeshStiffness = modified.meanMeshStiffness;
  m.rollAngle = modified.rollAngle;
  const std::size_t n = static_cast<std::size_t>(M * P);
  m.stiffness.assign(n, 0.0);
  m.separation = modified.separation;
  m.lambda = t.lambda;
  m.s = t.s;
  m.staticLoad = modified.pairLoad;
  m.pinionStressPerLoad = t.pinionStressPerLoad;
  m.gearStressPerLoad = t.gearStressPerLoad;
  for (std::size_t i = 0; i < n; ++i) {
    if (t.zone[i] == PairZone::Unavailable) continue;
    // pairStiffness is λ²/q (per unit of the approach Δ); the pair's own spring is 1/q.
    m.stiffness[i] = modified.pairStiffness[i] / (t.lambda[i] * t.lambda[i]);
    m.maxStaticLoad = std::max(m.maxStaticLoad, modified.pairLoad[i]);
  }
  m.ste = modified.ste;
  m.stePtp = modified.stePtp;
  m.maxStaticFilletStress = modified.maxFilletStress;

  m.coastStiffness = coastMeshStiffness(t.geometry, unmodified.meshStiffness);
  return m;
}

std::vector<double> coastMeshStiffness(const MeshGeometry& g, const std::vector<double>& unmodifiedStiffness) {
  // The coast flanks of a tooth pair meet on the mirrored line of action. For the pinion tooth
  // whose drive flank touches at s, its coast flank touches at roll angle 2(φ′ + β_b) − s/R_b1
  // (β_b the half tooth angle at the base circle), modulo one base pitch: the coast mesh runs
  // the drive mesh backwards with that phase. The coast flanks are unmodified, so their
  // stiffness is that of the unmodified gears' drive flanks at the mirrored position.
  const int M = static_cast<int>(unmodifiedStiffness.size());
  const double rb1 = g.pinion.baseRadius;
  const double beta = g.pinion.involuteHalfAngle(rb1);
  const double mirror = rb1 * 2.0 * (g.operatingPressureAngle + beta);
  std::vector<double> coast(static_cast<std::size_t>(M), 0.0);
  for (int k = 0; k < M; ++k) {
    const double s = g.sStart + g.basePitch * k / M;
    double x = (mirror - s - g.sStart) / g.basePitch;
    x = (x - std::floor(x)) * M;
    const int k0 = std::min(static_cast<int>(std::floor(x)), M - 1);
    const int k1 = (k0 + 1) % M;
    const double f = x - k0;
    const double ka = unmodifiedStiffness[static_cast<std::size_t>(k0)];
    const double kb = unmodifiedStiffness[static_cast<std::size_t>(k1)];
    coast[static_cast<std::size_t>(k)] = ka + f * (kb - ka);
  }
  return coast;
}

int stepsPerPeriod(const DriveTrain& drive, int positions, double fm) {
  const double highest = drive.naturalFrequencies.empty() ? 0.0 : drive.naturalFrequencies.back();
  const double need = std::max(static_cast<double>(std::max(positions, drive.minStepsPerPeriod)),
                               std::ceil(drive.stepsPerMode * highest / fm));
  const int multiple = static_cast<int>(std::ceil(need / positions - 1e-12));
  return std::max(1, multiple) * positions;
}

MeshExcitation buildExcitation(const DynamicMesh& m, int steps) {
  MeshExcitation x;
  buildExcitation(m, steps, x);
  return x;
}

void buildExcitation(const DynamicMesh& m, int steps, MeshExcitation& x) {
  const int M = m.positions, P = m.pairs, instants = 2 * steps + 1;
  x.steps = steps;
  x.pairs = P;
  const std::size_t n = static_cast<std::size_t>(instants * P);
  x.stiffness.assign(n, 0.0);
  x.separation.assign(n, 0.0);
  x.separationRate.assign(n, 0.0);
  x.lambda.assign(n, 1.0);
  x.lambdaRate.assign(n, 0.0);
  x.s.assign(n, 0.0);
  x.pinionStressPerLoad.assign(n, 0.0);
  x.gearStressPerLoad.assign(n, 0.0);
  x.coastStiffness.assign(static_cast<std::size_t>(instants), 0.0);
  x.pairArmScale = m.pairArmScale;
  x.pairFaceWidth = m.pairFaceWidth;
  const int perSlice = m.slicePairs > 0 ? m.slicePairs : P;
  const bool stress = m.pinionStressPerLoad.size() == m.stiffness.size();
  // Sample (pair p, position k) with k = M meaning the next cycle: pair p − 1 (of the same slice)
  // at position 0.
  auto index = [&](int p, int k) -> long {
    if (k < M) return static_cast<long>(p) * M + k;
    if (p % perSlice == 0) return -1;
    return static_cast<long>(p - 1) * M;
  };
  for (int i = 0; i < instants; ++i) {
    const double pos = static_cast<double>(i) * M / (2.0 * steps);
    int k0 = static_cast<int>(std::floor(pos));
    if (k0 >= M) k0 = M - 1;
    const double f = pos - k0;
    for (int p = 0; p < P; ++p) {
      const long a = index(p, k0), b = index(p, k0 + 1);
      const std::size_t o = static_cast<std::size_t>(i * P + p);
      const bool aOn = a >= 0 && m.stiffness[static_cast<std::size_t>(a)] > 0.0;
      const bool bOn = b >= 0 && m.stiffness[static_cast<std::size_t>(b)] > 0.0;
      if (aOn && bOn) {
        const std::size_t ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
        auto lerp = [f](double u, double v) { return u + f * (v - u); };
        x.stiffness[o] = lerp(m.stiffness[ua], m.stiffness[ub]);
        x.separation[o] = lerp(m.separation[ua], m.separation[ub]);
        x.separationRate[o] = (m.separation[ub] - m.separation[ua]) * M;
        x.lambda[o] = lerp(m.lambda[ua], m.lambda[ub]);
        x.lambdaRate[o] = (m.lambda[ub] - m.lambda[ua]) * M;
        x.s[o] = lerp(m.s[ua], m.s[ub]);
        if (stress) {
          x.pinionStressPerLoad[o] = lerp(m.pinionStressPerLoad[ua], m.pinionStressPerLoad[ub]);
          x.gearStressPerLoad[o] = lerp(m.gearStressPerLoad[ua], m.gearStressPerLoad[ub]);
        }
      } else if (aOn && f == 0.0) {
        // Exactly at a sample where the pair enters or leaves: its own values, as the static
        // solution has them.
        const std::size_t ua = static_cast<std::size_t>(a);
        x.stiffness[o] = m.stiffness[ua];
        x.separation[o] = m.separation[ua];
        x.lambda[o] = m.lambda[ua];
        x.s[o] = m.s[ua];
        if (stress) {
          x.pinionStressPerLoad[o] = m.pinionStressPerLoad[ua];
          x.gearStressPerLoad[o] = m.gearStressPerLoad[ua];
        }
      }
      // Otherwise the pair cannot touch in this interval (as in the static solution between samples).
    }
    const double ka = m.coastStiffness[static_cast<std::size_t>(k0)];
    const double kb = m.coastStiffness[static_cast<std::size_t>((k0 + 1) % M)];
    x.coastStiffness[static_cast<std::size_t>(i)] = ka + f * (kb - ka);
  }
}

void PeriodTrace::resize(int steps, int pairs) {
  const std::size_t n = static_cast<std::size_t>(steps + 1);
  state.resize(n);
  acceleration.resize(n);
  sample.resize(n);
  for (MeshSample& m : sample) {
    m.load.resize(static_cast<std::size_t>(pairs));
    m.friction.resize(static_cast<std::size_t>(pairs));
  }
}

namespace {

// One pair's excitation at one instant.
struct PairExcitation {
  double stiffness, separation, separationRate, lambda, lambdaRate, s;
};

// The excitation at one of the half-step instants: the tables' own values.
struct AtInstant {
  const double* stiffness;
  const double* separation;
  const double* separationRate;
  const double* lambda;
  const double* lambdaRate;
  const double* s;
  double coastStiffness;
  PairExcitation pair(int j) const {
    return {stiffness[j], separation[j], separationRate[j], lambda[j], lambdaRate[j], s[j]};
  }
};

// The excitation at a fraction f of the way from one half-step instant to the next, per pair on
// demand (no storage, so any number of pairs). Between two instants a pair touches only where it
// can at both (as between positions); exactly at an instant it has that instant's values. The
// rates are the slopes of the interval, which the earlier instant carries.
struct BetweenInstants {
  const MeshExcitation& x;
  std::size_t a, b;  // the two instants' first pair
  double f;
  double coastStiffness;
  PairExcitation pair(int j) const {
    const std::size_t ua = a + static_cast<std::size_t>(j), ub = b + static_cast<std::size_t>(j);
    const bool aOn = x.stiffness[ua] > 0.0, bOn = x.stiffness[ub] > 0.0;
    if (aOn && bOn) {
      return {x.stiffness[ua] + f * (x.stiffness[ub] - x.stiffness[ua]),
              x.separation[ua] + f * (x.separation[ub] - x.separation[ua]),
              x.separationRate[ua],
              x.lambda[ua] + f * (x.lambda[ub] - x.lambda[ua]),
              x.lambdaRate[ua],
              x.s[ua] + f * (x.s[ub] - x.s[ua])};
    }
    if ((f == 0.0 && aOn) || (f == 1.0 && bOn)) {
      const std::size_t only = f == 0.0 ? ua : ub;
      return {x.stiffness[only], x.separation[only], x.separationRate[only],
              x.lambda[only],    x.lambdaRate[only], x.s[only]};
    }
    return {0.0, 0.0, 0.0, 1.0, 0.0, 0.0};
  }
};

}  // namespace

TorsionalIntegrator::TorsionalIntegrator(const DriveTrain& drive, const MeshExcitation& excitation, double rpm)
    : drive_(drive), excitation_(excitation) {
  if (!(rpm > 0.0)) throw ModelError("operating.rpm_start", "speed must be positive");
  if (excitation.pairs > kMaxDynamicPairs) throw ModelError("mesh.contact_ratio", "too many tooth pairs");
  const double omega1 = rpm * 2.0 * kPi / 60.0;
  const double omega2 = omega1 * drive.baseRadiusPinion / drive.baseRadiusGear;
  omega_ = {omega1, omega1, omega2, omega2};
  if (drive.pinionTeeth <= 0) throw ModelError("pinion.teeth", "must be positive");
  meshPeriod_ = 60.0 / (drive.pinionTeeth * rpm);
}

double TorsionalIntegrator::nominalLoadTorque() const {
  return drive_.motorTorque * drive_.baseRadiusGear / drive_.baseRadiusPinion;
}

template <class Point>
void TorsionalIntegrator::forces(const Point& x, const TorsionalState& y, double loadTorque, std::array<double, 4>& a,
                                 MeshSample* sample) const {
  const DriveTrain& d = drive_;
  const double rb1 = d.baseRadiusPinion, rb2 = d.baseRadiusGear;
  const double X = rb1 * y.q[1] - rb2 * y.q[2];
  const double Xd = rb1 * y.v[1] - rb2 * y.v[2];
  const double phaseRate = 1.0 / meshPeriod_;  // du/dt
  const int P = excitation_.pairs;
  const bool record = sample && sample->load.size() >= static_cast<std::size_t>(P) &&
                      sample->friction.size() >= static_cast<std::size_t>(P);

  // Pairs in contact; the mesh damping is shared among them by stiffness. (Two passes over the
  // pairs, the approach recomputed in the second, so that no per-pair storage is needed.)
  double contactStiffness = 0.0;
  for (int j = 0; j < P; ++j) {
    const PairExcitation e = x.pair(j);
    if (e.stiffness > 0.0 && e.lambda * X - e.separation > 0.0) contactStiffness += e.stiffness;
  }
  double meshForce = 0.0;  // Σ λ_j W_j along the line of action
  double tf1 = 0.0, tf2 = 0.0;
  const bool friction = d.damping && d.friction;
  const double w1 = omega_[1] + y.v[1], w2 = omega_[2] + y.v[2];
  const double dampingPerStiffness = contactStiffness > 0.0 ? d.meshDamping / contactStiffness : 0.0;
  for (int j = 0; j < P; ++j) {
    const PairExcitation e = x.pair(j);
    double load = 0.0, mu = 0.0;
    const double approach = e.lambda * X - e.separation;
    if (e.stiffness > 0.0 && approach > 0.0) {
      const double rate = e.lambda * Xd + (e.lambdaRate * X - e.separationRate) * phaseRate;
      load = std::max(0.0, e.stiffness * (approach + dampingPerStiffness * rate));
      meshForce += e.lambda * load;
      if (friction && load > 0.0) {
        // Sliding and rolling (sum) velocities from the radii of curvature ρ₁ = s, ρ₂ = C sin φ′ − s
        // (a slice's scaled by its c).
        const auto ju = static_cast<std::size_t>(j);
        const double c = excitation_.pairArmScale.empty() ? 1.0 : excitation_.pairArmScale[ju];
        const double rho1 = c * e.s, rho2 = c * (d.lineOfActionLength - e.s);
        const double vs = rho1 * w1 - rho2 * w2, vt = rho1 * w1 + rho2 * w2;
        const double width = excitation_.pairFaceWidth.empty() ? d.faceWidth : excitation_.pairFaceWidth[ju];
        mu = frictionCoefficient(d.lubrication, {std::abs(vs), vt, load, width, d.lubricantViscosity});
        const double force = smoothedSign(vs, vt) * mu * load;
        tf1 -= force * rho1;
        tf2 += force * rho2;
      }
    }
    if (record) {
      sample->load[static_cast<std::size_t>(j)] = load;
      sample->friction[static_cast<std::size_t>(j)] = mu;
    }
  }
  // Back-side contact once the coast flanks close the backlash.
  double coast = 0.0;
  const double yCoast = -X - d.normalBacklash;
  if (yCoast > 0.0 && x.coastStiffness > 0.0) coast = std::max(0.0, x.coastStiffness * yCoast - d.meshDamping * Xd);

  if (d.model == DriveModel::GearPair) {
    // The gear pair alone: the motor torque on the pinion, the load torque on the gear; the motor
    // and load coordinates move with them (DriveTrain).
    a[1] = (d.motorTorque - rb1 * meshForce + rb1 * coast + tf1) / d.inertia[1];
    a[2] = (rb2 * meshForce - rb2 * coast + tf2 - loadTorque) / d.inertia[2];
    a[0] = a[1];
    a[3] = a[2];
  } else {
    const double ts1 = d.inputShaftStiffness * (y.q[0] - y.q[1]);
    const double ts2 = d.outputShaftStiffness * (y.q[2] - y.q[3]);
    const auto& C = d.shaftDamping;
    std::array<double, 4> damp;
    for (std::size_t r = 0; r < 4; ++r) {
      damp[r] = C[4 * r] * y.v[0] + C[4 * r + 1] * y.v[1] + C[4 * r + 2] * y.v[2] + C[4 * r + 3] * y.v[3];
    }
    a[0] = (d.motorTorque - ts1 - damp[0]) / d.inertia[0];
    a[1] = (ts1 - rb1 * meshForce + rb1 * coast + tf1 - damp[1]) / d.inertia[1];
    a[2] = (rb2 * meshForce - rb2 * coast + tf2 - ts2 - damp[2]) / d.inertia[2];
    a[3] = (ts2 - loadTorque - damp[3]) / d.inertia[3];
  }
  if (sample) {
    sample->approach = X;
    sample->coastLoad = coast;
    sample->meshForce = meshForce;
    sample->frictionTorquePinion = tf1;
    sample->frictionTorqueGear = tf2;
  }
}

void TorsionalIntegrator::accelerations(int instant, const TorsionalState& y, double loadTorque,
                                        std::array<double, 4>& a, MeshSample* sample) const {
  const MeshExcitation& x = excitation_;
  const std::size_t base = static_cast<std::size_t>(instant * x.pairs);
  const AtInstant p{x.stiffness.data() + base, x.separation.data() + base, x.separationRate.data() + base,
                    x.lambda.data() + base,    x.lambdaRate.data() + base, x.s.data() + base,
                    x.coastStiffness[static_cast<std::size_t>(instant)]};
  forces(p, y, loadTorque, a, sample);
}

void TorsionalIntegrator::meshLoads(double instant, const TorsionalState& y, MeshSample& sample) const {
  const MeshExcitation& x = excitation_;
  const int last = 2 * x.steps;
  instant = std::clamp(instant, 0.0, static_cast<double>(last));
  int i0 = std::min(static_cast<int>(std::floor(instant)), last - 1);
  const double f = instant - i0;
  const int P = x.pairs;
  const double kc = x.coastStiffness[static_cast<std::size_t>(i0)] +
                    f * (x.coastStiffness[static_cast<std::size_t>(i0 + 1)] - x.coastStiffness[static_cast<std::size_t>(i0)]);
  const BetweenInstants between{x, static_cast<std::size_t>(i0 * P), static_cast<std::size_t>((i0 + 1) * P), f, kc};
  std::array<double, 4> ignored;
  forces(between, y, 0.0, ignored, &sample);
}

double TorsionalIntegrator::period(TorsionalState& y, double loadTorque, PeriodTrace* trace) const {
  const int N = excitation_.steps;
  const double h = meshPeriod_ / N;
  const double ratio = drive_.baseRadiusPinion / drive_.baseRadiusGear;
  std::array<double, 4> k1, k2, k3, k4;
  TorsionalState t;
  double frictionSum = 0.0;
  MeshSample local;
  for (int n = 0; n < N; ++n) {
    MeshSample* rec = trace ? &trace->sample[static_cast<std::size_t>(n)] : &local;
    accelerations(2 * n, y, loadTorque, k1, rec);
    if (trace) {
      trace->state[static_cast<std::size_t>(n)] = y;
      trace->acceleration[static_cast<std::size_t>(n)] = k1;
    }
    frictionSum += rec->frictionTorquePinion + ratio * rec->frictionTorqueGear;
    for (int i = 0; i < 4; ++i) {
      t.q[i] = y.q[i] + 0.5 * h * y.v[i] + 0.125 * h * h * k1[i];
      t.v[i] = y.v[i] + 0.5 * h * k1[i];
    }
    accelerations(2 * n + 1, t, loadTorque, k2);
    for (int i = 0; i < 4; ++i) t.v[i] = y.v[i] + 0.5 * h * k2[i];
    accelerations(2 * n + 1, t, loadTorque, k3);
    for (int i = 0; i < 4; ++i) {
      t.q[i] = y.q[i] + h * y.v[i] + 0.5 * h * h * k3[i];
      t.v[i] = y.v[i] + h * k3[i];
    }
    accelerations(2 * n + 2, t, loadTorque, k4);
    for (int i = 0; i < 4; ++i) {
      y.q[i] += h * y.v[i] + h * h / 6.0 * (k1[i] + k2[i] + k3[i]);
      y.v[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
  }
  if (trace) {
    const std::size_t end = static_cast<std::size_t>(N);
    accelerations(2 * N, y, loadTorque, trace->acceleration[end], &trace->sample[end]);
    trace->state[end] = y;
  }
  return frictionSum / N;
}

TorsionalState TorsionalIntegrator::denseState(const PeriodTrace& trace, int n, double s) const {
  const double h = meshPeriod_ / excitation_.steps;
  const std::size_t a = static_cast<std::size_t>(n), b = a + 1;
  const TorsionalState& y0 = trace.state[a];
  const TorsionalState& y1 = trace.state[b];
  const auto& a0 = trace.acceleration[a];
  const auto& a1 = trace.acceleration[b];
  // Quintic Hermite basis on s ∈ [0, 1] for (q0, h v0, h² a0, h² a1, h v1, q1) and its derivative.
  const double s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
  const double H0 = 1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5, H5 = 1.0 - H0;
  const double H1 = s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5;
  const double H2 = 0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5;
  const double H3 = 0.5 * s3 - s4 + 0.5 * s5;
  const double H4 = -4.0 * s3 + 7.0 * s4 - 3.0 * s5;
  const double D0 = -30.0 * s2 + 60.0 * s3 - 30.0 * s4, D5 = -D0;
  const double D1 = 1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s4;
  const double D2 = s - 4.5 * s2 + 6.0 * s3 - 2.5 * s4;
  const double D3 = 1.5 * s2 - 4.0 * s3 + 2.5 * s4;
  const double D4 = -12.0 * s2 + 28.0 * s3 - 15.0 * s4;
  TorsionalState y;
  for (std::size_t i = 0; i < 4; ++i) {
    y.q[i] = H0 * y0.q[i] + H1 * h * y0.v[i] + H2 * h * h * a0[i] + H3 * h * h * a1[i] + H4 * h * y1.v[i] +
             H5 * y1.q[i];
    y.v[i] = (D0 * y0.q[i] + D1 * h * y0.v[i] + D2 * h * h * a0[i] + D3 * h * h * a1[i] + D4 * h * y1.v[i] +
              D5 * y1.q[i]) /
             h;
  }
  return y;
}

TorsionalState staticState(const DriveTrain& d, const DynamicMesh& m) {
  TorsionalState y;
  const double rb1 = d.baseRadiusPinion, rb2 = d.baseRadiusGear;
  const double ste0 = m.ste.empty() ? 0.0 : m.ste.front();
  y.q[2] = 0.0;
  y.q[1] = ste0 / rb1;
  if (d.model == DriveModel::GearPair) {
    y.q[0] = y.q[1];  // no shafts: motor and load coordinates move with the gears
    y.q[3] = y.q[2];
    return y;
  }
  y.q[0] = y.q[1] + d.motorTorque / d.inputShaftStiffness;
  y.q[3] = y.q[2] - d.motorTorque * rb2 / rb1 / d.outputShaftStiffness;
  return y;
}

}  // namespace gearopt
