#include "src/io/yaml_reader.hpp"

#include <map>

#include "src/io/input_files.hpp"
#include "src/io/schema.hpp"

namespace gearopt::io {

namespace {

class YamlReader {
 public:
  explicit YamlReader(ModelTree& tree) : tree_(tree) {}

  void read(std::string_view text) {
    YAML::Node root;
    if (const YamlDepth d = yamlDepth(text); d.depth > kMaxYamlDepth) {
      tree_.problems.push_back({lineOrigin(d.line), yamlDepthText(d)});
      tree_.readable = false;
      return;
    }
    try {
      root = YAML::Load(std::string(text));
    } catch (const YAML::Exception& error) {
      tree_.problems.push_back({origin(error.mark), "YAML syntax error: " + error.msg});
      tree_.readable = false;
      return;
    }
    if (!root.IsDefined() || root.IsNull()) {
      tree_.problems.push_back({lineOrigin(1), problemText("model", "(empty)", "the file holds no keys",
                                                           "a YAML map with units, cutter, pinion, gear, ...")});
      tree_.readable = false;
      return;
    }
    if (!root.IsMap()) {
      tree_.problems.push_back({origin(root.Mark()), problemText("model", valueText(root), "not a map of keys",
                                                                 "a YAML map with units, cutter, pinion, gear, ...")});
      tree_.readable = false;
      return;
    }
    walk(root, "");
  }

 private:
  Origin lineOrigin(int line) const {
    Origin o;
    o.file = tree_.source;
    o.line = line;
    return o;
  }
  Origin origin(const YAML::Mark& mark) const { return lineOrigin(mark.is_null() ? 1 : mark.line + 1); }

  void problem(const YAML::Mark& mark, std::string text) { tree_.problems.push_back({origin(mark), std::move(text)}); }

  std::string childList(const std::string& section) const {
    std::string list;
    for (const auto& child : sectionChildren(section)) list += (list.empty() ? "" : ", ") + child;
    return list;
  }

  void walk(const YAML::Node& map, const std::string& section) {
    std::map<std::string, int> seen;
    for (const auto& entry : map) {
      const YAML::Node& keyNode = entry.first;
      const YAML::Node& value = entry.second;
      const std::string name = keyNode.IsScalar() ? keyNode.Scalar() : valueText(keyNode);
      const std::string path = section.empty() ? name : section + "." + name;
      const int line = keyNode.Mark().line + 1;
      if (const auto first = seen.find(name); first != seen.end()) {
        problem(keyNode.Mark(), problemText(path, valueText(value), "given twice",
                                            "each key once; the first is at line " + std::to_string(first->second)));
        continue;
      }
      seen.emplace(name, line);
      // One name per level: "cutter.teeth:" at the top or "points[0]:" is no key of the schema (it
      // would slip past the duplicate check).
      const bool oneName = name.find_first_of(".[") == std::string::npos;
      if (oneName && isSection(path)) {
        readSection(path, keyNode, value);
      } else if (const KeySpec* spec = findKey(path); oneName && spec && keyNode.IsScalar()) {
        readValue(*spec, keyNode, value);
      } else {
        problem(keyNode.Mark(), problemText(path, valueText(value), "unknown key",
                                            "one of " + childList(section)));
      }
    }
  }

  void readSection(const std::string& path, const YAML::Node& keyNode, const YAML::Node& value) {
    tree_.setOrigin(path, origin(keyNode.Mark()));
    if (value.IsNull()) return;  // "pinion:" alone: every key takes its default
    // A section with a `name` key may be given by its name alone: `material: case-hardened-MQ`.
    if (const KeySpec* named = findKey(path + ".name"); named && value.IsScalar()) {
      readValue(*named, keyNode, value);
      return;
    }
    if (!value.IsMap()) {
      problem(keyNode.Mark(), problemText(path, valueText(value), "a section must be a map of keys",
                                          "keys among " + childList(path)));
      return;
    }
    walk(value, path);
  }

  void readValue(const KeySpec& spec, const YAML::Node& keyNode, const YAML::Node& value) {
    const Origin at = origin(keyNode.Mark());
    if (isListKind(spec.kind)) {
      if (!value.IsSequence()) {
        problem(keyNode.Mark(), problemText(spec.key, valueText(value), "not a list",
                                            spec.kind == ValueKind::Points ? "a list of [roll_deg, deviation] pairs"
                                                                           : expectedText(spec, UnitSystem::English)));
        tree_.reported.insert(spec.key);
        return;
      }
      tree_.setNode(spec.key, YAML::Clone(value), at);
      for (std::size_t i = 0; i < value.size(); ++i) {
        tree_.setOrigin(spec.key + "[" + std::to_string(i) + "]", origin(value[i].Mark()));
      }
      return;
    }
    if (value.IsNull()) {
      tree_.setScalar(spec.key, "", at);
    } else if (value.IsScalar()) {
      tree_.setScalar(spec.key, value.Scalar(), at);
    } else {
      problem(keyNode.Mark(), problemText(spec.key, valueText(value), "not a single value", ""));
      tree_.reported.insert(spec.key);
    }
  }

  ModelTree& tree_;
};

}  // namespace

ModelTree parseYamlModel(std::string_view text, const std::string& fileName) {
  ModelTree tree;
  tree.format = ModelFormat::Yaml;
  tree.source = fileName;
  YamlReader(tree).read(text);
  return tree;
}

}  // namespace gearopt::io
