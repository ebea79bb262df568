#include "models/peak_attribution.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace gearopt {

std::vector<MeshHarmonic> significantHarmonics(const std::vector<double>& spectrum, double share) {
  double power = 0.0;
  for (std::size_t h = 1; h < spectrum.size(); ++h) power += spectrum[h] * spectrum[h];
  std::vector<MeshHarmonic> out;
  if (!(power > 0.0)) return out;
  for (std::size_t h = 1; h < spectrum.size(); ++h) {
    const double s = spectrum[h] * spectrum[h] / power;
    if (s >= share) out.push_back({static_cast<int>(h), spectrum[h], s});
  }
  return out;
}

namespace {

// Prominence of the maximum at i: its value less the higher of the lowest points between it and
// the nearest higher (or the survey's end) on each side.
double prominenceAt(const std::vector<double>& v, std::size_t i) {
  double leftMin = v[i], rightMin = v[i];
  for (std::size_t j = i; j-- > 0;) {
    if (v[j] > v[i]) break;
    leftMin = std::min(leftMin, v[j]);
  }
  for (std::size_t j = i + 1; j < v.size(); ++j) {
    if (v[j] > v[i]) break;
    rightMin = std::min(rightMin, v[j]);
  }
  return v[i] - std::max(leftMin, rightMin);
}

}  // namespace

std::vector<PeakAttribution> attributePeaks(const std::vector<double>& rpm, const std::vector<double>& value,
                                            int pinionTeeth, const std::vector<DriveMode>& modes,
                                            const std::vector<MeshHarmonic>& harmonics,
                                            const std::vector<bool>& contactLoss, double prominence) {
  if (rpm.size() != value.size()) throw std::invalid_argument("attributePeaks: one value per speed");
  std::vector<PeakAttribution> peaks;
  for (std::size_t i = 1; i + 1 < value.size(); ++i) {
    // A plateau counts once, at its first point.
    if (!(value[i] > value[i - 1] && value[i] >= value[i + 1])) continue;
    if (prominenceAt(value, i) < prominence * std::abs(value[i])) continue;
    PeakAttribution p;
    p.rpm = rpm[i];
    p.value = value[i];
    const bool softened = i < contactLoss.size() && contactLoss[i];
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t n = 0; n < modes.size(); ++n) {
      for (const MeshHarmonic& h : harmonics) {
        const double resonance = 60.0 * modes[n].frequency / (h.harmonic * pinionTeeth);
        const double mismatch = p.rpm / resonance - 1.0;
        const bool within = std::abs(mismatch) <= kAttributionBand || (softened && mismatch < 0.0 && -mismatch <= kSofteningBand);
        if (!within || std::abs(mismatch) >= best) continue;
        best = std::abs(mismatch);
        p.attributed = true;
        p.mode = static_cast<int>(n);
        p.kind = modes[n].kind;
        p.naturalFrequency = modes[n].frequency;
        p.harmonic = h.harmonic;
        p.harmonicAmplitude = h.amplitude;
        p.harmonicShare = h.share;
        p.resonanceRpm = resonance;
        p.mismatch = mismatch;
      }
    }
    peaks.push_back(p);
  }
  return peaks;
}

}  // namespace gearopt
