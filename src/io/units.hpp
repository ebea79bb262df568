// The unit systems a model may be written in, and the one table of units GearOpt knows: what a
// model value of each quantity is written in (input), and what summaries and CSV files print
// (src/io/display_units.hpp builds its unit sets from this same table).
#pragma once

#include <optional>
#include <string_view>

#include "models/gear_system.hpp"

namespace gearopt::io {

// Exact definitions: 1 in = 0.0254 m, 1 lbf = 4.4482216152605 N (international pound).
inline constexpr double kMetresPerInch = 0.0254;
inline constexpr double kNewtonsPerPound = 4.4482216152605;
inline constexpr double kPascalsPerPsi = kNewtonsPerPound / (kMetresPerInch * kMetresPerInch);
inline constexpr double kNewtonMetresPerPoundInch = kNewtonsPerPound * kMetresPerInch;

// What a model value measures; decides its unit in each system.
enum class Quantity {
  None,                // ratios, counts, codes
  Length,              // in | m | mm
  Deviation,           // in | m | µm: profile deviations, relief amounts, STE
  DiametralPitch,      // 1/in (english models only)
  Module,              // mm (si and metric models)
  Pressure,            // psi | Pa | MPa
  Force,               // lb | N | N (messages only: no model key is a force)
  Torque,              // lb·in | N·m | N·m
  Inertia,             // lb·in·s² | kg·m² | kg·m²
  TorsionalStiffness,  // lb·in/rad | N·m/rad | N·m/rad
  Stiffness,           // lb/in | N/m | N/m (results only: mesh stiffness along the line of action)
  AngleDeg,            // degrees in all
  Speed,               // rpm in all
  Viscosity,           // centipoise (mPa·s) in all: lubricant data sheets quote it so
};

// One unit: its name for people ("lb·in"), its CSV-header form ("lbin") and its size in SI.
struct UnitDef {
  std::string_view label;
  std::string_view suffix;
  double toSI = 1.0;  // SI value = value in this unit × toSI (angles: into radians)
};

// The unit of `quantity` in `units`. DiametralPitch has no factor (module = 0.0254 m / P): its
// toSI is NaN, and siFactor refuses it.
UnitDef unitOf(Quantity quantity, UnitSystem units);

// Factor that turns a value of `quantity` written in `units` into SI (angles into radians).
// DiametralPitch has no factor; asking for one is a logic error.
double siFactor(Quantity quantity, UnitSystem units);

// The unit's name as users write it ("in", "lb·in", "N·m/rad"); empty for Quantity::None.
std::string_view unitLabel(Quantity quantity, UnitSystem units);

std::optional<UnitSystem> parseUnitSystem(std::string_view text);
std::string_view unitSystemName(UnitSystem units);
// "english, si or metric": the expected text of a unit-system value.
inline constexpr std::string_view kUnitSystemChoices = "english, si or metric";

}  // namespace gearopt::io
