#include "src/io/model_tree.hpp"

#include "src/io/input_files.hpp"
#include "src/io/schema.hpp"

namespace gearopt::io {

namespace {

std::vector<std::string> splitKey(std::string_view key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    parts.emplace_back(key.substr(start, dot - start));
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return parts;
}

// The enclosing path of a key: "a.b.points[3]" → "a.b.points" → "a.b" → "a" → "".
std::string parentPath(std::string_view key) {
  if (!key.empty() && key.back() == ']') return std::string(key.substr(0, key.rfind('[')));
  const auto dot = key.rfind('.');
  return dot == std::string_view::npos ? std::string() : std::string(key.substr(0, dot));
}

}  // namespace

std::string Origin::where() const {
  if (!option.empty()) return option;
  if (line > 0) return file + ":" + std::to_string(line);
  return file;
}

ModelTree::ModelTree() : root_(YAML::NodeType::Map) {}

ModelTree ModelTree::clone() const {
  ModelTree copy;
  copy.format = format;
  copy.source = source;
  copy.problems = problems;
  copy.reported = reported;
  copy.readable = readable;
  copy.root_ = YAML::Clone(root_);
  copy.origins_ = origins_;
  return copy;
}

YAML::Node ModelTree::find(std::string_view key) const {
  // Walk with const nodes: operator[] on a non-const node would insert the missing keys.
  const YAML::Node& root = root_;
  YAML::Node node;
  node.reset(root);
  for (const auto& part : splitKey(key)) {
    // "points[3]" is item 3 of the sequence "points".
    const auto bracket = part.find('[');
    const std::string name = part.substr(0, bracket);
    if (!node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node& parent = node;
    const YAML::Node child = parent[name];
    if (!child.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    node.reset(child);
    if (bracket != std::string::npos) {
      const std::size_t index = std::stoul(part.substr(bracket + 1));
      if (!node.IsSequence() || index >= node.size()) return YAML::Node(YAML::NodeType::Undefined);
      const YAML::Node& sequence = node;
      const YAML::Node item = sequence[index];
      node.reset(item);
    }
  }
  return node;
}

std::string ModelTree::text(std::string_view key) const {
  const YAML::Node node = find(key);
  return node.IsScalar() ? node.Scalar() : std::string();
}

void ModelTree::setNode(std::string_view key, YAML::Node value, Origin origin) {
  const auto parts = splitKey(key);
  YAML::Node node;
  node.reset(root_);
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node child = node[parts[i]];
    if (!child.IsMap()) child = YAML::Node(YAML::NodeType::Map);
    node.reset(child);
  }
  node[parts.back()] = value;
  setOrigin(key, std::move(origin));
}

void ModelTree::setScalar(std::string_view key, std::string text, Origin origin) {
  setNode(key, YAML::Node(std::move(text)), std::move(origin));
}

void ModelTree::erase(std::string_view key) {
  const auto dot = key.rfind('.');
  YAML::Node parent = dot == std::string_view::npos ? root_ : find(key.substr(0, dot));
  if (parent.IsMap()) parent.remove(std::string(key.substr(dot == std::string_view::npos ? 0 : dot + 1)));
  // Drop the key's origin and those of anything below it (point indices).
  const std::string k(key);
  for (auto it = origins_.begin(); it != origins_.end();) {
    const std::string& name = it->first;
    const bool below = name.size() > k.size() && name.compare(0, k.size(), k) == 0 &&
                       (name[k.size()] == '.' || name[k.size()] == '[');
    it = (name == k || below) ? origins_.erase(it) : std::next(it);
  }
}

const Origin* ModelTree::originOf(std::string_view key) const {
  const auto it = origins_.find(key);
  return it == origins_.end() ? nullptr : &it->second;
}

Origin ModelTree::locate(std::string_view key) const {
  for (std::string path(key); !path.empty(); path = parentPath(path)) {
    if (const Origin* origin = originOf(path)) return *origin;
  }
  Origin whole;
  whole.file = source;
  whole.legacy = format == ModelFormat::Legacy;
  return whole;
}

void ModelTree::forgetLines() {
  for (auto& entry : origins_) {
    if (entry.second.file == source) entry.second.line = 0;
  }
  for (auto& problem : problems) {
    if (problem.origin.file == source) problem.origin.line = 0;
  }
}

void ModelTree::setOrigin(std::string_view key, Origin origin) {
  origins_.insert_or_assign(std::string(key), std::move(origin));
}

namespace {
constexpr std::size_t kQuotedLimit = 60;  // bytes of a quoted key or value: a path, a point, a short text
}  // namespace

std::string valueText(const YAML::Node& node) {
  if (!node.IsDefined()) return "(missing)";
  if (node.IsNull()) return "(empty)";
  if (node.IsScalar()) return node.Scalar().empty() ? "(empty)" : node.Scalar();
  if (node.IsSequence()) {
    // A point: "[5, 0.00039]"; a list of points: its size.
    bool flat = true;
    for (const auto& item : node) flat = flat && item.IsScalar();
    if (!flat) return "(" + std::to_string(node.size()) + (node.size() == 1 ? " point)" : " points)");
    std::string text = "[";
    for (std::size_t i = 0; i < node.size(); ++i) text += (i ? ", " : "") + node[i].Scalar();
    return text + "]";
  }
  return "(a map)";
}

std::string fieldLabel(std::string_view key, const Origin& origin) {
  std::string label(key);
  if (origin.legacy) {
    if (const KeySpec* spec = findKey(key); spec && !spec->legacyName.empty()) {
      label += " (" + spec->legacyName + ")";
    }
  }
  return label;
}

std::string problemText(std::string_view field, std::string_view value, std::string_view what,
                        std::string_view expected) {
  // The field and the value may be any file's content (a study's model: naming /etc/passwd):
  // quoted as short excerpts.
  std::string text = excerpt(field, kQuotedLimit) + " = " + excerpt(value, kQuotedLimit) + ": " + std::string(what);
  if (!expected.empty()) text += " (expected " + std::string(expected) + ")";
  return text;
}

Problem problemAt(const ModelTree& tree, std::string_view key, std::string_view what,
                  std::string_view expected) {
  Problem problem;
  problem.origin = tree.locate(key);
  // A value located at a legacy line is named with its DANST-PC name only if it came from there.
  const Origin* own = tree.originOf(key);
  Origin labelOrigin = own ? *own : Origin{};
  problem.text = problemText(fieldLabel(key, labelOrigin), valueText(tree.find(key)), what, expected);
  return problem;
}

}  // namespace gearopt::io
