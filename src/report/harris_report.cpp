#include "src/report/harris_report.hpp"


#include "src/io/display_units.hpp"
#include "src/io/numbers.hpp"
#include "src/io/text.hpp"
#include "src/report/csv.hpp"
#include "src/report/static_report.hpp"

namespace gearopt::report {

namespace {


}  // namespace

std::string harrisSummary(const HarrisReport& r) {
  const io::UnitSet u = io::summaryUnits(r.system.units);
  const std::string title = r.system.name.empty() ? r.modelFile : r.system.name + " (" + r.modelFile + ")";
  std::string text = title + ": static transmission error against torque\n\n";
  const auto line = [](std::string_view a, std::string_view b, std::string_view c) {
    return std::string("  ").append(io::padLeft(a, 16)).append("  ").append(io::padLeft(b, 16)).append("  ").append(c) + "\n";
  };
  text += line(std::string("torque [").append(u.torque.label).append("]"),
               std::string("PTP STE [").append(u.deviation.label).append("]"), "loaded contact ratio");
  for (const auto& s : r.results) {
    text += line(io::significant(u.torque.fromSI(s.torque), 6), io::significant(u.deviation.fromSI(s.stePtp), 4),
                 io::significant(s.meanLoadedPairs, 4));
  }
  return text;
}

nlohmann::ordered_json harrisJson(const HarrisReport& r) {
  nlohmann::ordered_json j;
  std::vector<double> torques;
  std::vector<double> ptp;
  std::vector<std::vector<double>> curves;
  for (const auto& s : r.results) {
    torques.push_back(s.torque);
    ptp.push_back(s.stePtp);
    curves.push_back(s.ste);
  }
  j["model"] = r.modelFile;
  j["name"] = r.system.name;
  j["torques_Nm"] = torques;
  j["ste_ptp_m"] = ptp;
  j["roll_angle_deg"] = r.results.empty() ? std::vector<double>{} : degrees(r.results.front().rollAngle);
  j["ste_m"] = curves;
  return j;
}

std::vector<OutputFile> harrisCsvFiles(const HarrisReport& r, const std::filesystem::path& folder) {
  const io::UnitSet u = io::fileUnits(r.system.units);
  const std::string t(u.torque.suffix);
  const std::string l(u.deviation.suffix);
  CsvTable summary({"torque_" + t, "ste_ptp_" + l});
  std::vector<std::string> header{"roll_angle_deg"};
  for (const auto& s : r.results) {
    summary.addRow({u.torque.fromSI(s.torque), u.deviation.fromSI(s.stePtp)});
    header.push_back("ste_" + l + "_at_" + io::formatNumber(u.torque.fromSI(s.torque)) + "_" + t);
  }
  CsvTable curves(header);
  const std::size_t positions = r.results.empty() ? 0 : r.results.front().rollAngle.size();
  for (std::size_t k = 0; k < positions; ++k) {
    std::vector<double> cells{r.results.front().rollAngle[k] * kDegPerRad};
    for (const auto& s : r.results) cells.push_back(u.deviation.fromSI(s.ste[k]));
    curves.addRow(cells);
  }
  return {{folder / "harris.csv", summary.text()}, {folder / "harris_curves.csv", curves.text()}};
}

}  // namespace gearopt::report
