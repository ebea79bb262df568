// The steady state of the torsional model at one speed (MODEL.md §5): shooting for an orbit of one
// or k mesh periods, or the statistics of a window after the transient when none is found.
// models/steady_state.cpp.
#pragma once

#include <array>
#include <limits>
#include <string>

#include "models/torsional_integrator.hpp"

namespace gearopt {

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

}  // namespace gearopt
