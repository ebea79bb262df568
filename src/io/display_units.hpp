// Units of printed and written results: the model's own unit system (docs/contract.md: option values
// and summaries in the model's units; JSON always SI). The units themselves come from the one table
// in src/io/units.hpp that the model readers use too.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "models/gear_system.hpp"

namespace gearopt::io {

struct Unit {
  std::string_view label;   // for people: "in", "lb·in", "N/m"
  std::string_view suffix;  // for CSV headers: "in", "lbin", "N_per_m"
  double perSI = 1.0;       // value in this unit = SI value × perSI
  double fromSI(double si) const { return si * perSI; }
  // Each SI value in this unit.
  std::vector<double> fromSI(const std::vector<double>& si) const {
    std::vector<double> out;
    out.reserve(si.size());
    for (const double v : si) out.push_back(fromSI(v));
    return out;
  }
  double toSI(double value) const { return value / perSI; }
};

struct UnitSet {
  Unit length;     // radii, centre distance, tooth deflections
  Unit deviation;  // STE and profile deviations (µm in metric)
  Unit force;      // tooth loads
  Unit stress;     // fillet stress
  Unit torque;
  Unit stiffness;  // mesh and pair stiffness (linear, along the line of action)
};

// Human summaries: english in, lb, psi, lb·in, lb/in; si and metric in the metric system's units
// (mm, µm for STE and deviations, N, MPa, N·m, N/m), so an si summary never mixes mm and m.
UnitSet summaryUnits(UnitSystem units);

// CSV files: each system's own model units (english as the summary; si in base SI units, the
// units of an si model file; metric as its summary).
UnitSet fileUnits(UnitSystem units);

}  // namespace gearopt::io
