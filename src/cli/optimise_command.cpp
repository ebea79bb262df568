// `gearopt optimise STUDY` and `gearopt report STUDY`: the tip-relief search of a study (the Pareto
// front for two objectives; src/analysis/optimise.hpp) and the comparison of its optima
// (src/analysis/comparison.hpp). Under MPI every rank runs them alike; rank 0 speaks and writes.
#include <filesystem>
#include <memory>

#include <CLI/CLI.hpp>

#include "optim/objective.hpp"
#include "src/analysis/comparison.hpp"
#include "src/analysis/optimise.hpp"
#include "src/cli/commands.hpp"
#include "src/cli/progress.hpp"

namespace gearopt::cli {

namespace {

struct StudyOptions {
  std::string study;               // STUDY
  study::StudyOverrides overrides;  // --algorithm, --objective, --max-evals, --seed
  Delivery delivery;
  std::optional<unsigned> threads;  // --threads N
};

CLI::App* addStudyCommand(CLI::App& app, StudyOptions& o, const std::string& name, const std::string& what,
                          const std::string& studyHelp) {
  CLI::App* command = app.add_subcommand(name, what);
  command->add_option("STUDY", o.study, studyHelp)->required()->type_name("FILE");
  return command;
}

void addRest(CLI::App* command, StudyOptions& o, const std::string& budgetHelp, const std::string& seedHelp) {
  command->add_option("--max-evals", o.overrides.maxEvaluations, budgetHelp)->type_name("N")->check(strictNumber());
  command->add_option("--seed", o.overrides.seed, seedHelp)->type_name("S")->check(strictNumber());
  addDelivery(command, o.delivery);
  addThreadsOption(command, o.threads);
}

// Loads the study and runs `job` with the signal handlers and the status line in place.
template <typename Job>
int runStudy(Face& face, const std::string& command, const StudyOptions& o, Job&& job) {
  analysis::Destination destination = o.delivery.destination();
  study::Study s = study::loadStudy(o.study, o.overrides);
  if (destination.folder.empty()) destination.folder = std::filesystem::path("results") / s.name;
  int failed = 0;
  const auto transaction = beginOutputs(
      face, o.delivery, {command, destination.folder, {}, studyInputs(s), "summary.json", false}, failed);
  if (failed != 0) return failed;
  const InterruptScope interrupt;
  ProgressLine line(face.err, face.ranks.root() && progressWanted(o.delivery.quiet));
  analysis::Outputs outputs = job(std::move(s), o.threads.value_or(face.threads), destination, progressOf(line, face),
                                  interrupt.flag());
  line.clear();
  return deliver(face, o.delivery, transaction.get(), std::move(outputs), &interrupt);
}

}  // namespace

Command optimiseCommand(CLI::App& app) {
  auto o = std::make_shared<StudyOptions>();
  CLI::App* command =
      addStudyCommand(app, *o, "optimise",
                      "Search the tip relief (start roll angle and amount, per gear) that minimises a study's objective",
                      "Study file (configs/studies/*.yaml), naming the model and the search");
  command->alias("optimize");
  command->add_option("--algorithm", o->overrides.algorithm,
                      "Override the study's algorithm: direct-l, crs2-lm, mlsl-lds, isres, esch, bobyqa, cobyla, "
                      "neldermead, sbplx, or A+B (A polished by the local B), e.g. esch+bobyqa")
      ->type_name("A[+B]");
  command->add_option("--objective", o->overrides.objective,
                      "Override the study's objective: " + optim::objectiveNames())
      ->type_name("NAME");
  addRest(command, *o, "Evaluation budget of each search (one per shape combination)",
          "Random seed of the stochastic algorithms (same seed, same result)");
  return {command, [o](Face& face) {
            return runStudy(face, "optimise", *o, [](study::Study s, unsigned threads, const analysis::Destination& d,
                                                     const analysis::ProgressFn& progress, analysis::StopFlag stop) {
              return analysis::optimiseStudy({std::move(s), threads}, d, progress, stop);
            });
          },
          true};
}

Command reportCommand(CLI::App& app) {
  auto o = std::make_shared<StudyOptions>();
  CLI::App* command = addStudyCommand(
      app, *o, "report",
      "Compare the unmodified gears, the static optimum (min PTP STE at the design torque) and the dynamic optimum "
      "(min of the max dynamic factor over the speed band): table, curves, HTML and Markdown report",
      "Study file (configs/studies/*.yaml), naming the model, bands and searches");
  addRest(command, *o, "Evaluation budget of every search (each static shape search and the dynamic search)",
          "Random seed of every search (same seed, same result)");
  return {command, [o](Face& face) {
            return runStudy(face, "report", *o, [](study::Study s, unsigned threads, const analysis::Destination& d,
                                                   const analysis::ProgressFn& progress, analysis::StopFlag stop) {
              return analysis::comparisonOutputs(analysis::compareDesigns({std::move(s), threads}, progress, stop), d);
            });
          },
          true};
}

}  // namespace gearopt::cli
