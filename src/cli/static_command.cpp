// `gearopt static MODEL` and `gearopt harris MODEL --torques …`: the static solution at one torque
// (src/analysis/static.hpp) and at a family of them.
#include <memory>

#include <CLI/CLI.hpp>

#include "src/analysis/static.hpp"
#include "src/cli/commands.hpp"

namespace gearopt::cli {

namespace {

struct StaticOptions {
  ModelOptions model;
  analysis::StaticRequest request;
};

struct HarrisOptions {
  ModelOptions model;
  analysis::HarrisRequest request;
};

}  // namespace

Command staticCommand(CLI::App& app) {
  auto o = std::make_shared<StaticOptions>();
  CLI::App* command = app.add_subcommand(
      "static", "Geometry, contact ratio, mesh stiffness, load sharing, static transmission error over the mesh "
                "cycle, fillet stress and natural frequencies");
  addModelOptions(command, o->model, true);
  command->add_option("--torque", o->request.torque,
                      "Pinion torque (lb·in for english models, N·m for si and metric ones); default operating.torque")
      ->check(strictNumber());
  command->add_option("--samples", o->request.samples,
                      "For a model with a fitted covariance (fit-profile --write-model): the PTP STE's spread over N "
                      "samples of it")
      ->type_name("N")
      ->check(strictNumber());
  return {command, [o](Face& face) {
            o->request.threads = face.threads;
            return runModelCommand(face, "static", o->model, false, [&](const ModelJob& job) {
              return analysis::staticOutputs(job.model, o->model.model, analysis::runStatic(job.model, o->request),
                                             o->request, job.plots, job.destination);
            });
          }};
}

Command harrisCommand(CLI::App& app) {
  auto o = std::make_shared<HarrisOptions>();
  CLI::App* command = app.add_subcommand(
      "harris", "Static transmission error curves and their peak-to-peak value for a family of torques (Harris map)");
  addModelOptions(command, o->model, true);
  command->add_option("--torques", o->request.torques,
                      "Pinion torques, comma-separated (lb·in for english models, N·m for si and metric ones)")
      ->delimiter(',')
      ->required()
      ->type_name("T1,T2,...")
      ->check(strictNumber());
  return {command, [o](Face& face) {
            o->request.threads = face.threads;
            // Interruptible between torques (SIGINT 130, SIGTERM 143): the torques completed are
            // written, marked interrupted.
            return runModelCommand(face, "harris", o->model, true, [&](const ModelJob& job) {
              const analysis::HarrisRun run = analysis::runHarris(job.model, o->request, job.progress, job.stop);
              return analysis::harrisOutputs(job.model, o->model.model, run, o->request, job.plots, job.destination);
            });
          }};
}

}  // namespace gearopt::cli
