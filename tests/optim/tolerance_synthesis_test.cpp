// Tolerance synthesis (optim/tolerance_synthesis.hpp): the widest band on relief amount and start
// that keeps the robust statistic under a target holds on fresh samples, and 10 % wider does not;
// the relief envelope of a band bounds every relief inside it.
#include "optim/tolerance_synthesis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "optim/robust_objective.hpp"
#include "src/io/units.hpp"
#include "tests/models/cases.hpp"

namespace gearopt::optim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kInch = io::kMetresPerInch;

struct Test1 {
  GearSystem system = testing::loadCase("TEST-1.yaml");
  MeshGeometry geometry = buildGeometry(system);
  MeshTables tables = buildMeshTables(system, geometry);
};
const Test1& test1() {
  static const Test1 t;
  return t;
}

// Near TEST-1's static optimum (README: linear from about 25°, 0.001 in on both gears).
Modification drawnRelief(const MeshGeometry& g) {
  Modification m;
  m.gear[0] = TipRelief{25.0 * kDeg, g.pinion.tipRoll, 0.001 * kInch, ReliefShape::Linear};
  m.gear[1] = TipRelief{25.1 * kDeg, g.gear.tipRoll, 0.001 * kInch, ReliefShape::Linear};
  return m;
}

// PTP STE at the design torque, p95 over uniform samples of ±0.0001 in and ±0.5° (the main
// job's band) as the reference.
ObjectiveSettings reference(int samples, int offset = 0) {
  const Test1& t = test1();
  ObjectiveSettings s;
  s.kind = ObjectiveKind::StePtp;
  s.torque = t.system.torque;
  s.tolerances.gear[0] = {0.0001 * kInch, 0.5 * kDeg, 0.0};
  s.tolerances.gear[1] = s.tolerances.gear[0];
  s.tolerances.samples = samples;
  s.tolerances.sampleOffset = offset;
  s.tolerances.statistic = Statistic::P95;
  return s;
}

double statisticAt(const ObjectiveSettings& s, const ToleranceSettings& band, const Modification& design) {
  ObjectiveSettings x = s;
  const int samples = x.tolerances.samples, offset = x.tolerances.sampleOffset;
  x.tolerances = band;
  x.tolerances.samples = samples;
  x.tolerances.sampleOffset = offset;
  const Test1& t = test1();
  const RobustEvaluation e = RobustObjective(x, t.system, t.tables).evaluate(design);
  EXPECT_TRUE(e.ok()) << e.failure;
  return e.value;
}

TEST(ToleranceSynthesis, BandHoldsOnFreshSamplesAndTenPercentWiderDoesNot) {
  const Test1& t = test1();
  const Modification design = drawnRelief(t.geometry);
  const ObjectiveSettings s = reference(256);
  // The target halfway between the drawn design's PTP STE and its p95 over the reference band:
  // the band found lies strictly inside the reference one.
  const double nominal = statisticAt(s, scaledTolerances(s.tolerances, 0.0), design);
  const double full = statisticAt(s, s.tolerances, design);
  ASSERT_GT(full, 1.5 * nominal);
  const double target = 0.5 * (nominal + full);
  const ToleranceSynthesis r = synthesiseTolerances(s, t.system, t.tables, design, target);
  ASSERT_TRUE(r.feasible);
  ASSERT_FALSE(r.unbounded);
  EXPECT_GT(r.scale, 0.1);
  EXPECT_LT(r.scale, 1.0);
  EXPECT_LE(r.statistic, target);
  EXPECT_GT(r.wider, target);
  EXPECT_LE(r.widerScale, 1.01 * r.scale + 1e-12);  // bisection to 1 % of λ
  EXPECT_NEAR(r.band.gear[0].amount, r.scale * 0.0001 * kInch, 1e-15);
  EXPECT_NEAR(r.band.gear[1].startRoll, r.scale * 0.5 * kDeg, 1e-15);
  EXPECT_LE(r.sampleStatistic, r.statistic);  // the bound lies above the samples' own p95
  // Fresh samples: 1024 Sobol points after the 256 the synthesis used.
  const ObjectiveSettings fresh = reference(1024, 256);
  const double atBand = statisticAt(fresh, r.band, design);
  const double wider = statisticAt(fresh, scaledTolerances(s.tolerances, 1.1 * r.scale), design);
  std::printf("target %.5g m: band x%.4f, bound %.5g, samples %.5g; fresh %.5g; 10 %% wider fresh %.5g\n", target,
              r.scale, r.statistic, r.sampleStatistic, atBand, wider);
  EXPECT_LE(atBand, target);
  EXPECT_GT(wider, target);
}

TEST(ToleranceSynthesis, InfeasibleDesignHasNoBand) {
  const Test1& t = test1();
  const Modification design = drawnRelief(t.geometry);
  const ObjectiveSettings s = reference(16);
  const double nominal = statisticAt(s, scaledTolerances(s.tolerances, 0.0), design);
  const ToleranceSynthesis r = synthesiseTolerances(s, t.system, t.tables, design, 0.9 * nominal);
  EXPECT_FALSE(r.feasible);
  EXPECT_EQ(r.scale, 0.0);
  EXPECT_EQ(r.evaluations, 1);
}

TEST(ToleranceSynthesis, EnvelopeBoundsEveryReliefInsideTheBand) {
  const Test1& t = test1();
  const Modification design = drawnRelief(t.geometry);
  ToleranceSettings band = reference(32).tolerances;
  band.gear[0].slope = 0.00005 * kInch;
  std::vector<double> rolls;
  for (double deg = 15.0; deg <= 31.0; deg += 0.25) rolls.push_back(deg * kDeg);
  const ReliefEnvelope e = reliefEnvelope(design, band, t.geometry, 0, rolls);
  ASSERT_EQ(e.lower.size(), rolls.size());
  for (const ReliefDeviation& d : toleranceSamples(band)) {
    const Modification made = asMade(design, d, t.geometry);
    for (std::size_t i = 0; i < rolls.size(); ++i) {
      const double v = flankDeviation(made, 0, rolls[i]);
      // A sample inside the band lies inside the envelope of its corners (1e-15 m: rounding).
      EXPECT_GE(v, e.lower[i] - 1e-15);
      EXPECT_LE(v, e.upper[i] + 1e-15);
    }
  }
  // At the tip the envelope spans the amount and slope limits either way.
  const std::size_t tip = rolls.size() - 1;
  EXPECT_NEAR(e.upper[tip] - e.nominal[tip], 0.0001 * kInch + 0.00005 * kInch * (rolls[tip] - t.geometry.pinion.sapRoll) /
                                                                   (t.geometry.pinion.tipRoll - t.geometry.pinion.sapRoll),
              1e-12);
}

}  // namespace
}  // namespace gearopt::optim

#include "optim/drawing_spec.hpp"

namespace gearopt::optim {
namespace {

// The drawing spec: the ISO 21771 figures of the relief drawn, the bands, and a K-chart over the
// active profile whose envelope holds the drawn relief and widens to the band's limits.
TEST(DrawingSpec, ReliefBandsAndKChartOfADesign) {
  const Test1& t = test1();
  const Modification design = drawnRelief(t.geometry);
  const ToleranceSettings evaluated = reference(16).tolerances;
  ToleranceSynthesis synthesis;
  synthesis.band = scaledTolerances(evaluated, 0.5);
  const DrawingSpec spec = drawingSpec(design, t.geometry, evaluated, synthesis);
  for (std::size_t g = 0; g < 2; ++g) {
    const GearDrawing& d = spec.gear[g];
    const ToothGeometry& tooth = g == 0 ? t.geometry.pinion : t.geometry.gear;
    ASSERT_TRUE(d.relief);
    EXPECT_EQ(d.shape, ReliefShape::Linear);
    EXPECT_FALSE(d.fitted);
    EXPECT_NEAR(d.relief->tipAmount, 0.001 * kInch, 1e-15);
    // d_Ca = 2 r_b √(1 + ε_s²), L_Ca = r_b (ε_tip − ε_s).
    const double start = g == 0 ? 25.0 * kDeg : 25.1 * kDeg;
    EXPECT_NEAR(d.relief->startDiameter, 2.0 * tooth.baseRadius * std::sqrt(1.0 + start * start), 1e-12);
    EXPECT_NEAR(d.relief->startLength, tooth.baseRadius * (tooth.tipRoll - start), 1e-12);
    EXPECT_EQ(d.evaluated.amount, 0.0001 * kInch);
    EXPECT_NEAR(d.widest.amount, 0.00005 * kInch, 1e-15);
    ASSERT_EQ(d.diameter.size(), static_cast<std::size_t>(kChartPoints));
    EXPECT_NEAR(d.diameter.back(), 2.0 * tooth.outsideRadius, 1e-9);
    for (std::size_t i = 0; i < d.roll.size(); ++i) {
      EXPECT_LE(d.envelope.lower[i], d.envelope.nominal[i]);
      EXPECT_GE(d.envelope.upper[i], d.envelope.nominal[i]);
    }
    // At the tip: C_a ± the band's amount limit.
    EXPECT_NEAR(d.envelope.upper.back() - d.envelope.nominal.back(), 0.00005 * kInch, 1e-12);
    EXPECT_NEAR(d.envelope.nominal.back() - d.envelope.lower.back(), 0.00005 * kInch, 1e-12);
    // Below the earliest start (start − band) nothing is removed.
    EXPECT_EQ(d.envelope.upper.front(), 0.0);
  }
}

}  // namespace
}  // namespace gearopt::optim
