// What `gearopt explore MODEL|STUDY` and `gearopt report` put in an explorer page: the model, the speed band
// and the designs to load (docs/explore.md). The command line only parses and writes; this is the
// computation, kept apart from the faces.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "models/static_analysis.hpp"
#include "src/explorer/page.hpp"
#include "src/io/model_loader.hpp"

namespace gearopt::explorer {

struct ExplorePage {
  std::string name;                  // the model's stem or the study's name: results/<name>/
  bool study = false;                // the input was a study
  std::string html;                  // explore.html
  std::vector<std::string> designs;  // the titles of the designs it can load
                                     // (besides the model's own and unmodified)
  std::string designsFrom;           // the summary.json they came from; empty when none
};

// A study file is a YAML map with a `model:` key; anything else is a model.
bool isStudyFile(const std::filesystem::path& file);

// The page for a model (read with `load`'s --set and --mod), or for a study: its model, its speed band, and
// the designs in `resultsRoot`/<study name>/summary.json when a report or a Pareto study wrote one there (the
// report's designs, every Pareto point). InputError for a bad model or study, AssetsMissing when the explorer
// is not built.
ExplorePage explorePage(const std::filesystem::path& input, const io::LoadOptions& load,
                        const std::filesystem::path& resultsRoot);

// The designs of a report or a Pareto study's summary.json (docs/report.md, docs/optimise.md): each gear's
// relief as the design models hold it; a gear the study does not design, and a non-tip modification, stay the
// model's own.
std::vector<PageDesign> summaryDesigns(const std::string& summaryJson, const GearSystem& system,
                                       const std::string& source);

// A design of the report (its title and resolved modification) as the page loads it: a tip relief with its
// start roll angle and amount, no relief, or (digitised, fitted) the model's own.
PageDesign reportDesign(const std::string& title, const Modification& modification, UnitSystem units);

// The report's page (explore.html beside report.html) with the report's designs loaded, for the
// model of `modelFile`, its survey spanning `speeds` (rpm; the model's band when empty), the page
// naming the report's study (`studyFile`, its file name); nullopt when this build has no explorer,
// with `note` saying so, so that the report itself does not depend on it.
std::optional<std::string> reportPage(const io::ModelTree& tree, const GearSystem& system,
                                      const std::filesystem::path& modelFile, const std::vector<PageDesign>& designs,
                                      const std::vector<double>& speeds, const std::string& studyFile,
                                      std::string& note);

// The speed band a model's page opens with: rpm_start to rpm_end when the model gives a range, else half to
// one and a half times rpm_start.
std::array<double, 2> modelSpeedBand(const GearSystem& system);

}  // namespace gearopt::explorer
