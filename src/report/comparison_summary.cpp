#include "src/report/comparison_table.hpp"

#include "src/io/text.hpp"
#include "src/report/dynamic_report.hpp"

namespace gearopt::report {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using namespace comparison;

std::string comparisonSummary(const ComparisonReport& r, const fs::path& folder) {
  const io::UnitSet u = io::summaryUnits(r.system.units);
  const std::string title = r.system.name.empty() ? r.studyFile : r.system.name + " (" + r.studyFile + ")";
  std::string text = title + ": static vs dynamic" + (r.robust ? " vs robust" : "") + " tip-relief optimum\n\n";
  text += "  Verdict. " + verdictText(r) + "\n\n";
  text += "  design torque " + torqueLabel(r.torque, u.torque) + "; speed band " + rangeText(r.bandSpeeds, "rpm") + "\n";
  text += "  modes of the unmodified gears (* = a mesh-harmonic resonance inside the speed band):\n";
  const double lo = r.bandSpeeds.empty() ? 1.0 : *std::min_element(r.bandSpeeds.begin(), r.bandSpeeds.end());
  const double hi = r.bandSpeeds.empty() ? 0.0 : *std::max_element(r.bandSpeeds.begin(), r.bandSpeeds.end());
  for (const std::string& line : modeLines(r.modeDrive, lo, hi)) text += "  " + line + "\n";
  text += "\n";
  std::vector<Row> rows = tableRows(r, u);
  // The best value of each ranked row marked "*".
  for (Row& row : rows) {
    const std::vector<bool> best = bestCells(row);
    for (std::size_t d = 0; d < row.cells.size(); ++d) row.cells[d] += best[d] ? " *" : "  ";
  }
  std::size_t labelWidth = 0;
  const std::size_t n = r.designs.size();
  std::vector<std::size_t> widths(n);
  for (std::size_t d = 0; d < n; ++d) widths[d] = io::displayWidth(r.designs[d].title) + 2;
  for (const Row& row : rows) {
    labelWidth = std::max(labelWidth, io::displayWidth(row.label) + 2);
    for (std::size_t d = 0; d < n; ++d) widths[d] = std::max(widths[d], io::displayWidth(row.cells[d]) + 2);
  }
  text += "  " + io::padRight("", labelWidth);
  for (std::size_t d = 0; d < n; ++d) text += io::padLeft(r.designs[d].title, widths[d]);
  text += "\n";
  for (const Row& row : rows) {
    text += "  " + io::padRight(row.label, labelWidth);
    for (std::size_t d = 0; d < n; ++d) text += io::padLeft(row.cells[d], widths[d]);
    text += "\n";
  }
  text += "  (* = the best of the row)\n";
  text += "\n  " + dynamicNote(r) + "\n";
  if (const std::string note = plateauNote(r); !note.empty()) text += "  " + note + "\n";
  const std::vector<std::string> warnings = warningLines(r);
  if (!warnings.empty()) {
    text += "\n  Warnings:\n";
    for (const std::string& w : warnings) text += "    " + w + "\n";
  }
  text += "\n  Survey peaks (max dynamic load factor), each as a mode met by a mesh harmonic the STE carries:\n";
  for (const DesignEvaluation& d : r.designs) text += "    " + d.title + ": " + peaksText(d, u) + "\n";
  text += "\n";
  if (const std::string note = robustNote(r); !note.empty()) text += "  " + note + "\n";
  if (r.pareto) {
    const ParetoComparison& p = *r.pareto;
    const io::Unit a = study::objectiveUnit(p.objectives[0], u), b = study::objectiveUnit(p.objectives[1], u);
    text += "  Pareto front of " + std::string(optim::objectiveName(p.objectives[0])) + " and " +
            std::string(optim::objectiveName(p.objectives[1])) + ": " + std::to_string(p.front.size()) +
            " non-dominated designs (NSGA-II, " + std::to_string(p.evaluations) + " evaluations in " +
            num(p.seconds, 3) + " s), from " + num(a.fromSI(p.front.front()[0]), 4) + " " + std::string(a.label) +
            " to " + num(b.fromSI(p.front.back()[1]), 5) + " " + std::string(b.label) + "\n";
  }
  if (const std::string gaps = surveyGaps(r); !gaps.empty()) text += "  " + gaps + "\n";
  text += "  static search " + std::to_string(r.staticSearch.evaluations) + " evaluations in " +
          num(r.staticSearch.seconds, 3) + " s, dynamic search " + std::to_string(r.dynamicSearch.evaluations) +
          " evaluations in " + num(r.dynamicSearch.seconds, 3) + " s" +
          (r.robust ? ", robust search " + std::to_string(r.robustSearch.evaluations) + " evaluations in " +
                          num(r.robustSearch.seconds, 3) + " s"
                    : std::string()) +
          "; " + num(r.seconds, 3) + " s in all\n";
  if (r.drawing) {
    const std::vector<std::array<std::string, 3>> rows3 = drawingRows(r);
    std::size_t w0 = 0, w1 = 8, w2 = 8;
    for (const auto& row : rows3) {
      w0 = std::max(w0, io::displayWidth(row[0]) + 2);
      w1 = std::max(w1, io::displayWidth(row[1]) + 2);
      w2 = std::max(w2, io::displayWidth(row[2]) + 2);
    }
    text += "\n  Drawing spec: " + r.designs[r.drawing->design].title + "\n";
    text += "    " + io::padRight("", w0) + io::padLeft("pinion", w1) + io::padLeft("gear", w2) + "\n";
    for (const auto& row : rows3) text += "    " + io::padRight(row[0], w0) + io::padLeft(row[1], w1) + io::padLeft(row[2], w2) + "\n";
    text += "    " + drawingNote(r) + " (drawing_spec.csv, profile_tolerance_chart.png)\n";
  }
  text += "  report in " + (folder / "report.html").string() + " (and report.md)\n";
  return text;
}

}  // namespace gearopt::report
