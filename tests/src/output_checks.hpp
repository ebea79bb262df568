// What a reader of a results folder checks (docs/contract.md "Outputs land whole"): the manifest
// run.json lists every file with its size and SHA-256, and the folder holds those files and
// nothing else of gearopt's (no staging folder, no lock file, no temporary).
#pragma once

#include <filesystem>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "src/report/sha256.hpp"
#include "tests/src/test_support.hpp"

namespace gearopt::testing {

// Every entry under `folder`, hidden ones included, relative to it.
inline std::set<std::string> entriesUnder(const std::filesystem::path& folder) {
  std::set<std::string> names;
  std::error_code error;
  for (auto it = std::filesystem::recursive_directory_iterator(folder, error);
       it != std::filesystem::recursive_directory_iterator(); it.increment(error)) {
    if (it->is_regular_file() || it->is_directory()) {
      names.insert(std::filesystem::relative(it->path(), folder).generic_string());
    }
  }
  return names;
}

// Entries whose names say they are gearopt's unfinished work: staging folders, lock files,
// temporaries (its own and an earlier gearopt's), chart scratch files.
inline std::set<std::string> temporariesUnder(const std::filesystem::path& folder) {
  std::set<std::string> found;
  for (const auto& name : entriesUnder(folder)) {
    const std::string leaf = std::filesystem::path(name).filename().string();
    if (leaf.find(".gearopt") != std::string::npos || leaf.find("gearopt-chart-") != std::string::npos ||
        leaf.find(".tmp") != std::string::npos) {
      found.insert(name);
    }
  }
  return found;
}

// The folder holds exactly one consistent set: its manifest's files, with their sizes and
// checksums, and nothing else. `listed` receives the names.
inline ::testing::AssertionResult oneConsistentSet(const std::filesystem::path& folder, std::set<std::string>* listed = nullptr) {
  if (!std::filesystem::exists(folder / "run.json")) return ::testing::AssertionFailure() << folder << ": no run.json";
  const nlohmann::json m = nlohmann::json::parse(readFile(folder / "run.json"), nullptr, false);
  if (!m.is_object() || m.value("gearopt_manifest", 0) != 1) {
    return ::testing::AssertionFailure() << folder << "/run.json: not a manifest";
  }
  std::set<std::string> expected{"run.json"};
  for (const auto& f : m["files"]) {
    const std::string name = f["name"];
    expected.insert(name);
    for (auto p = std::filesystem::path(name).parent_path(); !p.empty(); p = p.parent_path()) {
      expected.insert(p.generic_string());
    }
    const std::string content = readFile(folder / name);
    if (content.size() != f["bytes"].get<std::size_t>() || report::sha256Hex(content) != f["sha256"]) {
      return ::testing::AssertionFailure() << folder << "/" << name << ": not the manifest's size or checksum";
    }
  }
  const std::set<std::string> present = entriesUnder(folder);
  if (present != expected) {
    std::string extra, missing;
    for (const auto& p : present) {
      if (!expected.count(p)) extra += " " + p;
    }
    for (const auto& e : expected) {
      if (!present.count(e)) missing += " " + e;
    }
    return ::testing::AssertionFailure() << folder << ": not the manifest's set; extra:" << extra
                                         << "; missing:" << missing;
  }
  if (listed) *listed = expected;
  return ::testing::AssertionSuccess();
}

}  // namespace gearopt::testing
