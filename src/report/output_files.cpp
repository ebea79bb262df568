#include "src/report/output_files.hpp"

#include <fstream>
#include <system_error>
#include <unistd.h>

namespace gearopt::report {

namespace {

std::filesystem::path temporaryName(const std::filesystem::path& path) {
  std::string name = ".";
  name += path.filename().string();
  name += ".tmp-";
  name += std::to_string(::getpid());
  return path.parent_path() / name;
}

void removeAll(const std::vector<std::filesystem::path>& paths) {
  std::error_code ignored;
  for (const auto& p : paths) std::filesystem::remove(p, ignored);
}

}  // namespace

void writeFiles(const std::vector<OutputFile>& files) {
  std::vector<std::filesystem::path> temporaries;
  try {
    for (const auto& file : files) {
      std::error_code error;
      const auto folder = file.path.parent_path();
      if (!folder.empty() && !std::filesystem::create_directories(folder, error) && error) {
        throw OutputError(folder.string() + ": cannot create the folder: " + error.message());
      }
      const auto temporary = temporaryName(file.path);
      temporaries.push_back(temporary);
      std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
      out << file.content;
      out.close();
      if (!out) throw OutputError(file.path.string() + ": cannot write the file");
    }
    for (std::size_t i = 0; i < files.size(); ++i) {
      std::error_code error;
      std::filesystem::rename(temporaries[i], files[i].path, error);
      if (error) throw OutputError(files[i].path.string() + ": cannot write the file: " + error.message());
    }
  } catch (...) {
    removeAll(temporaries);
    throw;
  }
}

}  // namespace gearopt::report
