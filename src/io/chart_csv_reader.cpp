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

namespace gearopt::io::chart {

namespace {

// ---- CSV --------------------------------------------------------------------------------------

constexpr const char* kHeaderExpected =
    "a header naming the columns, e.g. gear,roll_angle_deg,deviation_um, or --y deviation_<in|mm|um|m> (and --x) "
    "for a two-column file without one";

class CsvChartReader {
 public:
  CsvChartReader(const std::filesystem::path& file, const ChartReadOptions& options)
      : options_(options), problems_(file.string()) {
    chart_.file = file.string();
    chart_.format = ChartFormat::Csv;
  }

  ProfileChart read() {
    const std::string text = readTextFile(chart_.file, InputKind::Chart);
    const CsvText csv = readCsvRecords(text, options_.delimiter);
    for (const auto& p : csv.problems) problems_.add(p.line, p.text);
    ChartDialect& d = chart_.dialect;
    d.delimiter = csv.delimiter;
    d.delimiterDetected = csv.delimiterDetected;
    d.byteOrderMark = csv.byteOrderMark;
    d.crlf = csv.crlf;
    decimalComma_ = csv.delimiter == ';' || csv.delimiter == '\t';
    if (options_.sign) {
      chart_.sign = *options_.sign;
      chart_.signSource = "--sign";
    }
    d.quoted = csv.quoted;
    bool columnsKnown = false;
    int lastLine = 0;
    for (const auto& record : csv.records) {
      lastLine = record.line;
      if (!columnsKnown) {
        if (preamble(record)) continue;
        columnsKnown = true;
        chart_.headerLine = record.line;
        if (!header(record)) problems_.raise();
        if (chart_.dialect.header) continue;
      }
      row(record);
    }
    if (!columnsKnown) {
      problems_.add(lastLine + 1, problemText("header", "(missing)", "no header line and no chart points",
                                              kHeaderExpected));
      problems_.raise();
    }
    finish(lastLine);
    if (!problems_.empty()) problems_.raise();
    return std::move(chart_);
  }

 private:
  std::optional<double> number(const std::string& cell) {
    const auto v = parseCsvNumber(cell, decimalComma_);
    if (v && cell.find(',') != std::string::npos) chart_.dialect.decimalComma = true;
    return v;
  }

  // scale, sign and evaluation_range lines before the header; false for anything else.
  bool preamble(const CsvRecord& r) {
    const std::string keyword = lower(r.cells[0]);
    if (keyword == "scale") {
      scaleLine(r);
      return true;
    }
    if (keyword == "sign") {
      signLine(r);
      return true;
    }
    if (keyword == "evaluation_range") {
      rangeLine(r);
      return true;
    }
    return false;
  }

  void scaleLine(const CsvRecord& r) {
    const auto& row = r.cells;
    const bool perGear = row.size() == 3;
    const std::string field = perGear ? row[1] + ".scale" : "scale";
    const auto g = perGear ? gearIndex(lower(row[1])) : std::optional<int>(0);
    const auto value = row.size() >= 2 ? number(row.back()) : std::nullopt;
    if (row.size() < 2 || row.size() > 3 || !g) {
      problems_.add(r.line, problemText(field, r.text, "not a scale line", "scale,FACTOR or scale,pinion|gear,FACTOR"));
    } else if (!value || !(*value > 0.0)) {
      problems_.add(r.line, problemText(field, row.back(), value ? "not positive" : "not a number",
                                        "a number > 0, the chart scale factor"));
    } else if (perGear) {
      scaleOf_[static_cast<std::size_t>(*g)] = *value;
      scaleLine_[static_cast<std::size_t>(*g)] = r.line;
    } else {
      scaleAll_ = *value;
    }
  }

  void signLine(const CsvRecord& r) {
    const std::string value = r.cells.size() > 1 ? r.cells[1] : "(missing)";
    const auto sign = r.cells.size() == 2 ? parseDeviationSign(lower(value)) : std::nullopt;
    if (!sign) {
      problems_.add(r.line, problemText("sign", r.cells.size() > 2 ? r.text : value,
                                        r.cells.size() > 2 ? "not a sign line" : "unknown sign",
                                        "sign,removed-positive or sign,removed-negative"));
      return;
    }
    if (chart_.signSource.starts_with("line")) {
      problems_.add(r.line, problemText("sign", value, "a second sign line (the first is at " + chart_.signSource + ")",
                                        "one sign line"));
      return;
    }
    if (options_.sign && *options_.sign != *sign) {
      problems_.add(r.line, problemText("sign", value,
                                        "the chart's sign line contradicts --sign " +
                                            std::string(deviationSignName(*options_.sign)),
                                        "one convention: drop --sign or correct the line"));
      return;
    }
    chart_.sign = *sign;
    chart_.signSource = "line " + std::to_string(r.line);
  }

  // evaluation_range,[GEAR,][AXIS,]FROM,TO
  void rangeLine(const CsvRecord& r) {
    const auto& row = r.cells;
    const std::string expected =
        "evaluation_range,[pinion|gear,][AXIS,]FROM,TO with FROM < TO in the axis's unit, AXIS one of " +
        std::string(kAxisList);
    std::size_t at = 1;
    std::optional<int> g;
    if (at < row.size() && gearIndex(lower(row[at]))) g = gearIndex(lower(row[at++]));
    std::optional<ChartAxis> axis;
    if (at < row.size() && parseChartAxis(lower(row[at]))) axis = parseChartAxis(lower(row[at++]));
    const std::string field = (g ? std::string(kGearNames[*g]) + "." : "") + "evaluation_range";
    if (row.size() != at + 2) {
      problems_.add(r.line, problemText(field, r.text, "not a range line", expected));
      return;
    }
    const auto from = number(row[at]), to = number(row[at + 1]);
    if (!from || !to) {
      problems_.add(r.line, problemText(field, !from ? row[at] : row[at + 1], "not a number", expected));
      return;
    }
    if (!(*from < *to)) {
      problems_.add(r.line, problemText(field, r.text, "the range's start is not below its end", expected));
      return;
    }
    EvaluationRange range{axis.value_or(ChartAxis::RollAngleDeg), *from, *to, r.line};
    axisGiven_[r.line] = axis.has_value();  // without AXIS: the chart's own, known after the header
    for (int k = 0; k < 2; ++k) {
      if (g && *g != k) continue;
      auto& slot = ranges_[static_cast<std::size_t>(k)];
      if (slot) {
        problems_.add(r.line, problemText(std::string(kGearNames[k]) + ".evaluation_range", r.text,
                                          "a second range for the " + std::string(kGearNames[k]) + " (the first is at line " +
                                              std::to_string(slot->line) + ")",
                                          "one evaluation range per gear"));
        continue;
      }
      slot = range;
    }
  }

  void setUnit(const DeviationUnit& unit) {
    chart_.unitLabel = unit.label;
    chart_.unitSuffix = unit.suffix;
    chart_.metresPerUnit = unit.metres;
  }

  // The header, or the first row of a header-less file. False when the columns are unusable.
  bool header(const CsvRecord& r) {
    bool allNumbers = true;
    for (const auto& cell : r.cells) allNumbers = allNumbers && number(cell).has_value();
    if (allNumbers) return noHeader(r);
    columns_ = r.cells.size();
    if (!options_.columns.empty()) return mappedHeader(r);
    for (std::size_t c = 0; c < r.cells.size(); ++c) {
      const std::string name = canonicalColumn(r.cells[c]);
      const int at = static_cast<int>(c);
      const auto twice = [&](int& column) {
        if (column >= 0) {
          problems_.add(r.line, problemText("header", r.cells[c], "a second " + name.substr(0, name.find('_')) + " column",
                                            "each column once"));
          return;
        }
        column = at;
      };
      if (const auto axis = parseChartAxis(name)) {
        if (xColumn_ >= 0) {
          problems_.add(r.line, problemText("header", r.cells[c], "a second abscissa column",
                                            "one of " + std::string(kAxisList)));
          continue;
        }
        xColumn_ = at;
        chart_.axis = *axis;
      } else if (name == "gear") {
        twice(gearColumn_);
      } else if (name == "tooth") {
        twice(toothColumn_);
      } else if (name == "weight") {
        twice(weightColumn_);
      } else if (name.starts_with("deviation_")) {
        const DeviationUnit* unit = deviationUnit(name);
        if (!unit) {
          problems_.add(r.line, problemText("header", r.cells[c], "unknown deviation unit",
                                            "deviation_in, deviation_mm, deviation_um or deviation_m"));
        } else if (yColumn_ >= 0) {
          problems_.add(r.line, problemText("header", r.cells[c], "a second deviation column", "one deviation column"));
        } else {
          yColumn_ = at;
          setUnit(*unit);
        }
      } else {
        problems_.add(r.line, problemText("header", r.cells[c], "unknown column",
                                          "an abscissa (" + std::string(kAxisList) +
                                              "), deviation_<in|mm|um|m>, and optionally gear, tooth, weight; units "
                                              "in brackets read too (Diameter [mm]); or --columns x=NAME,y=NAME "
                                              "naming the file's own columns"));
      }
    }
    if (xColumn_ < 0 || yColumn_ < 0) {
      problems_.add(r.line, problemText("header", r.text, xColumn_ < 0 ? "no abscissa column" : "no deviation column",
                                        kHeaderExpected));
      return false;
    }
    // The options describe a header-less file; with a header they may only agree with it.
    if (options_.x && *options_.x != chart_.axis) {
      problems_.add(r.line, problemText("header", r.cells[static_cast<std::size_t>(xColumn_)],
                                        "contradicts --x " + std::string(chartAxisName(*options_.x)),
                                        "--x only for a chart without a header, or the header's own abscissa"));
    }
    if (options_.y && lower(*options_.y) != "deviation_" + chart_.unitSuffix) {
      problems_.add(r.line, problemText("header", r.cells[static_cast<std::size_t>(yColumn_)],
                                        "contradicts --y " + *options_.y,
                                        "--y only for a chart without a header, or the header's own deviation column"));
    }
    if (options_.gear && gearColumn_ >= 0) {
      problems_.add(r.line, problemText("header", r.cells[static_cast<std::size_t>(gearColumn_)],
                                        "a gear column and --gear " + std::string(kGearNames[*options_.gear]),
                                        "--gear only for a chart without a gear column"));
    }
    chart_.toothColumn = toothColumn_ >= 0;
    return true;
  }

  // --columns ROLE=NAME,...: the file's own column names for the abscissa (x), the deviation (y)
  // and optionally gear, tooth and weight; other columns are ignored. The abscissa's axis comes
  // from --x, else from the named column read as GearOpt's (roll_angle_deg, Diameter [mm], ...);
  // the deviation's unit from --y, else from the column's name or its unit in brackets.
  bool mappedHeader(const CsvRecord& r) {
    bool ok = true;
    for (const auto& [role, wanted] : options_.columns) {
      int found = -1;
      for (std::size_t c = 0; c < r.cells.size(); ++c) {
        if (lower(trimmed(r.cells[c])) == lower(trimmed(wanted))) found = static_cast<int>(c);
      }
      if (found < 0) {
        std::string names;
        for (const auto& cell : r.cells) names += (names.empty() ? "" : ", ") + trimmed(cell);
        problems_.add(r.line, problemText("--columns", role + "=" + wanted, "no such column in the header",
                                          "one of the header's columns: " + names));
        ok = false;
        continue;
      }
      const std::string& cell = r.cells[static_cast<std::size_t>(found)];
      const std::string name = canonicalColumn(cell);
      if (role == "x") {
        xColumn_ = found;
        if (options_.x) {
          chart_.axis = *options_.x;
        } else if (const auto axis = parseChartAxis(name)) {
          chart_.axis = *axis;
        } else {
          problems_.add(r.line, problemText("--columns", role + "=" + wanted, "the column's abscissa is not known",
                                            "--x AXIS with it (" + std::string(kAxisList) +
                                                "), or a column named so or with its unit in brackets"));
          ok = false;
        }
      } else if (role == "y") {
        yColumn_ = found;
        const DeviationUnit* unit = nullptr;
        if (options_.y) {
          unit = deviationUnit(lower(*options_.y));
        } else if (!(unit = deviationUnit(name))) {
          if (const auto u = bracketUnit(cell)) unit = deviationUnit("deviation_" + *u);
        }
        if (unit) {
          setUnit(*unit);
        } else {
          problems_.add(r.line, problemText("--columns", role + "=" + wanted, "the column's deviation unit is not known",
                                            "--y deviation_<in|mm|um|m> with it, or the unit in brackets "
                                            "(Deviation [um])"));
          ok = false;
        }
      } else if (role == "gear") {
        gearColumn_ = found;
      } else if (role == "tooth") {
        toothColumn_ = found;
      } else if (role == "weight") {
        weightColumn_ = found;
      }
    }
    if (ok && (xColumn_ < 0 || yColumn_ < 0)) {
      problems_.add(r.line, problemText("--columns", xColumn_ < 0 ? "(no x)" : "(no y)",
                                        "the abscissa and the deviation column must both be named",
                                        "--columns x=NAME,y=NAME[,gear=NAME,tooth=NAME,weight=NAME]"));
      ok = false;
    }
    if (options_.gear && gearColumn_ >= 0) {
      problems_.add(r.line, problemText("header", r.cells[static_cast<std::size_t>(gearColumn_)],
                                        "a gear column and --gear " + std::string(kGearNames[*options_.gear]),
                                        "--gear only for a chart without a gear column"));
      ok = false;
    }
    chart_.toothColumn = toothColumn_ >= 0;
    return ok;
  }

  bool noHeader(const CsvRecord& r) {
    chart_.dialect.header = false;
    if (!options_.y) {
      problems_.add(r.line, problemText("header", r.text, "no header (the first row is numbers) and no --y",
                                        kHeaderExpected));
      return false;
    }
    const DeviationUnit* unit = deviationUnit(lower(*options_.y));
    if (!unit) {
      problems_.add(r.line, problemText("--y", *options_.y, "unknown deviation column",
                                        "deviation_in, deviation_mm, deviation_um or deviation_m"));
      return false;
    }
    setUnit(*unit);
    chart_.axis = options_.x.value_or(ChartAxis::RollAngleDeg);
    columns_ = 2;
    xColumn_ = 0;
    yColumn_ = 1;
    return true;
  }

  int traceOf(GearChart& gear, const std::string& label) {
    auto& index = traceIndex_[gear.gear];
    if (const auto it = index.find(label); it != index.end()) return it->second;
    gear.teeth.push_back(label);
    last_[gear.gear].push_back(std::nullopt);
    return index[label] = static_cast<int>(gear.teeth.size()) - 1;
  }

  void row(const CsvRecord& r) {
    const auto& cells = r.cells;
    if (cells.size() != columns_) {
      const std::string what = std::to_string(cells.size()) + " values where the " +
                               (chart_.dialect.header ? "header has " + std::to_string(columns_)
                                                      : std::string("chart without a header has 2 (x, y)"));
      problems_.add(r.line, problemText("row", r.text, what, "one value per column"));
      return;
    }
    int g = options_.gear.value_or(0);
    if (gearColumn_ >= 0) {
      const auto parsed = gearIndex(lower(cells[static_cast<std::size_t>(gearColumn_)]));
      if (!parsed) {
        problems_.add(r.line, problemText("gear", cells[static_cast<std::size_t>(gearColumn_)], "unknown gear",
                                          "pinion or gear"));
        return;
      }
      g = *parsed;
    }
    const std::string name(kGearNames[g]);
    if (!gears_.count(g)) {
      gears_[g].gear = g;
      order_.push_back(g);
    }
    GearChart& gear = gears_[g];
    std::string label;
    if (toothColumn_ >= 0) {
      label = cells[static_cast<std::size_t>(toothColumn_)];
      if (label.empty()) {
        problems_.add(r.line, problemText(name + ".tooth", "(empty)", "no tooth label",
                                          "a label for each measured tooth, e.g. 1, 2, 3, 4"));
        return;
      }
    }
    const int trace = traceOf(gear, label);
    const std::string traceName = toothColumn_ >= 0 ? name + ".tooth[" + label + "]" : name;
    const auto cell = [&](int column) { return cells[static_cast<std::size_t>(column)]; };
    const std::string axisName(chartAxisName(chart_.axis));
    const auto x = number(cell(xColumn_));
    const auto deviation = number(cell(yColumn_));
    const auto weight = weightColumn_ >= 0 ? number(cell(weightColumn_)) : std::optional<double>(1.0);
    bool ok = true;
    if (!x) {
      problems_.add(r.line, problemText(name + "." + axisName, cell(xColumn_), "not a number",
                                        "a finite " + axisName.substr(0, axisName.rfind('_')) + " in " +
                                            axisUnit(chart_.axis)));
      ok = false;
    }
    if (!deviation) {
      problems_.add(r.line, problemText(name + ".deviation_" + chart_.unitSuffix, cell(yColumn_), "not a number",
                                        "a finite deviation in " + chart_.unitLabel));
      ok = false;
    }
    if (!weight || !(*weight > 0.0)) {
      problems_.add(r.line, problemText(name + ".weight", cell(weightColumn_), weight ? "not positive" : "not a number",
                                        "a number > 0"));
      ok = false;
    }
    auto& previous = last_[g][static_cast<std::size_t>(trace)];
    if (x && previous && !(*x > *previous)) {
      problems_.add(r.line, problemText(name + "." + axisName, cell(xColumn_),
                                        "not above the previous " + (toothColumn_ >= 0 ? traceName : name) +
                                            " point's " + formatNumber(*previous) + " " + axisUnit(chart_.axis),
                                        std::string("strictly increasing ") +
                                            (chart_.axis == ChartAxis::RollAngleDeg ? "roll angles"
                                                                                    : axisName.substr(0, axisName.rfind('_')) + "s") +
                                            (toothColumn_ >= 0 ? " per tooth" : " per gear")));
      ok = false;
    }
    if (x) previous = *x;
    if (!ok) return;
    ChartSample sample;
    sample.x = *x;
    sample.rollDeg = *x;
    sample.deviation = *deviation;
    sample.weight = *weight;
    sample.line = r.line;
    sample.trace = trace;
    gear.points.push_back(sample);
  }

  void finish(int lastLine) {
    if (order_.empty()) {
      problems_.add(lastLine + 1, problemText("points", "(0 points)", "no chart points after the header",
                                              "rows of abscissa and deviation"));
    }
    for (int g = 0; g < 2; ++g) {
      const auto k = static_cast<std::size_t>(g);
      if (scaleOf_[k] && !gears_.count(g)) {
        problems_.add(scaleLine_[k], problemText(std::string(kGearNames[g]) + ".scale", formatNumber(*scaleOf_[k]),
                                                 "no points for this gear", "a scale line only for gears the chart has"));
      }
    }
    const double signFactor = chart_.sign == DeviationSign::RemovedNegative ? -1.0 : 1.0;
    for (const int g : order_) {
      const auto k = static_cast<std::size_t>(g);
      GearChart gear = gears_[g];
      if (gear.teeth.empty()) gear.teeth = {""};
      gear.scale = scaleOf_[k].value_or(scaleAll_.value_or(1.0));
      if (ranges_[k]) {
        gear.evaluation = ranges_[k];
        if (!axisGiven_[ranges_[k]->line]) gear.evaluation->axis = chart_.axis;
      }
      for (auto& p : gear.points) {
        const double raw = p.deviation;
        p.deviation *= gear.scale * signFactor;
        if (!std::isfinite(p.deviation * chart_.metresPerUnit)) {
          problems_.add(p.line, problemText(std::string(kGearNames[g]) + ".deviation_" + chart_.unitSuffix,
                                            formatNumber(raw), "overflows times the chart scale " + formatNumber(gear.scale),
                                            "a deviation whose scaled value is a finite number"));
        }
      }
      chart_.gears.push_back(std::move(gear));
    }
  }

  const ChartReadOptions& options_;
  ProblemList problems_;
  ProfileChart chart_;
  bool decimalComma_ = false;
  std::optional<double> scaleAll_;
  std::array<std::optional<double>, 2> scaleOf_;
  std::array<int, 2> scaleLine_{};
  std::array<std::optional<EvaluationRange>, 2> ranges_;
  std::map<int, bool> axisGiven_;
  int xColumn_ = -1, yColumn_ = -1, gearColumn_ = -1, toothColumn_ = -1, weightColumn_ = -1;
  std::size_t columns_ = 0;
  std::map<int, GearChart> gears_;
  std::vector<int> order_;
  std::map<int, std::vector<std::optional<double>>> last_;  // per gear, per trace: the previous x
  std::map<int, std::map<std::string, int>> traceIndex_;     // per gear: tooth label → trace
};

}  // namespace

ProfileChart readCsv(const std::filesystem::path& file, const ChartReadOptions& options) {
  return CsvChartReader(file, options).read();
}

}  // namespace gearopt::io::chart
