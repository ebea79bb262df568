// What a design costs (models/design_cost.hpp) as the outputs show it: its JSON (SI), the lines a
// summary prints beside a reference design, and the warnings in words. The report and optimise
// share these.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "models/design_cost.hpp"
#include "src/io/display_units.hpp"

namespace gearopt::report {

nlohmann::ordered_json costJson(const DesignCost& cost, int pinionTeeth);
nlohmann::ordered_json costWarningsJson(const std::vector<CostWarning>& warnings);

// "a design's <what it costs>" lines for a summary: loaded contact ratio, mesh stiffness, its
// modes and resonance, static and (with a band) dynamic tooth load, fillet and contact stress,
// safety factors, each beside `reference`'s (the unmodified gears) in parentheses.
std::vector<std::string> costLines(const DesignCost& design, const DesignCost& reference, const io::UnitSet& units,
                                   int pinionTeeth, bool band);

// One warning in words, `title` the design's ("static optimum: the relief raises ...").
std::string costWarningText(const std::string& title, const CostWarning& warning, const DesignCost& design,
                            const io::UnitSet& units);

}  // namespace gearopt::report
