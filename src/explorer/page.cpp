#include "src/explorer/page.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "src/io/model_document.hpp"
#include "src/io/numbers.hpp"
#include "src/io/schema.hpp"
#include "src/io/units.hpp"
#include "src/io/yaml_writer.hpp"
#include "src/report/report_document.hpp"

namespace gearopt::explorer {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

#ifndef GEAROPT_EXPLORER_ASSETS
#define GEAROPT_EXPLORER_ASSETS ""
#endif

// What the page inlines from the assets folder, in this order (docs/explore.md lists them).
constexpr const char* kWasm = "gearopt_explorer.wasm";
constexpr const char* kGlue = "gearopt_explorer.js";
constexpr const char* kChartScript = "uplot.iife.min.js";
constexpr const char* kChartStyle = "uPlot.min.css";
constexpr const char* kChartLicence = "uPlot.LICENSE";
constexpr const char* kBody = "page/explore-body.html";
constexpr const char* kStyle = "page/explore.css";
constexpr const char* kScript = "page/explore.js";

std::string readAsset(const fs::path& assets, const char* name) {
  std::ifstream in(assets / name, std::ios::binary);
  if (!in) throw AssetsMissing("the explorer's asset " + (assets / name).string() + " cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Text inside <script> or <style> must not close the element early.
std::string inlined(std::string text, const char* name, const char* element) {
  const std::string close = std::string("</") + element;
  for (auto at = text.find("</"); at != std::string::npos; at = text.find("</", at + 2)) {
    std::string tag = text.substr(at, close.size());
    for (char& c : tag) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (tag == close) throw AssetsMissing(std::string("the explorer's asset ") + name + " contains " + close);
  }
  return text;
}

// JSON inside <script type="application/json">: "</" written as "<\/", which JSON reads back as "</".
std::string scriptJson(const Json& j) {
  std::string text = j.dump();
  for (auto at = text.find("</"); at != std::string::npos; at = text.find("</", at + 3)) text.replace(at, 2, "<\\/");
  return text;
}

Json reliefJson(const std::optional<PageRelief>& r) {
  if (!r) return nullptr;
  return {{"type", r->type},
          {"start_key", r->startKey},
          {"start", r->start},
          {"amount", r->amount},
          {"root_start", r->rootStart},
          {"root_amount", r->rootAmount}};
}

// The model's own modification of one gear: its slider values when it is a tip relief the sliders
// can set (the values as the model file wrote them), else nullopt (digitised, fitted, conventional).
std::optional<PageRelief> modelRelief(const io::ModelTree& tree, const GearSystem& system, int gear) {
  const ModificationSpec& spec = system.modification[static_cast<std::size_t>(gear)];
  const std::string prefix = "modification." + std::string(io::kGearNames[gear]) + ".";
  if (spec.type == ModificationType::None) return PageRelief{"none", "start_roll_deg", 0.0, 0.0};
  if (spec.type != ModificationType::Linear && spec.type != ModificationType::Parabolic1 &&
      spec.type != ModificationType::Parabolic2) {
    return std::nullopt;
  }
  PageRelief r;
  r.type = tree.text(prefix + "type");
  for (const char* key : {"start_percent", "start_roll_deg", "start_diameter", "start_length"}) {
    if (const auto v = io::parseReal(tree.text(prefix + key))) {
      r.startKey = key;
      r.start = *v;
      break;
    }
  }
  if (r.startKey.empty()) {  // the default start: 100 % of the way from the first transition point
    r.startKey = "start_percent";
    r.start = 100.0;
  }
  r.amount = io::parseReal(tree.text(prefix + "amount")).value_or(0.0);
  // Root relief: its start only with an amount (as the model reader takes them).
  r.rootAmount = io::parseReal(tree.text(prefix + "root_amount")).value_or(0.0);
  if (r.rootAmount > 0.0) r.rootStart = io::parseReal(tree.text(prefix + "root_start_roll_deg")).value_or(0.0);
  return r;
}

// The lead keys a face's sliders set (explorer::setFaceKey), in the page's order.
constexpr const char* kLeadKeys[] = {"lead_modification.pinion.crowning",
                                     "lead_modification.gear.crowning",
                                     "mesh.misalignment",
                                     "lead_modification.pinion.end_relief_i.amount",
                                     "lead_modification.pinion.end_relief_i.length",
                                     "lead_modification.pinion.end_relief_ii.amount",
                                     "lead_modification.pinion.end_relief_ii.length"};

bool slicedFace(const GearSystem& system) { return !system.face.spur() && !system.bevel.active(); }

// The model as YAML without its modification section, and each gear's own block of it ("  pinion:
// ..." lines), for the page to put together the model of the design it shows.
std::pair<std::string, std::array<std::string, 2>> modelYaml(const io::ModelTree& tree, const GearSystem& system,
                                                             const std::string& title) {
  io::ModelTree base = tree.clone();
  base.erase("modification");
  // The design's torque goes where this stands (the page writes it as io::formatReal does); for
  // a face, each lead key the sliders set too.
  base.setScalar("operating.torque", "@@TORQUE@@", io::Origin{});
  if (slicedFace(system)) {
    for (const char* key : kLeadKeys) base.setScalar(key, std::string("@@") + key + "@@", io::Origin{});
  }
  const std::string header = "The model " + title + " with the relief set in gearopt's relief explorer";
  std::array<std::string, 2> blocks;
  for (int g = 0; g < 2; ++g) {
    io::ModelTree only = tree.clone();
    for (const std::string& section : io::sectionChildren("")) {
      if (section != "modification" && section != "units") only.erase(section);
    }
    only.erase("modification." + std::string(io::kGearNames[1 - g]));
    const std::string text = io::writeYamlModel(only, "");
    const auto at = text.find("modification:\n");
    if (at != std::string::npos) blocks[static_cast<std::size_t>(g)] = text.substr(at + 14);
    while (!blocks[static_cast<std::size_t>(g)].empty() && blocks[static_cast<std::size_t>(g)].back() == '\n') {
      blocks[static_cast<std::size_t>(g)].pop_back();
    }
    if (!blocks[static_cast<std::size_t>(g)].empty()) blocks[static_cast<std::size_t>(g)] += '\n';
  }
  return {io::writeYamlModel(base, header), blocks};
}

}  // namespace

fs::path explorerAssets() {
  const char* set = std::getenv("GEAROPT_EXPLORER_DIR");
  const fs::path dir = set != nullptr && *set != '\0' ? fs::path(set) : fs::path(GEAROPT_EXPLORER_ASSETS);
  std::error_code error;
  if (dir.empty() || !fs::is_regular_file(dir / kWasm, error)) {
    throw AssetsMissing("this gearopt has no relief explorer: the WebAssembly module " + std::string(kWasm) +
                        " is not in " + (dir.empty() ? std::string("(no folder compiled in)") : dir.string()) +
                        "; build it with `bash scripts/build-explorer.sh` (scripts/test.sh does) or set "
                        "GEAROPT_EXPLORER_DIR to a folder that holds it (docs/explore.md)");
  }
  return dir;
}

PageRelief rollAngleRelief(UnitSystem units, std::string_view shape, double startRoll, double amount) {
  // As study::designModelYaml writes the design models: degrees = rad · 180/π, amount / the
  // deviation unit's factor.
  return {std::string(shape), "start_roll_deg", startRoll * kDegPerRad,
          amount / io::siFactor(io::Quantity::Deviation, units)};
}

PageDesign modelDesign(const std::string& title, const io::ModelTree& tree, const GearSystem& system) {
  PageDesign d;
  d.title = title;
  for (int g = 0; g < 2; ++g) d.relief[static_cast<std::size_t>(g)] = modelRelief(tree, system, g);
  if (slicedFace(system)) {
    for (const char* key : kLeadKeys) d.lead.emplace_back(key, io::parseReal(tree.text(key)).value_or(0.0));
  }
  return d;
}

std::string explorerPage(const PageInputs& in, const fs::path& assets) {
  const auto [baseYaml, ownBlocks] = modelYaml(in.tree, in.system, in.title);
  Json data;
  data["title"] = in.title;
  data["origin"] = in.origin;
  data["file_stem"] = in.fileStem;
  data["version"] = GEAROPT_VERSION;
  data["document"] = io::modelDocument(in.system);
  data["units"] = io::unitSystemName(in.system.units);
  data["torque"] = in.system.torque / io::siFactor(io::Quantity::Torque, in.system.units);
  data["speed_band_rpm"] = {in.speedBand[0], in.speedBand[1]};
  data["base_yaml"] = baseYaml;
  Json own = Json::array();
  for (int g = 0; g < 2; ++g) {
    const auto relief = modelRelief(in.tree, in.system, g);
    Json j = reliefJson(relief);
    if (!relief) {
      j = Json{{"type", nullptr}};
    }
    j["model_type"] = std::string(modificationTypeName(in.system.modification[static_cast<std::size_t>(g)].type));
    j["yaml"] = ownBlocks[static_cast<std::size_t>(g)];
    own.push_back(j);
  }
  data["model_relief"] = own;
  // A face's lead keys with the model's values as written (0 where it gives none), the unit of each.
  Json lead = Json::array();
  if (slicedFace(in.system)) {
    for (const char* key : kLeadKeys) {
      const io::KeySpec* spec = io::findKey(key);
      lead.push_back({{"key", key},
                      {"value", io::parseReal(in.tree.text(key)).value_or(0.0)},
                      {"unit", std::string(io::unitLabel(spec->quantity, in.system.units))}});
    }
  }
  data["lead"] = lead;
  Json designs = Json::array();
  for (const PageDesign& d : in.designs) {
    Json dl = Json::object();
    for (const auto& [key, value] : d.lead) dl[key] = value;
    designs.push_back(
        {{"title", d.title}, {"relief", {reliefJson(d.relief[0]), reliefJson(d.relief[1])}}, {"lead", dl}});
  }
  data["designs"] = designs;

  std::string html = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  // Nothing may come from elsewhere: scripts and styles inline, the WebAssembly module compiled
  // from the page's own bytes.
  html +=
      "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; script-src 'unsafe-inline' "
      "'wasm-unsafe-eval'; style-src 'unsafe-inline'; img-src data: blob:\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<title>GearOpt relief explorer</title>\n";
  html += "<style>\n" + inlined(readAsset(assets, kChartStyle), kChartStyle, "style") + "\n" +
          inlined(readAsset(assets, kStyle), kStyle, "style") + "\n</style>\n</head>\n<body>\n";
  html += readAsset(assets, kBody);
  html += "<script type=\"application/json\" id=\"gearopt-data\">" + scriptJson(data) + "</script>\n";
  html += "<script type=\"application/octet-stream\" id=\"gearopt-wasm\">" +
          report::base64(readAsset(assets, kWasm)) + "</script>\n";
  html += "<script type=\"text/plain\" id=\"uplot-licence\">" +
          inlined(readAsset(assets, kChartLicence), kChartLicence, "script") + "</script>\n";
  for (const char* script : {kGlue, kChartScript, kScript}) {
    html += "<script>\n" + inlined(readAsset(assets, script), script, "script") + "\n</script>\n";
  }
  html += "</body>\n</html>\n";
  return html;
}

}  // namespace gearopt::explorer
