// A tip-relief study: one search per relief-shape combination (shape is categorical, so it is
// enumerated rather than searched), each reported, the best kept.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "optim/objective.hpp"
#include "optim/relief_problem.hpp"
#include "optim/search.hpp"

namespace gearopt::optim {

struct ShapeChoice {
  enum class Kind {
    Same,   // the same shape on both gears: linear, parabolic1, parabolic2 (3 searches)
    All,    // every pinion × gear combination (9 searches)
    Fixed,  // exactly `fixed`
  } kind = Kind::Same;
  std::array<ReliefShape, 2> fixed{ReliefShape::Linear, ReliefShape::Linear};
};

// The combinations to search. A gear that is not designed keeps its modification, so its shape
// does not multiply the searches.
std::vector<std::array<ReliefShape, 2>> shapeCombinations(const ShapeChoice& choice, DesignVariables variables);

struct ReliefStudySettings {
  DesignVariables variables = DesignVariables::Both;
  ReliefKinds reliefs;                 // tip relief (default), root relief or both
  ShapeChoice shapes;
  ReliefBounds bounds{};               // SI, e.g. from defaultBounds()
  ConstraintSettings constraints;      // evaluated at `designTorque`
  double designTorque = 0.0;           // N·m
  SearchOptions search;
};

struct ShapeRun {
  std::array<ReliefShape, 2> shapes{};
  SearchSummary summary;
  std::array<std::optional<GearRelief>, 2> design;  // best point, physical; nullopt = gear not designed
  Modification modification;                         // best point as a modification
};

struct ReliefStudyResult {
  SearchStatus status = SearchStatus::Ok;
  std::string failure;
  // Interrupted: the runs completed so far, the last one possibly cut short (may be empty).
  std::vector<ShapeRun> runs;  // in the order searched
  std::size_t best = 0;        // index into runs: lowest feasible value (lowest violation if none is feasible)
  int evaluations = 0;
  double seconds = 0.0;
  const ShapeRun& bestRun() const { return runs.at(best); }
};

// The scaled search problem of one shape combination: x ∈ [0, 1]ⁿ written into `mod` through
// `problem` and evaluated by `objective` (and `constraints`); all four must outlive it.
SearchProblem reliefSearchProblem(const ReliefProblem& problem, Modification& mod, Objective& objective,
                                  const StaticConstraints& constraints, std::vector<double> start);

// Runs the searches with `objective` (one instance, reused by every evaluation). `fixed` is the
// modification of a gear that is not designed (the model's own). A numerical failure stops the
// study and is returned as its status; other exceptions propagate.
ReliefStudyResult optimiseRelief(const MeshGeometry& geometry, const MeshTables& tables, Objective& objective,
                                 const ReliefStudySettings& settings, const Modification& fixed,
                                 const ProgressFn& progress = {});

}  // namespace gearopt::optim
