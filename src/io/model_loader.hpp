// Loading a model file: detect its format, read it (and its .MOD profile), apply --set and
// --mod, validate, convert to SI.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "src/io/input_files.hpp"
#include "src/io/model_tree.hpp"
#include "models/gear_system.hpp"

namespace gearopt::io {

struct LoadOptions {
  std::vector<std::string> overrides;           // --set KEY=VALUE arguments, applied in order
  std::optional<std::filesystem::path> modFile;  // --mod FILE: the digitised profiles
};

// YAML for .yaml/.yml (any case); otherwise legacy if the text has the 50-line layout, else YAML.
ModelFormat detectFormat(const std::filesystem::path& file, std::string_view text);

// The file's text ('-': standard input), bounded and checked as readInputFile does; throws
// InputError ("FILE: cannot read: …", "FILE: too large …", "FILE:LINE: not UTF-8 …").
std::string readTextFile(const std::filesystem::path& file, InputKind kind);

// Reads the model into a tree: the file; for a legacy Imod = 4 without --mod, the .MOD beside
// it; then the --set overrides; then --mod FILE for every gear whose type is digitised. Content
// problems are collected in tree.problems (buildGearSystem throws them); only an unreadable
// model file throws here.
ModelTree readModelTree(const std::filesystem::path& file, const LoadOptions& options = {});

struct LoadedModel {
  ModelTree tree;      // kept for messages about later failures (ModelError) and for convert
  GearSystem system;   // SI
};

// readModelTree + buildGearSystem: throws InputError listing every problem.
LoadedModel loadModel(const std::filesystem::path& file, const LoadOptions& options = {});

}  // namespace gearopt::io
