// What every command's face shares (src/cli/*_command.cpp): a face parses its options, builds the
// computation's request, calls the computation (src/analysis) and delivers its outputs — the
// files all or nothing, the summary, the JSON at --json, the contract's exit codes. A new command
// is one computation and one such file, registered in app.cpp.
#pragma once

#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "src/analysis/analysis.hpp"
#include "src/cli/interrupt.hpp"
#include "src/cli/progress.hpp"
#include "src/io/model_loader.hpp"
#include "src/parallel/batch.hpp"
#include "src/report/plots.hpp"

namespace CLI {
class App;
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

// --json, --out and --quiet: where a command delivers.
struct Delivery {
  std::string json;  // --json PATH ("-" = standard output); empty = none
  std::string out;   // --out DIR; empty = the job's default folder
  bool quiet = false;
  analysis::Destination destination() const;
};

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
// --threads N (1 to 1024) of the commands that run in parallel.
void addThreadsOption(CLI::App* command, std::optional<unsigned>& threads);

// The status line on a terminal (not with --quiet, not on ranks other than 0), and the started
// marker: with GEAROPT_STARTED_FILE=PATH in the environment, PATH (PATH.RANK under several MPI
// ranks) is created at the computation's first progress, its signal handlers installed — what
// tests wait for instead of sleeping (docs/testing.md). Empty when neither is wanted, so that the
// computation formats nothing.
analysis::ProgressFn progressOf(ProgressLine& line, const Face& face);

// Delivers: the files (the JSON among them unless it goes to standard output) all or nothing,
// then the summary (to standard error when the JSON goes to standard output; not with --quiet),
// then the message. Nothing when the document is null but the message. On ranks other than 0
// nothing at all. Returns the exit code: 0, or for an interrupted computation 130 after SIGINT and
// 143 after SIGTERM (or another rank's signal), the message's "interrupted" naming the signal.
int deliver(Face& face, const Delivery& delivery, analysis::Outputs outputs, const InterruptScope* interrupt = nullptr);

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

// A model command: loads the model, checks --plots, runs `compute(job)` → Outputs (with the
// signal handlers and the status line when `interruptible`) and delivers.
template <typename Compute>
int runModelCommand(Face& face, const ModelOptions& options, bool interruptible, Compute&& compute);

// Runs a command and turns its failures into the contract's messages and exit codes: InputError
// and OutputError → 2, NumericalFailure → 3, the explorer's assets missing → 4, a failing batch item (a bug) → 1 named by the
// command, anything else → 1 (a bug).
int guarded(std::ostream& err, const std::string& command, const std::function<int()>& body);

// ---- runModelCommand ----------------------------------------------------------------------------

template <typename Compute>
int runModelCommand(Face& face, const ModelOptions& options, bool interruptible, Compute&& compute) {
  const analysis::Destination destination = options.delivery.destination();
  const io::LoadedModel model = options.load();
  // Before the computation, so that a bad --plots name fails at once.
  const report::PlotSelection plots = report::plotSelection(model.system, options.plots);
  if (!interruptible) return deliver(face, options.delivery, compute(ModelJob{model, plots, destination, {}, nullptr}));
  const InterruptScope interrupt;
  ProgressLine line(face.err, face.ranks.root() && progressWanted(options.delivery.quiet));
  analysis::Outputs outputs = compute(ModelJob{model, plots, destination, progressOf(line, face), interrupt.flag()});
  line.clear();
  return deliver(face, options.delivery, std::move(outputs), &interrupt);
}

}  // namespace gearopt::cli
