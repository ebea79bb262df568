// What `gearopt harris` prints and writes: PTP STE against torque, and the STE curve at each
// torque (the manual's "Harris map", Fig. 3).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "models/static_analysis.hpp"
#include "src/report/output_files.hpp"

namespace gearopt::report {

struct HarrisReport {
  std::string modelFile;
  const GearSystem& system;
  const std::vector<StaticResult>& results;  // one per torque, in the order asked
};

std::string harrisSummary(const HarrisReport& report);

// { "model", "torques_Nm", "ste_ptp_m", "roll_angle_deg", "ste_m": [torque][position] }; the
// caller adds "run".
nlohmann::ordered_json harrisJson(const HarrisReport& report);

// harris.csv (torque, PTP STE) and harris_curves.csv (roll angle, STE at each torque).
std::vector<OutputFile> harrisCsvFiles(const HarrisReport& report, const std::filesystem::path& folder);

}  // namespace gearopt::report
