// The relief problem on the manual's Test Case I: bounds, the design-vector mapping, the
// objectives, each algorithm family against a dense sweep of the real objective, the acceptance
// figures of issue 4 (optimum ≤ the manual's relief, ≥ 5× below unmodified), and root relief
// (issue 22): the deviation curve, the model input, its bounds, the 8-variable design vector and
// the search with tip and root relief against tip relief alone.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>

#include "models/dynamic_analysis.hpp"
#include "optim/objective.hpp"
#include "optim/relief_problem.hpp"
#include "optim/relief_search.hpp"
#include "optim/search.hpp"
#include "optim/tolerance.hpp"
#include "src/io/units.hpp"
#include "tests/figures.hpp"
#include "tests/models/cases.hpp"

namespace gearopt::optim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kInch = io::kMetresPerInch;

struct Test1 {
  GearSystem system = testing::loadCase("TEST-1.yaml");
  MeshGeometry geometry = buildGeometry(system);
  MeshTables tables = buildMeshTables(system, geometry);
  double torque = system.torque;  // 700 lb·in
};

const Test1& test1() {
  static const Test1 t;
  return t;
}

// MODEL.md §1 check values: pitch-point roll tan 20° = 20.854°, tip roll 30.95°, ±0.01°.
TEST(ReliefBounds, DefaultsSpanPitchPointToTip) {
  const Test1& t = test1();
  const ReliefBounds b = defaultBounds(t.tables, t.torque);
  for (int g = 0; g < 2; ++g) {
    EXPECT_NEAR(b[g].startRoll.lower / kDeg, 20.854, 0.01);
    EXPECT_NEAR(b[g].startRoll.upper / kDeg, 30.95, 0.01);
    EXPECT_EQ(b[g].amount.lower, 0.0);
  }
  // The single-pair deflection is W/k with k the single-pair stiffness: MODEL.md's ISO 6336
  // sanity band puts k near 8e7 N/m (±25 %) for these gears.
  const double W = t.torque / t.geometry.pinion.baseRadius;
  const double k = W / singlePairDeflection(t.tables, t.torque);
  EXPECT_GT(k, 0.75 * 8e7);
  EXPECT_LT(k, 1.25 * 8e7);
  EXPECT_DOUBLE_EQ(b[0].amount.upper, 3.0 * W / k);
}

TEST(ReliefProblem, MapsTheScaledVectorToEachGear) {
  const Test1& t = test1();
  const ReliefBounds b = defaultBounds(t.tables, t.torque);
  const Modification none;
  const ReliefProblem both(t.geometry, DesignVariables::Both, {ReliefShape::Linear, ReliefShape::Parabolic2}, b, none);
  ASSERT_EQ(both.dimension(), 4);
  Modification mod = both.workspace();
  const double x[4] = {0.0, 1.0, 0.5, 0.25};
  both.apply(x, mod);
  const auto& p = std::get<TipRelief>(mod.gear[0]);
  const auto& g = std::get<TipRelief>(mod.gear[1]);
  EXPECT_DOUBLE_EQ(p.startRoll, b[0].startRoll.lower);
  EXPECT_DOUBLE_EQ(p.amount, b[0].amount.upper);
  EXPECT_DOUBLE_EQ(g.startRoll, 0.5 * (b[1].startRoll.lower + b[1].startRoll.upper));
  EXPECT_DOUBLE_EQ(g.amount, 0.25 * b[1].amount.upper);
  EXPECT_EQ(g.shape, ReliefShape::Parabolic2);
  EXPECT_DOUBLE_EQ(p.tipRoll, t.geometry.pinion.tipRoll);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(both.scaled(i, both.physical(i, x[i])), x[i], 1e-12);

  const ReliefProblem tied(t.geometry, DesignVariables::Tied, {ReliefShape::Linear, ReliefShape::Linear}, b, none);
  ASSERT_EQ(tied.dimension(), 2);
  Modification tm = tied.workspace();
  const double y[2] = {0.3, 0.6};
  tied.apply(y, tm);
  EXPECT_EQ(std::get<TipRelief>(tm.gear[0]).startRoll, std::get<TipRelief>(tm.gear[1]).startRoll);
  EXPECT_EQ(std::get<TipRelief>(tm.gear[0]).amount, std::get<TipRelief>(tm.gear[1]).amount);

  // Only the pinion is designed: the gear keeps the fixed modification.
  Modification fixed;
  fixed.gear[1] = TipRelief{25 * kDeg, t.geometry.gear.tipRoll, 1e-5, ReliefShape::Linear};
  const ReliefProblem pinion(t.geometry, DesignVariables::PinionOnly, {ReliefShape::Linear, ReliefShape::Linear}, b, fixed);
  ASSERT_EQ(pinion.dimension(), 2);
  Modification pm = pinion.workspace();
  pinion.apply(y, pm);
  EXPECT_EQ(std::get<TipRelief>(pm.gear[1]).amount, 1e-5);
  EXPECT_FALSE(pinion.design(y)[1].has_value());
}

TEST(ShapeCombinations, SameAllAndOneGear) {
  EXPECT_EQ(shapeCombinations({ShapeChoice::Kind::Same, {}}, DesignVariables::Both).size(), 3u);
  EXPECT_EQ(shapeCombinations({ShapeChoice::Kind::All, {}}, DesignVariables::Both).size(), 9u);
  EXPECT_EQ(shapeCombinations({ShapeChoice::Kind::All, {}}, DesignVariables::PinionOnly).size(), 3u);
  EXPECT_EQ(shapeCombinations({ShapeChoice::Kind::Fixed, {ReliefShape::Linear, ReliefShape::Parabolic1}},
                              DesignVariables::Both),
            (std::vector<std::array<ReliefShape, 2>>{{ReliefShape::Linear, ReliefShape::Parabolic1}}));
}

// The objectives are the evaluator's own figures: ste-ptp is solveStatic's PTP STE; ste-band
// worst is the largest of the band's, mean their average.
TEST(Objectives, AgreeWithTheFullStaticSolution) {
  const Test1& t = test1();
  const Modification manual = resolveModification(t.system, t.tables, t.torque);
  StePtpObjective ptp(t.tables, t.torque);
  EXPECT_NEAR(ptp(manual), solveStatic(t.tables, manual, t.torque).stePtp, 1e-15);
  const std::vector<double> band = {0.5 * t.torque, t.torque, 1.1 * t.torque};
  std::vector<double> values;
  for (const double T : band) values.push_back(solveStatic(t.tables, manual, T).stePtp);
  SteBandObjective worst(t.tables, band, BandAggregate::Worst);
  SteBandObjective mean(t.tables, band, BandAggregate::Mean);
  SteBandObjective weighted(t.tables, band, BandAggregate::Mean, {0.0, 2.0, 0.0});
  EXPECT_NEAR(worst(manual), *std::max_element(values.begin(), values.end()), 1e-15);
  EXPECT_NEAR(mean(manual), (values[0] + values[1] + values[2]) / 3.0, 1e-15);
  EXPECT_NEAR(weighted(manual), values[1], 1e-15);
  // The dynamic factor over a band is the worst of the band's steady states (the survey warm-starts
  // its second speed from its first, the objective solves each from its static state: equal to
  // the steady-state tolerance).
  ObjectiveSettings dynamic;
  dynamic.kind = ObjectiveKind::DynamicFactor;
  dynamic.torque = t.torque;
  dynamic.speeds = {6000.0, 8500.0};
  const auto df = makeObjective(dynamic, t.system, t.tables);
  const DynamicWorkspace w = buildDynamicWorkspace(t.system, t.torque);
  const std::vector<DynamicResult> sweep = sweepDynamic(w.drive, w.mesh, dynamic.speeds);
  EXPECT_NEAR((*df)(manual), std::max(sweep[0].dynamicFactor, sweep[1].dynamicFactor), 1e-7);
}

// One variable of the real objective: the amount of a linear relief from 24.5° on both gears
// (tied), PTP STE at 700 lb·in, against a 2001-point sweep of the same range. Tolerance 0.5 %
// of the sweep minimum: PTP STE is a max − min with a kink at its optimum, so the sweep's own
// minimum sits up to slope × half a spacing (≈0.1 % here) above the true one, and the
// optimiser must not be worse than the sweep beyond that.
TEST(ReliefSearch, OneVariableMatchesADenseSweep) {
  const Test1& t = test1();
  const ReliefBounds b = defaultBounds(t.tables, t.torque);
  const double top = b[0].amount.upper;
  StePtpObjective ptp(t.tables, t.torque);
  Modification mod;
  const auto value = [&](double amount) {
    for (int g = 0; g < 2; ++g) {
      const double tip = g == 0 ? t.geometry.pinion.tipRoll : t.geometry.gear.tipRoll;
      mod.gear[static_cast<std::size_t>(g)] = TipRelief{24.5 * kDeg, tip, amount, ReliefShape::Linear};
    }
    return ptp(mod);
  };
  double sweepMin = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 2000; ++i) sweepMin = std::min(sweepMin, value(top * i / 2000.0));

  SearchProblem p;
  p.dimension = 1;
  p.lower = {0.0};
  p.upper = {1.0};
  p.start = {0.5};
  p.objective = [&](const double* x) { return value(x[0] * top); };
  for (const std::string a : {"direct-l", "crs2-lm", "esch", "bobyqa", "esch+bobyqa", "neldermead", "sbplx", "cobyla"}) {
    SearchOptions o;
    o.algorithm = *parseAlgorithmChoice(a);
    // ESCH alone has no step-size adaptation (NLopt's ESCH mutates with a fixed Cauchy spread), so
    // it resolves the kink only to a few per cent: 5 % for it; esch+bobyqa is held to 0.5 %.
    const bool eschAlone = a == "esch";
    o.maxEvaluations = eschAlone ? 2000 : 300;
    const SearchSummary s = search(p, o);
    ASSERT_EQ(s.status, SearchStatus::Ok) << a;
    EXPECT_LE(s.value, sweepMin * (eschAlone ? 1.05 : 1.005)) << a << ": " << s.value << " vs sweep " << sweepMin;
    EXPECT_GE(s.value, sweepMin * 0.995) << a;  // and not below what the sweep can resolve
    EXPECT_DOUBLE_EQ(s.value, value(s.x[0] * top)) << a;
  }
}

// Issue 4 acceptance, on the same tables: the static optimum at 700 lb·in has a PTP STE no
// higher than the manual's relief (linear from 24.5°, 0.0010 in, on both gears, as TEST-1.yaml
// holds it) and at least 5 times lower than the unmodified gears'.
TEST(ReliefSearch, Test1StaticOptimumBeatsTheManualRelief) {
  const Test1& t = test1();
  StePtpObjective ptp(t.tables, t.torque);
  const Modification manual = resolveModification(t.system, t.tables, t.torque);
  ASSERT_NEAR(std::get<TipRelief>(manual.gear[0]).amount, 0.0010 * kInch, 1e-12);
  ASSERT_NEAR(std::get<TipRelief>(manual.gear[0]).startRoll, 24.5 * kDeg, 1e-12);
  const double manualValue = ptp(manual);
  const double unmodified = ptp(Modification{});

  ReliefStudySettings settings;
  settings.bounds = defaultBounds(t.tables, t.torque);
  settings.designTorque = t.torque;
  settings.search.maxEvaluations = 1500;  // small for CI; the default 3000 gains ~2 % more
  const ReliefStudyResult r = optimiseRelief(t.geometry, t.tables, ptp, settings, manual);
  ASSERT_EQ(r.status, SearchStatus::Ok);
  ASSERT_EQ(r.runs.size(), 3u);
  const ShapeRun& best = r.bestRun();
  for (const auto& run : r.runs) EXPECT_LE(best.summary.value, run.summary.value);
  EXPECT_LE(best.summary.value, manualValue);
  EXPECT_LE(5.0 * best.summary.value, unmodified);
  testing::recordFigure("optimum_in", best.summary.value / 0.0254);
  testing::recordFigure("manual_in", manualValue / 0.0254);
  testing::recordFigure("unmodified_in", unmodified / 0.0254);
  // The value reported is the value of the design reported.
  EXPECT_DOUBLE_EQ(ptp(best.modification), best.summary.value);
  // Inside the default bounds.
  for (int g = 0; g < 2; ++g) {
    const auto& d = best.design[static_cast<std::size_t>(g)];
    ASSERT_TRUE(d);
    EXPECT_GE(d->startRoll, settings.bounds[g].startRoll.lower);
    EXPECT_LE(d->startRoll, settings.bounds[g].startRoll.upper);
    EXPECT_GT(d->amount, 0.0);
  }
}

TEST(ReliefSearch, SameSeedSameResultOnTheRealObjective) {
  const Test1& t = test1();
  StePtpObjective ptp(t.tables, t.torque);
  ReliefStudySettings settings;
  settings.bounds = defaultBounds(t.tables, t.torque);
  settings.designTorque = t.torque;
  settings.shapes = {ShapeChoice::Kind::Fixed, {ReliefShape::Linear, ReliefShape::Linear}};
  settings.search.maxEvaluations = 300;
  settings.search.seed = 42;
  const ReliefStudyResult a = optimiseRelief(t.geometry, t.tables, ptp, settings, Modification{});
  const ReliefStudyResult b = optimiseRelief(t.geometry, t.tables, ptp, settings, Modification{});
  EXPECT_EQ(a.bestRun().summary.value, b.bestRun().summary.value);
  EXPECT_EQ(a.evaluations, b.evaluations);
}

// Constraints through AUGLAG on the real problem: a minimum loaded contact ratio above what the
// unconstrained optimum has must be met by the constrained optimum.
TEST(ReliefSearch, LoadedContactRatioConstraintIsMet) {
  const Test1& t = test1();
  StePtpObjective ptp(t.tables, t.torque);
  ReliefStudySettings settings;
  settings.bounds = defaultBounds(t.tables, t.torque);
  settings.designTorque = t.torque;
  settings.shapes = {ShapeChoice::Kind::Fixed, {ReliefShape::Linear, ReliefShape::Linear}};
  settings.search.maxEvaluations = 600;
  const ReliefStudyResult free = optimiseRelief(t.geometry, t.tables, ptp, settings, Modification{});
  const double freeRatio = solveStatic(t.tables, free.bestRun().modification, t.torque).meanLoadedPairs;
  settings.constraints.minLoadedContactRatio = freeRatio + 0.05;
  const ReliefStudyResult constrained = optimiseRelief(t.geometry, t.tables, ptp, settings, Modification{});
  ASSERT_TRUE(constrained.bestRun().summary.feasible);
  const double ratio = solveStatic(t.tables, constrained.bestRun().modification, t.torque).meanLoadedPairs;
  EXPECT_GE(ratio, (freeRatio + 0.05) * (1.0 - 1e-6));
  EXPECT_GE(constrained.bestRun().summary.value, free.bestRun().summary.value * (1.0 - 1e-9));
}

TEST(RootRelief, RisesFromItsStartToTheFormPoint) {
  const RootRelief linear{0.30, 0.10, 2e-5, ReliefShape::Linear};
  EXPECT_EQ(linear.at(0.35), 0.0);                  // above the start: none
  EXPECT_EQ(linear.at(0.30), 0.0);
  EXPECT_NEAR(linear.at(0.20), 1e-5, 1e-18);        // half-way: half the amount
  EXPECT_NEAR(linear.at(0.10), 2e-5, 1e-18);        // the amount at the form point
  EXPECT_NEAR(linear.at(0.05), 2e-5, 1e-18);        // and below it (contact extension reaches there)
  const RootRelief parabolic{0.30, 0.10, 2e-5, ReliefShape::Parabolic1};
  EXPECT_NEAR(parabolic.at(0.20), 0.25 * 2e-5, 1e-18);  // tangent at the start: A u²
  const ProfileRelief both{TipRelief{0.40, 0.50, 1e-5, ReliefShape::Linear}, linear};
  EXPECT_NEAR(deviationAt(Deviation{both}, 0.45), 0.5e-5, 1e-18);
  EXPECT_NEAR(deviationAt(Deviation{both}, 0.20), 1e-5, 1e-18);
  EXPECT_EQ(deviationAt(Deviation{both}, 0.35), 0.0);  // between the two: the involute
  EXPECT_EQ(tipReliefOf(Deviation{both})->amount, 1e-5);
}

// The model's root_start_roll_deg and root_amount on a tip-relief type: the same shape from the
// start down to the form point. Zero root amount is the tip relief alone, to the last bit; a root
// relief starting below the loaded zone changes nothing either, one inside it lowers the load
// the root carries.
TEST(RootRelief, ModelInputBecomesAProfileRelief) {
  const Test1& t = test1();
  GearSystem s = t.system;
  const StaticResult tipOnly = solveStatic(t.tables, resolveModification(s, t.tables, t.torque), t.torque);
  s.modification[0].rootAmount = 0.0;
  s.modification[0].rootStartRoll = 15.0 * kDeg;
  EXPECT_TRUE(std::holds_alternative<TipRelief>(resolveModification(s, t.tables, t.torque).gear[0]));
  s.modification[0].rootAmount = 0.0005 * kInch;
  const Modification mod = resolveModification(s, t.tables, t.torque);
  const auto* both = std::get_if<ProfileRelief>(&mod.gear[0]);
  ASSERT_NE(both, nullptr);
  EXPECT_EQ(both->root.formRoll, t.geometry.pinion.formRoll);
  EXPECT_EQ(both->root.shape, both->tip.shape);
  const StaticResult withRoot = solveStatic(t.tables, mod, t.torque);
  EXPECT_NE(withRoot.stePtp, tipOnly.stePtp);
  // Loads still sum to the transmitted load at every position.
  for (int k = 0; k < withRoot.positions; ++k) {
    double sum = 0.0;
    for (int p = 0; p < withRoot.pairs; ++p) sum += withRoot.pairLoad[static_cast<std::size_t>(p * withRoot.positions + k)];
    EXPECT_NEAR(sum, withRoot.transmittedLoad, 1e-9 * withRoot.transmittedLoad) << k;
  }
  s.modification[0].rootStartRoll = 0.5 * t.geometry.pinion.formRoll;  // below the form point
  EXPECT_THROW(resolveModification(s, t.tables, t.torque), ModelError);
}

TEST(RootRelief, DefaultBoundsSpanFormPointToPitchPoint) {
  const Test1& t = test1();
  const ReliefBounds b = defaultBounds(t.tables, t.torque);
  for (int g = 0; g < 2; ++g) {
    const ToothGeometry& tooth = g == 0 ? t.geometry.pinion : t.geometry.gear;
    EXPECT_EQ(b[g].rootStartRoll.lower, tooth.formRoll);
    EXPECT_EQ(b[g].rootStartRoll.upper, pitchPointRoll(t.geometry, g));
    EXPECT_NEAR(b[g].rootStartRoll.upper / kDeg, 20.854, 0.01);  // MODEL.md §1: tan 20°
    EXPECT_EQ(b[g].rootAmount.lower, 0.0);
    EXPECT_EQ(b[g].rootAmount.upper, b[g].amount.upper);
  }
}

TEST(RootRelief, EightVariablesForTipAndRootOnBothGears) {
  const Test1& t = test1();
  const ReliefBounds b = defaultBounds(t.tables, t.torque);
  const ReliefProblem p(t.geometry, DesignVariables::Both, {ReliefShape::Linear, ReliefShape::Linear}, b,
                        Modification{}, ReliefKinds{true, true});
  ASSERT_EQ(p.dimension(), 8);
  EXPECT_EQ(p.variableName(0), "pinion_start_roll");
  EXPECT_EQ(p.variableName(3), "pinion_root_amount");
  EXPECT_EQ(p.variableName(6), "gear_root_start_roll");
  Modification mod = p.workspace();
  const double x[8] = {0.5, 0.5, 0.25, 1.0, 0.5, 0.0, 0.0, 0.5};
  p.apply(x, mod);
  const auto& pinion = std::get<ProfileRelief>(mod.gear[0]);
  EXPECT_NEAR(pinion.root.startRoll, b[0].rootStartRoll.lower + 0.25 * (b[0].rootStartRoll.upper - b[0].rootStartRoll.lower), 1e-15);
  EXPECT_EQ(pinion.root.amount, b[0].rootAmount.upper);
  const auto design = p.design(x);
  ASSERT_TRUE(design[1] && design[1]->root);
  EXPECT_EQ(design[1]->root->startRoll, b[1].rootStartRoll.lower);
  EXPECT_NEAR(design[1]->root->amount, 0.5 * b[1].rootAmount.upper, 1e-18);
  // Its scaled point maps back to itself.
  const std::vector<double> back = p.scaledPoint(design);
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(back[static_cast<std::size_t>(i)], x[i], 1e-12) << i;
  // Tied: one tip and one root relief for both gears, 4 variables; root alone: 2 per gear.
  EXPECT_EQ(ReliefProblem(t.geometry, DesignVariables::Tied, {ReliefShape::Linear, ReliefShape::Linear}, b,
                          Modification{}, ReliefKinds{true, true})
                .dimension(),
            4);
  EXPECT_EQ(ReliefProblem(t.geometry, DesignVariables::Both, {ReliefShape::Linear, ReliefShape::Linear}, b,
                          Modification{}, ReliefKinds{false, true})
                .dimension(),
            4);
}

// The manufacturing scatter of a tolerance study moves a root relief as it moves the tip relief.
TEST(RootRelief, ToleranceSamplesScatterTheRootReliefToo) {
  const Test1& t = test1();
  Modification nominal;
  nominal.gear[0] = ProfileRelief{TipRelief{25 * kDeg, t.geometry.pinion.tipRoll, 2e-5, ReliefShape::Linear},
                                  RootRelief{15 * kDeg, t.geometry.pinion.formRoll, 1e-5, ReliefShape::Linear}};
  ReliefDeviation d;
  d.amount = {1e-6, 0.0};
  d.startRoll = {0.2 * kDeg, 0.0};
  const Modification made = asMade(nominal, d, t.geometry);
  const auto& both = std::get<ProfileRelief>(made.gear[0]);
  EXPECT_NEAR(both.tip.amount, 2.1e-5, 1e-18);
  EXPECT_NEAR(both.root.amount, 1.1e-5, 1e-18);
  EXPECT_NEAR(both.root.startRoll, 15.2 * kDeg, 1e-15);
}

// The check: with the same budget, starting from the tip-only optimum, the search over tip
// and root relief of both gears (8 variables) ends at least as low as tip relief alone (its start
// is that optimum with no root relief, whose value it has exactly).
TEST(RootRelief, EightVariableSearchIsAtLeastAsGoodAsTipOnly) {
  const Test1& t = test1();
  StePtpObjective ptp(t.tables, t.torque);
  ReliefStudySettings settings;
  settings.bounds = defaultBounds(t.tables, t.torque);
  settings.designTorque = t.torque;
  settings.shapes = {ShapeChoice::Kind::Fixed, {ReliefShape::Linear, ReliefShape::Linear}};
  settings.search.maxEvaluations = 600;  // small for CI
  const ReliefStudyResult tipOnly = optimiseRelief(t.geometry, t.tables, ptp, settings, Modification{});
  ASSERT_EQ(tipOnly.status, SearchStatus::Ok);
  const ShapeRun& best = tipOnly.bestRun();

  const ReliefProblem both(t.geometry, DesignVariables::Both, best.shapes, settings.bounds, Modification{},
                           ReliefKinds{true, true});
  Modification mod = both.workspace();
  const StaticConstraints none(t.tables, t.torque, {});
  const std::vector<double> start = both.scaledPoint(best.design);
  both.apply(start.data(), mod);
  EXPECT_DOUBLE_EQ(ptp(mod), best.summary.value);  // no root relief: the tip-only optimum itself
  SearchOptions options = settings.search;
  options.algorithm = AlgorithmChoice{Algorithm::Bobyqa, std::nullopt};  // local, from that start
  const SearchSummary eight = search(reliefSearchProblem(both, mod, ptp, none, start), options);
  ASSERT_EQ(eight.status, SearchStatus::Ok);
  EXPECT_LE(eight.evaluations, settings.search.maxEvaluations);
  const auto text = [](double v) {
    std::ostringstream os;
    os << std::setprecision(6) << v;
    return os.str();
  };
  RecordProperty("tip_only_ste_ptp_m", text(best.summary.value));
  RecordProperty("tip_and_root_ste_ptp_m", text(eight.value));
  EXPECT_LE(eight.value, best.summary.value);
  // The value reported is that of the design reported.
  Modification check = both.workspace();
  both.apply(eight.x.data(), check);
  EXPECT_DOUBLE_EQ(ptp(check), eight.value);
}

}  // namespace
}  // namespace gearopt::optim
