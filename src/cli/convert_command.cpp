// `gearopt convert MODEL`: the YAML equivalent of a model (src/analysis/convert.hpp).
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
            return deliver(face, o->model.delivery,
                           analysis::convertModel(o->model.load(), request, o->model.delivery.destination()));
          }};
}

}  // namespace gearopt::cli
