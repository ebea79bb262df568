#include "src/io/overrides.hpp"

#include <cmath>
#include <cstdio>
#include <optional>
#include <utility>

#include "src/io/numbers.hpp"
#include "src/io/input_files.hpp"
#include "src/io/schema.hpp"
#include "src/io/units.hpp"

namespace gearopt::io {

namespace {

// Keys that replace another when given (the pair are alternatives).
const std::vector<std::pair<std::string, std::string>>& supersedes() {
  static const std::vector<std::pair<std::string, std::string>> pairs = [] {
    std::vector<std::pair<std::string, std::string>> list;
    for (const auto gear : kGearNames) {
      const std::string p = "modification." + std::string(gear) + ".";
      // The four ways to state where relief starts: one replaces the others.
      const char* starts[] = {"start_percent", "start_roll_deg", "start_diameter", "start_length"};
      for (const char* given : starts) {
        for (const char* replaced : starts) {
          if (given != replaced) list.emplace_back(p + given, p + replaced);
        }
      }
    }
    list.emplace_back("mesh.center_distance_extension", "mesh.center_distance_code");
    // A given centre distance decides the backlash, and replaces the legacy way of stating it.
    for (const char* replaced : {"mesh.backlash", "mesh.center_distance_code", "mesh.center_distance_extension"}) {
      list.emplace_back("mesh.center_distance", replaced);
      list.emplace_back(replaced, "mesh.center_distance");
    }
    return list;
  }();
  return pairs;
}

std::string sectionOf(std::string_view key) {
  const auto dot = key.rfind('.');
  return dot == std::string_view::npos ? std::string() : std::string(key.substr(0, dot));
}

std::string knownKeys(std::string_view key) {
  // Offer the keys of the deepest section the user got right.
  std::string section = sectionOf(key);
  while (!section.empty() && !isSection(section)) section = sectionOf(section);
  std::string list;
  for (const auto& child : sectionChildren(section)) {
    list += (list.empty() ? "" : ", ") + (section.empty() ? child : section + "." + child);
  }
  return list;
}

// The SI suffix of the JSON documents for a quantity (docs/contract.md), or none.
std::optional<std::string_view> siSuffix(Quantity quantity) {
  switch (quantity) {
    case Quantity::Length:
    case Quantity::Deviation:
    case Quantity::Module: return "_m";
    case Quantity::Pressure: return "_Pa";
    case Quantity::Torque: return "_Nm";
    case Quantity::Inertia: return "_kg_m2";
    case Quantity::TorsionalStiffness: return "_Nm_per_rad";
    case Quantity::Viscosity: return "_Pa_s";
    default: return std::nullopt;
  }
}

// `key` as an SI-suffixed name of a schema key: the key and its spec, or none.
std::optional<std::pair<std::string, const KeySpec*>> siKey(std::string_view key) {
  for (const auto& spec : modelKeys()) {
    if (spec.kind != ValueKind::Real) continue;
    const auto suffix = siSuffix(spec.quantity);
    if (!suffix) continue;
    // A key that names its own unit (lubricant_viscosity_cp) drops it for the SI one.
    std::string base = spec.key;
    if (spec.quantity == Quantity::Viscosity && base.ends_with("_cp")) base.resize(base.size() - 3);
    if (key == base + std::string(*suffix)) return std::make_pair(spec.key, &spec);
  }
  return std::nullopt;
}

}  // namespace

void applyOverride(ModelTree& tree, std::string_view assignment) {
  Origin origin;
  origin.option = "--set " + std::string(assignment);
  const auto equals = assignment.find('=');
  if (equals == std::string_view::npos) {
    tree.problems.push_back({origin, problemText(assignment, "(missing)", "no '=' in the option", "KEY=VALUE")});
    return;
  }
  const std::string key(trim(assignment.substr(0, equals)));
  const std::string value(trim(assignment.substr(equals + 1)));
  const KeySpec* spec = key.find('[') == std::string::npos ? findKey(key) : nullptr;
  if (!spec) {
    if (const auto si = siKey(key)) {
      // An SI value for a key of the model's units: converted, then set like any other.
      const auto units = parseUnitSystem(tree.text("units"));
      const auto number = parseReal(value);
      if (!number || !std::isfinite(*number)) {
        tree.problems.push_back({origin, problemText(key, value, "not a number",
                                                     "a number in SI (" + std::string(*siSuffix(si->second->quantity)).substr(1) +
                                                         ") for " + si->first)});
        return;
      }
      if (!units) {
        tree.problems.push_back({origin, problemText(key, value, "the model states no unit system to convert into",
                                                     "units: english, si or metric in the model")});
        return;
      }
      char text[32];
      std::snprintf(text, sizeof text, "%.15g", *number / siFactor(si->second->quantity, *units));
      applyOverride(tree, si->first + "=" + text);
      // Messages about the value name what the user wrote.
      tree.setOrigin(si->first, origin);
      return;
    }
    tree.problems.push_back({origin, problemText(key, value, "unknown key", "one of " + knownKeys(key))});
    return;
  }
  if (key == "units") {
    tree.problems.push_back({origin, problemText(key, value, "the unit system cannot be changed with --set",
                                                 "values in the model's own units, " + tree.text("units"))});
    return;
  }
  for (const auto& [given, dropped] : supersedes()) {
    if (given == key) tree.erase(dropped);
  }
  // The new value is checked afresh even if the file's value was already reported.
  tree.reported.erase(key);
  if (!isListKind(spec->kind)) {
    tree.setScalar(key, value, origin);
    return;
  }
  YAML::Node points;
  if (yamlDepth(value).depth > kMaxYamlDepth) {
    tree.problems.push_back({origin, problemText(key, excerpt(value), "nested too deep to read",
                                                 "a list like [[5, 0.0004], [30, 0]]")});
    return;
  }
  try {
    points = YAML::Load(value);
  } catch (const YAML::Exception&) {
  }
  if (!points.IsSequence()) {
    tree.problems.push_back({origin, problemText(key, value, "not a list",
                                                 spec->kind == ValueKind::Points ? "a list like [[5, 0.0004], [30, 0]]"
                                                                                 : expectedText(*spec, UnitSystem::English))});
    return;
  }
  tree.erase(key);
  tree.setNode(key, points, origin);
  for (std::size_t i = 0; i < points.size(); ++i) tree.setOrigin(key + "[" + std::to_string(i) + "]", origin);
}

void applyOverrides(ModelTree& tree, const std::vector<std::string>& assignments) {
  for (const auto& assignment : assignments) applyOverride(tree, assignment);
}

}  // namespace gearopt::io
