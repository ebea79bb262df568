// All-or-nothing output: a run computes everything first, then writes each file under a
// temporary name in its target folder and renames it into place, so a failed run leaves no
// partial or stale-looking results.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "models/errors.hpp"

namespace gearopt::report {

struct OutputFile {
  std::filesystem::path path;
  std::string content;
};

// Creates the folders, writes every file to a temporary sibling, then renames them all into
// place. On any failure the temporary files are removed and OutputError (models/errors.hpp) is thrown; files already
// renamed stay (each rename is atomic).
void writeFiles(const std::vector<OutputFile>& files);

}  // namespace gearopt::report
