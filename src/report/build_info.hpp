// What a build records about itself: the git commit it was built from and the versions of the
// libraries it was built against. The values are generated at build time by cmake/build_info.cmake
// (the list of libraries is GEAROPT_DEPENDENCY_VERSIONS in CMakeLists.txt, the one place to add
// one); `gearopt --version` and every JSON "run" section show them.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace gearopt::report {

// `git describe --always --dirty` of the source tree at build time; "unknown" without git.
const char* gitCommit();

// {library, version} in CMakeLists.txt's order; "unknown" where CMake found no version.
const std::vector<std::pair<std::string, std::string>>& dependencyVersions();

// Adds gearopt_version, git_commit and dependencies to a JSON "run" object.
void addBuildInfo(nlohmann::ordered_json& run);

// What `gearopt --version` prints: the version, the commit and the libraries' versions.
std::string versionText();

}  // namespace gearopt::report
