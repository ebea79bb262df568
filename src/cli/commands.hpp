// The subcommands of the command line, one face each (src/cli/*_command.cpp): each adds its
// subcommand and options to the app and returns what runs it (app.cpp lists them).
#pragma once

#include "src/cli/face.hpp"

namespace gearopt::cli {

Command staticCommand(CLI::App& app);
Command harrisCommand(CLI::App& app);
Command dynamicCommand(CLI::App& app);
Command sweepCommand(CLI::App& app);
Command bifurcationCommand(CLI::App& app);
Command convertCommand(CLI::App& app);
Command optimiseCommand(CLI::App& app);
Command fitProfileCommand(CLI::App& app);
Command reportCommand(CLI::App& app);
Command mapCommand(CLI::App& app);
Command exploreCommand(CLI::App& app);

}  // namespace gearopt::cli
