#include "src/cli/app.hpp"

#include <algorithm>
#include <sstream>

#include <CLI/CLI.hpp>

#include "models/errors.hpp"
#include "src/cli/commands.hpp"
#include "src/io/input_files.hpp"
#include "src/io/numbers.hpp"
#include "src/parallel/batch.hpp"
#include "src/report/build_info.hpp"

namespace gearopt::cli {

int run(int argc, const char* const* argv, std::ostream& out, std::ostream& err, unsigned threads) {
  CLI::App app{"GearOpt: static and dynamic analysis of spur gear pairs, a re-implementation of NASA's DANST.\n"
               "Option values are in the model's unit system: torque in lb·in for english models, "
               "N·m for si and metric ones; "
               "speeds in rpm.",
               "gearopt"};
  app.set_version_flag("--version", report::versionText());
  app.require_subcommand(1);
  // A new command: its face (src/cli/NAME_command.cpp) and one line here.
  const std::vector<Command> commands = {staticCommand(app),   harrisCommand(app),     dynamicCommand(app),
                                         sweepCommand(app),    convertCommand(app),    optimiseCommand(app),
                                         fitProfileCommand(app), reportCommand(app),   mapCommand(app),
                                         exploreCommand(app),    bifurcationCommand(app)};
  // Paths and values reach the JSON: an argument that is not UTF-8 is refused before anything runs.
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg(argv[i]);
    if (!io::invalidUtf8(arg)) continue;
    const std::string_view before = i > 1 ? std::string_view(argv[i - 1]) : std::string_view();
    const std::string named = before.rfind("--", 0) == 0 ? std::string(before) + " " + io::excerpt(arg)
                                                          : "argument " + std::to_string(i) + " (" + io::excerpt(arg) + ")";
    try {
      io::requireUtf8(arg, named);
    } catch (const InputError& error) {
      err << error.what() << "\n";
      return kBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // --help and --version arrive here too, with exit code 0.
    return app.exit(error, out, err) == 0 ? kOk : kBadInput;
  }
  if (const auto problem = parallel::launcherProblem(parallel::mpiBuild(), parallel::launcherInfo())) {
    err << "gearopt: " << *problem << "\n";
    return kBadInput;
  }
  const parallel::MpiScope mpi;
  const auto chosen = std::find_if(commands.begin(), commands.end(), [](const Command& c) { return c.app->parsed(); });
  const parallel::Ranks ranks = parallel::ranks();
  // Only some split their work across ranks; the others would run whole on every rank, each
  // writing the same files.
  if (ranks.size > 1 && !chosen->acrossRanks) {
    if (ranks.root()) {
      err << "gearopt: " << chosen->app->get_name() << " runs as one process, not as " << ranks.size
          << " MPI ranks (expected map, sweep, optimise or report under mpirun or srun)\n";
    }
    return kBadInput;
  }
  // Under MPI only rank 0 speaks and writes; every rank ends with rank 0's exit code.
  std::ostringstream silent;
  Face face{out, ranks.root() ? err : silent, threads, ranks};
  return parallel::shareExitCode(guarded(face.err, chosen->app->get_name(), [&] { return chosen->run(face); }));
}

}  // namespace gearopt::cli
