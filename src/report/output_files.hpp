// All-or-nothing output: a run computes everything first, then writes each file under a
// temporary name in its target folder and renames it into place, so a failed run leaves no
// partial or stale-looking results.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace gearopt::report {

struct OutputFile {
  std::filesystem::path path;
  std::string content;
};

// A file or folder could not be written (exit code 2: the user chose the place).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Creates the folders, writes every file to a temporary sibling, then renames them all into
// place. On any failure the temporary files are removed and OutputError is thrown; files already
// renamed stay (each rename is atomic).
void writeFiles(const std::vector<OutputFile>& files);

}  // namespace gearopt::report
