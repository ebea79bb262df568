#include "src/report/build_info.hpp"

namespace gearopt::report {

void addBuildInfo(nlohmann::ordered_json& run) {
  run["gearopt_version"] = GEAROPT_VERSION;
  run["git_commit"] = gitCommit();
  nlohmann::ordered_json dependencies = nlohmann::ordered_json::object();
  for (const auto& [name, version] : dependencyVersions()) dependencies[name] = version;
  run["dependencies"] = dependencies;
}

std::string versionText() {
  std::string text = std::string("gearopt ") + GEAROPT_VERSION + "\ncommit " + gitCommit() + "\nbuilt with";
  const auto& versions = dependencyVersions();
  for (std::size_t i = 0; i < versions.size(); ++i) {
    text += (i == 0 ? " " : ", ") + versions[i].first + " " + versions[i].second;
  }
  return text;
}

}  // namespace gearopt::report
