// `gearopt convert MODEL`: the YAML equivalent of a model (src/analysis/convert.hpp).
#include <filesystem>
#include <memory>

#include <CLI/CLI.hpp>

#include "src/analysis/convert.hpp"
#include "src/cli/commands.hpp"

namespace gearopt::cli {

namespace {

struct ConvertOptions {
  ModelOptions model;
  std::string units;  // --units english|si|metric; empty = the model's own
};

}  // namespace

Command convertCommand(CLI::App& app) {
  auto o = std::make_shared<ConvertOptions>();
  CLI::App* command = app.add_subcommand(
      "convert", "Print the YAML equivalent of a model (e.g. a DANST-PC file), in its own units or --units");
  addModelOptions(command, o->model, false);
  command->add_option("--units", o->units, "Write the model in this unit system")
      ->check(CLI::IsMember({"english", "si", "metric"}))
      ->type_name("english|si|metric");
  return {command, [o](Face& face) {
            const analysis::ConvertRequest request{o->model.model, o->model.sets, o->model.mod, o->units};
            const Delivery& delivery = o->model.delivery;
            io::LoadedModel model = o->model.load();
            // convert --out DIR writes one model file, atomically beside itself, with no manifest:
            // DIR may be a folder of models.
            std::vector<report::PlannedFile> planned;
            if (!delivery.out.empty()) {
              planned.push_back({std::filesystem::path(delivery.out) /
                                     (std::filesystem::path(o->model.model).stem().string() + ".yaml"),
                                 "--out " + delivery.out + ":"});
            }
            int failed = 0;
            const auto transaction = beginOutputs(
                face, delivery, {"convert", {}, planned, modelInputs(o->model.model, o->model.mod), "", false}, failed);
            if (failed != 0) return failed;
            analysis::Outputs outputs = analysis::convertModel(std::move(model), request, delivery.destination());
            signals::throwIfReceived("before the model was written");
            return deliver(face, delivery, transaction.get(), std::move(outputs));
          }};
}

}  // namespace gearopt::cli
