// The drive train of the 4-DOF model: its modes, their names and damping, and the constant part of
// the equations of motion (MODEL.md §5).
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "models/drive_train.hpp"

namespace gearopt {

namespace {

constexpr double kPi = std::numbers::pi;

// Coordinates (θ_M, θ_1, θ_2, θ_L), θ_2 positive in the gear's driven sense so that the mesh
// deflection is R_b1 θ_1 − R_b2 θ_2.
Eigen::Matrix4d stiffnessMatrix(const GearSystem& sys, double rb1, double rb2, double km) {
  const double k1 = sys.inputShaftStiffness, k2 = sys.outputShaftStiffness;
  Eigen::Matrix4d K = Eigen::Matrix4d::Zero();
  K(0, 0) = k1;
  K(0, 1) = K(1, 0) = -k1;
  K(1, 1) = k1 + km * rb1 * rb1;
  K(1, 2) = K(2, 1) = -km * rb1 * rb2;
  K(2, 2) = km * rb2 * rb2 + k2;
  K(2, 3) = K(3, 2) = -k2;
  K(3, 3) = k2;
  return K;
}

Eigen::Vector4d inertiaVector(const GearSystem& sys) {
  return {sys.motorInertia, sys.pinion.inertia, sys.gear.inertia, sys.loadInertia};
}

struct ModeBasis {
  std::vector<DriveMode> modes;
  std::vector<Eigen::Vector4d> vectors;  // M-normalised eigenvectors of the flexible modes
  std::vector<double> omega;             // rad/s
};

// The gear pair alone: the rigid rotation and one mode, the gears against each other through the
// mesh spring, φ ∝ (R_b1/J₁, −R_b2/J₂) in (θ₁, θ₂); motor and load components 0 (there are none).
ModeBasis gearPairBasis(const GearSystem& sys, const MeshGeometry& g, double km) {
  const double rb1 = g.pinion.baseRadius, rb2 = g.gear.baseRadius;
  const double j1 = sys.pinion.inertia, j2 = sys.gear.inertia;
  ModeBasis b;
  const double w2 = km * (rb1 * rb1 / j1 + rb2 * rb2 / j2);
  if (!(w2 > 0.0)) return b;
  Eigen::Vector4d v(0.0, rb1 / j1, -rb2 / j2, 0.0);
  v /= std::sqrt(j1 * v(1) * v(1) + j2 * v(2) * v(2));  // M-normalised
  DriveMode m;
  m.frequency = std::sqrt(w2) / (2.0 * kPi);
  const double big = std::max(std::abs(v(1)), std::abs(v(2)));
  const double sign = std::abs(v(1)) >= std::abs(v(2)) ? (v(1) > 0 ? 1.0 : -1.0) : (v(2) > 0 ? 1.0 : -1.0);
  for (int c = 0; c < 4; ++c) m.shape[static_cast<std::size_t>(c)] = sign * v(c) / big;
  m.energyShare = {0.0, 1.0, 0.0};
  m.kind = ModeKind::GearPair;
  b.modes.push_back(m);
  b.vectors.push_back(v);
  b.omega.push_back(std::sqrt(w2));
  return b;
}

ModeBasis modeBasis(const GearSystem& sys, const MeshGeometry& g, double km) {
  if (sys.driveModel == DriveModel::GearPair) return gearPairBasis(sys, g, km);
  const double rb1 = g.pinion.baseRadius, rb2 = g.gear.baseRadius;
  const Eigen::Matrix4d K = stiffnessMatrix(sys, rb1, rb2, km);
  const Eigen::Vector4d J = inertiaVector(sys);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix4d> solver(K, J.asDiagonal().toDenseMatrix());
  ModeBasis b;
  const double largest = solver.eigenvalues().maxCoeff();
  for (int i = 0; i < 4; ++i) {
    const double w2 = solver.eigenvalues()(i);
    if (!(w2 > 1e-9 * largest)) continue;  // the rigid-body rotation
    const Eigen::Vector4d v = solver.eigenvectors().col(i);
    DriveMode m;
    m.frequency = std::sqrt(w2) / (2.0 * kPi);
    int big = 0;
    for (int c = 1; c < 4; ++c) {
      if (std::abs(v(c)) > std::abs(v(big))) big = c;
    }
    for (int c = 0; c < 4; ++c) m.shape[static_cast<std::size_t>(c)] = v(c) / v(big);
    const double e1 = sys.inputShaftStiffness * std::pow(v(0) - v(1), 2);
    const double em = km * std::pow(rb1 * v(1) - rb2 * v(2), 2);
    const double e2 = sys.outputShaftStiffness * std::pow(v(2) - v(3), 2);
    const double total = e1 + em + e2;
    m.energyShare = {e1 / total, em / total, e2 / total};
    b.modes.push_back(m);
    b.vectors.push_back(v);
    b.omega.push_back(std::sqrt(w2));
  }
  // The gear-pair mode is the one whose strain energy sits most in the mesh; the others are named
  // after the shaft that holds their energy.
  std::size_t pair = 0;
  for (std::size_t i = 1; i < b.modes.size(); ++i) {
    if (b.modes[i].energyShare[1] > b.modes[pair].energyShare[1]) pair = i;
  }
  for (std::size_t i = 0; i < b.modes.size(); ++i) {
    DriveMode& m = b.modes[i];
    const double in = m.energyShare[0], out = m.energyShare[2];
    m.kind = i == pair          ? ModeKind::GearPair
             : in >= 2.0 * out  ? ModeKind::InputShaft
             : out >= 2.0 * in  ? ModeKind::OutputShaft
                                : ModeKind::BothShafts;
  }
  return b;
}

double meshFrequencyOf(int pinionTeeth, double rpm) { return pinionTeeth * rpm / 60.0; }

}  // namespace

const char* modeKindName(ModeKind kind) {
  switch (kind) {
    case ModeKind::GearPair: return "gear-pair";
    case ModeKind::InputShaft: return "input-shaft";
    case ModeKind::OutputShaft: return "output-shaft";
    case ModeKind::BothShafts: return "both-shafts";
  }
  return "gear-pair";
}

std::vector<DriveMode> driveModes(const GearSystem& sys, const MeshGeometry& g, double meanMeshStiffness) {
  return modeBasis(sys, g, meanMeshStiffness).modes;
}

std::vector<double> naturalFrequencies(const GearSystem& sys, const MeshGeometry& g, double meanMeshStiffness) {
  std::vector<double> hz;
  for (const DriveMode& m : driveModes(sys, g, meanMeshStiffness)) hz.push_back(m.frequency);
  return hz;
}

double meshFrequency(const MeshGeometry& g, double rpm) { return meshFrequencyOf(g.pinion.teeth, rpm); }

std::vector<double> resonanceSpeeds(const MeshGeometry& g, const std::vector<double>& hz) {
  std::vector<double> rpm;
  for (double f : hz) rpm.push_back(60.0 * f / g.pinion.teeth);
  return rpm;
}

std::vector<double> harmonicResonanceSpeeds(int pinionTeeth, double hz) {
  std::vector<double> rpm;
  for (int h = 1; h <= kMaxHarmonic; ++h) rpm.push_back(60.0 * hz / (h * pinionTeeth));
  return rpm;
}

DriveTrain buildDriveTrain(const GearSystem& sys, const MeshGeometry& g, double meanMeshStiffness, double torque) {
  DriveTrain d;
  const bool gearPair = sys.driveModel == DriveModel::GearPair;
  d.model = sys.driveModel;
  d.inertia = {gearPair ? 0.0 : sys.motorInertia, sys.pinion.inertia, sys.gear.inertia, gearPair ? 0.0 : sys.loadInertia};
  d.inputShaftStiffness = gearPair ? 0.0 : sys.inputShaftStiffness;
  d.outputShaftStiffness = gearPair ? 0.0 : sys.outputShaftStiffness;
  d.baseRadiusPinion = g.pinion.baseRadius;
  d.baseRadiusGear = g.gear.baseRadius;
  d.pinionTeeth = g.pinion.teeth;
  d.lineOfActionLength = g.lineOfActionLength;
  d.normalBacklash = g.backlashLineOfAction;
  d.faceWidth = g.faceWidth;
  d.damping = sys.damping;
  d.friction = sys.damping;
  d.lubrication = sys.lubrication;
  d.lubricantViscosity = sys.lubricantViscosity;
  d.motorTorque = torque;
  d.stepsPerMode = sys.stepsPerMode;
  // Four steps per mesh position: the mesh changes slope at every position and the peaks between
  // steps are found from the dense output, which needs the steps to resolve the motion.
  d.minStepsPerPeriod = 4 * sys.meshPositions;
  d.maxPeriods = sys.maxPeriods;
  d.undampedPeriods = sys.undampedPeriods;
  const ModeBasis basis = modeBasis(sys, g, meanMeshStiffness);
  d.modes = basis.modes;
  for (const DriveMode& m : d.modes) d.naturalFrequencies.push_back(m.frequency);
  if (!sys.damping) return d;

  const double rb1 = d.baseRadiusPinion, rb2 = d.baseRadiusGear;
  const double j1 = sys.pinion.inertia, j2 = sys.gear.inertia;
  d.meshDamping = 2.0 * sys.meshDampingRatio * std::sqrt(meanMeshStiffness * j1 * j2 / (rb1 * rb1 * j2 + rb2 * rb2 * j1));
  if (gearPair) {
    // No shafts, no shaft damping. The mesh damper c_m on the one mode of mass
    // J₁J₂/(R_b1²J₂ + R_b2²J₁) and stiffness k̄ gives it exactly the mesh damping ratio ψ.
    for (std::size_t i = 0; i < d.modes.size(); ++i) {
      const double w = basis.omega[i];
      const double equivalentMass = j1 * j2 / (rb1 * rb1 * j2 + rb2 * rb2 * j1);
      d.modes[i].dampingRatio = d.meshDamping / (2.0 * equivalentMass * w);
      d.slowestDecayRate = d.modes[i].dampingRatio * w;
    }
    return d;
  }

  // Modal shaft damping (see buildDriveTrain's declaration). The eigenvectors are M-normalised
  // (m_i = 1), so C_s = Σ_i 2 Z_i ω_i (M φ_i)(M φ_i)ᵀ over the shaft modes.
  const Eigen::Vector4d J = inertiaVector(sys);
  const Eigen::Vector4d gvec(0.0, rb1, -rb2, 0.0);
  Eigen::Matrix4d Cs = Eigen::Matrix4d::Zero();
  for (std::size_t i = 0; i < d.modes.size(); ++i) {
    if (d.modes[i].kind == ModeKind::GearPair) continue;
    const Eigen::Vector4d& phi = basis.vectors[i];
    const double w = basis.omega[i];
    const double fromMesh = d.meshDamping * std::pow(gvec.dot(phi), 2) / (2.0 * w);
    const double z = std::max(0.0, sys.shaftDampingRatio - fromMesh);
    const Eigen::Vector4d mphi = J.cwiseProduct(phi);
    Cs += 2.0 * z * w * mphi * mphi.transpose();
  }
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) d.shaftDamping[static_cast<std::size_t>(4 * r + c)] = 0.5 * (Cs(r, c) + Cs(c, r));
  }

  // Damping ratio and decay rate of each mode of the damped linearised system (mean mesh
  // stiffness, the mesh damper always engaged): the eigenvalues λ = −ζω ± iω√(1 − ζ²) of the
  // first-order system, matched to the undamped modes by |λ| ≈ ω_i.
  const Eigen::Matrix4d K = stiffnessMatrix(sys, rb1, rb2, meanMeshStiffness);
  const Eigen::Matrix4d C = Cs + d.meshDamping * gvec * gvec.transpose();
  Eigen::Matrix<double, 8, 8> A = Eigen::Matrix<double, 8, 8>::Zero();
  A.topRightCorner<4, 4>() = Eigen::Matrix4d::Identity();
  const Eigen::Vector4d invJ = J.cwiseInverse();
  A.bottomLeftCorner<4, 4>() = -(invJ.asDiagonal() * K);
  A.bottomRightCorner<4, 4>() = -(invJ.asDiagonal() * C);
  const Eigen::EigenSolver<Eigen::Matrix<double, 8, 8>> eigen(A, false);
  std::vector<bool> used(8, false);
  d.slowestDecayRate = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < d.modes.size(); ++i) {
    const double w = basis.omega[i];
    int best = -1;
    for (int e = 0; e < 8; ++e) {
      const std::complex<double> l = eigen.eigenvalues()(e);
      if (used[static_cast<std::size_t>(e)] || l.imag() <= 0.0) continue;
      if (best < 0 || std::abs(std::abs(l) - w) < std::abs(std::abs(eigen.eigenvalues()(best)) - w)) best = e;
    }
    double zeta, rate;
    if (best >= 0 && std::abs(std::abs(eigen.eigenvalues()(best)) - w) < 0.5 * w) {
      used[static_cast<std::size_t>(best)] = true;
      const std::complex<double> l = eigen.eigenvalues()(best);
      zeta = -l.real() / std::abs(l);
      rate = -l.real();
    } else {
      // Overdamped or lost among its neighbours: the modal projection.
      const Eigen::Vector4d& phi = basis.vectors[i];
      zeta = phi.dot(C * phi) / (2.0 * w);
      rate = zeta * w;
    }
    d.modes[i].dampingRatio = zeta;
    d.slowestDecayRate = std::min(d.slowestDecayRate, rate);
  }
  if (!std::isfinite(d.slowestDecayRate)) d.slowestDecayRate = 0.0;
  return d;
}

}  // namespace gearopt
