// `gearopt fit-profile CHART`: digitised profile charts (.MOD or CSV) fitted into smooth
// modifications per gear (src/analysis/fit_profile.hpp); with --write-model, a model that uses them.
#include <filesystem>
#include <memory>

#include <CLI/CLI.hpp>

#include "src/analysis/fit_profile.hpp"
#include "src/cli/commands.hpp"

namespace gearopt::cli {

namespace {

struct FitOptions {
  analysis::FitRequest request;
  Delivery delivery;
};

// The options that name one of a few choices: the request's field, the choices, the help text.
struct Choice {
  const char* option;
  std::string analysis::FitRequest::*field;
  const char* type;
  std::vector<std::string> choices;
  const char* help;
};

const Choice kChoices[] = {
    {"--shape", &analysis::FitRequest::shape, "SHAPE", {"tip-root", "spline", "auto"},
     "tip-root (tip and root relief: start, amount, exponent 1..3 each), spline (natural cubic smoothing spline) or "
     "auto (the lower BIC of both); default tip-root"},
    {"--loss", &analysis::FitRequest::loss, "LOSS", {"huber", "cauchy", "none"},
     "Robust loss against mis-digitised points: cauchy (default), huber or none (plain least squares)"},
    {"--x", &analysis::FitRequest::x, "AXIS", {"roll_angle_deg", "roll_length_mm", "roll_length_in", "diameter_mm", "diameter_in"},
     "Abscissa of a chart without a header: roll_angle_deg (default), roll_length_mm, roll_length_in (along the line "
     "of action from the base circle), diameter_mm or diameter_in"},
    {"--y", &analysis::FitRequest::y, "COLUMN", {"deviation_in", "deviation_mm", "deviation_um", "deviation_m"},
     "Deviation column of a chart without a header: deviation_in, deviation_mm, deviation_um or deviation_m"},
    {"--gear", &analysis::FitRequest::gear, "GEAR", {"pinion", "gear"},
     "The gear of a chart without a gear column: pinion (default) or gear"},
    {"--delimiter", &analysis::FitRequest::delimiter, "SEP", {",", ";", "tab", "comma", "semicolon"},
     "CSV separator: ',', ';' or tab (default: detected; ';' and tab allow decimal commas)"},
    {"--sign", &analysis::FitRequest::sign, "SIGN", {"removed-positive", "removed-negative"},
     "How the chart signs removed material (relief): removed-positive (GearOpt's and DANST's convention, the "
     "default) or removed-negative (as measuring machines usually plot it)"},
};

}  // namespace

Command fitProfileCommand(CLI::App& app) {
  auto o = std::make_shared<FitOptions>();
  analysis::FitRequest& r = o->request;
  CLI::App* command = app.add_subcommand(
      "fit-profile",
      "Fit digitised profile charts (DANST-PC .MOD or CSV) into smooth fitted modifications, per gear: tip and root "
      "relief (Ceres, robust loss, several starts, covariance) or a smoothing spline");
  command->add_option("CHART", r.chart,
                      "Profile chart: a DANST-PC .MOD file (deviations in in after its scale factors) or a .csv/.tsv "
                      "with a header gear,tooth,roll_angle_deg,deviation_<in|mm|um|m>,weight (gear, tooth, weight "
                      "optional; abscissa also roll_length_mm|in or diameter_mm|in), or two header-less columns x,y")
      ->required()
      ->type_name("FILE");
  for (const Choice& c : kChoices) {
    command->add_option(c.option, r.*c.field, c.help)->check(CLI::IsMember(c.choices))->type_name(c.type);
  }
  command->add_option("--loss-scale", r.lossScale,
                      "Residual scale of the robust loss, in the chart's deviation unit; default 2.385 (cauchy) or "
                      "1.345 (huber) × a robust noise σ of a plain fit")
      ->type_name("X")
      ->check(strictNumber());
  command->add_option("--columns", r.columns,
                      "The file's own column names: x=NAME,y=NAME (abscissa and deviation) and optionally gear=, "
                      "tooth=, weight=; other columns are ignored. --x and --y give the named columns' axis and unit "
                      "unless their names say it (roll_angle_deg, Diameter [mm], Deviation [um])")
      ->type_name("MAP");
  command->add_option("--model", r.model,
                      "The gear system the chart belongs to: its base radii turn roll lengths and diameters into roll "
                      "angles (--write-model serves too)")
      ->type_name("MODEL");
  command->add_option("--write-model", r.writeModel,
                      "Write DIR/<model-stem>-fitted.yaml: MODEL with the fitted modification (and its parameters' "
                      "covariance) in place of each fitted gear's own, and compare the static PTP STE of both at the "
                      "model's torque")
      ->type_name("MODEL");
  addDelivery(command, o->delivery,
              {"Write the results as JSON (SI units) to PATH; '-' = standard output, the summary then goes to standard "
               "error",
               "Folder for the CSV files (default results/<chart-stem>/fit-profile/)", "Do not print the summary"});
  return {command, [o](Face& face) {
            analysis::Destination destination = o->delivery.destination();
            const analysis::FitRequest& request = o->request;
            if (destination.folder.empty()) {
              destination.folder =
                  std::filesystem::path("results") / std::filesystem::path(request.chart).stem() / "fit-profile";
            }
            std::vector<std::filesystem::path> inputs{request.chart};
            for (const std::string& m : {request.model, request.writeModel}) {
              if (m.empty()) continue;
              for (auto& p : modelInputs(m, "")) inputs.push_back(std::move(p));
            }
            int failed = 0;
            const auto transaction =
                beginOutputs(face, o->delivery, {"fit-profile", destination.folder, {}, inputs, "", false}, failed);
            if (failed != 0) return failed;
            return deliver(face, o->delivery, transaction.get(),
                           analysis::fitOutputs(analysis::fitProfile(o->request, destination), destination));
          }};
}

}  // namespace gearopt::cli
