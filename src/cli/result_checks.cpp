#include "src/cli/result_checks.hpp"

#include <cmath>
#include <utility>

#include "src/io/numbers.hpp"

namespace gearopt::cli {

std::optional<std::string> nonFinite(const std::vector<double>& values, const std::string& what) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      return what + "[" + std::to_string(i) + "] is not finite (" + io::formatNumber(values[i]) + ")";
    }
  }
  return std::nullopt;
}

std::optional<std::string> staticResultProblem(const StaticResult& s) {
  if (!s.converged) {
    return "the static solution did not converge (" + std::to_string(s.maxIterations) + " iterations)";
  }
  const std::pair<const std::vector<double>*, const char*> arrays[] = {
      {&s.ste, "ste"},
      {&s.meshStiffness, "mesh stiffness"},
      {&s.pairLoad, "pair load"},
      {&s.pairArm, "pair arm"},
      {&s.pairStiffness, "pair stiffness"},
      {&s.separation, "separation"},
      {&s.pinionDeflection, "pinion deflection"},
      {&s.gearDeflection, "gear deflection"},
      {&s.pinionStress, "pinion fillet stress"},
      {&s.gearStress, "gear fillet stress"}};
  for (const auto& [values, name] : arrays) {
    if (auto problem = nonFinite(*values, name)) return problem;
  }
  const std::vector<double> scalars = {s.transmittedLoad,    s.stePtp,           s.meanMeshStiffness,
                                       s.maxFilletStress[0], s.maxFilletStress[1], s.meanLoadedPairs};
  return nonFinite(scalars, "summary value");
}

}  // namespace gearopt::cli
