#include "models/safety_factors.hpp"

namespace gearopt {

const IsoMaterial* findIsoMaterial(std::string_view name) {
  for (const IsoMaterial& m : kIsoMaterials) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

SafetyFactors safetyFactors(const std::array<MaterialAllowables, 2>& materials,
                            const std::array<double, 2>& filletStress, const std::array<double, 2>& contactStress) {
  SafetyFactors f;
  for (std::size_t g = 0; g < 2; ++g) {
    const MaterialAllowables& m = materials[g];
    // Y_NT = Y_δrelT = Y_RrelT = Y_X = 1 and Z_NT = Z_L = Z_v = Z_R = Z_W = Z_X = 1 (header).
    if (m.bendingLimit > 0.0 && filletStress[g] > 0.0) {
      f.bending[g] = m.bendingLimit * kStressCorrectionFactorTest / filletStress[g];
    }
    if (m.contactLimit > 0.0 && contactStress[g] > 0.0) f.contact[g] = m.contactLimit / contactStress[g];
  }
  return f;
}

}  // namespace gearopt
