#include "models/contact_stress.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace gearopt {

double hertzContactStress(double load, double faceWidth, double combinedModulus, double rho1, double rho2) {
  if (!(load > 0.0) || !(rho1 > 0.0) || !(rho2 > 0.0)) return 0.0;
  return std::sqrt(load * combinedModulus * (1.0 / rho1 + 1.0 / rho2) / (std::numbers::pi * faceWidth));
}

ContactStress contactStress(const MeshTables& tables, const std::vector<double>& pairLoad, double transmittedLoad) {
  const auto size = static_cast<std::size_t>(tables.pairs) * static_cast<std::size_t>(tables.positions);
  if (pairLoad.size() != size) throw std::invalid_argument("contactStress: pair loads not laid out as the mesh tables");
  const MeshGeometry& g = tables.geometry;
  const double rb1 = g.pinion.baseRadius;
  const double rb2 = g.gear.baseRadius;
  // The operating pitch point divides the line of action in the ratio of the base radii.
  const double pitchS = g.lineOfActionLength * rb1 / (rb1 + rb2);
  ContactStress out;
  out.stress.assign(size, 0.0);
  std::array<double, 2> whole{};
  for (int p = 0; p < tables.pairs; ++p) {
    for (int k = 0; k < tables.positions; ++k) {
      const std::size_t i = tables.at(p, k);
      const double load = pairLoad[i];
      if (!(load > 0.0)) continue;
      if (tables.zone[i] != PairZone::Theoretical) {
        if (transmittedLoad > 0.0) out.maxCornerLoadShare = std::max(out.maxCornerLoadShare, load / transmittedLoad);
        continue;
      }
      const double sigma = hertzContactStress(load, g.faceWidth, tables.combinedModulus, rb1 * tables.pinionRoll[i],
                                              rb2 * tables.gearRoll[i]);
      out.stress[i] = sigma;
      if (sigma > out.max) {
        out.max = sigma;
        out.maxPair = p;
        out.maxPosition = k;
        out.maxPinionRoll = tables.pinionRoll[i];
      }
      // Below the pitch point the contact lies on the pinion's dedendum, above it on the gear's.
      const std::size_t own = tables.s[i] <= pitchS ? 0 : 1;
      out.maxDedendum[own] = std::max(out.maxDedendum[own], sigma);
      whole[0] = whole[1] = out.max;
    }
  }
  for (std::size_t gear = 0; gear < 2; ++gear) {
    if (out.maxDedendum[gear] == 0.0) out.maxDedendum[gear] = whole[gear];
  }
  return out;
}

}  // namespace gearopt
