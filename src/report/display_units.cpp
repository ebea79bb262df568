#include "src/report/display_units.hpp"

#include "src/io/units.hpp"

namespace gearopt::report {

namespace {

UnitSet english() {
  using namespace gearopt::io;
  return {{"in", "in", 1.0 / kMetresPerInch},
          {"lb", "lb", 1.0 / kNewtonsPerPound},
          {"psi", "psi", 1.0 / kPascalsPerPsi},
          {"lb·in", "lbin", 1.0 / kNewtonMetresPerPoundInch},
          {"lb/in", "lb_per_in", kMetresPerInch / kNewtonsPerPound}};
}

}  // namespace

UnitSet summaryUnits(UnitSystem units) {
  if (units == UnitSystem::English) return english();
  return {{"mm", "mm", 1e3}, {"N", "N", 1.0}, {"MPa", "MPa", 1e-6}, {"N·m", "Nm", 1.0}, {"N/m", "N_per_m", 1.0}};
}

UnitSet fileUnits(UnitSystem units) {
  if (units == UnitSystem::English) return english();
  return {{"m", "m", 1.0}, {"N", "N", 1.0}, {"Pa", "Pa", 1.0}, {"N·m", "Nm", 1.0}, {"N/m", "N_per_m", 1.0}};
}

}  // namespace gearopt::report
