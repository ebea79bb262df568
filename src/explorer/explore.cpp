#include "src/explorer/explore.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <variant>

#include "optim/relief_problem.hpp"
#include "models/errors.hpp"
#include "src/io/units.hpp"
#include "src/study/study_config.hpp"

namespace gearopt::explorer {

namespace {

namespace fs = std::filesystem;

std::string titleOf(const GearSystem& system, const fs::path& file) {
  const std::string name = file.filename().string();
  return system.name.empty() ? name : system.name + " (" + name + ")";
}

// One gear of a summary.json design: {shape, start_roll_deg, amount_m[, designed]}.
std::optional<PageRelief> summaryRelief(const nlohmann::ordered_json& j, bool designedByStudy, UnitSystem units) {
  if (!j.is_object()) return std::nullopt;
  const std::string shape = j.value("shape", std::string("none"));
  const bool designed = j.value("designed", designedByStudy);
  if (!designed) return std::nullopt;  // the model's own
  if (shape == "none") return PageRelief{"none", "start_roll_deg", 0.0, 0.0};
  if (!optim::parseShape(shape) || !j.contains("start_roll_deg") || !j["start_roll_deg"].is_number())
    return std::nullopt;
  // The values of the design models: start_roll_deg as written, the amount in the model's unit.
  return PageRelief{shape, "start_roll_deg", j["start_roll_deg"].get<double>(),
                    j.value("amount_m", 0.0) / io::siFactor(io::Quantity::Deviation, units)};
}

// The band of `speeds` (rpm), widened to ±50 % of a single speed; the model's without speeds.
std::array<double, 2> speedBand(const GearSystem& system, const std::vector<double>& speeds) {
  if (speeds.empty()) return modelSpeedBand(system);
  const auto [lo, hi] = std::minmax_element(speeds.begin(), speeds.end());
  if (*hi > *lo) return {*lo, *hi};
  return {0.5 * *lo, 1.5 * *lo};
}

std::string readIfThere(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return {};
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The designs of a sliced report's summary.json ({"designs": [{"title", "model_file"}, ...]},
// docs/report.md "Sliced models"): each design's model beside it, read back, as the report's page
// loads it (modelDesign).
std::vector<PageDesign> slicedReportDesigns(const std::string& text, const fs::path& summary) {
  std::vector<PageDesign> designs;
  const auto j = nlohmann::ordered_json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.contains("designs") || !j["designs"].is_array()) return designs;
  for (const auto& e : j["designs"]) {
    if (!e.contains("model_file") || !e["model_file"].is_string()) continue;
    const io::LoadedModel model = io::loadModel(summary.parent_path() / e["model_file"].get<std::string>(), {});
    designs.push_back(modelDesign(e.value("title", e["model_file"].get<std::string>()), model.tree, model.system));
  }
  return designs;
}

}  // namespace

bool isStudyFile(const fs::path& file) {
  try {
    const YAML::Node root = YAML::LoadFile(file.string());
    return root.IsMap() && root["model"].IsDefined();
  } catch (const YAML::Exception&) {
    return false;  // not YAML: a model in the legacy format, or unreadable (the
                   // model reader says)
  }
}

std::array<double, 2> modelSpeedBand(const GearSystem& s) {
  if (s.rpmEnd > s.rpmStart && s.rpmStart > 0.0) return {s.rpmStart, s.rpmEnd};
  return {0.5 * s.rpmStart, 1.5 * s.rpmStart};
}

PageDesign reportDesign(const std::string& title, const Modification& modification, UnitSystem units) {
  PageDesign d;
  d.title = title;
  for (std::size_t g = 0; g < 2; ++g) {
    const Deviation& dev = modification.gear[g];
    if (std::holds_alternative<NoDeviation>(dev)) {
      d.relief[g] = PageRelief{"none", "start_roll_deg", 0.0, 0.0};
    } else if (const auto* tip = std::get_if<TipRelief>(&dev)) {
      d.relief[g] = rollAngleRelief(units, optim::shapeName(tip->shape), tip->startRoll, tip->amount);
    } else if (const auto* profile = std::get_if<ProfileRelief>(&dev)) {
      // Tip and root relief (a study designing root relief): the root's start and amount as
      // study::designModelYaml writes them.
      PageRelief r = rollAngleRelief(units, optim::shapeName(profile->tip.shape), profile->tip.startRoll,
                                     profile->tip.amount);
      if (profile->root.amount > 0.0) {
        r.rootStart = profile->root.startRoll * kDegPerRad;
        r.rootAmount = profile->root.amount / io::siFactor(io::Quantity::Deviation, units);
      }
      d.relief[g] = r;
    }  // a digitised or fitted flank: the model's own
  }
  return d;
}

std::vector<PageDesign> summaryDesigns(const std::string& text, const GearSystem& system, const std::string& source) {
  nlohmann::ordered_json j;
  try {
    j = nlohmann::ordered_json::parse(text);
  } catch (const nlohmann::ordered_json::exception& e) {
    throw InputError(source + ": not JSON: " + e.what());
  }
  std::vector<PageDesign> designs;
  // A report: {"designs": {"unmodified": {"title", "pinion", "gear"}, ...}}.
  if (j.contains("designs") && j["designs"].is_object()) {
    for (const auto& [key, e] : j["designs"].items()) {
      PageDesign d;
      d.title = e.value("title", key);
      for (std::size_t g = 0; g < 2; ++g)
        d.relief[g] = summaryRelief(e.value(g == 0 ? "pinion" : "gear", nlohmann::ordered_json()), true, system.units);
      designs.push_back(std::move(d));
    }
  }
  // A Pareto study: {"pareto": [{"values", "pinion": {..., "designed"}, "gear"}, ...]}.
  if (j.contains("pareto") && j["pareto"].is_array()) {
    const auto& front = j["pareto"];
    const auto names = j.value("objectives", nlohmann::ordered_json::array());
    for (std::size_t i = 0; i < front.size(); ++i) {
      PageDesign d;
      d.title = "Pareto point " + std::to_string(i + 1) + " of " + std::to_string(front.size());
      if (front[i].contains("values") && names.size() == 2) {
        std::ostringstream v;
        v.precision(4);
        v << " (" << names[0].get<std::string>() << " " << front[i]["values"][0].get<double>() << ", "
          << names[1].get<std::string>() << " " << front[i]["values"][1].get<double>() << ")";
        d.title += v.str();
      }
      for (std::size_t g = 0; g < 2; ++g)
        d.relief[g] = summaryRelief(front[i].value(g == 0 ? "pinion" : "gear", nlohmann::ordered_json()), false, system.units);
      designs.push_back(std::move(d));
    }
  }
  return designs;
}

std::optional<std::string> reportPage(const io::ModelTree& tree, const GearSystem& system, const fs::path& modelFile,
                                      const std::vector<PageDesign>& designs, const std::vector<double>& speeds,
                                      const std::string& studyFile, std::string& note) {
  fs::path assets;
  try {
    assets = explorerAssets();
  } catch (const AssetsMissing& missing) {
    note = std::string("explore.html not written: ") + missing.what();
    return std::nullopt;
  }
  std::string titles;
  for (std::size_t i = 0; i < designs.size(); ++i) {
    titles += (i == 0 ? "" : i + 1 == designs.size() ? " and " : ", ") + designs[i].title;
  }
  const std::string origin = "The report's designs are loaded (the report of study " + studyFile +
                             ", report.html beside this page): " + titles +
                             ". Choose one under Design; the sliders start from the model's relief.";
  note = "explore.html: the relief explorer with these designs, beside report.html";
  return explorerPage({tree, system, titleOf(system, modelFile), modelFile.stem().string(), origin, designs,
                       speedBand(system, speeds)},
                      assets);
}

ExplorePage explorePage(const fs::path& input, const io::LoadOptions& load, const fs::path& resultsRoot) {
  const fs::path assets = explorerAssets();  // before the work: say at once when it cannot be done
  ExplorePage page;
  if (isStudyFile(input)) {
    study::StudyOverrides overrides;
    const study::Study s = study::loadStudy(input, overrides);
    page.study = true;
    page.name = s.name;
    const GearSystem& system = s.model.system;
    const std::array<double, 2> band = speedBand(system, s.report.surveySpeeds.empty() ? s.speeds : s.report.surveySpeeds);
    const fs::path summary = resultsRoot / s.name / "summary.json";
    std::vector<PageDesign> designs;
    if (const std::string text = readIfThere(summary); !text.empty()) {
      designs = summaryDesigns(text, system, summary.string());
      if (designs.empty()) designs = slicedReportDesigns(text, summary);
      page.designsFrom = summary.string();
    }
    for (const auto& d : designs) page.designs.push_back(d.title);
    const std::string origin = "Study " + input.filename().string() + ", model " + s.modelPath.filename().string() +
                               ". " +
                               (designs.empty() ? "No results of it were found in " + summary.string() +
                                                      ": run gearopt report or a Pareto study to add its designs."
                                                : std::to_string(designs.size()) + " designs of its results (" +
                                                      summary.string() + ") are loaded: choose one under Design.");
    page.html = explorerPage(
        {s.model.tree, system, titleOf(system, s.modelPath), s.modelPath.stem().string(), origin, designs, band},
        assets);
    return page;
  }
  const io::LoadedModel model = io::loadModel(input, load);
  page.name = input.stem().string();
  const std::string origin = "Model " + input.filename().string() + ".";
  page.html = explorerPage({model.tree,
                            model.system,
                            titleOf(model.system, input),
                            input.stem().string(),
                            origin,
                            {},
                            modelSpeedBand(model.system)},
                           assets);
  return page;
}

}  // namespace gearopt::explorer
