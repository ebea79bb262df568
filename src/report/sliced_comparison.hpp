// What `gearopt report` writes for a sliced model (docs/report.md "Sliced models"): a straight
// bevel pair's unmodified, static-optimum and dynamic-optimum designs with their per-slice static
// tables, RMS DTE up and down the frequency ratio and bifurcation diagrams; a face of slices'
// unmodified, static and robust optima with K_Hβ, PTP STE, the line-load contours and the
// misalignment sensitivity. Formatters only: the numbers are the computation layer's
// (src/analysis/report_sliced.hpp); JSON in SI, the page and CSV in the model's units.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "models/bevel_mesh.hpp"
#include "models/continuation.hpp"
#include "models/helical_static.hpp"
#include "optim/relief_problem.hpp"
#include "optim/robust_objective.hpp"
#include "src/report/output_files.hpp"

namespace gearopt::report {

struct SlicedDesignRecord {
  std::string key, title;
  std::string modelFile;
  std::array<std::optional<optim::GearRelief>, 2> design;
  Modification modification;
  std::optional<optim::RobustEvaluation> evaluation;  // the study's objective
  std::optional<double> dynamicValue;                 // the dynamic stage's objective (SI)
  const BevelMesh* bevelMesh = nullptr;               // a bevel pair's static solution, or
  const BevelStaticResult* bevelStatic = nullptr;
  const HelicalFace* face = nullptr;                  // a face's
  const HelicalStaticResult* helicalStatic = nullptr;
  // A bevel pair's sweeps (ascending speed, the design's own gear-pair mode) and diagram.
  const std::vector<DynamicResult>* up = nullptr;
  const std::vector<DynamicResult>* down = nullptr;
  const std::vector<HysteresisBand>* jumps = nullptr;
  const DriveTrain* drive = nullptr;
  std::size_t designStep = 0;  // the design ratio's index in up and down
  const std::vector<DynamicResult>* bifurcationSteps = nullptr;
  const DriveTrain* bifurcationDrive = nullptr;
  int poincarePeriods = 0;
  std::vector<double> faceLoadFactor, stePtp;  // a face: at each misalignment
  // The design's own charts (its static, sweep and bifurcation outputs), as files beside the page.
  struct ChartFile {
    std::string file;  // relative to the page: "static_optimum/sweep/dte_rms_up_down.png"
    std::string png;
  };
  std::vector<ChartFile> chartFiles;
};

struct SlicedSearchRecord {
  std::string algorithm;
  int maxEvaluations = 0;
  long long seed = 0;
  int evaluations = 0;
  double seconds = 0.0;
};

struct SlicedComparisonReport {
  explicit SlicedComparisonReport(const GearSystem& model) : system(model) {}
  const GearSystem& system;
  std::string studyFile, studyName, modelFile, version;
  bool bevel = false;
  double torque = 0.0;  // N·m
  std::string objective;     // the study's (the static and robust searches')
  // A bevel pair's dynamic stage (the dynamic optimum's search); none: the study has none (a face).
  struct Dynamic {
    std::string objective;  // dte-rms, …
    double ratio = 0.0;     // ω_m/ω_n of the model's gear-pair mode
    double gearPairModeHz = 0.0, rpm = 0.0;
    SlicedSearchRecord search;
    std::string kept;       // what the dynamic optimum is: the search's best, or the start kept
  };
  std::optional<Dynamic> dynamic;
  std::string reliefKinds, variables;
  int dimension = 0;  // design variables
  SlicedSearchRecord search;
  optim::ToleranceSettings tolerances;
  std::vector<optim::LoadCase> dutyCycle;
  struct Grid {
    double from = 0.0, to = 0.0, step = 0.0;
  };
  std::optional<Grid> ratioSweep;
  double designRatio = 0.0;
  struct Diagram {
    double from = 0.0, to = 0.0;
    int points = 0, periods = 0;
  };
  std::optional<Diagram> bifurcation;
  std::vector<double> misalignments;  // m, total f_ma
  double modelMisalignment = 0.0;     // m
  std::vector<SlicedDesignRecord> designs;
  std::string studyText, modelText;
  double seconds = 0.0;
  bool explorePage = false;  // explore.html, the relief explorer with these designs, is beside the page
};

// Everything but "run" and the designs' own documents: "face" (bevel or sliced), the settings,
// "designs" [{key, title, relief, ste_ptp_m, mean_mesh_stiffness_N_per_m,
// slices[] (bevel), face_load_factor (face), objective, at_design_ratio {up, down} (bevel),
// jumps (bevel), misalignment (face)}] (docs/report.md "Sliced models").
nlohmann::ordered_json slicedComparisonJson(const SlicedComparisonReport& report);

// designs.csv, slices.csv (bevel) or misalignment.csv (face), the combined charts (PNG + SVG),
// report.md (the figures linked) and report.html (the figures embedded), in `folder`.
std::vector<OutputFile> slicedComparisonFiles(const SlicedComparisonReport& report, const std::filesystem::path& folder);

// The human summary, in the model's units.
std::string slicedComparisonSummary(const SlicedComparisonReport& report, const std::filesystem::path& folder);

}  // namespace gearopt::report
