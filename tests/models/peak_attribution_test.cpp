// Peak attribution: survey peaks named as a mode met by a mesh harmonic, for every harmonic the
// STE spectrum carries, not a fixed 1-4.
#include "models/peak_attribution.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gearopt {
namespace {

constexpr int kTeeth = 50;

std::vector<DriveMode> twoModes() {
  DriveMode shaft;
  shaft.frequency = 310.0;
  shaft.kind = ModeKind::InputShaft;
  DriveMode pair;
  pair.frequency = 4000.0;
  pair.kind = ModeKind::GearPair;
  return {shaft, pair};
}

// A survey with resonance peaks (Lorentzians of half-width 1 % of their speed) at `centres` rpm.
struct Survey {
  std::vector<double> rpm, value;
};
Survey survey(const std::vector<double>& centres) {
  Survey s;
  for (double n = 500.0; n <= 1500.0; n += 2.0) {
    double v = 1.0;
    for (const double c : centres) {
      const double x = (n - c) / (0.01 * c);
      v += 0.1 / (1.0 + x * x);
    }
    s.rpm.push_back(n);
    s.value.push_back(v);
  }
  return s;
}

TEST(PeakAttribution, SignificantHarmonicsByShareOfPower) {
  // Amplitudes 10, 3, 1, 0.5 (index 0 the mean, ignored): power 110.25; shares 0.907, 0.082,
  // 0.0091, 0.0023: the 1 % threshold keeps h = 1 and 2.
  const std::vector<double> spectrum{7.0, 10.0, 3.0, 1.0, 0.5};
  const auto h = significantHarmonics(spectrum);
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(h[0].harmonic, 1);
  EXPECT_EQ(h[1].harmonic, 2);
  EXPECT_NEAR(h[1].share, 9.0 / 110.25, 1e-12);
  EXPECT_EQ(h[1].amplitude, 3.0);
  EXPECT_EQ(significantHarmonics(spectrum, 0.005).size(), 3u);
  EXPECT_TRUE(significantHarmonics({1.0, 0.0, 0.0}).empty());  // no AC excitation
}

TEST(PeakAttribution, PeakAtOneFifthOfTheModeIsTheFifthHarmonic) {
  // f_n = 4000 Hz, N₁ = 50: h = 5 meets it at 60·4000/(5·50) = 960 rpm, h = 6 at 800 rpm.
  const Survey s = survey({960.0, 800.0});
  std::vector<MeshHarmonic> harmonics;
  for (int h = 1; h <= 8; ++h) harmonics.push_back({h, 1e-6 / h, 0.1});
  const auto peaks = attributePeaks(s.rpm, s.value, kTeeth, twoModes(), harmonics);
  ASSERT_EQ(peaks.size(), 2u);
  EXPECT_NEAR(peaks[0].rpm, 800.0, 2.0);
  EXPECT_TRUE(peaks[0].attributed);
  EXPECT_EQ(peaks[0].harmonic, 6);
  EXPECT_EQ(peaks[0].mode, 1);
  EXPECT_NEAR(peaks[1].rpm, 960.0, 2.0);
  ASSERT_TRUE(peaks[1].attributed);
  EXPECT_EQ(peaks[1].harmonic, 5);
  EXPECT_EQ(peaks[1].kind, ModeKind::GearPair);
  EXPECT_NEAR(peaks[1].resonanceRpm, 960.0, 1e-9);
  EXPECT_NEAR(peaks[1].harmonicAmplitude, 1e-6 / 5, 1e-18);
  EXPECT_NEAR(peaks[1].naturalFrequency, 4000.0, 0.0);
}

TEST(PeakAttribution, AHarmonicTheSpectrumDoesNotCarryNamesNoPeak) {
  // Without a significant 5th harmonic the 960 rpm peak meets no resonance within 6 %: the 4th
  // harmonic meets the mode at 1200 rpm, the 6th at 800; the shaft mode's harmonics are far off.
  const Survey s = survey({960.0});
  std::vector<MeshHarmonic> harmonics;
  for (int h : {1, 2, 3, 4, 6}) harmonics.push_back({h, 1e-6, 0.2});
  const auto peaks = attributePeaks(s.rpm, s.value, kTeeth, twoModes(), harmonics);
  ASSERT_EQ(peaks.size(), 1u);
  EXPECT_FALSE(peaks[0].attributed);
}

TEST(PeakAttribution, RipplesAndEndsAreNoPeaks) {
  // A rising survey with a ±0.2 % ripple: its maxima stand 0.3 % above their neighbours, none is
  // 1 % prominent; the highest point, at the end, is no peak.
  std::vector<double> rpm, value;
  for (int i = 0; i < 100; ++i) {
    rpm.push_back(1000.0 + 10.0 * i);
    value.push_back(1.0 + 0.001 * i + 0.002 * ((i % 2) ? 1.0 : -1.0));
  }
  EXPECT_TRUE(attributePeaks(rpm, value, kTeeth, twoModes(), {{1, 1e-6, 1.0}}).empty());
}

}  // namespace
}  // namespace gearopt

namespace gearopt {
namespace {

TEST(PeakAttribution, ContactLossLetsAPeakLeanBelowItsResonance) {
  // h = 1 meets the 4000 Hz mode at 4800 rpm; a softened peak 12 % lower, at 4224 rpm, is that
  // resonance when the teeth separate there, and nothing within 6 % when they do not.
  Survey s;
  for (double n = 3500.0; n <= 5500.0; n += 8.0) {
    const double x = (n - 4224.0) / 42.0;
    s.rpm.push_back(n);
    s.value.push_back(1.0 + 0.5 / (1.0 + x * x));
  }
  std::vector<bool> loss;
  for (const double n : s.rpm) loss.push_back(n > 4100.0 && n < 4350.0);
  const std::vector<MeshHarmonic> harmonics{{1, 1e-6, 0.9}, {2, 1e-7, 0.09}};
  const auto softened = attributePeaks(s.rpm, s.value, kTeeth, twoModes(), harmonics, loss);
  ASSERT_EQ(softened.size(), 1u);
  ASSERT_TRUE(softened[0].attributed);
  EXPECT_EQ(softened[0].harmonic, 1);
  EXPECT_NEAR(softened[0].mismatch, 4224.0 / 4800.0 - 1.0, 1e-3);
  const auto rigid = attributePeaks(s.rpm, s.value, kTeeth, twoModes(), harmonics);
  ASSERT_EQ(rigid.size(), 1u);
  EXPECT_FALSE(rigid[0].attributed);
}

}  // namespace
}  // namespace gearopt
