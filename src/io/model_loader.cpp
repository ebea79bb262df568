#include "src/io/model_loader.hpp"

#include <array>
#include <cctype>

#include "models/errors.hpp"
#include "src/io/digitised_profile.hpp"
#include "src/io/input_files.hpp"
#include "src/io/legacy_reader.hpp"
#include "src/io/overrides.hpp"
#include "src/io/schema.hpp"
#include "src/io/system_builder.hpp"
#include "src/io/yaml_reader.hpp"

namespace gearopt::io {

namespace {

std::string lowerExtension(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::array<bool, 2> digitisedGears(const ModelTree& tree) {
  std::array<bool, 2> digitised{};
  for (int g = 0; g < 2; ++g) {
    digitised[static_cast<std::size_t>(g)] =
        tree.text("modification." + std::string(kGearNames[g]) + ".type") == "digitised";
  }
  return digitised;
}

// A legacy Imod = 4 model carries its profile in STEM.MOD beside it.
void readSiblingProfile(const std::filesystem::path& file, ModelTree& tree) {
  const auto digitised = digitisedGears(tree);
  if (!digitised[0] && !digitised[1]) return;
  const std::string typeKey = digitised[0] ? "modification.pinion.type" : "modification.gear.type";
  const auto profile = findDigitisedProfile(file);
  if (!profile) {
    Problem problem = problemAt(tree, typeKey, "no digitised profile file beside the model",
                                file.stem().string() + ".MOD in " +
                                    (file.has_parent_path() ? file.parent_path().string() : std::string(".")) +
                                    ", or --mod FILE");
    tree.problems.push_back(problem);
    for (int g = 0; g < 2; ++g) {
      if (digitised[static_cast<std::size_t>(g)]) {
        tree.reported.insert("modification." + std::string(kGearNames[g]) + ".points");
      }
    }
    return;
  }
  readDigitisedProfile(readTextFile(*profile, InputKind::Profile), profile->string(), digitised, tree);
}

void readOptionProfile(const std::filesystem::path& modFile, ModelTree& tree) {
  Origin option;
  option.option = "--mod " + modFile.string();
  const auto digitised = digitisedGears(tree);
  if (!digitised[0] && !digitised[1]) {
    tree.problems.push_back({option, problemText("modification.{pinion,gear}.type", "(not digitised)",
                                                 "no gear has a digitised modification to read",
                                                 "type digitised (Imod = 4) for the gears the file describes")});
    return;
  }
  std::string text;
  try {
    text = readInputFile(modFile, InputKind::Profile);
  } catch (const InputError& error) {
    // "FILE: cannot read: …" under the option's name.
    std::string message = error.what();
    const std::string prefix = modFile.string() + ": ";
    if (message.rfind(prefix, 0) == 0) message.erase(0, prefix.size());
    tree.problems.push_back({option, message});
    return;
  }
  readDigitisedProfile(text, modFile.string(), digitised, tree);
}

}  // namespace

ModelFormat detectFormat(const std::filesystem::path& file, std::string_view text) {
  const std::string ext = lowerExtension(file);
  if (ext == ".yaml" || ext == ".yml") return ModelFormat::Yaml;
  return looksLikeLegacy(text) ? ModelFormat::Legacy : ModelFormat::Yaml;
}

std::string readTextFile(const std::filesystem::path& file, InputKind kind) { return readInputFile(file, kind); }

ModelTree readModelTree(const std::filesystem::path& file, const LoadOptions& options) {
  const std::string text = readTextFile(file, InputKind::Model);
  const std::string name = file == "-" ? "standard input" : file.string();
  ModelTree tree = detectFormat(file, text) == ModelFormat::Legacy ? parseLegacyModel(text, name)
                                                                   : parseYamlModel(text, name);
  if (tree.format == ModelFormat::Legacy && !options.modFile && file != "-") readSiblingProfile(file, tree);
  applyOverrides(tree, options.overrides);
  if (options.modFile) readOptionProfile(*options.modFile, tree);
  return tree;
}

LoadedModel loadModel(const std::filesystem::path& file, const LoadOptions& options) {
  ModelTree tree = readModelTree(file, options);
  GearSystem system = buildGearSystem(tree);
  return {std::move(tree), std::move(system)};
}

}  // namespace gearopt::io
