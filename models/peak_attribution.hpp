// Which resonance a peak of a speed survey is: a mode f_n of the drive train met by harmonic h of
// the mesh frequency, h f_m = f_n, i.e. at n = 60 f_n/(h N₁) rpm. The static transmission error
// is what excites the mesh; its spectrum over one mesh period says which harmonics carry
// excitation, so the harmonics considered are every h whose STE harmonic carries at least a
// stated share of the spectrum's power (not a fixed 1 … 4): a pair whose STE has a strong 5th
// harmonic shows a resonance at f_n/5.
#pragma once

#include <vector>

#include "models/dynamic_analysis.hpp"

namespace gearopt {

// A harmonic counts when A_h² ≥ kHarmonicShare Σ_{h'≥1} A_h'² (A from amplitudeSpectrum of the
// STE over one mesh period): 1 % of the STE's AC power, an amplitude of a tenth of the RMS
// excitation.
inline constexpr double kHarmonicShare = 0.01;
// A survey maximum is a peak when it stands above the higher of the two minima between it and
// the next higher point on either side (its topographic prominence) by at least this share of
// its value: ripples of the survey's own resolution are not peaks.
inline constexpr double kPeakProminence = 0.01;
// A peak is attributed to the resonance h f_m = f_n nearest to it in speed when it lies within
// this share of that speed: nonlinear softening and the design's own mesh stiffness move a
// resonance by a few percent, neighbouring harmonics of the same mode lie 1/h apart.
inline constexpr double kAttributionBand = 0.06;
// With contact loss at the peak the mesh softens (a clearance nonlinearity: the resonance bends
// to lower speed, MODEL.md §10), so such a peak may lie up to this share below the resonance.
inline constexpr double kSofteningBand = 0.15;

struct MeshHarmonic {
  int harmonic = 0;        // h ≥ 1
  double amplitude = 0.0;  // the STE's amplitude at h f_m, m
  double share = 0.0;      // A_h² / Σ A², of the STE's AC power
};

// The harmonics of `spectrum` (index h, amplitudeSpectrum's layout; index 0 the mean) that carry
// at least `share` of its power, ascending in h.
std::vector<MeshHarmonic> significantHarmonics(const std::vector<double>& spectrum, double share = kHarmonicShare);

struct PeakAttribution {
  double rpm = 0.0;    // the peak's speed
  double value = 0.0;  // the survey's value there
  bool attributed = false;
  int mode = -1;                  // index into the modes
  ModeKind kind = ModeKind::GearPair;
  double naturalFrequency = 0.0;  // Hz
  int harmonic = 0;               // h
  double harmonicAmplitude = 0.0; // m, the STE's amplitude at h f_m
  double harmonicShare = 0.0;
  double resonanceRpm = 0.0;      // 60 f_n/(h N₁)
  double mismatch = 0.0;          // rpm / resonanceRpm − 1
};

// The prominent local maxima of `value` over `rpm` (ascending; the survey's ends are not peaks),
// in ascending speed, each attributed to the nearest resonance h f_m = f_n over `modes` and
// `harmonics` within kAttributionBand (below it within kSofteningBand where `contactLoss`, one
// flag per speed or empty, says the teeth separate there).
std::vector<PeakAttribution> attributePeaks(const std::vector<double>& rpm, const std::vector<double>& value,
                                            int pinionTeeth, const std::vector<DriveMode>& modes,
                                            const std::vector<MeshHarmonic>& harmonics,
                                            const std::vector<bool>& contactLoss = {},
                                            double prominence = kPeakProminence);

}  // namespace gearopt
