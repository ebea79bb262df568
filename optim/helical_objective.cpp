#include "optim/helical_objective.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "models/lead_modification.hpp"

namespace gearopt::optim {

HelicalStaticObjective::HelicalStaticObjective(const GearSystem& system, const HelicalFace& face,
                                               FaceObjectiveKind kind, std::vector<double> torques,
                                               BandAggregate aggregate, std::vector<double> weights)
    : face_(face),
      system_(system),
      kind_(kind),
      torques_(std::move(torques)),
      aggregate_(aggregate),
      weights_(std::move(weights)),
      design_(helicalFaceDesign(system, face, Modification{})) {
  if (torques_.empty()) throw std::invalid_argument("HelicalStaticObjective: no torque");
  weights_ = normalisedWeights(std::move(weights_), torques_.size(), "HelicalStaticObjective");
}

void HelicalStaticObjective::setFace(const FaceSpec& face) {
  system_.face.lead = face.lead;
  system_.face.misalignment = face.misalignment;
  for (std::size_t j = 0; j < face_.layout.size(); ++j) {
    const FaceSeparation sep = faceSeparation(system_.face, system_.faceWidth, face_.layout[j].y);
    design_.designs[j].lead = {sep.pinion + sep.mesh, sep.gear};  // as helicalFaceDesign sets it
  }
}

double HelicalStaticObjective::evaluate(double torque) {
  bool converged = true;
  const double value = kind_ == FaceObjectiveKind::StePtp
                           ? helicalTransmissionErrorPtp(face_, design_, torque, scratch_.solve, &converged)
                           : helicalFaceLoadFactor(face_, design_, torque, scratch_, &converged).factor;
  if (!converged) {
    throw NumericalFailure("the static solution of the face did not converge at " + std::to_string(torque) + " N·m");
  }
  return value;  // NaN passes through: the search reports it with the design point
}

double HelicalStaticObjective::operator()(const Modification& mod) {
  // Every slice's profile is the design's, except a measured topography's gear.
  for (Modification& profile : design_.profiles) {
    for (std::size_t g = 0; g < 2; ++g) {
      if (!system_.face.topography[g].empty()) continue;
      profile.gear[g] = mod.gear[g];
      profile.slope[g] = mod.slope[g];
    }
  }
  double result = aggregate_ == BandAggregate::Worst ? -std::numeric_limits<double>::infinity() : 0.0;
  for (std::size_t i = 0; i < torques_.size(); ++i) {
    const double value = evaluate(torques_[i]);
    if (std::isnan(value)) return value;
    result = aggregate_ == BandAggregate::Worst ? std::max(result, value) : result + weights_[i] * value;
  }
  return result;
}

}  // namespace gearopt::optim
