// The static objectives of sliced models (optim/sliced_objective.hpp): each value is the full
// static solution's figure of the same model (the helical face's or the bevel pair's), a design's
// lead modification is the model with that lead, the duty cycle aggregates as the spur band does,
// a misalignment tolerance's worst case is the model solved at the sampled misalignments, and the
// lead design variables map to the model's lead keys. HELICAL-1 at 24 slices keeps each test fast.
#include "optim/sliced_objective.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <iomanip>
#include <sstream>

#include "models/lead_modification.hpp"
#include "optim/relief_search.hpp"
#include "tests/figures.hpp"
#include "tests/models/cases.hpp"
#include "tests/models/helical_cases.hpp"
#include "tests/models/slice_cases.hpp"

namespace gearopt::optim {
namespace {

GearSystem helical(double misalignment, int slices = 24) {
  GearSystem s = gearopt::testing::loadCase("HELICAL-1.yaml");
  s.face.misalignment = misalignment;
  s.face.slices = slices;
  return s;
}

ObjectiveSettings settingsFor(ObjectiveKind kind, double torque) {
  ObjectiveSettings o;
  o.kind = kind;
  o.torque = torque;
  return o;
}

// The full helical solution of `s` with profile `profile` and `s`'s own lead and misalignment.
HelicalStaticResult full(const GearSystem& s, const Modification& profile) {
  const HelicalFace face = buildHelicalFace(s, faceSliceCount(s));
  return solveHelicalStatic(face, helicalFaceDesign(s, face, profile), s.torque);
}

TEST(SlicedObjective, HelicalValuesAreTheFullSolution) {
  const GearSystem s = helical(10e-6);
  const auto model = buildSlicedModel(s);
  Modification tip = gearopt::testing::tipReliefFromTransition(model->referenceTables().geometry, 8e-6);
  tip.lead = s.face.lead;
  SlicedObjective ptp(settingsFor(ObjectiveKind::StePtp, s.torque), model);
  SlicedObjective khb(settingsFor(ObjectiveKind::FaceLoadFactor, s.torque), model);
  const HelicalStaticResult r = full(s, tip);
  EXPECT_EQ(ptp(tip), r.sliced.stePtp);  // the same solve
  // The sampled positions' loads, summed per slice in another order than the full solution's.
  EXPECT_NEAR(khb(tip), r.faceLoadFactor, 1e-12 * r.faceLoadFactor);
  // The batch evaluation (threads, items) gives the serial value.
  EXPECT_EQ(khb.evaluateBatch({tip}).front().value, khb(tip));
}

TEST(SlicedObjective, DesignLeadIsTheModelWithThatLead) {
  const GearSystem s = helical(15e-6);
  const auto model = buildSlicedModel(s);
  SlicedObjective khb(settingsFor(ObjectiveKind::FaceLoadFactor, s.torque), model);
  Modification none;
  const double misaligned = khb(none);
  Modification crowned = none;
  crowned.lead[0].crowning = 8e-6;
  GearSystem crownedModel = s;
  crownedModel.face.lead[0].crowning = 8e-6;
  const HelicalStaticResult r = full(crownedModel, none);  // solved from scratch (same helix)
  EXPECT_NEAR(khb(crowned), r.faceLoadFactor, 1e-12 * r.faceLoadFactor);
  EXPECT_LT(khb(crowned), misaligned);  // crowning takes up the misalignment's load gathering
  EXPECT_EQ(khb(none), misaligned);     // nothing left over from the last call
  // An end relief at both ends: the model with those keys.
  Modification ended = none;
  ended.lead[0].endI = ended.lead[0].endII = EndRelief{6e-6, 5e-3, EndReliefShape::Linear};
  GearSystem endedModel = s;
  endedModel.face.lead[0].endI = endedModel.face.lead[0].endII = ended.lead[0].endI;
  const HelicalStaticResult e = full(endedModel, none);
  EXPECT_NEAR(khb(ended), e.faceLoadFactor, 1e-12 * e.faceLoadFactor);
}

TEST(SlicedObjective, DutyCycleIsAggregatedLikeTheSpurBand) {
  const GearSystem s = helical(10e-6, 12);
  const auto model = buildSlicedModel(s);
  const Modification none;
  const std::vector<double> torques = {100.0, 200.0, 300.0};
  std::vector<double> each;
  for (const double t : torques) each.push_back(SlicedObjective(settingsFor(ObjectiveKind::FaceLoadFactor, t), model)(none));
  // A misalignment weighs most at the lightest load: K_Hβ falls with torque.
  EXPECT_GT(each[0], each[1]);
  EXPECT_GT(each[1], each[2]);
  ObjectiveSettings cycle = settingsFor(ObjectiveKind::FaceLoadFactor, 200.0);
  cycle.dutyCycle = {{100.0, 1.0, {}}, {200.0, 2.0, {}}, {300.0, 1.0, {}}};
  cycle.caseAggregate = BandAggregate::Worst;
  EXPECT_EQ(SlicedObjective(cycle, model)(none), *std::max_element(each.begin(), each.end()));
  cycle.caseAggregate = BandAggregate::Mean;
  const double mean = SlicedObjective(cycle, model)(none);
  EXPECT_NEAR(mean, 0.25 * each[0] + 0.5 * each[1] + 0.25 * each[2], 1e-15 * mean);  // weights 1:2:1
  EXPECT_THROW(SlicedObjective(settingsFor(ObjectiveKind::DteRms, 200.0), model), std::invalid_argument);
}

TEST(SlicedObjective, BevelStePtpIsTheBevelSolution) {
  const GearSystem s = gearopt::testing::loadCase("BEVEL-32-32.yaml");
  const auto model = buildSlicedModel(s);
  const Modification tip = gearopt::testing::tipReliefFromTransition(model->referenceTables().geometry, 10e-6);
  SlicedObjective ptp(settingsFor(ObjectiveKind::StePtp, s.torque), model);
  const std::vector<Modification> each(model->bevel->mesh.slices.size(), tip);
  const BevelStaticResult r = solveBevelStatic(*model->bevel, each, s.torque);
  EXPECT_EQ(ptp(tip), r.sliced.stePtp);
  // K_Hβ is a face's; a bevel pair's slices are not one.
  EXPECT_THROW(SlicedObjective(settingsFor(ObjectiveKind::FaceLoadFactor, s.torque), model), std::invalid_argument);
}

TEST(SlicedObjective, HelicalDefaultBoundsAreThreeTimesTheSlicesPitchDeflection) {
  // The default tip-relief amount bound is 3 × the single-pair deflection at the pitch point, the
  // crowning's that plus |f_ma|; on a helical face the reference slice's at its share of the
  // torque, with the slices' compliance (the normal section's): checked against the virtual spur
  // pair of the normal section read at the pitch point's heights, over cos β_b.
  const GearSystem s = helical(15e-6);
  const auto model = buildSlicedModel(s);
  const MeshTables& t = model->referenceTables();
  const double torque = model->referenceTorque(s.torque);
  ReliefBounds b = defaultBounds(t, torque);
  defaultLeadBounds(b, t, torque, s.faceWidth, s.face.misalignment);
  const int N = static_cast<int>(model->mesh().slices.size());
  const MeshTables vt = gearopt::testing::normalSectionTables(s, s.faceWidth / N);
  const double cb = std::cos(model->helical->helix.baseHelixAngle);
  const double single = gearopt::testing::normalSectionPairDeflection(vt, t.geometry, gearopt::testing::pitchPointS(t.geometry),
                                                                      torque / t.geometry.pinion.baseRadius, cb);
  gearopt::testing::recordFigure("amount_upper_um", b[0].amount.upper * 1e6);
  gearopt::testing::recordFigure("crowning_upper_um", b[0].crowning.upper * 1e6);
  // The normal section's samples read by linear interpolation, 1/256 of a base pitch apart: ~1e-5.
  for (const GearBounds& g : b) EXPECT_NEAR(g.amount.upper, 3.0 * single, 1e-4 * 3.0 * single);
  EXPECT_NEAR(b[0].crowning.upper, 3.0 * single + 15e-6, 1e-4 * 3.0 * single);
  EXPECT_NEAR(b[0].endAmount.upper, 3.0 * single + 15e-6, 1e-4 * 3.0 * single);
}

TEST(SlicedObjective, BevelDefaultBoundsAreTheHeelSlicesOwn) {
  // A bevel pair's slices are transverse Tredgold spurs: their tables keep the geometry's own
  // compliance, and the default bounds are those of the heel slice's spur tables, bit for bit.
  const GearSystem s = gearopt::testing::loadCase("BEVEL-32-32.yaml");
  const auto model = buildSlicedModel(s);
  const MeshTables& t = model->referenceTables();
  EXPECT_FALSE(t.flankCompliance);
  const GearSystem& heel = model->bevel->sliceSystems.front();
  const MeshTables spur = buildMeshTables(heel, buildGeometry(heel));
  const double torque = model->referenceTorque(s.torque);
  const ReliefBounds a = defaultBounds(t, torque), b = defaultBounds(spur, torque);
  for (std::size_t g = 0; g < 2; ++g) {
    EXPECT_EQ(a[g].amount.upper, b[g].amount.upper);
    EXPECT_EQ(a[g].startRoll.lower, b[g].startRoll.lower);
  }
  EXPECT_EQ(singlePairDeflection(t, torque), singlePairDeflection(spur, torque));
}

TEST(SlicedObjective, MisalignmentToleranceWorstIsTheModelAtTheSampledMisalignments) {
  const GearSystem s = helical(10e-6, 12);
  const auto model = buildSlicedModel(s);
  ObjectiveSettings settings = settingsFor(ObjectiveKind::FaceLoadFactor, s.torque);
  settings.tolerances.misalignment = 5e-6;
  settings.tolerances.samples = 8;
  settings.tolerances.statistic = Statistic::Worst;
  SlicedObjective khb(settings, model);
  Modification crowned;
  crowned.lead[0].crowning = 6e-6;
  const RobustEvaluation e = khb.evaluateBatch({crowned}).front();
  ASSERT_TRUE(e.ok()) << e.failure;
  ASSERT_EQ(e.sampleValues.size(), 8u);
  double worst = 0.0;
  for (std::size_t k = 0; k < khb.samples().size(); ++k) {
    const double dev = khb.samples()[k].misalignment;
    EXPECT_LE(std::abs(dev), 5e-6);
    // The model assembled at that misalignment, solved from scratch.
    GearSystem made = s;
    made.face.misalignment = s.face.misalignment + dev;
    made.face.lead[0].crowning = 6e-6;
    const double direct = full(made, Modification{}).faceLoadFactor;
    EXPECT_NEAR(e.sampleValues[k], direct, 1e-12 * direct) << "sample " << k;
    worst = std::max(worst, direct);
  }
  EXPECT_NEAR(e.value, worst, 1e-12 * worst);
  EXPECT_NEAR(khb(crowned), worst, 1e-12 * worst);
  // The deviations spread over the band (Sobol points, not one value).
  const auto [lo, hi] = std::minmax_element(khb.samples().begin(), khb.samples().end(),
                                            [](const auto& a, const auto& b) { return a.misalignment < b.misalignment; });
  EXPECT_LT(lo->misalignment, -2e-6);
  EXPECT_GT(hi->misalignment, 2e-6);
}

TEST(SlicedObjective, MisalignmentToleranceKeepsTheReliefSamples) {
  // Sobol coordinates do not depend on the number of dimensions drawn: adding the misalignment
  // leaves every relief deviation of every sample bit for bit as it was.
  ToleranceSettings relief;
  relief.gear[0] = {2e-6, 0.01, 1e-6};
  relief.gear[1] = {1e-6, 0.02, 0.0};
  relief.samples = 32;
  ToleranceSettings both = relief;
  both.misalignment = 4e-6;
  const auto a = toleranceSamples(relief);
  const auto b = toleranceSamples(both);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t s = 0; s < a.size(); ++s) {
    EXPECT_EQ(a[s].amount, b[s].amount);
    EXPECT_EQ(a[s].startRoll, b[s].startRoll);
    EXPECT_EQ(a[s].slope, b[s].slope);
    EXPECT_EQ(a[s].misalignment, 0.0);
  }
}

TEST(SlicedObjective, LeadVariablesAreThePinionsLeadKeys) {
  const GearSystem s = helical(15e-6, 12);
  const auto model = buildSlicedModel(s);
  const MeshTables& tables = model->referenceTables();
  ReliefBounds bounds = defaultBounds(tables, model->referenceTorque(s.torque));
  defaultLeadBounds(bounds, tables, model->referenceTorque(s.torque), s.faceWidth, s.face.misalignment);
  EXPECT_EQ(bounds[0].endLength.upper, 0.5 * s.faceWidth);  // the two ends' reliefs may not overlap
  EXPECT_GT(bounds[0].crowning.upper, s.face.misalignment);
  const ReliefProblem problem(tables.geometry, DesignVariables::Tied, {ReliefShape::Linear, ReliefShape::Linear}, bounds,
                              Modification{}, ReliefKinds{true, false, true, true});
  ASSERT_EQ(problem.dimension(), 5);  // tied start and amount, crowning, end amount and length
  EXPECT_EQ(problem.variableName(2), "pinion_crowning");
  EXPECT_EQ(problem.variableName(4), "pinion_end_length");
  const std::vector<double> x = {0.5, 0.2, 0.25, 0.1, 0.5};
  Modification mod = problem.workspace();
  problem.apply(x.data(), mod);
  EXPECT_DOUBLE_EQ(mod.lead[0].crowning, problem.physical(2, 0.25));
  EXPECT_DOUBLE_EQ(mod.lead[0].endI.amount, problem.physical(3, 0.1));
  EXPECT_EQ(mod.lead[0].endII.amount, mod.lead[0].endI.amount);
  EXPECT_DOUBLE_EQ(mod.lead[0].endII.length, problem.physical(4, 0.5));
  EXPECT_TRUE(mod.lead[1].empty());  // the gear's lead is not designed
  const auto design = problem.design(x.data());
  ASSERT_TRUE(design[0] && design[0]->lead && design[0]->lead->crowning && design[0]->lead->end);
  EXPECT_EQ(*design[0]->lead->crowning, mod.lead[0].crowning);
  const std::vector<double> back = problem.scaledPoint(design);
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(back[i], x[i], 1e-12) << i;
  EXPECT_THROW(ReliefProblem(tables.geometry, DesignVariables::GearOnly, {ReliefShape::Linear, ReliefShape::Linear},
                             bounds, Modification{}, ReliefKinds{true, false, true, false}),
               std::invalid_argument);
}

TEST(SlicedObjective, BevelEightVariableSearchIsAtLeastAsGoodAsTipOnly) {
  // Issue 22 item 5 on the bevel pair: tip and root relief on both gears (8 variables) from the
  // tip-only optimum, with the same budget, ends no worse than tip only.
  const GearSystem s = gearopt::testing::loadCase("BEVEL-32-32.yaml");
  const auto model = buildSlicedModel(s);
  const MeshTables& tables = model->referenceTables();
  SlicedObjective ptp(settingsFor(ObjectiveKind::StePtp, s.torque), model);
  ReliefStudySettings settings;
  settings.bounds = defaultBounds(tables, model->referenceTorque(s.torque));
  settings.designTorque = s.torque;
  settings.shapes = {ShapeChoice::Kind::Fixed, {ReliefShape::Linear, ReliefShape::Linear}};
  settings.search.maxEvaluations = 600;  // small for CI
  const ReliefStudyResult tipOnly = optimiseRelief(tables.geometry, tables, ptp, settings, Modification{});
  ASSERT_EQ(tipOnly.status, SearchStatus::Ok);
  const ShapeRun& best = tipOnly.bestRun();
  EXPECT_LT(best.summary.value, ptp(Modification{}));  // relief helps the unmodified bevel pair

  const ReliefProblem eight(tables.geometry, DesignVariables::Both, best.shapes, settings.bounds, Modification{},
                            ReliefKinds{true, true});
  ASSERT_EQ(eight.dimension(), 8);
  Modification mod = eight.workspace();
  const StaticConstraints none(tables, s.torque, {});
  const std::vector<double> start = eight.scaledPoint(best.design);
  eight.apply(start.data(), mod);
  EXPECT_DOUBLE_EQ(ptp(mod), best.summary.value);  // no root relief: the tip-only optimum itself
  SearchOptions options = settings.search;
  options.algorithm = AlgorithmChoice{Algorithm::Bobyqa, std::nullopt};  // local, from that start
  const SearchSummary result = search(reliefSearchProblem(eight, mod, ptp, none, start), options);
  ASSERT_EQ(result.status, SearchStatus::Ok);
  EXPECT_LE(result.evaluations, settings.search.maxEvaluations);
  gearopt::testing::recordFigure("bevel_tip_only_ste_ptp_m", best.summary.value);
  gearopt::testing::recordFigure("bevel_tip_and_root_ste_ptp_m", result.value);
  EXPECT_LE(result.value, best.summary.value);
  Modification check = eight.workspace();
  eight.apply(result.x.data(), check);
  EXPECT_DOUBLE_EQ(ptp(check), result.value);  // the value reported is the design reported's
}

}  // namespace
}  // namespace gearopt::optim
