// The static objectives of a face solved as slices (issue 23; models/helical_static.hpp): a
// helical pair, or a spur pair with lead modifications, misalignment or a measured topography.
// ste-ptp and face-load-factor (K_Hβ), each the worst or the weighted mean over a list of torques
// (the duty cycle's), as SteBandObjective does for one spur mesh. The design variable is the
// profile modification, the same on every slice (a gear with a measured topography keeps its
// grid); the lead modifications and misalignment are the model's, or set by setFace (a crowning
// or an end relief as a design variable, a misalignment sample of a robust study).
#pragma once

#include <string_view>
#include <vector>

#include "models/helical_static.hpp"
#include "optim/objective.hpp"

namespace gearopt::optim {

enum class FaceObjectiveKind { StePtp, FaceLoadFactor };

// docs/contract.md's name of the K_Hβ objective.
inline constexpr std::string_view kFaceLoadFactorObjective = "face-load-factor";

class HelicalStaticObjective final : public Objective {
 public:
  // `face` (built from `system`) must outlive the objective. Throws std::invalid_argument for no
  // torques or weights that are not one per torque summing to a positive number (empty = equal).
  HelicalStaticObjective(const GearSystem& system, const HelicalFace& face, FaceObjectiveKind kind,
                         std::vector<double> torques, BandAggregate aggregate = BandAggregate::Worst,
                         std::vector<double> weights = {});
  double operator()(const Modification& mod) override;
  // The lead modifications and misalignment of the following calls (the helix and the
  // topographies stay the model's): each slice's lead separation recomputed, nothing allocated.
  void setFace(const FaceSpec& face);

 private:
  double evaluate(double torque);

  const HelicalFace& face_;
  GearSystem system_;
  FaceObjectiveKind kind_;
  std::vector<double> torques_;
  BandAggregate aggregate_;
  std::vector<double> weights_;
  HelicalFaceDesign design_;
  FaceScratch scratch_;
};

}  // namespace gearopt::optim
