// `explore`: the relief explorer's page, explore.html, for a model or a study (docs/explore.md);
// the page itself is src/explorer's.
#pragma once

#include <filesystem>

#include "src/analysis/analysis.hpp"
#include "src/io/model_loader.hpp"

namespace gearopt::analysis {

struct ExploreRequest {
  std::filesystem::path input;                    // a model, or a study file (its model and its results' designs)
  io::LoadOptions load;                           // --set, --mod (models only)
  std::filesystem::path resultsRoot = "results";  // where a study's summary.json is looked for
  unsigned threads = 0;                           // for the run record only
};

// explore.html in the destination's folder (default results/<model-stem>/explore/, for a study
// results/<study-name>/), the document naming it, its size and the designs it loads. InputError
// for a bad model or study; explorer::AssetsMissing, before any work, when this build has no
// explorer.
Outputs explore(const ExploreRequest& request, const Destination& destination);

}  // namespace gearopt::analysis
