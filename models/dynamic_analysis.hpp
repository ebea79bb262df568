// The 4-DOF torsional model (MODEL.md §5): motor, pinion, gear, load, joined by two shafts and a
// mesh whose stiffness, separation and damping vary over the mesh cycle; friction, tooth
// separation and back-side contact through the backlash. Steady state at one speed (periodic,
// subharmonic or, when no orbit is found, the statistics of a stated window) and speed surveys.
//
// Coordinates are the deviations q = θ − Ω t from the nominal rotation (θ₂ and θ_L positive in
// the driven sense, Ω₂ = Ω₁ R_b1/R_b2), so the state stays small at any speed. The mesh advances
// with the nominal rotation: position u ∈ [0, 1) of the mesh cycle is t/T_m (mod 1).
//
// The stages live in three sources: models/drive_train.cpp (modes, damping, the drive train),
// models/torsional_integrator.cpp (the mesh over the cycle, the integrator and its dense output)
// and models/steady_state.cpp (shooting, subharmonics, the window after the transient);
// models/dynamic_analysis.cpp turns a steady state into the result and runs surveys.
#pragma once

#include <array>
#include <atomic>
#include <functional>
#include <limits>
#include <optional>
#include <string>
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

// ---------------------------------------------------------------------------------------------
// The mesh over one cycle and the integrator.

// The mesh over one cycle, sampled at the model's positions, from the static solution at the
// operating torque: per pair the stiffness along its load line (the secant stiffness 1/q of the
// static solution, so that the dynamic loads reduce to the static ones at low speed), the
// separation e (gap plus modification), the arm ratio λ and the line-of-action coordinate s;
// and the coast-side mesh stiffness for back contact (unmodified flanks, mirrored positions).
// Per-pair arrays are [pair * positions + k] as in MeshTables; past the last position pair p
// continues as pair p − 1 at position 0 (the mesh shifts by one base pitch).
struct DynamicMesh {
  int positions = 0;
  int pairs = 0;
  double torque = 0.0;
  double transmittedLoad = 0.0;   // T₁/R_b1
  double meanMeshStiffness = 0.0;
  std::vector<double> rollAngle;  // pinion roll angle of each position, rad
  std::vector<double> stiffness;  // N/m along the pair's load line; 0 where the pair cannot touch
  std::vector<double> separation; // m
  std::vector<double> lambda;
  std::vector<double> s;          // m
  std::vector<double> staticLoad; // N
  std::vector<double> pinionStressPerLoad;  // Pa/N
  std::vector<double> gearStressPerLoad;
  std::vector<double> coastStiffness;       // [k], N/m
  std::vector<double> ste;                  // [k], static transmission error, m
  double stePtp = 0.0;
  double maxStaticLoad = 0.0;               // max static load on one pair, N
  std::array<double, 2> maxStaticFilletStress{};  // Pa
  // A mesh of slices (models/sliced_dynamics.hpp): the pairs are the slices' side by side,
  // slicePairs per slice (slice j's pair p is pair j·slicePairs + p, and continues as pair p − 1
  // of the same slice past the last position); 0 = one mesh. Per pair, constant over the cycle:
  // the scale of its slice's radii of curvature against the reference line of action (the
  // friction arms ρ₁ = c s, ρ₂ = c (C sin φ′ − s), s in the reference slice's scale) and its face
  // width (the friction law's line load). Empty: 1 and the drive's face width.
  int slicePairs = 0;
  std::vector<double> pairArmScale;
  std::vector<double> pairFaceWidth;
};

// `unmodified` is the static solution of the unmodified gears at the same torque (the coast
// flanks carry no relief); the optimiser computes it once per study.
DynamicMesh buildDynamicMesh(const MeshTables& tables, const StaticResult& modified, const StaticResult& unmodified);

// The coast-side mesh stiffness at each position of a mesh of geometry `geometry`, from the
// unmodified drive-side mesh stiffness at its positions (the mirrored positions, interpolated).
std::vector<double> coastMeshStiffness(const MeshGeometry& geometry, const std::vector<double>& unmodifiedStiffness);

// The excitation over one mesh period at the integrator's resolution: 2N + 1 equally spaced
// instants (every half step, both ends included), per pair [instant * pairs + j]. Built from a
// DynamicMesh by linear interpolation, or directly (tests: a harmonic separation).
struct MeshExcitation {
  int steps = 0;  // N, time steps per mesh period
  int pairs = 0;
  std::vector<double> stiffness;   // N/m
  std::vector<double> separation;  // e, m
  std::vector<double> separationRate;  // de/du per unit mesh phase u ∈ [0, 1), m
  std::vector<double> lambda;
  std::vector<double> lambdaRate;  // dλ/du
  std::vector<double> s;           // m
  std::vector<double> pinionStressPerLoad;  // Pa/N (empty: no stress output)
  std::vector<double> gearStressPerLoad;
  std::vector<double> coastStiffness;  // [instant], N/m
  std::vector<double> pairArmScale;    // [pair], DynamicMesh's (empty: 1)
  std::vector<double> pairFaceWidth;   // [pair], m (empty: the drive's face width)
};

// Steps per period: at least the mesh positions and `stepsPerMode` steps per period of the
// highest natural frequency, rounded up to a multiple of the positions so that every position is
// a time step.
int stepsPerPeriod(const DriveTrain& drive, int positions, double meshFrequencyHz);
MeshExcitation buildExcitation(const DynamicMesh& mesh, int steps);
// The same into `out`, reusing its storage.
void buildExcitation(const DynamicMesh& mesh, int steps, MeshExcitation& out);

// The integrator's state: deviations from the nominal rotation and their rates.
struct TorsionalState {
  std::array<double, 4> q{};  // rad
  std::array<double, 4> v{};  // rad/s
};

// The most pairs a dynamic mesh may have: a spur mesh has 2 or 3, a sliced mesh (a bevel pair's
// Tredgold slices, a helical face's slices) its slices' pairs together. The integrator's storage
// is sized from the mesh's own pairs (buildExcitation, PeriodTrace::resize); this only bounds the
// memory a run takes (the excitation holds 8 values per pair per half step: 2048 pairs at 1000
// steps per period are 260 MB), above the 400 slices × 5 pairs of the largest HELICAL-1 face.
inline constexpr int kMaxDynamicPairs = 2048;

// What one instant of the integration saw, for the outputs.
struct MeshSample {
  double approach = 0.0;          // X = R_b1 q₁ − R_b2 q₂, m (the dynamic transmission error)
  // Per pair j < pairs, sized by PeriodTrace::resize (or the caller); left empty, the pairs are
  // not recorded (the integration's steps outside a trace).
  std::vector<double> load;       // drive-side pair loads, N
  std::vector<double> friction;   // friction coefficient of each pair
  double coastLoad = 0.0;         // N
  double meshForce = 0.0;         // Σ λ_j W_j, N: the drive-side pair loads' moment about the pinion axis / R_b1
  double frictionTorquePinion = 0.0;  // N·m, about the pinion axis
  double frictionTorqueGear = 0.0;
};

// One mesh period at the integrator's steps, for the outputs and their dense evaluation: the
// state and accelerations at each of the N + 1 step instants (both ends) and what the mesh saw.
struct PeriodTrace {
  std::vector<TorsionalState> state;
  std::vector<std::array<double, 4>> acceleration;
  std::vector<MeshSample> sample;
  void resize(int steps, int pairs);  // reuses the storage it has
};

// Fixed-step Runge–Kutta–Nyström integration of whole mesh periods (DANST; Kreyszig's
// fourth-order RKN for y″ = f(t, y, y′)), with a dense output between the steps.
class TorsionalIntegrator {
 public:
  TorsionalIntegrator(const DriveTrain& drive, const MeshExcitation& excitation, double rpm);

  // Integrates one mesh period from `state`, with load torque `loadTorque` on the load inertia.
  // Returns the period mean of the friction torques projected on the rigid-body mode (N·m on
  // the pinion side), which the load torque must balance. `trace`, if given (sized for N steps),
  // receives the N + 1 instants of the period.
  double period(TorsionalState& state, double loadTorque, PeriodTrace* trace = nullptr) const;

  // Accelerations at half-step instant `instant` (0..2N) of the period; fills `sample` if given.
  void accelerations(int instant, const TorsionalState& state, double loadTorque, std::array<double, 4>& a,
                     MeshSample* sample = nullptr) const;

  // Dense output: the state at fraction θ ∈ [0, 1] of step n of a traced period, from the quintic
  // Hermite interpolant of the angles through their values, rates and accelerations at both ends
  // (interpolation error O(h⁶), below the RKN step's own O(h⁵)).
  TorsionalState denseState(const PeriodTrace& trace, int step, double theta) const;
  // What the mesh carries at a fractional half-step instant x ∈ [0, 2N] for `state`: the
  // excitation interpolated linearly between the half-step instants, as between positions.
  void meshLoads(double instant, const TorsionalState& state, MeshSample& sample) const;

  const DriveTrain& drive() const { return drive_; }
  const MeshExcitation& excitation() const { return excitation_; }
  double meshPeriod() const { return meshPeriod_; }
  // The load torque that balances the motor torque without friction: T_M R_b2/R_b1.
  double nominalLoadTorque() const;

 private:
  template <class Point>  // the excitation at one instant (torsional_integrator.cpp)
  void forces(const Point& point, const TorsionalState& y, double loadTorque, std::array<double, 4>& a,
              MeshSample* sample) const;
  const DriveTrain& drive_;
  const MeshExcitation& excitation_;
  double meshPeriod_ = 0.0;
  std::array<double, 4> omega_{};
};

// The static deflections of the shafts and the mesh at the start of the cycle (zero rates).
TorsionalState staticState(const DriveTrain& drive, const DynamicMesh& mesh);

// ---------------------------------------------------------------------------------------------
// The steady state.

// How the motion at a speed was found (README "Dynamic analysis"):
//   Periodic           an orbit of one mesh period (shooting, or integration until it repeats);
//   Subharmonic        an orbit of k = 2…8 mesh periods, seen in the Poincaré samples (the state
//                      once per mesh period) after the transient and solved by shooting over k
//                      periods ("period-k");
//   SteadyNonPeriodic  no orbit of k ≤ 8 periods, but the motion's statistics are stationary:
//                      the largest tooth load of each quarter of the window agrees with the
//                      others within 0.5 % (a small oscillation not locked to the mesh, or a
//                      motion near an orbit that does not attract);
//   Unsettled          no orbit, and the window's quarters disagree more (vibro-impact,
//                      quasi-periodic or chaotic motion whose statistics a window only estimates);
//   Undamped           Idamp 0: no steady state; the last of a set number of periods.
// Periodic and Subharmonic are settled: their statistics are the orbit's own. The others report
// the statistics of a window integrated after the transient.
enum class ResponseType { Periodic, Subharmonic, SteadyNonPeriodic, Unsettled, Undamped };
// "periodic", "period-k", "steady-non-periodic", "unsettled", "undamped".
std::string responseName(ResponseType type, int orbitPeriods);

// What a neighbouring solution hands on to the next: the start of its orbit, its load torque and
// the Jacobian of its one-period map (scaled unknowns), which shooting then updates (Broyden)
// instead of recomputing.
struct WarmStart {
  bool valid = false;
  TorsionalState start;
  double loadTorque = 0.0;
  bool haveJacobian = false;
  std::array<double, 64> jacobian{};  // 8 × 8, column-major as Eigen's
};

struct DynamicOptions {
  bool shooting = true;         // Newton on the one-period map, integration as the fallback
  int stepsPerPeriod = 0;       // 0 = from the drive train (stepsPerPeriod())
  // Accepted end-of-period mismatch, scaled: angles by the static mesh deflection (as a pinion
  // angle), rates by that times 2π max(f_m, f_1).
  double tolerance = 1e-7;
  const WarmStart* warm = nullptr;  // start from a neighbouring solution (sweeps, objectives)
  bool spectra = true;              // false: leave the spectra empty (objectives need none)
  // Continuation (MODEL.md §10; models/continuation.hpp): `warm` is the previous speed's final
  // state and the motion must be the one reached from it. Shooting still starts there, but when it
  // finds no attracting orbit the transient is integrated from that state, never restarted from
  // the static one (which could land on another of coexisting motions).
  bool continuation = false;
  // After the statistics, integrate this many further mesh periods and record the Poincaré
  // section (DTE and its rate once per mesh period, at the start of each period); 0 = none.
  int poincarePeriods = 0;
  // With poincarePeriods: also record the trajectory (DTE and its rate at every mesh position)
  // over those periods, the phase portrait.
  bool portrait = false;
};

enum class SteadyStateMethod { Shooting, Integration };

// The transient and the window of statistics (README): the transient lasts until every mode of
// the linearised system has decayed by e⁻⁷ (10⁻³), at least kMinTransientPeriods mesh periods;
// the window is the longer of kWindowPeriods mesh periods and kWindowModePeriods periods of the
// lowest mode, so the 99th percentile of the per-period peaks rests on at least 200 samples and
// a slow modulation is seen ten times.
inline constexpr int kMinTransientPeriods = 100;
inline constexpr int kWindowPeriods = 200;
inline constexpr int kWindowModePeriods = 10;
inline constexpr int kMaxOrbitPeriods = 8;
// A window whose quarters' maxima agree within this share of the largest counts as stationary
// (SteadyNonPeriodic).
inline constexpr double kStationarySpread = 0.005;

struct SteadyState {
  ResponseType response = ResponseType::Periodic;
  int orbitPeriods = 1;     // k of an orbit; the window's length otherwise
  TorsionalState start;     // start of the orbit or of the window, q₁ = 0
  double loadTorque = 0.0;  // N·m on the load inertia, balancing the motor torque and friction
  int periods = 0;          // mesh periods integrated to find it (Newton trials included)
  int transientPeriods = 0; // of those, integrated as the transient (no orbit found by shooting)
  // Shooting: the largest Floquet multiplier apart from the rigid-body one (< 1: the orbit
  // attracts); NaN when no orbit was found by shooting.
  double floquetMultiplier = std::numeric_limits<double>::quiet_NaN();
  SteadyStateMethod method = SteadyStateMethod::Shooting;
  bool warmStarted = false;
  WarmStart next;           // what the next speed or design may start from (orbits only)
  // Shooting traced the period of a one-period orbit into the caller's trace: the outputs need
  // not integrate it again.
  bool traced = false;
};

// The steady state from `initial` (or options.warm). Never throws on numerical trouble: what was
// found is in `response`. `trace`, if given, receives shooting's last period (see `traced`).
SteadyState findSteadyState(const TorsionalIntegrator& integrator, const TorsionalState& initial,
                            double deflectionScale, const DynamicOptions& options = {},
                            PeriodTrace* trace = nullptr);

// ---------------------------------------------------------------------------------------------
// The result at one speed.

struct DynamicResult {
  double rpm = 0.0;
  double meshFrequency = 0.0;                 // Hz
  std::vector<double> naturalFrequencies;     // Hz
  std::vector<double> resonanceSpeeds;        // rpm, mesh frequency = each natural frequency
  int positions = 0;
  int pairs = 0;
  int stepsPerPeriod = 0;
  std::vector<double> rollAngle;              // [k], rad
  // Mesh-cycle arrays at the model's positions, [pair * positions + k], of the reported mesh
  // period: the orbit's (or the window's) period with the highest peak tooth load.
  std::vector<double> dynamicLoad;            // N
  std::vector<double> staticLoad;             // N
  std::vector<double> frictionCoefficient;
  std::vector<double> dynamicPinionStress;    // Pa
  std::vector<double> dynamicGearStress;
  // [k]
  std::vector<double> totalDynamicLoad;       // N, drive side
  std::vector<double> totalStaticLoad;
  std::vector<double> coastLoad;              // N
  std::vector<double> dte;                    // m, dynamic transmission error
  std::vector<double> ste;                    // m
  std::vector<double> frictionTorquePinion;   // N·m
  std::vector<double> frictionTorqueGear;
  // Statistics over the orbit (k periods) or the window, extremes between the time steps from
  // the dense output.
  double dtePtp = 0.0;
  double dteRms = 0.0;                        // about its mean
  double stePtp = 0.0;
  double maxDynamicLoad = 0.0;                // N, max over pairs and time
  double maxStaticLoad = 0.0;                 // N, max static load on one pair
  double transmittedLoad = 0.0;               // W = T₁/R_b1, N
  double dynamicFactor = 0.0;                 // maxDynamicLoad / maxStaticLoad (the manual's 1/Kv)
  double dynamicLoadFactor = 0.0;             // maxDynamicLoad / W (NASA's dynamic studies)
  // Max over the orbit (or the window) of the total dynamic mesh torque on the pinion,
  // R_b1 (Σ λ_j W_j − W_coast), between the time steps too, over the applied torque T₁ (MODEL.md
  // §10): 1 for a rigid mesh, above 1 where the mesh rings.
  double maxDynamicMeshTorque = 0.0;          // N·m
  double dynamicMeshTorqueFactor = 0.0;
  // The peak tooth load of each mesh period observed: its 99th percentile (nearest rank), its
  // smallest and its spread (largest − smallest)/largest.
  double periodPeakP99 = 0.0;                 // N
  double periodPeakMin = 0.0;                 // N
  double periodPeakSpread = 0.0;
  // No orbit: the spread (largest − smallest)/largest of the maxima of the window's four quarters.
  double windowQuarterSpread = 0.0;
  std::array<double, 2> maxDynamicFilletStress{};  // Pa, pinion and gear
  std::array<double, 2> maxStaticFilletStress{};
  bool contactLoss = false;                   // all drive-side pairs separated at some instant
  double contactLossFraction = 0.0;           // of the time steps
  bool backContact = false;
  double meshEfficiency = 1.0;                // mean output power / mean input power
  double loadTorque = 0.0;                    // N·m, the balancing load torque
  // Amplitude spectra over the reported mesh period: harmonic h at h·f_m, h = 0 … positions/2.
  std::vector<double> harmonicFrequency;      // Hz
  std::vector<double> steSpectrum;            // m
  std::vector<double> dteSpectrum;            // m
  std::vector<double> loadSpectrum;           // N, total drive-side dynamic load
  bool undamped = false;                      // Idamp 0: no steady state, the last of undampedPeriods
  ResponseType response = ResponseType::Periodic;
  int orbitPeriods = 1;                       // k of an orbit, 0 without one
  bool settled = false;                       // an orbit of k ≤ 8 periods was found (Periodic, Subharmonic)
  bool converged = false;                     // the same (kept for the CSV column and older scripts)
  bool periodic = false;                      // the same
  bool finite = true;                         // every output is finite (else a numerical failure)
  int statisticsPeriods = 0;                  // mesh periods the statistics span (k, or the window)
  int transientPeriods = 0;                   // periods integrated as the transient before them
  int periodsToSteadyState = 0;               // mesh periods integrated to find it (Newton trials included)
  bool warmStarted = false;                   // started from a neighbouring solution
  SteadyStateMethod method = SteadyStateMethod::Shooting;
  double periodicityResidual = 0.0;           // scaled mismatch after the orbit (or the window's last period)
  double floquetMultiplier = std::numeric_limits<double>::quiet_NaN();  // see SteadyState
  bool refined = false;                       // a speed a survey added around a peak or resonance
  WarmStart next;                             // for the next speed or design
  // The state at the end of everything integrated here (the orbit's start again for an orbit, the
  // end of the window otherwise, after the Poincaré periods if any) and its load torque: where a
  // continuation's next speed starts. Valid whenever the result is finite.
  WarmStart end;
  // The Poincaré section (DynamicOptions::poincarePeriods): DTE (λ = R_b1 q₁ − R_b2 q₂, the
  // rotation-invariant mesh approach) and its rate at the start of each mesh period, m and m/s.
  std::vector<double> poincareDte;
  std::vector<double> poincareDteRate;
  // What the section shows: k ≥ 1 for a motion whose samples repeat every k periods (k ≤
  // kMaxPoincarePeriod; period-1 is one point), 0 for a cloud (quasi-periodic or chaotic), −1 when
  // no section was recorded.
  int poincarePeriod = -1;
  // The phase portrait (DynamicOptions::portrait): DTE and its rate at every mesh position over
  // the Poincaré periods.
  std::vector<double> portraitDte;
  std::vector<double> portraitDteRate;
};

// The longest repetition the Poincaré section is searched for (docs/bifurcation.md).
inline constexpr int kMaxPoincarePeriod = 16;
// The period k ≥ 1 of Poincaré samples (DTE and rate, same length): the smallest k ≤
// kMaxPoincarePeriod with |x_i − x_{i+k}| ≤ tolerance·scale for every sample (DTE scaled by
// `dteScale`, rate by `rateScale`), 0 for none (a cloud). Fewer than 2k samples cannot show period
// k; −1 for no samples.
int poincarePeriodOf(const std::vector<double>& dte, const std::vector<double>& rate, double dteScale,
                     double rateScale, double tolerance = 1e-4);
// The response name of a Poincaré period: "period-k", or "aperiodic" for 0.
std::string poincareResponseName(int period);

// The steady-state response at pinion speed `rpm`. Numerical trouble is reported in the result
// (`response`, `finite`), never thrown; ModelError for an impossible request (non-positive
// speed).
DynamicResult solveDynamic(const DriveTrain& drive, const DynamicMesh& mesh, double rpm,
                           const DynamicOptions& options = {});

// Everything a dynamic run needs from a model, built once: tables, static solutions, mesh,
// drive train.
struct DynamicWorkspace {
  MeshTables tables;
  Modification modification;
  StaticResult modified;
  StaticResult unmodified;
  DynamicMesh mesh;
  DriveTrain drive;
};
DynamicWorkspace buildDynamicWorkspace(const GearSystem& system, double torque);

// ---------------------------------------------------------------------------------------------
// Surveys.

// The thread count a survey uses when asked for 0: the CPUs this process may run on
// (sched_getaffinity) unless set here (the command line sets it from --threads or
// GEAROPT_THREADS). Results never depend on it.
void setDefaultThreadCount(unsigned threads);  // 0 = the CPUs available
unsigned defaultThreadCount();

// Speeds of a survey are solved in chunks of this many consecutive speeds: the first of a chunk
// from the static state, each other from its predecessor's orbit (when it had one). Chunks run
// in parallel; the chunk size does not depend on the thread count, so neither do the results.
inline constexpr int kSurveyChunk = 8;

// A speed survey on `threads` threads (0 = defaultThreadCount()), warm-started in chunks.
// `progress(done, total)` is called after each speed from the worker threads, serialised.
// When `stop` becomes true no further speed is started; the speeds under way finish and the
// result is the completed prefix of `rpms` (shorter than `rpms`).
std::vector<DynamicResult> sweepDynamic(const DriveTrain& drive, const DynamicMesh& mesh,
                                        const std::vector<double>& rpms, const DynamicOptions& options = {},
                                        unsigned threads = 0,
                                        const std::function<void(int done, int total)>& progress = {},
                                        const std::atomic<bool>* stop = nullptr);

// Independent steady states (e.g. the speeds of an objective's band, each from its own warm
// start), on `threads` threads, in item order.
std::vector<DynamicResult> solveDynamicBatch(const DriveTrain& drive, const DynamicMesh& mesh,
                                             const std::vector<double>& rpms,
                                             const std::vector<const WarmStart*>& warm, unsigned threads = 0);

// Where solveDynamicBatch runs its items: on threads here, unless the application installs a
// runner (MPI ranks, src/map/distributed_sweep.hpp), which must return every result in item order
// to every caller, as the threads would. Empty = threads.
using DynamicBatchRunner = std::function<std::vector<DynamicResult>(
    const DriveTrain&, const DynamicMesh&, const std::vector<double>& rpms, const std::vector<const WarmStart*>& warm)>;
void setDynamicBatchRunner(DynamicBatchRunner runner);

// Where a survey should add speeds (README "Refinement"), from its results in ascending speed:
// (a) around every resonance speed f_n/h (h = 1 … kMaxHarmonic) inside the range whose nearest
// survey speed is farther than a quarter of the mode's half-power half-width ζ_n n_r: speeds
// spaced ζ_n n_r/4 over ±3 ζ_n n_r (at most 25 per resonance, never closer than 0.1 rpm), plus
// the resonance speed itself; (b) around every sampled local maximum of the dynamic factor more
// than 2 % above both neighbours (a sharp peak): 7 speeds evenly between the neighbours. Speeds
// already in the survey are not repeated; the result is sorted.
std::vector<double> refinementSpeeds(const DriveTrain& drive, const std::vector<DynamicResult>& survey);
// Zooming on the highest dynamic factor of a survey (ascending speed), when it is not at either
// end: the midpoints between it and each neighbour, while that interval is wider than
// 2 × max(0.5 rpm, 10⁻⁴ of its speed).
std::vector<double> zoomSpeeds(const std::vector<DynamicResult>& survey);

// A survey of `rpms` (ascending) refined as `gearopt sweep` does: the survey, then the speeds of
// refinementSpeeds() as a survey of their own, then up to 10 rounds of zoomSpeeds(); the added
// results are marked `refined` and merged in ascending speed. The first speed of each chunk of
// added speeds starts from the orbit of the nearest lower speed already solved (near a jump two
// motions coexist: the added speeds follow the branch an ascending sweep follows). Each batch is
// chunked as sweepDynamic, so the result does not depend on the thread count.
// `progress(done, total)` counts over all batches (total grows as speeds are added). On `stop`,
// the speeds completed so far (see sweepDynamic) and no further batch.
std::vector<DynamicResult> refinedSweep(const DriveTrain& drive, const DynamicMesh& mesh,
                                        const std::vector<double>& rpms, unsigned threads = 0,
                                        const std::function<void(int done, int total)>& progress = {},
                                        const std::atomic<bool>* stop = nullptr);

// Amplitude spectrum of one period of samples: |X_h|·2/n (h ≥ 1), |X_0|/n, h = 0 … n/2.
std::vector<double> amplitudeSpectrum(const std::vector<double>& samples);

}  // namespace gearopt
