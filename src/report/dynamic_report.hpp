// What `gearopt dynamic` and `gearopt sweep` print and write: the human summaries (model units),
// the JSON documents (SI, docs/contract.md `dynamic` and `sweep`) and the CSV tables (model units).
// The JSON builders here are the one place these documents are made (the command line and the
// Python module both call them).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "models/dynamic_analysis.hpp"
#include "models/peak_attribution.hpp"
#include "src/io/display_units.hpp"
#include "src/report/output_files.hpp"

namespace gearopt::report {

struct DynamicReport {
  std::string modelFile;  // the model's file name, e.g. "TEST-1.yaml"
  const GearSystem& system;
  double torque;  // N·m, the operating torque of the run
  const DynamicResult& result;
  const DriveTrain& drive;  // its modes
};

std::string dynamicSummary(const DynamicReport& report);

// Everything but the "run" object (timings, paths), which the caller adds.
nlohmann::ordered_json dynamicJson(const DynamicReport& report);

// mesh_cycle.csv (loads, transmission errors, friction, stresses over one mesh cycle) and
// spectra.csv (harmonics of STE, DTE and total dynamic load) in `folder`.
std::vector<OutputFile> dynamicCsvFiles(const DynamicReport& report, const std::filesystem::path& folder);

// Which dynamic factor the survey chart shows: the manual's 1/Kv (max dynamic / max static tooth
// load) or the load factor of NASA's dynamic studies (max dynamic tooth load / W).
enum class SurveyFactor { Manual, Applied };
// "manual" or "applied"; another text is an InputError naming the argument `name`.
SurveyFactor parseSurveyFactor(const std::string& text, const std::string& name);

struct SweepReport {
  std::string modelFile;
  const GearSystem& system;
  double torque;                                  // N·m
  const std::vector<DynamicResult>& results;      // one per speed, ascending speed (refined ones marked)
  const DriveTrain& drive;                        // modes, with the mean mesh stiffness
  SurveyFactor factor = SurveyFactor::Manual;     // of the chart
  // The harmonics the STE carries and the survey's peaks named by them (models/peak_attribution);
  // none given: no peak section, no f_n/h marks.
  const std::vector<MeshHarmonic>* harmonics = nullptr;
  const std::vector<PeakAttribution>* peaks = nullptr;
};

// The survey's peaks in words, one line each: "1002 rpm (1.12): gear-pair mode 4273 Hz met by
// mesh harmonic 5 (at 1025 rpm; STE harmonic 0.36 µm, 5.6 % of its power)".
std::vector<std::string> peakLines(const std::vector<PeakAttribution>& peaks, const io::UnitSet& units);
nlohmann::ordered_json peaksJson(const std::vector<PeakAttribution>& peaks);
nlohmann::ordered_json harmonicsJson(const std::vector<MeshHarmonic>& harmonics);

std::string sweepSummary(const SweepReport& report);
nlohmann::ordered_json sweepJson(const SweepReport& report);
// sweep.csv: one row per speed.
std::vector<OutputFile> sweepCsvFiles(const SweepReport& report, const std::filesystem::path& folder);

// The name of a steady-state method as the outputs spell it: "shooting", "integration".
const char* methodName(SteadyStateMethod method);

// The modes as the JSON documents give them: frequency, kind, shape, strain-energy shares, damping
// ratio and the resonance speeds of the mesh harmonics 1 … kMaxHarmonic.
nlohmann::ordered_json modesJson(const DriveTrain& drive);
// One line per mode for the summaries: "181.5 Hz  shaft mode, both shafts (input 48 %, mesh 4 %,
// output 49 % of its strain energy), damping 2 %; mesh harmonics 1-4 meet it at 388.9, ... rpm",
// the speeds inside [lo, hi] marked with '*' (none marked when lo > hi).
std::vector<std::string> modeLines(const DriveTrain& drive, double lo, double hi);
// "shaft mode (both shafts)", "gear-pair mode", ...
std::string modeTitle(const DriveMode& mode);

}  // namespace gearopt::report
