#include "src/analysis/analysis.hpp"

#include "models/dynamic_analysis.hpp"
#include "src/parallel/batch.hpp"
#include "src/report/build_info.hpp"

namespace gearopt::analysis {

namespace fs = std::filesystem;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

std::string absolutePath(const fs::path& path) {
  std::error_code error;
  const auto full = fs::absolute(path, error);
  return (error ? path : full).lexically_normal().string();
}

unsigned threadCount(unsigned threads) { return threads > 0 ? threads : defaultThreadCount(); }

Json runHead(const Destination& destination, unsigned threads) {
  Json run;
  run["seconds"] = secondsSince(destination.start);
  run["threads"] = threadCount(threads);  // may differ between runs; results do not depend on it
  return run;
}

void addJsonPath(Json& run, const Destination& destination) {
  if (!destination.json.empty() && destination.json != "-") run["json_path"] = absolutePath(destination.json);
}

Json studyRunRecord(const Destination& destination, unsigned threads, const fs::path& study, const fs::path& folder) {
  Json run = runHead(destination, threads);
  run["ranks"] = parallel::ranks().size;  // MPI ranks the work went across
  report::addBuildInfo(run);
  run["study_path"] = absolutePath(study);
  run["out_dir"] = absolutePath(folder);
  addJsonPath(run, destination);
  return run;
}

}  // namespace gearopt::analysis
