// The static objectives of a sliced face (optim/helical_objective.hpp): each is the full helical
// static solution's figure, over a torque list as the spur band objective aggregates it, and the
// face spec can be changed between calls.
#include "optim/helical_objective.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "tests/models/cases.hpp"
#include "tests/models/slice_cases.hpp"

namespace gearopt::optim {
namespace {

TEST(HelicalObjective, StePtpAndFaceLoadFactorAreTheFullSolutions) {
  GearSystem s = gearopt::testing::loadCase("HELICAL-1.yaml");
  s.face.misalignment = 10e-6;
  const HelicalFace face = buildHelicalFace(s, 24);
  const Modification tip = gearopt::testing::tipReliefFromTransition(face.mesh.slices.front()->geometry, 8e-6);
  const HelicalStaticResult full = solveHelicalStatic(face, helicalFaceDesign(s, face, tip), s.torque);
  HelicalStaticObjective ptp(s, face, FaceObjectiveKind::StePtp, {s.torque});
  HelicalStaticObjective khb(s, face, FaceObjectiveKind::FaceLoadFactor, {s.torque});
  EXPECT_EQ(ptp(tip), full.sliced.stePtp);  // the same solve
  // The sampled positions' loads, summed per slice in another order than the full solution's.
  EXPECT_NEAR(khb(tip), full.faceLoadFactor, 1e-12 * full.faceLoadFactor);
  FaceScratch scratch;
  const FaceLoadFactor f = helicalFaceLoadFactor(face, helicalFaceDesign(s, face, tip), s.torque, scratch);
  EXPECT_EQ(f.position, full.faceLoadFactorPosition);
  for (std::size_t j = 0; j < face.layout.size(); ++j) {
    EXPECT_NEAR(scratch.lineLoad[j], full.cycleLineLoad[j], 1e-12 * full.meanLineLoad) << "slice " << j;
  }
}

TEST(HelicalObjective, SetFaceIsTheModelWithThatFace) {
  GearSystem s = gearopt::testing::loadCase("HELICAL-1.yaml");
  s.face.misalignment = 15e-6;
  const HelicalFace face = buildHelicalFace(s, 24);
  const Modification none;
  HelicalStaticObjective khb(s, face, FaceObjectiveKind::FaceLoadFactor, {s.torque});
  const double misaligned = khb(none);
  GearSystem crowned = s;
  crowned.face.lead[0].crowning = 8e-6;
  khb.setFace(crowned.face);
  const double withCrowning = khb(none);
  // The crowned model solved from scratch (same tables: the helix is unchanged).
  const HelicalStaticResult full = solveHelicalStatic(face, helicalFaceDesign(crowned, face, none), s.torque);
  EXPECT_NEAR(withCrowning, full.faceLoadFactor, 1e-12 * full.faceLoadFactor);
  EXPECT_LT(withCrowning, misaligned);
  khb.setFace(s.face);
  EXPECT_EQ(khb(none), misaligned);  // back to the model's face: nothing left over
}

TEST(HelicalObjective, TorqueListIsAggregatedLikeTheSpurBand) {
  GearSystem s = gearopt::testing::loadCase("HELICAL-1.yaml");
  s.face.misalignment = 10e-6;
  const HelicalFace face = buildHelicalFace(s, 12);
  const Modification none;
  const std::vector<double> torques = {100.0, 200.0, 300.0};
  std::vector<double> each;
  for (const double t : torques) each.push_back(HelicalStaticObjective(s, face, FaceObjectiveKind::FaceLoadFactor, {t})(none));
  // A misalignment weighs most at the lightest load: K_Hβ falls with torque.
  EXPECT_GT(each[0], each[1]);
  EXPECT_GT(each[1], each[2]);
  EXPECT_EQ(HelicalStaticObjective(s, face, FaceObjectiveKind::FaceLoadFactor, torques)(none),
            *std::max_element(each.begin(), each.end()));
  const double mean =
      HelicalStaticObjective(s, face, FaceObjectiveKind::FaceLoadFactor, torques, BandAggregate::Mean, {1, 2, 1})(none);
  EXPECT_NEAR(mean, 0.25 * each[0] + 0.5 * each[1] + 0.25 * each[2], 1e-15 * mean);
  EXPECT_THROW(HelicalStaticObjective(s, face, FaceObjectiveKind::StePtp, {}), std::invalid_argument);
}

}  // namespace
}  // namespace gearopt::optim
