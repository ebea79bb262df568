#include "src/analysis/convert.hpp"

#include "src/io/system_builder.hpp"
#include "src/io/unit_conversion.hpp"
#include "src/io/units.hpp"
#include "src/io/yaml_writer.hpp"
#include "src/io/model_document.hpp"

namespace gearopt::analysis {

namespace fs = std::filesystem;

Outputs convertModel(io::LoadedModel model, const ConvertRequest& request, const Destination& destination) {
  std::string header = "Converted by gearopt " + std::string(GEAROPT_VERSION) + " from " +
                       request.modelFile.filename().string() +
                       (model.tree.format == io::ModelFormat::Legacy
                            ? " (DANST-PC 50-line input format);\ncomments give each value's unit and its DANST-PC "
                              "name and line there"
                            : "");
  for (const auto& set : request.sets) header += "\nwith --set " + set;
  if (!request.mod.empty()) header += "\nwith --mod " + fs::path(request.mod).filename().string();
  if (const auto units = io::parseUnitSystem(request.units)) {
    // The model was validated in its own units; the converted tree must read back the same.
    model.tree = io::convertUnits(model.tree, *units);
    model.system = io::buildGearSystem(model.tree);
    header += "\nwith --units " + request.units;
  }
  Outputs out;
  out.summary = io::writeYamlModel(model.tree, header);
  if (!destination.folder.empty()) {
    out.files.push_back({destination.folder / (request.modelFile.stem().string() + ".yaml"), out.summary});
  }
  out.document = io::modelDocument(model.system);
  return out;
}

}  // namespace gearopt::analysis
