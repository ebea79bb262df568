// Hertzian contact stress of the flanks (ISO 6336-2's basis), static and dynamic, at every mesh
// position and pair. Two cylinders of the involutes' radii of curvature at the contact point,
// ρ₁ = R_b1 ε₁ and ρ₂ = R_b2 ε₂ (the same radii the Weber term of the compliance uses), pressed
// together by the pair load W over the face width b:
//   σ_H = √(W E* (1/ρ₁ + 1/ρ₂) / (π b))
// (Johnson, Contact Mechanics, 1985, eq. 4.45: p₀ = √(P′E*/(πR)), 1/R = 1/ρ₁ + 1/ρ₂, E* the
// combined modulus MeshTables::combinedModulus). With W = F_t/cos α_wt at the pitch point this is
// ISO 6336-2's nominal σ_H0 = Z_H Z_E √(F_t (u + 1)/(d₁ b u)), Z_E = √(E*/π); GearOpt takes the
// load of each pair from its own load sharing, so neither Z_ε nor Z_B/Z_D is applied: the stress
// at the single-pair points follows from the load the pair carries there.
//
// Only contacts on the line of action (involute on involute, PairZone::Theoretical) are rated.
// A tip corner touching the mate's flank beyond the path of contact (contact extension) is an
// edge contact whose stress depends on the tip's edge rounding, which the model does not
// resolve; the largest share of W such a corner carries is reported beside the stresses instead.
#pragma once

#include <array>
#include <vector>

#include "models/static_analysis.hpp"

namespace gearopt {

// σ_H (Pa) of a line contact: load (N) along the common normal, face width (m), combined modulus
// E* (Pa), radii of curvature (m, both convex).
double hertzContactStress(double load, double faceWidth, double combinedModulus, double rho1, double rho2);

// The contact stress of each pair at each position for its load, and its extremes.
struct ContactStress {
  std::vector<double> stress;  // Pa, [pair * positions + k]; 0 where the pair is unloaded or at a corner
  double max = 0.0;            // Pa, over every rated contact
  double maxPinionRoll = 0.0;  // rad, the pinion roll angle of the contact that carries `max`
  int maxPair = -1;
  int maxPosition = -1;
  // Per gear (0 pinion, 1 gear) the largest stress on that gear's dedendum (its roll angle below
  // its operating pitch point), where ISO 6336-2 rates pitting (Z_B for the pinion, Z_D for the
  // wheel); the largest stress of the whole flank if no contact lies below the pitch point.
  std::array<double, 2> maxDedendum{};
  double maxCornerLoadShare = 0.0;  // largest load of a corner contact / W (not rated)
};

// From pair loads laid out as MeshTables' (StaticResult::pairLoad, DynamicResult::dynamicLoad),
// W the transmitted load T₁/R_b1 (N).
ContactStress contactStress(const MeshTables& tables, const std::vector<double>& pairLoad, double transmittedLoad);

}  // namespace gearopt
