// `gearopt dynamic MODEL` and `gearopt sweep MODEL`: the steady state at one speed and a speed
// survey (src/analysis/dynamic.hpp).
#include <memory>

#include <CLI/CLI.hpp>

#include "src/analysis/dynamic.hpp"
#include "src/cli/commands.hpp"

namespace gearopt::cli {

namespace {

const char* const kTorqueHelp =
    "Pinion torque (lb·in for english models, N·m for si and metric ones); default operating.torque";

struct DynamicOptions {
  ModelOptions model;
  analysis::DynamicRequest request;
};

struct SweepOptions {
  ModelOptions model;
  analysis::SweepRequest request;
  std::string factor = "manual";    // --factor manual|applied
  std::optional<unsigned> threads;  // --threads N
  std::string direction = "survey";  // --direction survey|up|down|both
};

}  // namespace

Command dynamicCommand(CLI::App& app) {
  auto o = std::make_shared<DynamicOptions>();
  CLI::App* command = app.add_subcommand(
      "dynamic", "Steady-state dynamic response at one speed (4-DOF torsional model): dynamic tooth loads and factor, "
                 "dynamic transmission error, contact loss, dynamic fillet stress, friction, spectra");
  addModelOptions(command, o->model, true);
  command->add_option("--rpm", o->request.rpm, "Pinion speed (rpm); default operating.rpm_start")
      ->type_name("R")
      ->check(strictNumber());
  command->add_option("--torque", o->request.torque, kTorqueHelp)->check(strictNumber());
  command->add_flag("--strict", o->request.strict,
                    "Exit with 3 (writing nothing) when the motion reaches no orbit of up to 8 mesh periods; without it "
                    "such a speed is reported with its window statistics, flagged");
  command->add_flag("--portrait", o->request.portrait,
                    "Also write the phase portrait (DTE against its rate) and the Poincaré section (the DTE once per "
                    "mesh period) after the steady state: portrait.csv, poincare.csv, the phase_portrait chart");
  command->add_option("--periods", o->request.portraitPeriods, "With --portrait: the mesh periods recorded (default 32)")
      ->type_name("N")
      ->check(strictNumber());
  return {command, [o](Face& face) {
            o->request.threads = face.threads;
            return runModelCommand(face, "dynamic", o->model, false, [&](const ModelJob& job) {
              return analysis::dynamicOutputs(job.model, o->model.model, analysis::runDynamic(job.model, o->request),
                                              o->request, job.plots, job.destination);
            });
          }};
}

Command sweepCommand(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* command = app.add_subcommand(
      "sweep", "Speed survey: dynamic factor, peak tooth loads and contact loss from --from to --to by --step "
               "(speeds computed in parallel on all cores)");
  addModelOptions(command, o->model, true);
  analysis::SweepRequest& r = o->request;
  command->add_option("--from", r.from, "First pinion speed (rpm); default operating.rpm_start")->type_name("R1")->check(strictNumber());
  command->add_option("--to", r.to, "Last pinion speed (rpm); default operating.rpm_end")->type_name("R2")->check(strictNumber());
  command->add_option("--step", r.step, "Speed increment (rpm); default operating.rpm_step")->type_name("S")->check(strictNumber());
  command->add_option("--direction", o->direction,
                      "survey (default: every speed solved on its own, in parallel), or a continuation sweep, each "
                      "speed from the previous one's end state: up, down or both (both directions, and the jumps "
                      "between them: sweep_up.csv, sweep_down.csv, jumps.csv, dte_rms_up_down chart)")
      ->type_name("survey|up|down|both");
  command->add_flag("--ratio", r.ratio,
                    "--from, --to and --step are frequency ratios ω_m/ω_n (mesh frequency over the gear-pair mode, "
                    "the drive train's mode whose strain energy sits most in the mesh) instead of rpm");
  command->add_option("--torque", r.torque, kTorqueHelp)->check(strictNumber());
  command->add_option("--samples", r.samples,
                      "For a model with a fitted covariance (fit-profile --write-model): the dynamic factor's spread "
                      "over N samples of it at each speed")
      ->type_name("N")
      ->check(strictNumber());
  command->add_flag("--strict", r.strict,
                    "Exit with 3 (writing nothing) when any speed reaches no orbit of up to 8 mesh periods; without it "
                    "those speeds are reported with their window statistics, flagged");
  command->add_flag("!--no-refine", r.refine,
                    "Do not add speeds around resonance speeds between the survey's speeds and around sharp peaks");
  command->add_option("--factor", o->factor,
                      "Which dynamic factor the survey chart shows: manual (max dynamic / max static tooth load, the "
                      "manual's 1/Kv; default) or applied (max dynamic tooth load / transmitted load W)")
      ->type_name("manual|applied");
  addThreadsOption(command, o->threads);
  return {command, [o](Face& face) {
            o->request.threads = o->threads.value_or(face.threads);
            o->request.factor = report::parseSurveyFactor(o->factor, "--factor");
            o->request.mode = analysis::parseSweepMode(o->direction, "--direction");
            return runModelCommand(face, "sweep", o->model, true, [&](const ModelJob& job) {
              const analysis::SweepRun run = analysis::runSweep(job.model, o->request, job.progress, job.stop);
              return analysis::sweepOutputs(job.model, o->model.model, run, o->request, job.plots, job.destination);
            });
          },
          true};
}

}  // namespace gearopt::cli
