// What every GearOpt fuzz target checks. A reader given bad input reports it: the readers collect
// problems in the tree and buildGearSystem throws gearopt::InputError, each message starting with
// the file it is about. Any other exception, a crash, a hang or a sanitizer report is a bug, and
// so is a model the validator accepts with a value that is not finite in SI.
#pragma once

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "models/gear_system.hpp"
#include "models/errors.hpp"
#include "src/io/model_tree.hpp"
#include "src/io/system_builder.hpp"

namespace gearopt::fuzz {

[[noreturn]] inline void fail(std::string_view what, std::string_view detail) {
  std::fprintf(stderr, "gearopt fuzz: %.*s\n%.*s\n", static_cast<int>(what.size()), what.data(),
               static_cast<int>(detail.size()), detail.data());
  std::abort();
}

inline void requireFinite(double value, std::string_view field) {
  if (!std::isfinite(value)) fail("the validator accepted a value that is not finite in SI", field);
}

inline void requireFinite(const std::vector<DigitisedPoint>& points, std::string_view field) {
  for (const auto& p : points) {
    requireFinite(p.rollAngle, field);
    requireFinite(p.deviation, field);
  }
}

// The base radii the chart fuzz target resolves roll lengths and diameters with: Test Case III's
// (25 and 31 teeth, diametral pitch 8, 20°: N/16 in × cos 20°).
inline constexpr std::array<double, 2> kChartBaseRadius = {0.0372941, 0.0462446};

// Every number of an accepted model is finite in SI (a value in range in the model's units can
// still overflow on conversion).
inline void checkAccepted(const GearSystem& s) {
  for (const auto& [value, field] : std::initializer_list<std::pair<double, const char*>>{
           {s.hobOffset, "hobOffset"},
           {s.module, "module"},
           {s.pressureAngle, "pressureAngle"},
           {s.faceWidth, "faceWidth"},
           {s.backlash, "backlash"},
           {s.centerDistanceExtension, "centerDistanceExtension"},
           {s.centerDistance, "centerDistance"},
           {s.cutterProfileShift, "cutterProfileShift"},
           {s.torque, "torque"},
           {s.rpmStart, "rpmStart"},
           {s.rpmEnd, "rpmEnd"},
           {s.rpmStep, "rpmStep"},
           {s.meshDampingRatio, "meshDampingRatio"},
           {s.shaftDampingRatio, "shaftDampingRatio"},
           {s.lubricantViscosity, "lubricantViscosity"},
           {s.motorInertia, "motorInertia"},
           {s.loadInertia, "loadInertia"},
           {s.inputShaftStiffness, "inputShaftStiffness"},
           {s.outputShaftStiffness, "outputShaftStiffness"},
           {s.stepsPerMode, "stepsPerMode"}}) {
    requireFinite(value, field);
  }
  for (const GearSpec* g : {&s.pinion, &s.gear}) {
    for (const double value : {g->outsideDiameter, g->cutterAddendum, g->cutterEdgeRadius, g->clearance,
                               g->youngsModulus, g->poisson, g->inertia, g->boreRadius, g->profileShift}) {
      requireFinite(value, "pinion/gear spec");
    }
  }
  for (const auto& m : s.modification) {
    requireFinite(m.start.value, "modification.start");
    requireFinite(m.amount, "modification.amount");
    requireFinite(m.points, "modification.points");
    for (const FittedRelief* r : {&m.fitted.tip, &m.fitted.root}) {
      for (const double value : {r->startRoll, r->endRoll, r->amount, r->exponent}) {
        requireFinite(value, "modification.fitted");
      }
    }
    requireFinite(m.fitted.blendWidth, "modification.fitted.blendWidth");
    requireFinite(m.fitted.knots, "modification.fitted.knots");
    const auto& c = m.fitted.covariance;
    if (c.matrix.size() != c.parameters.size() * c.parameters.size()) fail("a covariance of the wrong size", "");
    for (const double value : c.matrix) requireFinite(value, "modification.fitted.covariance");
  }
}

// Each message of an input error names one of `files` first ("FILE:LINE: ..." or "FILE: ..."),
// except the note InputError appends after its first kMaxMessages ("(and N more problems; ...").
inline void checkMessages(const InputError& error, std::initializer_list<std::string_view> files) {
  if (error.messages().empty()) fail("an InputError without messages", "");
  const auto& messages = error.messages();
  if (messages.size() > InputError::kMaxMessages + 1) fail("more input error messages than the cap", "");
  const bool truncated = messages.size() == InputError::kMaxMessages + 1;
  for (std::size_t i = 0; i < messages.size(); ++i) {
    const std::string& message = messages[i];
    if (truncated && i + 1 == messages.size()) {
      if (message.rfind("(and ", 0) != 0) fail("a truncated input error without its note", message);
      continue;
    }
    bool named = false;
    for (const auto file : files) {
      named = named || (message.size() > file.size() && message.compare(0, file.size(), file) == 0 &&
                        message[file.size()] == ':');
    }
    if (!named) fail("an input error message that does not start with its file", message);
  }
}

// Validates a tree the way loadModel does: either a model (checked) or an InputError (checked).
inline void validate(const io::ModelTree& tree, std::initializer_list<std::string_view> files) {
  try {
    checkAccepted(io::buildGearSystem(tree));
  } catch (const InputError& error) {
    checkMessages(error, files);
  }
}

}  // namespace gearopt::fuzz
