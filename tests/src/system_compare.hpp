// Field-by-field comparison of two GearSystems (it has no operator==), exact or to a relative
// tolerance, naming the field that differs.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <tuple>

#include "models/gear_system.hpp"

namespace gearopt::testing {

class SystemComparer {
 public:
  explicit SystemComparer(double relativeTolerance) : tolerance_(relativeTolerance) {}

  void compare(const GearSystem& a, const GearSystem& b) {
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.units, b.units);
    EXPECT_EQ(a.hobOffsetUsed, b.hobOffsetUsed);
    real("hobOffset", a.hobOffset, b.hobOffset);
    real("module", a.module, b.module);
    real("pressureAngle", a.pressureAngle, b.pressureAngle);
    EXPECT_EQ(a.cutterTeeth, b.cutterTeeth);
    EXPECT_EQ(a.cutterType, b.cutterType);
    real("cutterProfileShift", a.cutterProfileShift, b.cutterProfileShift);
    gear("pinion", a.pinion, b.pinion);
    gear("gear", a.gear, b.gear);
    real("faceWidth", a.faceWidth, b.faceWidth);
    real("backlash", a.backlash, b.backlash);
    EXPECT_EQ(a.extendedCenterDistance, b.extendedCenterDistance);
    real("centerDistanceExtension", a.centerDistanceExtension, b.centerDistanceExtension);
    real("centerDistance", a.centerDistance, b.centerDistance);
    real("torque", a.torque, b.torque);
    real("rpmStart", a.rpmStart, b.rpmStart);
    real("rpmEnd", a.rpmEnd, b.rpmEnd);
    real("rpmStep", a.rpmStep, b.rpmStep);
    EXPECT_EQ(a.lubrication, b.lubrication);
    EXPECT_EQ(a.damping, b.damping);
    real("meshDampingRatio", a.meshDampingRatio, b.meshDampingRatio);
    real("shaftDampingRatio", a.shaftDampingRatio, b.shaftDampingRatio);
    real("lubricantViscosity", a.lubricantViscosity, b.lubricantViscosity);
    EXPECT_EQ(a.driveModel, b.driveModel);
    real("motorInertia", a.motorInertia, b.motorInertia);
    real("loadInertia", a.loadInertia, b.loadInertia);
    real("inputShaftStiffness", a.inputShaftStiffness, b.inputShaftStiffness);
    real("outputShaftStiffness", a.outputShaftStiffness, b.outputShaftStiffness);
    EXPECT_EQ(a.dynamic, b.dynamic);
    EXPECT_EQ(a.contactExtension, b.contactExtension);
    EXPECT_EQ(a.meshPositions, b.meshPositions);
    EXPECT_EQ(a.elasticity, b.elasticity);
    EXPECT_EQ(a.allowImplausible, b.allowImplausible);
    EXPECT_EQ(a.foundation, b.foundation);
    real("stepsPerMode", a.stepsPerMode, b.stepsPerMode);
    EXPECT_EQ(a.maxPeriods, b.maxPeriods);
    EXPECT_EQ(a.undampedPeriods, b.undampedPeriods);
    for (std::size_t g = 0; g < 2; ++g) modification(g == 0 ? "pinion" : "gear", a.modification[g], b.modification[g]);
    face(a.face, b.face);
    EXPECT_EQ(a.plots, b.plots);
    EXPECT_EQ(a.plotDevice, b.plotDevice);
  }

 private:
  void real(const std::string& field, double a, double b) {
    if (tolerance_ == 0.0) {
      EXPECT_EQ(a, b) << field;
    } else {
      EXPECT_NEAR(a, b, tolerance_ * std::max(std::fabs(a), std::fabs(b))) << field;
    }
  }

  void gear(const std::string& name, const GearSpec& a, const GearSpec& b) {
    EXPECT_EQ(a.teeth, b.teeth) << name;
    real(name + ".outsideDiameter", a.outsideDiameter, b.outsideDiameter);
    real(name + ".cutterAddendum", a.cutterAddendum, b.cutterAddendum);
    real(name + ".cutterEdgeRadius", a.cutterEdgeRadius, b.cutterEdgeRadius);
    real(name + ".clearance", a.clearance, b.clearance);
    real(name + ".youngsModulus", a.youngsModulus, b.youngsModulus);
    real(name + ".poisson", a.poisson, b.poisson);
    real(name + ".inertia", a.inertia, b.inertia);
    real(name + ".boreRadius", a.boreRadius, b.boreRadius);
    real(name + ".profileShift", a.profileShift, b.profileShift);
  }

  void modification(const std::string& name, const ModificationSpec& a, const ModificationSpec& b) {
    EXPECT_EQ(a.type, b.type) << name;
    EXPECT_EQ(a.start.kind, b.start.kind) << name;
    real(name + ".start", a.start.value, b.start.value);
    real(name + ".amount", a.amount, b.amount);
    real(name + ".rootStartRoll", a.rootStartRoll, b.rootStartRoll);
    real(name + ".rootAmount", a.rootAmount, b.rootAmount);
    ASSERT_EQ(a.points.size(), b.points.size()) << name;
    for (std::size_t i = 0; i < a.points.size(); ++i) {
      real(name + ".points.roll", a.points[i].rollAngle, b.points[i].rollAngle);
      real(name + ".points.deviation", a.points[i].deviation, b.points[i].deviation);
    }
  }

  void face(const FaceSpec& a, const FaceSpec& b) {
    real("face.helix.angle", a.helix.angle, b.helix.angle);
    EXPECT_EQ(a.helix.hand, b.helix.hand);
    real("face.misalignment", a.misalignment, b.misalignment);
    for (std::size_t g = 0; g < 2; ++g) {
      const std::string name = std::string("face.") + (g == 0 ? "pinion" : "gear");
      const LeadModificationSpec &la = a.lead[g], &lb = b.lead[g];
      real(name + ".crowning", la.crowning, lb.crowning);
      real(name + ".helixSlope", la.helixSlope, lb.helixSlope);
      for (const auto& [end, ea, eb] : {std::tuple{"endI", la.endI, lb.endI}, std::tuple{"endII", la.endII, lb.endII}}) {
        real(name + "." + end + ".amount", ea.amount, eb.amount);
        real(name + "." + end + ".length", ea.length, eb.length);
        EXPECT_EQ(ea.shape, eb.shape) << name << "." << end;
      }
      const Topography &ta = a.topography[g], &tb = b.topography[g];
      ASSERT_EQ(ta.rollAngle.size(), tb.rollAngle.size()) << name;
      ASSERT_EQ(ta.facePosition.size(), tb.facePosition.size()) << name;
      ASSERT_EQ(ta.deviation.size(), tb.deviation.size()) << name;
      for (std::size_t i = 0; i < ta.rollAngle.size(); ++i) real(name + ".topography.roll", ta.rollAngle[i], tb.rollAngle[i]);
      for (std::size_t i = 0; i < ta.facePosition.size(); ++i) {
        real(name + ".topography.face", ta.facePosition[i], tb.facePosition[i]);
      }
      for (std::size_t i = 0; i < ta.deviation.size(); ++i) {
        real(name + ".topography.deviation", ta.deviation[i], tb.deviation[i]);
      }
    }
  }

  double tolerance_;
};

inline void expectSameSystem(const GearSystem& a, const GearSystem& b) { SystemComparer(0.0).compare(a, b); }
inline void expectNearSystem(const GearSystem& a, const GearSystem& b, double tolerance) {
  SystemComparer(tolerance).compare(a, b);
}

}  // namespace gearopt::testing
