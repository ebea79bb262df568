// The drive train of the 4-DOF torsional model (MODEL.md §5): motor, pinion, gear and load
// inertias, two shafts, the mesh spring and damper; its modes (natural frequencies, shapes, what
// each deforms) and damping. models/drive_train.cpp.
#pragma once

#include <array>
#include <vector>

#include "models/geometry.hpp"
#include "models/static_analysis.hpp"

namespace gearopt {

// ---------------------------------------------------------------------------------------------
// Modes of the drive train.

// What a mode mostly deforms, from the strain energy of its shape (mesh spring with the mean
// mesh stiffness, the two shafts): the gear-pair mode when the mesh holds at least half of it; a
// shaft mode otherwise, named after the shaft holding at least twice the other's energy, or
// "both shafts" when neither does.
enum class ModeKind { GearPair, InputShaft, OutputShaft, BothShafts };
const char* modeKindName(ModeKind kind);  // "gear-pair", "input-shaft", "output-shaft", "both-shafts"

struct DriveMode {
  double frequency = 0.0;                 // Hz, undamped
  std::array<double, 4> shape{};          // motor, pinion, gear, load; largest |component| = 1, positive
  std::array<double, 3> energyShare{};    // strain energy in the input shaft, the mesh, the output shaft
  ModeKind kind = ModeKind::GearPair;
  double dampingRatio = 0.0;              // of the damped linearised system (buildDriveTrain)
};

// The three flexible modes of the undamped 4-DOF system with the mean mesh stiffness, ascending
// (the rigid-body mode left out); for the gear-pair model its one mode,
// ω² = k̄ (R_b1²/J₁ + R_b2²/J₂). dampingRatio is left 0 here.
std::vector<DriveMode> driveModes(const GearSystem& system, const MeshGeometry& geometry, double meanMeshStiffness);

// Natural frequencies (Hz) of the same, ascending.
std::vector<double> naturalFrequencies(const GearSystem& system, const MeshGeometry& geometry,
                                       double meanMeshStiffness);

// Mesh frequency f_m = N₁ n₁/60 (Hz) at pinion speed n₁ (rpm).
double meshFrequency(const MeshGeometry& geometry, double rpm);

// The pinion speeds (rpm) at which the mesh frequency equals each natural frequency.
std::vector<double> resonanceSpeeds(const MeshGeometry& geometry, const std::vector<double>& naturalFrequenciesHz);

// The mesh harmonics that excite a mode: harmonic h of the mesh frequency meets f_n at
// 60 f_n/(h N₁) rpm, h = 1 … kMaxHarmonic.
inline constexpr int kMaxHarmonic = 4;
std::vector<double> harmonicResonanceSpeeds(int pinionTeeth, double naturalFrequencyHz);

// ---------------------------------------------------------------------------------------------
// The drive train.

// The constant part of the model: inertias, shafts, damping, friction law, solution settings.
//
// The gear-pair model (DriveModel::GearPair) keeps the four coordinates so that one integrator,
// one steady-state solver and one set of outputs serve both: the motor coordinate moves with the
// pinion and the load coordinate with the gear (q₀ ≡ q₁, q₃ ≡ q₂: no shafts), the motor torque
// acts on the pinion and the load torque on the gear, J_M = J_L = 0 and the shaft stiffnesses and
// damping are zero. Its one flexible mode is the gear-pair mode.
struct DriveTrain {
  DriveModel model = DriveModel::FourDof;
  std::array<double, 4> inertia{};  // J_M, J_1, J_2, J_L, kg·m² (J_M = J_L = 0 for the gear pair)
  double inputShaftStiffness = 0.0;   // N·m/rad
  double outputShaftStiffness = 0.0;
  // Shaft damping as a modal damping matrix (N·m·s/rad, row-major 4 × 4, torques = −C q̇): every
  // shaft mode gets the model's shaft damping ratio in all (the mesh damper's share included),
  // the gear-pair mode and the rigid-body rotation none from it (see buildDriveTrain).
  std::array<double, 16> shaftDamping{};
  double meshDamping = 0.0;           // c_m, N·s/m, shared among the loaded pairs by stiffness
  double baseRadiusPinion = 0.0;      // m
  double baseRadiusGear = 0.0;
  int pinionTeeth = 0;                // the mesh period is 60/(N₁ n₁)
  double lineOfActionLength = 0.0;    // C sin φ′, m: ρ₂ = this − s
  double normalBacklash = 0.0;        // B cos φ′, m
  double faceWidth = 0.0;             // m
  bool damping = true;                // Idamp: damping and friction on
  bool friction = true;               // may be switched off alone (tests, efficiency)
  Lubrication lubrication = Lubrication::Buckingham;
  double lubricantViscosity = 0.0;    // Pa·s
  double motorTorque = 0.0;           // T_M, N·m
  std::vector<double> naturalFrequencies;  // Hz, with the mean mesh stiffness
  std::vector<DriveMode> modes;            // the same modes, with their damping ratios
  // Slowest decay rate of the damped linearised system, 1/s (min over the modes of ζω): sets the
  // transient before a window of statistics.
  double slowestDecayRate = 0.0;
  double stepsPerMode = 30.0;
  int minStepsPerPeriod = 121;        // the mesh positions: outputs are sampled there
  int maxPeriods = 20000;
  int undampedPeriods = 100;
};

// Mesh damping c_m = 2ψ√(k̄ J₁J₂/(R_b1²J₂ + R_b2²J₁)) (MODEL.md §5), `meanMeshStiffness` the
// static solution's at the operating torque. Shaft damping is modal: with the undamped modes φ_i
// (mass m_i = φ_iᵀMφ_i) C_s = M Φ diag(2 Z_i ω_i/m_i) Φᵀ M over the shaft modes, Z_i = ζ_s less
// what the mesh damper already gives mode i (c_m (gᵀφ_i)²/(2ω_i m_i), g = (0, R_b1, −R_b2, 0)), so
// each shaft mode of the linearised system decays at the shaft damping ratio ζ_s; C_s has no
// component on the rigid-body rotation or the gear-pair mode.
DriveTrain buildDriveTrain(const GearSystem& system, const MeshGeometry& geometry, double meanMeshStiffness,
                           double torque);

}  // namespace gearopt
