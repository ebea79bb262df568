// What `gearopt optimise` writes of a Pareto study (`objectives: [A, B]`, src/study/pareto_study.hpp):
// the JSON document of docs/contract.md, pareto.csv (the front, model units) and the summary.
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "src/study/pareto_study.hpp"
#include "src/study/study_config.hpp"

namespace gearopt::report {

struct ParetoReport {
  const study::Study& study;
  const Modification& fixed;  // the model's own modification (gears not designed keep it)
  const study::ParetoStudyResult& result;
};

// Everything but "run".
nlohmann::ordered_json paretoJson(const ParetoReport& report);

std::string paretoCsv(const ParetoReport& report);

std::string paretoSummary(const ParetoReport& report, const std::filesystem::path& folder);

}  // namespace gearopt::report
