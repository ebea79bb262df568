// gearopt: the command-line front end (src/cli).
#include <cstdlib>
#include <iostream>
#include <string>

#include "src/cli/app.hpp"

int main(int argc, char** argv) {
  // GEAROPT_THREADS=N: the threads of speed surveys and batch objectives (default all cores).
  unsigned threads = 0;
  if (const char* value = std::getenv("GEAROPT_THREADS"); value && *value) {
    char* end = nullptr;
    const long n = std::strtol(value, &end, 10);
    if (*end != '\0' || n < 1 || n > 1024) {
      std::cerr << "GEAROPT_THREADS=" << value << ": not a thread count (expected an integer 1 to 1024)\n";
      return 2;
    }
    threads = static_cast<unsigned>(n);
  }
  return gearopt::cli::run(argc, argv, std::cout, std::cerr, threads);
}
