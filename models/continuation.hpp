// Forward and backward speed sweeps by continuation, the jumps between their branches, and the
// frequency-ratio axis (MODEL.md §10). With contact loss the mesh is a clearance oscillator: near
// a resonance two stable motions can coexist and the one reached depends on where the motion
// started. A sweep that starts each speed from the previous speed's final state follows one
// branch until it ends; sweeping up and down traces both, and where they differ is the hysteresis
// band. Sequential by nature (each speed needs the last), so no threads here: the two directions
// are independent and a caller may run them side by side.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "models/dynamic_analysis.hpp"

namespace gearopt {

enum class SweepDirection { Up, Down };
std::string_view directionName(SweepDirection direction);  // "up", "down"

// The frequency of the gear-pair mode (Hz): the drive train's mode of kind GearPair (the one whose
// strain energy sits most in the mesh); 0 if there is none.
double gearPairModeFrequency(const DriveTrain& drive);
// The pinion speed (rpm) at which the mesh frequency is `ratio` times the gear-pair mode, ω_m/ω_n,
// and back. ModelError when the drive train has no gear-pair mode.
double rpmAtFrequencyRatio(const DriveTrain& drive, double ratio);
double frequencyRatioAt(const DriveTrain& drive, double rpm);

// The speeds `rpms` (ascending) solved in the direction's order, each from the previous speed's
// final state (DynamicResult::end, with its orbit's Jacobian when it had one) with
// DynamicOptions::continuation; the first from options.warm if given, else the static state.
// Results come in the order solved (descending speed for Down). `options` applies to every speed
// (e.g. poincarePeriods for a bifurcation diagram). `progress(done, total)` after each speed;
// when `stop` becomes true, the speeds solved so far.
std::vector<DynamicResult> continuationSweep(const DriveTrain& drive, const DynamicMesh& mesh,
                                             const std::vector<double>& rpms, SweepDirection direction,
                                             const DynamicOptions& options = {},
                                             const std::function<void(int done, int total)>& progress = {},
                                             const std::atomic<bool>* stop = nullptr);

// Where an up and a down sweep over the same speeds reached different motions. Two results at a
// speed differ when their responses differ (periodic, period-k, ...) or their RMS DTE differs by
// more than `relativeTolerance` of the larger (the measure nonlinear gear studies plot; orbits
// repeat to 10⁻⁷ of the static deflection, so 1 % is far above the solver's noise and far below
// a jump's size). Consecutive differing speeds form one band.
inline constexpr double kJumpTolerance = 0.01;
struct HysteresisBand {
  double fromRpm = 0.0;  // the band's lowest and highest speed
  double toRpm = 0.0;
  std::vector<double> rpm;              // every speed in the band, ascending
  std::vector<double> upDteRms;         // m, the up sweep's at each
  std::vector<double> downDteRms;       // m, the down sweep's
  std::vector<std::string> upResponse;  // responseName of each
  std::vector<std::string> downResponse;
  double largestDifference = 0.0;       // max |up − down| / max(up, down) of the RMS DTE
  double largestDifferenceRpm = 0.0;
};
// Speeds present in only one sweep (one was stopped) are skipped.
std::vector<HysteresisBand> findHysteresis(const std::vector<DynamicResult>& up, const std::vector<DynamicResult>& down,
                                           double relativeTolerance = kJumpTolerance);

}  // namespace gearopt
