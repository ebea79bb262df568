// What every command's face shares (src/cli/*_command.cpp): a face parses its options, builds the
// computation's request, calls the computation (src/analysis) and delivers its outputs — the
// files all or nothing, the summary, the JSON at --json, the contract's exit codes. A new command
// is one computation and one such file, registered in app.cpp.
#pragma once

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "src/analysis/analysis.hpp"
#include "src/analysis/static.hpp"
#include "src/cli/interrupt.hpp"
#include "src/cli/progress.hpp"
#include "src/io/model_loader.hpp"
#include "src/parallel/batch.hpp"
#include "src/io/signals.hpp"
#include "src/report/output_files.hpp"
#include "src/report/plots.hpp"
#include "src/study/study_config.hpp"

namespace CLI {
class App;
class Validator;
}

namespace gearopt::cli {

// docs/contract.md exit codes (1 is an internal error, a bug: not in the contract's list).
// kNotBuilt: the command needs a part this build does not have (explore without its WebAssembly module).
enum ExitCode : int { kOk = 0, kInternalError = 1, kBadInput = 2, kNumericalFailure = 3, kNotBuilt = 4 };

// What a command's face gets from the command line.
struct Face {
  std::ostream& out;
  std::ostream& err;     // standard error on MPI rank 0, silent on the others
  unsigned threads = 0;  // GEAROPT_THREADS (0: all CPUs); a command's --threads overrides it
  parallel::Ranks ranks;
};

// A subcommand and what runs it once parsed; `acrossRanks` when it splits its work across MPI
// ranks (the others run as one process).
struct Command {
  CLI::App* app = nullptr;
  std::function<int(Face&)> run;
  bool acrossRanks = false;
};

// --json, --out, --quiet and --wait-lock: where a command delivers.
struct Delivery {
  std::string json;  // --json PATH ("-" = standard output); empty = none
  std::string out;   // --out DIR; empty = the job's default folder
  bool quiet = false;
  double waitLock = 0.0;  // --wait-lock SECONDS: for another run's lock on the folder
  analysis::Destination destination() const;
};

// The check of every numeric option: a plain decimal number (io::parseReal), so that an empty value
// (--torque "") or hex (--torque 0x10) is refused instead of read as the default or as 16.
const CLI::Validator& strictNumber();

// The run's output transaction (docs/contract.md "Outputs land whole"), begun before the
// computation: every output path checked, the folder locked, what killed runs left recovered.
struct OutputRequest {
  std::string command;                        // "sweep"
  std::filesystem::path folder;               // the results folder; empty: none (convert without --out)
  std::vector<report::PlannedFile> files;     // files named by options (--write-model's, convert's YAML)
  std::vector<std::filesystem::path> inputs;  // the run's input files: never written over
  // The folder's own copy of the JSON document (map.json, summary.json), which --json may name;
  // any other --json inside the folder must end in .json (the rest are the command's own files).
  std::string ownDocument;
  bool addToSet = false;  // report::OutputPlan::addToSet (explore.html beside a report)
};
// Begins the transaction of `request` with the delivery's --json and --wait-lock: on MPI rank 0
// alone (the others get null), and every rank learns the outcome, so that no rank waits in a
// collective for one that gave up. `failed` is 0, or the exit code of the failure already reported.
std::unique_ptr<report::OutputTransaction> beginOutputs(Face& face, const Delivery& delivery,
                                                        const OutputRequest& request, int& failed);
// The input files of a model command: MODEL, --mod, and the .MOD beside a legacy model.
std::vector<std::filesystem::path> modelInputs(const std::string& model, const std::string& mod);
// The input files of a study command: the study and its model (with the .MOD beside it).
std::vector<std::filesystem::path> studyInputs(const study::Study& study);

// The options of the commands that take a MODEL.
struct ModelOptions {
  std::string model;              // MODEL
  std::vector<std::string> sets;  // --set KEY=VALUE
  std::string mod;                // --mod FILE
  std::optional<std::string> plots;  // --plots all|none|LIST (analysis commands)
  Delivery delivery;
  io::LoadOptions loadOptions() const;  // --set, --mod
  io::LoadedModel load() const;
};

// MODEL, --json, --out, --quiet, --set, --mod and (`analysis`: commands that write results, not
// convert) --plots.
void addModelOptions(CLI::App* command, ModelOptions& options, bool analysis);
// --json, --out and --quiet of the commands without a MODEL (optimise, report, map, fit-profile),
// with their help texts.
struct DeliveryHelp {
  std::string json = "Also write the JSON summary (SI units) to PATH; '-' = standard output, the summary then goes to "
                     "standard error";
  std::string out = "Output folder (default results/<study-name>/)";
  std::string quiet = "Print neither progress nor the summary";
};
void addDelivery(CLI::App* command, Delivery& delivery, const DeliveryHelp& help = {});
// --wait-lock SECONDS of every command that writes files (part of addModelOptions and addDelivery).
void addWaitLockOption(CLI::App* command, double& seconds);
// --threads N (1 to 1024) of the commands that run in parallel.
void addThreadsOption(CLI::App* command, std::optional<unsigned>& threads);

// The status line on a terminal (not with --quiet, not on ranks other than 0), and the started
// marker: with GEAROPT_STARTED_FILE=PATH in the environment, PATH (PATH.RANK under several MPI
// ranks) is created at the computation's first progress, its signal handlers installed — what
// tests wait for instead of sleeping (docs/testing.md). Empty when neither is wanted, so that the
// computation formats nothing.
analysis::ProgressFn progressOf(ProgressLine& line, const Face& face);

// Delivers through the run's transaction `transaction` (begun before the computation): the files
// (the JSON among them unless it goes to standard output) written and published together (the
// manifest marks an interrupted run), then the summary (to standard error when the JSON goes to
// standard output; not with --quiet), each write checked, then the message. Nothing when the
// document is null but the message (the transaction then leaves the folder as it was). On ranks
// other than 0 nothing at all. Returns the exit code: 0, or for an interrupted computation 130
// after SIGINT and 143 after SIGTERM (or another rank's signal), the message's "interrupted"
// naming the signal; a signal that came after the computation had completed (while the charts
// were drawn) makes the run interrupted too.
int deliver(Face& face, const Delivery& delivery, report::OutputTransaction* transaction, analysis::Outputs outputs,
            const InterruptScope* interrupt = nullptr);

// What a model command's computation gets: the model, the charts --plots asked for (checked
// before the computation), where the outputs go, and for an interruptible command the status line
// and the stop flag of its signal handlers.
struct ModelJob {
  const io::LoadedModel& model;
  const report::PlotSelection& plots;
  const analysis::Destination& destination;
  analysis::ProgressFn progress;
  analysis::StopFlag stop = nullptr;
};

// A model command `job`: loads the model, checks --plots, begins the outputs in its folder (--out
// or results/<model-stem>/<job>/), runs `compute(job)` → Outputs (with the signal handlers and the
// status line when `interruptible`) and delivers.
template <typename Compute>
int runModelCommand(Face& face, const std::string& job, const ModelOptions& options, bool interruptible,
                    Compute&& compute);

// Runs a command and turns its failures into the contract's messages and exit codes: InputError
// and OutputError → 2, NumericalFailure → 3, the explorer's assets missing → 4, a failing batch item (a bug) → 1 named by the
// command, anything else → 1 (a bug).
int guarded(std::ostream& err, const std::string& command, const std::function<int()>& body);

// ---- runModelCommand ----------------------------------------------------------------------------

template <typename Compute>
int runModelCommand(Face& face, const std::string& job, const ModelOptions& options, bool interruptible,
                    Compute&& compute) {
  analysis::Destination destination = options.delivery.destination();
  const io::LoadedModel model = options.load();
  // Before the computation, so that a bad --plots name fails at once.
  const report::PlotSelection plots = report::plotSelection(model.system, options.plots);
  destination.folder = analysis::modelFolder(options.model, job, destination);
  int failed = 0;
  const auto transaction = beginOutputs(
      face, options.delivery, {job, destination.folder, {}, modelInputs(options.model, options.mod), "", false}, failed);
  if (failed != 0) return failed;
  if (!interruptible) {
    signals::throwIfReceived("before the computation");
    return deliver(face, options.delivery, transaction.get(), compute(ModelJob{model, plots, destination, {}, nullptr}));
  }
  const InterruptScope interrupt;
  ProgressLine line(face.err, face.ranks.root() && progressWanted(options.delivery.quiet));
  analysis::Outputs outputs = compute(ModelJob{model, plots, destination, progressOf(line, face), interrupt.flag()});
  line.clear();
  return deliver(face, options.delivery, transaction.get(), std::move(outputs), &interrupt);
}

}  // namespace gearopt::cli
