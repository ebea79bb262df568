// What the report concludes about its designs (issue 20): each design's cost (its own modes,
// loads, stresses, safety factors), its survey's peaks named by mode and mesh harmonic, the steady
// state at its band's worst speed, the warnings against the unmodified gears, the verdict (which
// design is quietest, which carries least, which is robust) and the drawing spec of the chosen
// design with the widest tolerance band that keeps its robust statistic under the study's target.
// Computation only: src/report formats it.
#pragma once

#include "models/static_analysis.hpp"
#include "optim/objective.hpp"
#include "src/report/comparison_report.hpp"
#include "src/study/study_config.hpp"

namespace gearopt::analysis {

// d.cost, d.peaks and d.worstSpeed of one evaluated design (its designStatic, band and survey
// filled); `unmodified` the unmodified gears' static solution at `torque` (the coast mesh),
// `kind` the dynamic objective whose worst band speed the dynamic load chart shows.
void assessDesign(report::DesignEvaluation& d, const GearSystem& system, const MeshTables& tables,
                  const StaticResult& unmodified, double torque, optim::ObjectiveKind kind);

// Every design's warnings against designs[0] (the unmodified gears) and the verdict; `drawing`
// the key of the design the drawing spec is for (empty: the robust optimum when there is one,
// else the dynamic optimum).
void concludeComparison(report::ComparisonReport& r, const std::string& drawing);

// The drawing spec of r.designs[r.verdict.drawing]: with tolerances, the widest band of the
// study's proportions that keeps the robust statistic at most `target` (SI; nullopt: 110 % of the
// design's own statistic). Without tolerances the band is the design as drawn (λ = 0).
report::DrawingRecord drawingFor(const report::ComparisonReport& r, const study::Study& study, const MeshTables& tables,
                                 std::optional<double> target);

// What `mod` costs at `torque` (N·m) over `speeds` (rpm; empty: static figures only), every speed
// from a cold start: for summaries outside the report (optimise).
DesignCost evaluateCost(const GearSystem& system, const MeshTables& tables, const Modification& mod, double torque,
                        const std::vector<double>& speeds);

// The dynamic search's gain against its own noise (report::GainRecord).
report::GainRecord gainAgainstNoise(const report::ComparisonReport& r, double start, double value,
                                    std::size_t startDesign);

}  // namespace gearopt::analysis
