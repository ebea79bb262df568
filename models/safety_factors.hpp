// ISO 6336-2/-3 safety factors against pitting (S_H) and tooth-root breakage (S_F) from the
// stresses GearOpt computes, with each gear's allowable stress numbers (ISO 6336-5).
//
//   S_F = σ_FG/σ_F,  σ_FG = σ_F,lim Y_ST Y_NT Y_δrelT Y_RrelT Y_X   (ISO 6336-3, eqs. 4 and 5)
//   S_H = σ_HG/σ_H,  σ_HG = σ_H,lim Z_NT Z_L Z_v Z_R Z_W Z_X         (ISO 6336-2, eqs. 11 and 13)
//
// σ_F is the gear's largest fillet stress over the mesh cycle (ISO 6336-3 method B's Y_F Y_S
// construction at every mesh position with the load that pair carries: static, or the dynamic
// load as computed), σ_H the largest Hertzian stress on the gear's dedendum
// (models/contact_stress.hpp). The load factors of ISO 6336-1 are replaced by what the model
// computes: K_v and K_Fα/K_Hα by the dynamic and shared loads themselves, Z_ε and Z_B/Z_D by the
// load and curvature at each contact. The others are 1, as docs/modelling-choices.md states:
//   K_A = 1        the duty cycle and the torques are explicit, no application factor on top;
//   K_Fβ = K_Hβ = 1  the face is one spur slice, the load uniform across it (no lead model);
//   Y_ST = 2       the stress correction factor of the reference test gears (ISO 6336-3);
//   Y_NT = Z_NT = 1  endurance (≥ 3·10⁶ cycles for bending, ≥ 5·10⁷ for pitting);
//   Y_δrelT = Y_RrelT = 1  the test gear's notch sensitivity and root roughness;
//   Y_X = Z_X = 1  size factors: ISO 6336-3 takes Y_X = 1 up to module 5 mm and less above (not
//                  applied here: a stated simplification for modules above 5 mm); Z_X = 1;
//   Z_L Z_v Z_R = 1  lubricant, velocity and roughness as the reference test (the model gives
//                  no lubricant grade, line speed rating or flank roughness);
//   Z_W = 1        work hardening: the mates are of equal hardness.
#pragma once

#include <array>
#include <limits>
#include <string_view>

#include "models/gear_system.hpp"

namespace gearopt {

inline constexpr double kStressCorrectionFactorTest = 2.0;  // Y_ST, ISO 6336-3

// Named ISO 6336-5 grades: `pinion.material: case-hardened-MQ`. Case-carburised wrought steel
// (ISO 6336-5:2016, Eh, surface hardness 58–64 HRC; MQ with core hardness ≥ 30 HRC), the
// constant values of its σ_H,lim and σ_F,lim diagrams for the three quality grades.
struct IsoMaterial {
  std::string_view name;
  std::string_view description;
  double bendingLimit;  // σ_F,lim, Pa
  double contactLimit;  // σ_H,lim, Pa
};
inline constexpr std::array<IsoMaterial, 3> kIsoMaterials = {{
    {"case-hardened-ML", "case-carburised wrought steel, ISO 6336-5 grade ML", 312e6, 1300e6},
    {"case-hardened-MQ", "case-carburised wrought steel, ISO 6336-5 grade MQ", 500e6, 1500e6},
    {"case-hardened-ME", "case-carburised wrought steel, ISO 6336-5 grade ME", 525e6, 1650e6},
}};
const IsoMaterial* findIsoMaterial(std::string_view name);

struct SafetyFactors {
  static constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  std::array<double, 2> bending{kNone, kNone};  // S_F, pinion and gear; NaN where σ_F,lim is not given
  std::array<double, 2> contact{kNone, kNone};  // S_H; NaN where σ_H,lim is not given
};

// `filletStress` σ_F and `contactStress` σ_H per gear (Pa, pinion and gear).
SafetyFactors safetyFactors(const std::array<MaterialAllowables, 2>& materials,
                            const std::array<double, 2>& filletStress, const std::array<double, 2>& contactStress);

}  // namespace gearopt
