// `convert`: a model (e.g. a DANST-PC file) as YAML, in its own units or another system's.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "src/analysis/analysis.hpp"
#include "src/io/model_loader.hpp"

namespace gearopt::analysis {

struct ConvertRequest {
  std::filesystem::path modelFile;  // as named
  std::vector<std::string> sets;    // the --set overrides it was loaded with, for the header
  std::string mod;                  // the --mod file it was loaded with
  std::string units;                // english, si or metric; empty = the model's own
};

// The YAML as the summary, the validated model (SI) as the document; with destination.folder,
// <model-stem>.yaml written there too. The model converted to other units must read back the same
// (an InputError otherwise).
Outputs convertModel(io::LoadedModel model, const ConvertRequest& request, const Destination& destination);

}  // namespace gearopt::analysis
