#include "src/io/display_units.hpp"

#include "src/io/units.hpp"

namespace gearopt::io {

namespace {

Unit unit(Quantity quantity, UnitSystem units) {
  const UnitDef u = unitOf(quantity, units);
  return {u.label, u.suffix, 1.0 / u.toSI};
}

UnitSet unitSet(UnitSystem units) {
  return {unit(Quantity::Length, units), unit(Quantity::Deviation, units),    unit(Quantity::Force, units),
          unit(Quantity::Pressure, units), unit(Quantity::Torque, units), unit(Quantity::Stiffness, units)};
}

}  // namespace

UnitSet summaryUnits(UnitSystem units) {
  return unitSet(units == UnitSystem::English ? UnitSystem::English : UnitSystem::Metric);
}

UnitSet fileUnits(UnitSystem units) { return unitSet(units); }

}  // namespace gearopt::io
