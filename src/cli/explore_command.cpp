// `gearopt explore MODEL|STUDY`: the relief explorer page, explore.html (src/analysis/explore.hpp,
// docs/explore.md); exit 4 when this build has no explorer.
#include <filesystem>
#include <memory>

#include <CLI/CLI.hpp>

#include "src/analysis/explore.hpp"
#include "src/cli/commands.hpp"

namespace gearopt::cli {

Command exploreCommand(CLI::App& app) {
  auto o = std::make_shared<ModelOptions>();
  CLI::App* command = app.add_subcommand("explore",
                                         "Write explore.html: the relief explorer, GearOpt's evaluator in the browser "
                                         "with sliders for each gear's relief and the torque and live STE, load "
                                         "sharing, Harris map and dynamic factor charts; for a study, with the "
                                         "designs of its results");
  command->add_option("MODEL", o->model, "A model, or a study file (its model and the designs of its results)")
      ->required()
      ->type_name("MODEL|STUDY");
  addDelivery(command, o->delivery,
              {"Write what was written (paths, size, designs) as JSON to PATH; '-' = standard output",
               "Folder for explore.html (default results/<model-stem>/explore/, for a study results/<study-name>/)",
               "Do not print the summary"});
  command->add_option("--set", o->sets, "Override a model value, in the model's units (repeatable; models only)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  command->add_option("--mod", o->mod, "Digitised profile file for a digitised model (models only)")->type_name("FILE");
  return {command, [o](Face& face) {
            analysis::ExploreRequest request;
            request.input = o->model;
            request.load = o->loadOptions();
            request.threads = face.threads;
            analysis::Outputs outputs = analysis::explore(request, o->delivery.destination());
            // explore.html joins the folder's set (a study's report stays whole beside it); its
            // inputs are the model or the study and the summary.json the designs came from.
            std::vector<std::filesystem::path> inputs = modelInputs(o->model, o->mod);
            inputs.insert(inputs.end(), outputs.inputs.begin(), outputs.inputs.end());
            int failed = 0;
            const auto transaction =
                beginOutputs(face, o->delivery, {"explore", outputs.folder, {}, inputs, "", true}, failed);
            if (failed != 0) return failed;
            return deliver(face, o->delivery, transaction.get(), std::move(outputs));
          }};
}

}  // namespace gearopt::cli
