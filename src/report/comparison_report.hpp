// What `gearopt report` prints and writes: the comparison of three designs of one gear pair —
// the unmodified gears, the static optimum (min PTP STE at the design torque) and the dynamic
// optimum (min of the max dynamic factor over the speed band) — and, with a duty cycle or
// tolerances, a fourth, the robust optimum, all four evaluated on the same tolerance samples; with
// two `objectives` also their Pareto front. As a table, CSV curves, the report page (one
// self-contained HTML file and the same as Markdown with the charts' PNG files beside it) and the
// JSON summary (SI). Computation is the caller's; this only formats.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "models/design_cost.hpp"
#include "models/dynamic_analysis.hpp"
#include "models/peak_attribution.hpp"
#include "optim/drawing_spec.hpp"
#include "optim/relief_problem.hpp"
#include "optim/robust_objective.hpp"
#include "optim/search.hpp"
#include "src/study/robust_designs.hpp"
#include "src/report/output_files.hpp"
#include "src/report/report_document.hpp"

namespace gearopt::report {

// One design and everything computed for it, SI.
struct DesignEvaluation {
  std::string key;    // "unmodified", "static_optimum", "dynamic_optimum", "robust_optimum" (JSON keys, CSV columns)
  std::string title;  // "unmodified", "static optimum", "dynamic optimum", "robust optimum"
  // Each gear's relief; nullopt = no relief on that gear.
  std::array<std::optional<optim::GearRelief>, 2> relief;
  Modification modification;                // the design's modification of both gears
  StaticResult designStatic;                // full static solution at the design torque
  std::vector<double> bandStePtp;           // PTP STE at each torque of the torque band, m
  std::vector<double> harrisStePtp;         // PTP STE at each torque of the Harris map, m
  std::vector<DynamicResult> band;          // at each speed of the speed band (the objective's)
  std::vector<DynamicResult> tableSpeeds;   // at each table speed
  std::vector<DynamicResult> survey;        // at each survey speed
  std::vector<bool> surveySettled;          // an orbit was found (else the survey shows the window's statistics)
  std::vector<double> naturalFrequencies;   // Hz, with this design's mean mesh stiffness
  std::vector<DriveMode> modes;             // the same modes, named and damped
  DynamicResult designSpeed;                // at the model's design speed (ComparisonReport::designSpeed)
  // What the design costs (its own modes, loads, stresses, safety factors), the warnings against
  // the unmodified gears, its survey's peaks named by mode and mesh harmonic, and the steady state
  // at the band's worst speed for the design's dynamic objective (the dynamic load chart).
  DesignCost cost;
  std::vector<CostWarning> warnings;
  std::vector<PeakAttribution> peaks;
  DynamicResult worstSpeed;

  double maxBandDynamicFactor() const;
  // The dynamic objective `kind` over the band: its worst value and the speed of it.
  double maxBandObjective(optim::ObjectiveKind kind) const;
  double maxBandObjectiveRpm(optim::ObjectiveKind kind) const;
  double maxBandDynamicFactorRpm() const;
  double maxBandDynamicLoadFactor() const;
  bool bandContactLoss() const;
  std::array<double, 2> maxBandDynamicFilletStress() const;  // Pa, pinion and gear
  double worstBandStePtp() const;
  std::vector<double> unsettledSurveySpeeds() const;  // rpm
};

// How one search went.
struct SearchRecord {
  std::string algorithm;       // "crs2-lm+bobyqa"
  int maxEvaluations = 0;      // budget per search
  unsigned long seed = 0;
  int evaluations = 0;         // all searches together
  double seconds = 0.0;
  std::vector<std::string> terminations;  // per stage, e.g. "crs2-lm: evaluation budget used"
};

// A design on the tolerance samples (ComparisonReport::robust): its duty-cycle STE objective and
// the dynamic optimum's objective (ComparisonReport::dynamicObjective: by default the max dynamic
// load factor) over the speed band of the case with speeds.
struct RobustDesign {
  optim::RobustEvaluation ste;      // the static objective, per case and sample
  optim::RobustEvaluation dynamic;  // the dynamic objective, per speed and sample (speedValues)
  std::vector<study::OnBound> onBound;    // of an optimum's design variables
};

struct RobustComparison {
  std::string objective;               // the robust optimum's objective, e.g. "ste-ptp"
  optim::ToleranceSettings tolerances; // samples 0: a duty cycle without tolerances
  optim::BandAggregate aggregate = optim::BandAggregate::Mean;
  std::vector<optim::LoadCase> cases;  // the static objective's cases (weights normalised)
  double dynamicTorque = 0.0;          // N·m, the case whose speeds the dynamic factor chart shows
  std::vector<double> dynamicSpeeds;   // rpm
  std::vector<RobustDesign> designs;   // the order of ComparisonReport::designs
  double value = 0.0;                  // the robust optimum's statistic as its search found it
};

// The Pareto front of the study's two objectives with every design's values.
struct ParetoComparison {
  std::array<optim::ObjectiveKind, 2> objectives{};
  std::vector<std::array<double, 2>> front;  // SI, sorted by the first
  std::size_t knee = 0;
  std::array<double, 2> singleOptima{};      // each objective optimised alone
  std::vector<std::array<double, 2>> designs;  // each design's values, the order of ComparisonReport::designs
  int evaluations = 0;
  int generations = 0;
  int population = 0;
  double seconds = 0.0;
};

// The tie-break of the dynamic optimum on the dynamic-factor plateau and the plateau's flatness.
struct PlateauRecord {
  bool ran = false;
  double startRms = 0.0;        // dynamic-load-rms of the dynamic-factor optimum
  double rms = 0.0;             // of the reported dynamic optimum
  bool tieBreakImproved = false;
  int evaluations = 0;
  double step = 0.0;            // the neighbourhood: ± this share of each variable's range
  double factorMin = 0.0, factorMax = 0.0;  // max dynamic factor over the neighbours
  double rmsMin = 0.0, rmsMax = 0.0;
  int neighbours = 0;
};

// Which design serves which goal: the index (into ComparisonReport::designs) with the lowest value
// of each headline quantity.
struct Verdict {
  std::size_t quietest = 0;          // PTP STE at the design torque
  std::size_t leastLoad = 0;         // max dynamic tooth load over the band (= max dynamic load factor)
  std::size_t lowestRootStress = 0;  // max dynamic fillet stress over the band, the larger gear's
  std::optional<std::size_t> robust; // the robust statistic (with a duty cycle or tolerances)
  std::size_t drawing = 0;           // the design the drawing spec is for
};

// The drawing spec at the end of the report (optim/drawing_spec.hpp) and how its band was found.
struct DrawingRecord {
  std::size_t design = 0;   // index into designs
  optim::DrawingSpec spec;
  std::string objective;    // the robust statistic's objective, e.g. "ste-ptp"
  bool defaultTarget = true;  // the target was 110 % of the design's own statistic (no report.drawing_spec.target)
};

// Whether an optimum gains more than its search's own noise: `noise` is the larger of the
// objective's standard deviation over the tolerance samples of the start design (what
// manufacturing adds) and half the spread of the objective within ±2 % of each design variable
// around the optimum.
struct GainRecord {
  double start = 0.0;
  double value = 0.0;
  double noise = 0.0;
  std::string noiseSource;  // "tolerance samples" or "neighbourhood"
  bool belowNoise = false;
};

struct ComparisonReport {
  explicit ComparisonReport(const GearSystem& model) : system(model) {}
  std::string studyFile;   // the study's file name
  std::string studyName;
  std::string modelFile;   // the model's file name
  const GearSystem& system;
  double torque = 0.0;                  // design torque, N·m
  std::string variables;                // "both", "tied", "pinion", "gear"
  std::vector<double> bandSpeeds;       // rpm
  std::vector<double> tableSpeeds;      // rpm
  std::vector<double> surveySpeeds;     // rpm
  std::vector<double> torqueBand;       // N·m
  std::vector<double> harrisTorques;    // N·m
  std::vector<double> resonanceSpeeds;  // rpm, of the unmodified gears
  DriveTrain modeDrive;                 // the unmodified gears' drive train: its modes, named
  double designSpeed = 0.0;             // rpm, the model's operating.rpm_start (the dynamic load chart)
  std::vector<DesignEvaluation> designs;  // unmodified, static optimum, dynamic optimum (, robust optimum)
  std::optional<RobustComparison> robust;  // with a duty cycle or tolerances
  std::optional<ParetoComparison> pareto;  // with objectives: [A, B]
  PlateauRecord plateau;
  // The dynamic optimum's objective (dynamic_search.objective): dynamic-load-factor by default.
  optim::ObjectiveKind dynamicObjective = optim::kDefaultDynamicObjective;
  // The dynamic optimum is the unmodified gears: no relief the search found carries less.
  bool dynamicIsUnmodified = false;
  // A designed amount the search left below any manufacturable relief was set to 0.
  bool dynamicSnapped = false;
  // ... and set to 0 it was no better than the start, which stays the answer.
  bool dynamicSnappedToStart = false;
  GainRecord dynamicGain;
  Verdict verdict;
  std::optional<DrawingRecord> drawing;
  SearchRecord robustSearch;
  double modelReliefStePtp = 0.0;       // PTP STE of the model's own modification at the design torque, m
  // Static search: one per shape combination; the value of each (PTP STE, m).
  SearchRecord staticSearch;
  std::vector<std::pair<std::string, double>> staticRuns;  // shapes text, best PTP STE
  // Dynamic search, started from the static optimum.
  SearchRecord dynamicSearch;
  double dynamicStartValue = 0.0;   // the dynamic objective of the search's start over the band
  std::string dynamicStart;         // "static optimum" or "unmodified gears": the better start
  double dynamicSearchValue = 0.0;  // the best the search found
  bool dynamicSearchFeasible = true;
  bool keptStart = false;           // the search found nothing better than its start (dynamicStart)
  int dynamicUnsettled = 0;         // candidates with a speed of the band that reached no orbit
  std::string version;              // gearopt version
  std::string studyText;            // the study file as read
  std::string modelText;            // the model as used, YAML in its own units
  double seconds = 0.0;             // whole run
};

// The files the report writes, by name (relative to the output folder).
struct ReportFileNames {
  std::string comparison = "comparison.csv";
  std::string ste = "ste.csv";
  std::string harris = "harris.csv";
  std::string survey = "dynamic_factor.csv";
  std::string markdown = "report.md";
  std::string html = "report.html";
  std::string json = "summary.json";
  std::string staticModel;   // <name>-static-optimum.yaml
  std::string dynamicModel;  // <name>-dynamic-optimum.yaml
  std::string robustModel;   // <name>-robust-optimum.yaml (with a duty cycle or tolerances)
  std::string robust = "robust.csv";
  std::string pareto = "pareto.csv";
  std::string drawing = "drawing_spec.csv";
};

// The human summary, in the model's units.
std::string comparisonSummary(const ComparisonReport& report, const std::filesystem::path& folder);

// Everything but the "run" object, which the caller adds.
nlohmann::ordered_json comparisonJson(const ComparisonReport& report);

// comparison.csv, ste.csv, harris.csv and dynamic_factor.csv in `folder` (model units).
std::vector<OutputFile> comparisonCsvFiles(const ComparisonReport& report, const std::filesystem::path& folder,
                                           const ReportFileNames& names);

// The report page: the table, the note on the dynamic optimum, the charts (`figures`, from
// comparison_charts.hpp), what each file holds, the settings, the inputs (study and model) and the
// tool version.
Document comparisonDocument(const ComparisonReport& report, const ReportFileNames& names,
                            const std::vector<Figure>& figures);

// report.md (the figures linked to their PNG files), report.html (the figures embedded) and each
// figure's PNG file, in `folder`.
std::vector<OutputFile> comparisonPages(const ComparisonReport& report, const std::filesystem::path& folder,
                                        const ReportFileNames& names, const std::vector<Figure>& figures);

}  // namespace gearopt::report
