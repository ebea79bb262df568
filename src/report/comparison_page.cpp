#include "src/report/comparison_table.hpp"

#include "models/geometry.hpp"
#include "src/io/numbers.hpp"
#include "src/io/text.hpp"
#include "src/report/dynamic_report.hpp"

namespace gearopt::report {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using namespace comparison;

Document comparisonDocument(const ComparisonReport& r, const ReportFileNames& names, const std::vector<Figure>& figures) {
  const io::UnitSet u = io::summaryUnits(r.system.units);
  const io::UnitSet fu = io::fileUnits(r.system.units);
  const std::string dev(u.deviation.label);  // STE (µm for metric models)
  Document doc;
  doc.title = (r.system.name.empty() ? r.modelFile : r.system.name) + ": static vs dynamic" +
              (r.robust ? " vs robust" : "") + " tip-relief optimum";
  auto& b = doc.blocks;
  b.push_back(Heading{1, doc.title});
  b.push_back(Paragraph{"Study `" + r.studyFile + "` on model `" + r.modelFile + "`, written by `gearopt report` " +
                        r.version + "."});
  std::string robustText;
  if (r.robust) {
    const RobustComparison& rb = *r.robust;
    robustText = " and the **robust optimum** (the relief that minimises " + rb.objective + " over the study's duty cycle" +
                 (rb.tolerances.active() ? ", its " + statisticText(rb) + " of the relief as made" : std::string()) +
                 "; all four designs are evaluated on the same samples)";
  }
  b.push_back(Paragraph{
      std::string(r.robust ? "Four" : "Three") +
      " designs of the same gear pair: the **unmodified** gears, the **static optimum** (the tip relief that "
      "minimises the peak-to-peak static transmission error at the design torque, " +
      torqueLabel(r.torque, u.torque) +
      "), the **dynamic optimum** (the relief that minimises the max " + dynamicLabel(r.dynamicObjective) +
      " over the speed band, " + rangeText(r.bandSpeeds, "rpm") +
      ", searched from the better of the static optimum and the unmodified gears)" + robustText +
      ". Values in the model's units; roll angles are each gear's own, in degrees."});
  b.push_back(Heading{2, "Verdict"});
  b.push_back(Paragraph{verdictText(r)});

  b.push_back(Heading{2, "Comparison"});
  Table table;
  table.header.push_back("");
  table.rightAligned.push_back(false);
  for (const auto& d : r.designs) {
    table.header.push_back(d.title);
    table.rightAligned.push_back(true);
  }
  for (const Row& row : tableRows(r, u)) {
    std::vector<std::string> cells{row.label};
    const std::vector<bool> best = bestCells(row);
    for (std::size_t d = 0; d < row.cells.size(); ++d) cells.push_back(best[d] ? "**" + row.cells[d] + "**" : row.cells[d]);
    table.rows.push_back(std::move(cells));
  }
  b.push_back(std::move(table));
  b.push_back(Paragraph{"The best value of each row in bold (the lowest; the highest for the loaded contact ratio, the "
                        "mesh stiffness and the safety factors)."});
  if (const std::vector<std::string> warnings = warningLines(r); !warnings.empty()) {
    b.push_back(Heading{3, "Warnings"});
    b.push_back(BulletList{warnings});
  }
  b.push_back(Paragraph{dynamicNote(r) + " By construction the dynamic optimum's max " + dynamicLabel(r.dynamicObjective) +
                        " over the band (" + num(r.designs[2].maxBandObjective(r.dynamicObjective), 6) +
                        ") is no higher than the static optimum's (" +
                        num(r.designs[1].maxBandObjective(r.dynamicObjective), 6) + ") or, when the search started "
                        "there, the unmodified gears' (" + num(r.designs[0].maxBandObjective(r.dynamicObjective), 6) + ")."});
  if (const std::string note = plateauNote(r); !note.empty()) b.push_back(Paragraph{note});
  if (const std::string note = robustNote(r); !note.empty()) b.push_back(Paragraph{note});
  if (const std::string gaps = surveyGaps(r); !gaps.empty()) b.push_back(Paragraph{gaps});
  b.push_back(Paragraph{"For reference, the model's own modification gives a PTP STE of " +
                        num(u.deviation.fromSI(r.modelReliefStePtp), 4) + " " + dev +
                        " at the design torque; the static optimum is " +
                        num(r.designs[0].designStatic.stePtp / r.designs[1].designStatic.stePtp, 3) +
                        " times lower than the unmodified gears'."});

  {
    BulletList peaks;
    for (const DesignEvaluation& d : r.designs) peaks.items.push_back(d.title + ": " + peaksText(d, u));
    b.push_back(Heading{3, "Survey peaks"});
    b.push_back(Paragraph{"Each peak of the speed survey's max dynamic load factor named as a mode of the design's own "
                          "drive train met by a mesh harmonic h whose STE harmonic carries at least " +
                          num(100.0 * kHarmonicShare, 2) + " % of the STE's power (within " +
                          num(100.0 * kAttributionBand, 2) + " % of that resonance's speed):"});
    b.push_back(std::move(peaks));
  }
  // The profile-tolerance chart goes with the drawing spec at the end.
  std::vector<Figure> charts, drawingFigures;
  for (const Figure& f : figures) (f.file.rfind("profile_tolerance", 0) == 0 ? drawingFigures : charts).push_back(f);
  if (!charts.empty()) {
    b.push_back(Heading{2, "Charts"});
    std::string colours;
    for (std::size_t d = 0; d < r.designs.size(); ++d) {
      static constexpr std::array<const char*, 4> kColourNames = {"blue", "vermillion", "green", "reddish purple"};
      colours += (colours.empty() ? "" : ", ") + r.designs[d].title + " " + kColourNames[d % kColourNames.size()];
    }
    b.push_back(Paragraph{"The " + std::string(r.designs.size() == 4 ? "four" : "three") +
                          " designs overlaid, one colour per design (" + colours +
                          "), from the same data as the CSV files; values in the model's units."});
    for (const Figure& f : charts) {
      b.push_back(Heading{3, f.alt});
      b.push_back(f);
    }
  }

  b.push_back(Heading{2, "Files"});
  Table files;
  files.header = {"file", "holds"};
  const auto file = [&](const std::string& name, const std::string& holds) {
    files.rows.push_back({"`" + name + "`", holds});
  };
  file(names.html, "this report as one self-contained page, the charts embedded");
  file(names.markdown, "this report in Markdown, the charts linked to the PNG files beside it");
  for (const Figure& f : figures) file(f.file, "chart: " + f.alt + " (" + std::to_string(f.width) + " × " +
                                                   std::to_string(f.height) + " pixels)");
  file(names.comparison,
       "the table above, one row per design (`design` = unmodified, static_optimum, dynamic_optimum): relief per "
       "gear, PTP STE at the design torque and at each torque of the band, the max dynamic factor over the speed "
       "band and at each table speed, contact loss (1/0), max static and dynamic fillet stress per gear, the max "
       "dynamic load factor, and what each design costs: max static and dynamic tooth load, loaded contact ratio, "
       "mean mesh stiffness, gear-pair mode, static and dynamic contact stress per gear (and the safety factors "
       "when the model gives allowables) (" +
           std::string(fu.deviation.label) + ", " + std::string(fu.stress.label) + ", " + std::string(fu.force.label) + ")");
  if (r.drawing) {
    file(names.drawing, "the drawing spec's profile-tolerance (K-) chart: per gear the diameter (" +
                            std::string(fu.length.label) + "), the roll angle (deg), the relief as drawn and the least "
                            "and most material removed inside the widest band (" + std::string(fu.deviation.label) + ")");
  }
  file(names.ste, "STE over one mesh cycle at the design torque: pinion roll angle (deg), then each design's STE (" +
                      std::string(fu.deviation.label) + ")");
  file(names.harris, "Harris map: torque (" + std::string(fu.torque.label) + "), then each design's PTP STE (" +
                         std::string(fu.deviation.label) + ")");
  file(names.survey, "speed survey: pinion speed (rpm), then each design's dynamic factor, max dynamic load on one "
                     "tooth pair (" + std::string(fu.force.label) + "), contact loss (1/0), whether an orbit was "
                     "found (`converged_*` 1/0: where not, the values are a window's maxima), dynamic load factor "
                     "(max tooth load / W) and the response type");
  if (r.robust) {
    file(names.robust, "each design on the tolerance samples: `design`, `quantity` (the objective per duty-cycle "
                       "case, the dynamic optimum's objective per speed), torque (" + std::string(fu.torque.label) +
                       "), rpm, then the value as drawn, mean, sd, 5th percentile, median, 95th percentile and worst");
  }
  if (r.pareto) file(names.pareto, "the Pareto front (one row per point, the knee flagged) and each design's two values");
  file(names.json, "all of it in SI units (the JSON summary)");
  file(names.staticModel, "the model with the static optimum's relief, ready for `gearopt static`, `sweep`, ...");
  file(names.dynamicModel, "the model with the dynamic optimum's relief");
  if (r.robust) file(names.robustModel, "the model with the robust optimum's relief");
  b.push_back(std::move(files));

  b.push_back(Heading{2, "Settings"});
  BulletList settings;
  std::string staticRuns;
  for (const auto& [shapes, value] : r.staticRuns) {
    staticRuns += (staticRuns.empty() ? " " : "; ") + shapes + " " + num(u.deviation.fromSI(value), 4) + " " + dev;
  }
  settings.items.push_back("Design variables: " + r.variables + "; bounds and constraints as in the study.");
  settings.items.push_back("Static search: minimise PTP STE at " + torqueLabel(r.torque, u.torque) + ", " +
                           r.staticSearch.algorithm + ", budget " + std::to_string(r.staticSearch.maxEvaluations) +
                           " per shape combination, seed " + std::to_string(r.staticSearch.seed) + "; " +
                           std::to_string(r.staticSearch.evaluations) + " evaluations in " +
                           num(r.staticSearch.seconds, 3) + " s. Per shape combination:" + staticRuns + ".");
  settings.items.push_back(
      "Dynamic search: minimise the max dynamic factor over the speed band with the static optimum's shapes, from "
      "the static optimum, " +
      r.dynamicSearch.algorithm + ", budget " + std::to_string(r.dynamicSearch.maxEvaluations) + ", seed " +
      std::to_string(r.dynamicSearch.seed) + "; " + std::to_string(r.dynamicSearch.evaluations) + " evaluations in " +
      num(r.dynamicSearch.seconds, 3) + " s" +
      (r.dynamicUnsettled > 0 ? "; " + std::to_string(r.dynamicUnsettled) +
                                    " candidates reached no orbit at some speed of the band and were valued by that "
                                    "speed's window maximum"
                              : std::string()) +
      ".");
  if (r.robust) {
    settings.items.push_back("Robust search: " + r.robustSearch.algorithm + ", budget " +
                             std::to_string(r.robustSearch.maxEvaluations) + ", seed " +
                             std::to_string(r.robustSearch.seed) + ", the static optimum's shapes; " +
                             std::to_string(r.robustSearch.evaluations) + " evaluations in " +
                             num(r.robustSearch.seconds, 3) + " s.");
  }
  std::string speeds;
  for (const double rpm : r.bandSpeeds) speeds += (speeds.empty() ? "" : ", ") + io::formatNumber(rpm);
  settings.items.push_back("Speed band: " + speeds + " rpm. Survey: " + rangeText(r.surveySpeeds, "rpm") +
                           ". Torque band: " + rangeText(r.torqueBand, std::string(u.torque.label), u.torque.perSI) +
                           ". Harris map: " + rangeText(r.harrisTorques, std::string(u.torque.label), u.torque.perSI) +
                           ". Design speed (the dynamic load chart): " + rpmText(r.designSpeed) + ".");
  std::string modes;
  for (const std::string& line : modeLines(r.modeDrive, 1.0, 0.0)) modes += (modes.empty() ? "" : "; ") + line;
  settings.items.push_back("Model: DANST's 4-DOF torsional model (motor, pinion, gear, load), the mesh from the "
                           "static load sharing at the design torque. Modes of the unmodified gears: " + modes + ".");
  settings.items.push_back("Run time " + num(r.seconds, 3) + " s (gearopt " + r.version + ").");
  b.push_back(std::move(settings));

  b.push_back(Heading{2, "Inputs"});
  b.push_back(Paragraph{"The study, `" + r.studyFile + "`, as read:"});
  b.push_back(CodeBlock{"yaml", r.studyText});
  b.push_back(Paragraph{"The model, `" + r.modelFile +
                        "`, as used (the keys it gives, in its own units, each with its unit; every other key has "
                        "its default):"});
  b.push_back(CodeBlock{"yaml", r.modelText});
  if (r.drawing) {
    b.push_back(Heading{2, "Drawing spec: " + r.designs[r.drawing->design].title});
    b.push_back(Paragraph{"The tip relief of the " + r.designs[r.drawing->design].title +
                          " as ISO 21771 states it (C_a at the tip, d_Ca where the relief starts, L_Ca its length "
                          "along the path of contact from the tip; the shapes' equations in docs/models.md), with "
                          "the tolerance band it was evaluated on and the widest band that keeps its robust "
                          "statistic under the target."});
    Table spec;
    spec.header = {"", "pinion", "gear"};
    spec.rightAligned = {false, true, true};
    for (const auto& row : drawingRows(r)) spec.rows.push_back({row[0], row[1], row[2]});
    b.push_back(std::move(spec));
    b.push_back(Paragraph{drawingNote(r)});
    for (const Figure& f : drawingFigures) {
      b.push_back(Heading{3, f.alt});
      b.push_back(f);
    }
  }
  b.push_back(Paragraph{"Written by gearopt " + r.version + "."});
  return doc;
}

std::vector<OutputFile> comparisonPages(const ComparisonReport& r, const fs::path& folder, const ReportFileNames& names,
                                        const std::vector<Figure>& figures) {
  const Document doc = comparisonDocument(r, names, figures);
  std::vector<OutputFile> files{{folder / names.markdown, markdownText(doc) + "\n"},
                                {folder / names.html, htmlText(doc)}};
  for (const Figure& f : figures) files.push_back({folder / f.file, f.png});
  return files;
}

}  // namespace gearopt::report
