#include "src/io/unit_conversion.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "src/io/fitted_covariance.hpp"
#include "src/io/numbers.hpp"
#include "src/io/schema.hpp"
#include "src/io/units.hpp"

namespace gearopt::io {

namespace {

// A converted value as a person would write it: 15 significant digits (0.001 in is 25.4 µm, not
// 25.400000000000002), a relative change of at most 5e-16, far inside the 1e-12 the round trip
// promises; then the shortest text of that double.
std::string convertedText(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.15g", value);
  return formatReal(parseReal(text).value_or(value));
}

class Converter {
 public:
  Converter(ModelTree& tree, UnitSystem from, UnitSystem to) : tree_(tree), from_(from), to_(to) {}

  void run() {
    for (const KeySpec& spec : modelKeys()) {
      if (!tree_.has(spec.key)) continue;
      switch (spec.kind) {
        case ValueKind::Real:
          // The cutter's pitch changes key between english and the others; a bevel's module is in
          // mm in every system (its factor is 1).
          if ((spec.quantity == Quantity::DiametralPitch || spec.quantity == Quantity::Module) &&
              spec.key.rfind("cutter.", 0) == 0) {
            pitch(spec);
          } else {
            scalar(spec.key, factor(spec.quantity));
          }
          break;
        case ValueKind::Points:
          points(spec.key, factor(spec.quantity));
          break;
        case ValueKind::Matrix:
          if (spec.quantity == Quantity::None) {
            covariance(spec.key);
          } else {
            grid(spec.key, factor(spec.quantity));
          }
          break;
        case ValueKind::Numbers:
          grid(spec.key, factor(spec.quantity));
          break;
        default:
          break;
      }
    }
    tree_.setScalar("units", std::string(unitSystemName(to_)), origin("units"));
  }

 private:
  // Value in `to` = value in `from` × factor.
  double factor(Quantity q) const { return q == Quantity::None ? 1.0 : siFactor(q, from_) / siFactor(q, to_); }

  Origin origin(const std::string& key) const {
    const Origin* own = tree_.originOf(key);
    return own ? *own : tree_.locate(key);
  }

  void scalar(const std::string& key, double f) {
    if (f == 1.0) return;  // same unit: keep the text as written
    const auto value = parseReal(tree_.text(key));
    if (value) tree_.setScalar(key, convertedText(*value * f), origin(key));
  }

  // english models give the diametral pitch P in 1/in, si and metric ones the module in mm.
  void pitch(const KeySpec& spec) {
    const bool toEnglish = to_ == UnitSystem::English;
    const bool isPitch = spec.quantity == Quantity::DiametralPitch;
    if (isPitch != toEnglish) {
      const std::string other = isPitch ? "cutter.module" : "cutter.diametral_pitch";
      const auto value = parseReal(tree_.text(spec.key));
      if (!value || *value == 0.0 || tree_.has(other)) return;  // left for the validator to report
      const Origin where = origin(spec.key);
      tree_.erase(spec.key);
      tree_.setScalar(other, convertedText(kMetresPerInch * 1e3 / *value), where);
    }
  }

  // [roll angle deg, deviation] pairs: the angle is in degrees in every system.
  void points(const std::string& key, double f) {
    if (f == 1.0) return;
    YAML::Node list = tree_.find(key);
    if (!list.IsSequence()) return;
    YAML::Node converted(YAML::NodeType::Sequence);
    for (const auto& item : list) {
      YAML::Node copy = YAML::Clone(item);
      if (item.IsSequence() && item.size() == 2 && item[1].IsScalar()) {
        if (const auto value = parseReal(item[1].Scalar())) copy[1] = convertedText(*value * f);
      }
      converted.push_back(copy);
    }
    tree_.setNode(key, converted, origin(key));
  }

  // A list of numbers, or of rows of numbers, all in one quantity.
  void grid(const std::string& key, double f) {
    if (f == 1.0) return;
    const YAML::Node list = tree_.find(key);
    if (!list.IsSequence()) return;
    const auto scaled = [&](const YAML::Node& item) {
      YAML::Node copy = YAML::Clone(item);
      if (item.IsScalar()) {
        if (const auto value = parseReal(item.Scalar())) copy = convertedText(*value * f);
      } else if (item.IsSequence()) {
        for (std::size_t j = 0; j < item.size(); ++j) {
          if (!item[j].IsScalar()) continue;
          if (const auto value = parseReal(item[j].Scalar())) copy[j] = convertedText(*value * f);
        }
      }
      return copy;
    };
    YAML::Node converted(YAML::NodeType::Sequence);
    for (const auto& item : list) converted.push_back(scaled(item));
    tree_.setNode(key, converted, origin(key));
  }

  // Entry (i, j) of a covariance scales by the factors of parameters i and j.
  void covariance(const std::string& key) {
    const std::string prefix = key.substr(0, key.size() - std::string("matrix").size());
    const YAML::Node names = tree_.find(prefix + "parameters");
    const YAML::Node rows = tree_.find(key);
    if (!names.IsSequence() || !rows.IsSequence() || rows.size() != names.size()) return;
    std::vector<double> f;
    for (const auto& name : names) {
      if (!name.IsScalar()) return;
      f.push_back(fittedParameterSiFactor(name.Scalar(), from_) / fittedParameterSiFactor(name.Scalar(), to_));
    }
    YAML::Node converted(YAML::NodeType::Sequence);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      YAML::Node row = YAML::Clone(rows[i]);
      if (rows[i].IsSequence() && rows[i].size() == f.size()) {
        for (std::size_t j = 0; j < f.size(); ++j) {
          if (!rows[i][j].IsScalar()) continue;
          if (const auto value = parseReal(rows[i][j].Scalar())) row[j] = convertedText(*value * f[i] * f[j]);
        }
      }
      converted.push_back(row);
    }
    tree_.setNode(key, converted, origin(key));
  }

  ModelTree& tree_;
  UnitSystem from_;
  UnitSystem to_;
};

}  // namespace

ModelTree convertUnits(const ModelTree& tree, UnitSystem to) {
  ModelTree result = tree.clone();
  const auto from = parseUnitSystem(tree.text("units"));
  if (!from || *from == to) return result;
  Converter(result, *from, to).run();
  return result;
}

}  // namespace gearopt::io
