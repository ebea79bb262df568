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

// ---- .MOD -------------------------------------------------------------------------------------

void checkModOptions(ProblemList& problems, const ChartReadOptions& options) {
  if (options.x || options.y || options.gear || options.delimiter) {
    const std::string given = options.x ? "--x" : options.y ? "--y" : options.gear ? "--gear" : "--delimiter";
    problems.add(1, problemText(given, "(given)", "a .MOD chart has both gears in roll angle and inches",
                                "--x, --y, --gear and --delimiter only for CSV charts"));
  }
}

}  // namespace

ProfileChart readMod(const std::filesystem::path& file, const ChartReadOptions& options) {
  ProfileChart chart;
  chart.file = file.string();
  chart.format = ChartFormat::Mod;
  chart.unitLabel = "in";  // the manual: "use 1.0 if data is in inches"
  chart.unitSuffix = "in";
  chart.metresPerUnit = kMetresPerInch;
  const std::string text = readTextFile(file, InputKind::Chart);
  ModelTree tree;
  tree.source = chart.file;
  const DigitisedProfileHeader header = readDigitisedProfile(text, chart.file, {true, true}, tree);
  ProblemList problems(chart.file);
  checkModOptions(problems, options);
  for (const auto& p : tree.problems) problems.add(p.origin.line, p.text);
  // The file's sign line has already turned its deviations to removed-positive; --sign without
  // one does it here.
  double signFactor = 1.0;
  if (header.sign) {
    chart.sign = *header.sign;
    chart.signSource = "line " + std::to_string(header.signLine);
    if (options.sign && *options.sign != *header.sign) {
      problems.add(header.signLine,
                   problemText("sign", std::string(deviationSignName(*header.sign)),
                               "the chart's sign line contradicts --sign " + std::string(deviationSignName(*options.sign)),
                               "one convention: drop --sign or correct the line"));
    }
  } else if (options.sign) {
    chart.sign = *options.sign;
    chart.signSource = "--sign";
    if (chart.sign == DeviationSign::RemovedNegative) signFactor = -1.0;
  }
  chart.headerLine = header.signLine > 0 ? header.signLine : 1;
  for (int g = 0; g < 2; ++g) {
    const std::string prefix = "modification." + std::string(kGearNames[g]) + ".";
    const std::string pointsKey = prefix + "points";
    if (tree.reported.count(pointsKey) || !tree.has(pointsKey)) continue;
    GearChart gear;
    gear.gear = g;
    gear.teeth = {""};
    gear.pointsField = pointsKey;
    if (const Origin* marker = tree.originOf(pointsKey)) gear.pointsLine = marker->line;
    const std::string scaleKey = prefix + "scale";
    const Origin scaleOrigin = tree.locate(scaleKey);
    const auto scale = parseReal(tree.text(scaleKey));
    if (!scale || !(*scale > 0.0)) {
      problems.add(scaleOrigin.line, problemText(scaleKey, tree.text(scaleKey), scale ? "not positive" : "not a number",
                                                 "a number > 0, the chart scale factor"));
    } else {
      gear.scale = *scale;
    }
    const YAML::Node list = tree.find(pointsKey);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string field = pointsKey + "[" + std::to_string(i) + "]";
      const Origin* origin = tree.originOf(field);
      const int line = origin ? origin->line : 0;
      const std::string rollText = list[i][0].Scalar(), deviationText = list[i][1].Scalar();
      const auto roll = parseReal(rollText);
      const auto deviation = parseReal(deviationText);
      const std::string value = "[" + rollText + ", " + deviationText + "]";
      if (!roll || !deviation) {
        problems.add(line, problemText(field, value, "not a pair of numbers",
                                       "a roll angle in deg and a deviation, both finite numbers"));
        continue;
      }
      if (!gear.points.empty() && !(*roll > gear.points.back().x)) {
        problems.add(line, problemText(field, value,
                                       "roll angle not above the previous point's " +
                                           formatNumber(gear.points.back().x) + " deg",
                                       "strictly increasing roll angles"));
      }
      const double scaled = *deviation * gear.scale * signFactor;
      if (!std::isfinite(scaled * chart.metresPerUnit)) {
        problems.add(line, problemText(field, value, "overflows times the chart scale " + formatNumber(gear.scale),
                                       "a deviation whose scaled value is a finite number"));
        continue;
      }
      ChartSample sample;
      sample.x = *roll;
      sample.rollDeg = *roll;
      sample.deviation = scaled;
      sample.line = line;
      gear.points.push_back(sample);
    }
    chart.gears.push_back(std::move(gear));
  }
  if (!problems.empty()) problems.raise();
  return chart;
}

}  // namespace gearopt::io::chart
