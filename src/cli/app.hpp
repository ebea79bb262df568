// The `gearopt` command line (CLI11): subcommands, options, help, version, exit codes.
#pragma once

#include <iosfwd>

namespace gearopt::cli {

// Parses the arguments and runs the chosen subcommand; returns the exit code (docs/contract.md:
// 0 ok, 2 bad input or usage, 3 numerical failure, 130/143 interrupted). `threads`: the default
// thread count (GEAROPT_THREADS; 0 = all CPUs).
int run(int argc, const char* const* argv, std::ostream& out, std::ostream& err, unsigned threads = 0);

}  // namespace gearopt::cli
