#include "optim/relief_search.hpp"

#include <algorithm>
#include <chrono>

namespace gearopt::optim {

std::vector<std::array<ReliefShape, 2>> shapeCombinations(const ShapeChoice& choice, DesignVariables variables) {
  constexpr std::array<ReliefShape, 3> kShapes = {ReliefShape::Linear, ReliefShape::Parabolic1,
                                                  ReliefShape::Parabolic2};
  std::vector<std::array<ReliefShape, 2>> result;
  if (choice.kind == ShapeChoice::Kind::Fixed) return {choice.fixed};
  const bool oneGear = variables == DesignVariables::PinionOnly || variables == DesignVariables::GearOnly;
  for (const ReliefShape a : kShapes) {
    if (choice.kind == ShapeChoice::Kind::Same || oneGear) {
      result.push_back({a, a});
    } else {
      for (const ReliefShape b : kShapes) result.push_back({a, b});
    }
  }
  return result;
}

SearchProblem reliefSearchProblem(const ReliefProblem& problem, Modification& mod, Objective& objective,
                                  const StaticConstraints& constraints, std::vector<double> start) {
  SearchProblem sp;
  sp.dimension = problem.dimension();
  sp.lower.assign(static_cast<std::size_t>(sp.dimension), 0.0);
  sp.upper.assign(static_cast<std::size_t>(sp.dimension), 1.0);
  sp.start = std::move(start);
  sp.objective = [&problem, &mod, &objective](const double* x) {
    problem.apply(x, mod);
    return objective(mod);
  };
  if (constraints.count() > 0) {
    sp.constraintCount = constraints.count();
    sp.constraints = [&problem, &mod, &constraints](const double* x, double* c) {
      problem.apply(x, mod);
      constraints.evaluate(mod, c);
    };
  }
  return sp;
}

ReliefStudyResult optimiseRelief(const MeshGeometry& geometry, const MeshTables& tables, Objective& objective,
                                 const ReliefStudySettings& settings, const Modification& fixed,
                                 const ProgressFn& progress) {
  const auto clock = std::chrono::steady_clock::now();
  ReliefStudyResult result;
  const StaticConstraints constraints(tables, settings.designTorque, settings.constraints);
  for (const auto& shapes : shapeCombinations(settings.shapes, settings.variables)) {
    const ReliefProblem problem(geometry, settings.variables, shapes, settings.bounds, fixed, settings.reliefs);
    Modification mod = problem.workspace();
    // Local-only runs start at the box centre.
    const SearchProblem sp = reliefSearchProblem(
        problem, mod, objective, constraints, std::vector<double>(static_cast<std::size_t>(problem.dimension()), 0.5));
    const int offset = result.evaluations;
    const ProgressFn runProgress = progress ? ProgressFn([&](int evaluations, double best) {
      progress(offset + evaluations, best);
    })
                                            : ProgressFn{};
    ShapeRun run;
    run.shapes = shapes;
    run.summary = search(sp, settings.search, runProgress);
    result.evaluations += run.summary.evaluations;
    if (run.summary.status == SearchStatus::NumericalFailure) {
      result.status = SearchStatus::NumericalFailure;
      result.failure = run.summary.failure;
      result.runs.push_back(std::move(run));
      break;
    }
    const bool interrupted = run.summary.status == SearchStatus::Interrupted;
    if (interrupted) result.status = SearchStatus::Interrupted;
    if (interrupted && run.summary.evaluations == 0) break;  // nothing of this run to report
    run.design = problem.design(run.summary.x.data());
    run.modification = problem.workspace();
    problem.apply(run.summary.x.data(), run.modification);
    result.runs.push_back(std::move(run));
    if (interrupted) break;
  }
  // Lowest feasible value; if no run found a feasible point, the least violating one.
  for (std::size_t i = 1; i < result.runs.size(); ++i) {
    const SearchSummary& a = result.runs[i].summary;
    const SearchSummary& b = result.runs[result.best].summary;
    const bool better = a.feasible != b.feasible ? a.feasible
                        : a.feasible            ? a.value < b.value
                                                : a.maxViolation < b.maxViolation;
    if (better) result.best = i;
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock).count();
  return result;
}

}  // namespace gearopt::optim
