// gearopt: the command-line front end (src/cli).
#include <iostream>

#include "src/cli/app.hpp"

int main(int argc, char** argv) { return gearopt::cli::run(argc, argv, std::cout, std::cerr); }
