// What `gearopt optimise` and `gearopt report` say about designs evaluated over a duty cycle and
// tolerances (docs/contract.md: `designs`, `on_bound`, `duty_cycle`, `tolerances`): the JSON of
// an evaluation (value, nominal, statistics, per-case statistics, SI), of a design's relief, and
// the design variables that sit on a bound.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "models/gear_system.hpp"
#include "models/modification.hpp"
#include "optim/objective.hpp"
#include "optim/relief_problem.hpp"
#include "optim/relief_search.hpp"
#include "optim/robust_objective.hpp"
#include "src/io/display_units.hpp"
#include "src/io/model_tree.hpp"

namespace gearopt::study {

// The unit of an objective's value: the STE objectives and dte-rms are lengths, dynamic-load a
// force, the dynamic factor and dynamic-load-rms ratios (empty unit).
io::Unit objectiveUnit(optim::ObjectiveKind kind, const io::UnitSet& units);

// A design variable within 0.1 % of its range of a bound.
struct OnBound {
  std::string variable;  // "pinion_start_roll_deg", "gear_amount_m", "tied_start_roll_deg", …
  bool upper = false;    // else the lower bound
  double value = 0.0;    // in the variable's unit (deg or m)
  double bound = 0.0;
};
inline constexpr double kOnBoundFraction = 1e-3;
std::vector<OnBound> onBound(const optim::ReliefProblem& problem, const std::vector<double>& x);
// Those of a search's best point: `relief` gives its variables and bounds, `fixed` the model's
// modification of a gear that is not designed.
std::vector<OnBound> onBound(const optim::ShapeRun& run, const MeshGeometry& geometry,
                             const optim::ReliefStudySettings& relief, const Modification& fixed);
nlohmann::ordered_json onBoundJson(const std::vector<OnBound>& flags);
// "pinion start roll at its lower bound 20.854°" …, for the summaries; empty when none.
std::string onBoundText(const std::vector<OnBound>& flags, const std::string& lengthUnit, double lengthPerMetre);

// One gear's relief in the JSON of a design: start_roll_deg, amount_m and shape of a tip relief,
// else the model's modification type; `designed` whether the search chose it.
nlohmann::ordered_json reliefJson(const Modification& mod, const GearSystem& system, int gear, bool designed);

// {"value", "nominal", "statistics": {mean, sd, p95, worst}, "per_case": [{torque_Nm, mean, sd,
// p95, worst, nominal}]}; with `speeds` the dynamic objectives' per-speed statistics too.
nlohmann::ordered_json evaluationJson(const optim::RobustEvaluation& e);

// The model of `study` with `design`'s relief written in, in the model's own units (a gear that
// is not designed keeps its modification); `tool` names the writer in the origin ("gearopt
// optimise").
std::string designModelYaml(const io::ModelTree& tree, UnitSystem units,
                            const std::array<std::optional<optim::GearRelief>, 2>& design, const std::string& header,
                            const std::string& tool);

// The study's duty cycle (the cases the objective evaluates) and tolerances, SI.
nlohmann::ordered_json dutyCycleJson(const std::vector<optim::LoadCase>& cases, optim::BandAggregate aggregate);
nlohmann::ordered_json tolerancesJson(const optim::ToleranceSettings& tolerances);

}  // namespace gearopt::study
