#include "src/io/profile_chart.hpp"
#include "src/io/chart_support.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <optional>

#include "models/errors.hpp"
#include "src/io/csv_records.hpp"
#include "src/io/digitised_profile.hpp"
#include "src/io/model_loader.hpp"
#include "src/io/model_tree.hpp"
#include "src/io/numbers.hpp"
#include "src/io/problem_list.hpp"
#include "src/io/schema.hpp"
#include "src/io/units.hpp"

namespace gearopt::io {

namespace chart {

std::string lower(std::string text) {
  for (auto& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

std::string trimmed(std::string_view text) {
  const auto begin = text.find_first_not_of(" \t");
  if (begin == std::string_view::npos) return {};
  const auto end = text.find_last_not_of(" \t");
  return std::string(text.substr(begin, end - begin + 1));
}

namespace {

// A unit as column names write it: µm and μm (micro sign or Greek mu) → um, ° → deg.
std::string unitSuffixOf(std::string unit) {
  for (const std::string mu : {"\u00b5", "\u03bc"}) {
    for (std::size_t at; (at = unit.find(mu)) != std::string::npos;) unit.replace(at, mu.size(), "u");
  }
  if (unit == "\u00b0" || unit == "degree" || unit == "degrees") return "deg";
  return unit;
}

}  // namespace

std::optional<std::string> bracketUnit(const std::string& cell) {
  const std::string t = trimmed(cell);
  if (t.size() < 3) return std::nullopt;
  const char close = t.back();
  const char open = close == ']' ? '[' : close == ')' ? '(' : '\0';
  const auto at = open ? t.rfind(open) : std::string::npos;
  if (at == std::string::npos) return std::nullopt;
  return unitSuffixOf(lower(trimmed(t.substr(at + 1, t.size() - at - 2))));
}

std::string canonicalColumn(const std::string& cell) {
  std::string t = lower(trimmed(cell));
  std::string unit;
  if (const auto u = bracketUnit(t)) {
    unit = *u;
    t = trimmed(t.substr(0, t.rfind(t.back() == ']' ? '[' : '(')));
  }
  std::string name;
  for (const char c : t) name += (c == ' ' || c == '-' || c == '\t') ? '_' : c;
  while (name.find("__") != std::string::npos) name.erase(name.find("__"), 1);
  return unit.empty() ? name : name + "_" + unit;
}

std::string pointsText(std::size_t n) { return "(" + std::to_string(n) + " point" + (n == 1 ? "" : "s") + ")"; }

const AxisInfo& axisInfo(ChartAxis axis) {
  for (const auto& a : kAxes) {
    if (a.axis == axis) return a;
  }
  return kAxes[0];
}

bool isDiameter(ChartAxis a) { return a == ChartAxis::DiameterMm || a == ChartAxis::DiameterIn; }

std::string axisUnit(ChartAxis a) {
  return a == ChartAxis::RollAngleDeg ? "deg" : (axisInfo(a).metres == 1e-3 ? "mm" : "in");
}

const DeviationUnit* deviationUnit(std::string_view column) {
  if (!column.starts_with("deviation_")) return nullptr;
  const std::string_view suffix = column.substr(10);
  for (const auto& u : kUnits) {
    if (suffix == u.suffix) return &u;
  }
  return nullptr;
}

std::optional<int> gearIndex(std::string_view name) {
  if (name == "pinion") return 0;
  if (name == "gear") return 1;
  return std::nullopt;
}

}  // namespace chart

namespace {

using namespace chart;

// ---- Axes and evaluation range ------------------------------------------------------------------

struct Converted {
  std::optional<double> rollDeg;
  std::string problem;  // why not
};

// x in `axis`'s unit to the gear's roll angle, deg.
Converted toRollDeg(ChartAxis axis, double x, double baseRadius) {
  if (axis == ChartAxis::RollAngleDeg) return {x, ""};
  const double metres = x * axisInfo(axis).metres;
  double roll = 0.0;
  if (isDiameter(axis)) {
    const double ratio = 0.5 * metres / baseRadius;
    if (!(ratio >= 1.0)) {
      return {std::nullopt, "inside the base circle (base diameter " +
                                formatNumber(2.0 * baseRadius / axisInfo(axis).metres) + " " + axisUnit(axis) + ")"};
    }
    roll = std::sqrt((ratio - 1.0) * (ratio + 1.0));  // tan of the pressure angle at the point
  } else {
    if (!(metres >= 0.0)) return {std::nullopt, "negative: before the base circle's tangent point"};
    roll = metres / baseRadius;
  }
  roll *= kDegPerRad;
  if (!std::isfinite(roll)) return {std::nullopt, "converts to a roll angle that is not finite"};
  return {roll, ""};
}

}  // namespace

std::optional<ChartAxis> parseChartAxis(std::string_view name) {
  for (const auto& a : kAxes) {
    if (name == a.name) return a.axis;
  }
  return std::nullopt;
}

std::string_view chartAxisName(ChartAxis axis) { return axisInfo(axis).name; }

std::optional<std::vector<std::pair<std::string, std::string>>> parseColumnMapping(std::string_view text,
                                                                                   std::string* problem) {
  std::vector<std::pair<std::string, std::string>> mapping;
  std::size_t from = 0;
  while (from <= text.size()) {
    const std::size_t comma = std::min(text.find(',', from), text.size());
    const std::string item = trimmed(text.substr(from, comma - from));
    const auto equals = item.find('=');
    const std::string role = equals == std::string::npos ? item : lower(trimmed(item.substr(0, equals)));
    const std::string name = equals == std::string::npos ? "" : trimmed(item.substr(equals + 1));
    const bool known = role == "x" || role == "y" || role == "gear" || role == "tooth" || role == "weight";
    const bool twice = std::any_of(mapping.begin(), mapping.end(), [&](const auto& m) { return m.first == role; });
    if (equals == std::string::npos || name.empty() || !known || twice) {
      if (problem) {
        *problem = "--columns " + std::string(text) + ": " + item + ": " +
                   (twice ? "a role given twice" : known || equals == std::string::npos ? "not ROLE=NAME" : "unknown role") +
                   " (expected x=NAME,y=NAME[,gear=NAME,tooth=NAME,weight=NAME], each role once)";
      }
      return std::nullopt;
    }
    mapping.emplace_back(role, name);
    from = comma + 1;
  }
  return mapping;
}

std::vector<ChartSample> GearChart::trace(int index) const {
  std::vector<ChartSample> result;
  for (const auto& p : points) {
    if (p.trace == index) result.push_back(p);
  }
  return result;
}

ProfileChart readProfileChart(const std::filesystem::path& file, const ChartReadOptions& options) {
  const std::string extension = lower(file.extension().string());
  if (extension == ".csv" || extension == ".tsv") return readCsv(file, options);
  return readMod(file, options);
}

void resolveProfileChart(ProfileChart& chart, const ChartResolveOptions& options) {
  ProblemList problems(chart.file);
  const auto needsRadius = [&](ChartAxis axis, int line, const std::string& field) {
    if (!axisNeedsBaseRadius(axis) || options.baseRadius) return false;
    problems.add(line, problemText(field, std::string(chartAxisName(axis)),
                                   std::string(isDiameter(axis) ? "a diameter" : "a roll length") +
                                       " needs the gear's base radius to become a roll angle",
                                   options.modelHint + ", the gear system the chart belongs to"));
    return true;
  };
  if (needsRadius(chart.axis, chart.headerLine, chart.dialect.header ? "header" : "--x")) problems.raise();
  for (auto& gear : chart.gears) {
    const std::string name(kGearNames[gear.gear]);
    const double rb = options.baseRadius ? (*options.baseRadius)[static_cast<std::size_t>(gear.gear)] : 0.0;
    const std::string axisName(chartAxisName(chart.axis));
    for (auto& p : gear.points) {
      const Converted c = toRollDeg(chart.axis, p.x, rb);
      if (!c.rollDeg) {
        problems.add(p.line, problemText(name + "." + axisName, formatNumber(p.x), c.problem,
                                         isDiameter(chart.axis) ? "a diameter at or outside the base circle"
                                                                : "a roll length ≥ 0"));
        continue;
      }
      p.rollDeg = *c.rollDeg;
    }
    if (gear.evaluation) {
      const EvaluationRange range = *gear.evaluation;
      const std::string field = name + ".evaluation_range";
      if (needsRadius(range.axis, range.line, field)) continue;
      const Converted from = toRollDeg(range.axis, range.from, rb), to = toRollDeg(range.axis, range.to, rb);
      if (!from.rollDeg || !to.rollDeg) {
        problems.add(range.line, problemText(field, formatNumber(!from.rollDeg ? range.from : range.to),
                                             !from.rollDeg ? from.problem : to.problem,
                                             "a range on the gear's involute"));
        continue;
      }
      gear.evaluation->fromRollDeg = *from.rollDeg;
      gear.evaluation->toRollDeg = *to.rollDeg;
      // In the chart's own axis the comparison is exact; in another, in roll angle.
      for (auto& p : gear.points) {
        p.evaluated = range.axis == chart.axis ? (p.x >= range.from && p.x <= range.to)
                                               : (p.rollDeg >= *from.rollDeg && p.rollDeg <= *to.rollDeg);
      }
    }
  }
  if (!problems.empty()) problems.raise();
  for (const auto& gear : chart.gears) {
    const std::string name(kGearNames[gear.gear]);
    const std::size_t traces = gear.teeth.size();
    // One pass: per trace its evaluated and total count, last line and previous point.
    std::vector<std::size_t> evaluated(traces, 0), all(traces, 0);
    std::vector<int> lastLine(traces, chart.headerLine);
    std::vector<const ChartSample*> previous(traces, nullptr);
    for (const auto& p : gear.points) {
      const auto t = static_cast<std::size_t>(p.trace);
      ++all[t];
      lastLine[t] = p.line;
      // Distinct abscissas that round to one roll angle (1-ulp apart diameters).
      if (previous[t] && !(p.rollDeg > previous[t]->rollDeg)) {
        problems.add(p.line, problemText(name + "." + std::string(chartAxisName(chart.axis)), formatNumber(p.x),
                                         "the same roll angle as the previous point's " + formatNumber(previous[t]->x),
                                         "points at distinct roll angles"));
      }
      previous[t] = &p;
      if (p.evaluated) ++evaluated[t];
    }
    for (std::size_t t = 0; t < traces; ++t) {
      if (evaluated[t] >= static_cast<std::size_t>(options.minimumPoints)) continue;
      const std::string field = chart.toothColumn ? name + ".tooth[" + gear.teeth[t] + "].points"
                                : gear.pointsField.empty() ? name + ".points"
                                                           : gear.pointsField;
      const int line = gear.pointsLine > 0 ? gear.pointsLine : lastLine[t];
      const std::string count = pointsText(evaluated[t]) + (evaluated[t] < all[t] ? " in the evaluation range" : "");
      problems.add(line, problemText(field, count,
                                     "fewer points than the " + options.shapeName + " shape's " +
                                         std::to_string(options.minimumPoints) + " parameters",
                                     "at least " + std::to_string(options.minimumPoints) + " points"));
    }
  }
  if (!problems.empty()) problems.raise();
}

}  // namespace gearopt::io
