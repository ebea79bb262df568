#include "src/report/map_report.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "models/errors.hpp"
#include "src/io/display_units.hpp"
#include "src/io/model_tree.hpp"
#include "src/io/numbers.hpp"
#include "src/io/schema.hpp"
#include "src/io/text.hpp"
#include "src/io/units.hpp"
#include "src/report/csv.hpp"
#include "src/report/plots_map.hpp"
#include "src/study/map_outputs.hpp"

namespace gearopt::report {

namespace {

using Json = nlohmann::ordered_json;
using Kind = study::MapAxis::Kind;

io::Quantity keyQuantity(const std::string& key) {
  const io::KeySpec* spec = io::findKey(key);
  return spec ? spec->quantity : io::Quantity::None;
}

Json numberOrNull(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

const io::Unit* unitOf(const study::OutputSpec& spec, const io::UnitSet& u) {
  switch (spec.unit) {
    case study::OutputUnit::Deviation: return &u.deviation;
    case study::OutputUnit::Force: return &u.force;
    case study::OutputUnit::Stress: return &u.stress;
    case study::OutputUnit::Stiffness: return &u.stiffness;
    default: return nullptr;
  }
}

std::string yName(const study::MapAxis& y) {
  if (y.kind == Kind::Speed) return "speed";
  if (y.kind == Kind::Torque) return "torque";
  return y.keys.front();
}

std::string quoted(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string q = "\"";
  for (char c : text) {
    if (c == '"') q += '"';
    q += c == '\n' ? ' ' : c;
  }
  return q + "\"";
}

// The y values in the model's units.
std::vector<double> yModelValues(const study::Study& study) {
  const auto& y = study.map->y;
  std::vector<double> v = y.values;
  if (y.kind == Kind::Torque) {
    const double f = io::siFactor(io::Quantity::Torque, study.model.system.units);
    for (double& t : v) t /= f;
  }
  return v;
}

std::string yModelUnit(const study::Study& study) {
  const auto& y = study.map->y;
  if (y.kind == Kind::Speed) return "rpm";
  if (y.kind == Kind::Torque) return std::string(io::unitLabel(io::Quantity::Torque, study.model.system.units));
  return keyModelUnit(y.keys.front(), study.model.system.units);
}

}  // namespace

double keyToSI(const std::string& key, double value, UnitSystem units) {
  const io::Quantity q = keyQuantity(key);
  if (q == io::Quantity::DiametralPitch) return value / io::kMetresPerInch;  // teeth per metre of diameter
  return value * io::siFactor(q, units);
}

std::string keySIUnit(const std::string& key) {
  switch (keyQuantity(key)) {
    case io::Quantity::AngleDeg: return "rad";
    case io::Quantity::DiametralPitch: return "1/m";
    case io::Quantity::Module: return "m";
    case io::Quantity::Speed: return "rpm";
    case io::Quantity::Viscosity: return "Pa·s";
    default: return std::string(io::unitLabel(keyQuantity(key), UnitSystem::SI));
  }
}

std::string keyModelUnit(const std::string& key, UnitSystem units) {
  return std::string(io::unitLabel(keyQuantity(key), units));
}

Json mapJson(const study::Study& study, const study::MapResult& result) {
  const study::MapSettings& map = *study.map;
  const UnitSystem units = study.model.system.units;
  Json j;
  j["study"] = study.name;
  j["model"] = study.modelPath.filename().string();
  j["torque_Nm"] = study.objective.torque;
  j["x_keys"] = map.x.keys;
  std::vector<double> x;
  for (double v : result.x) x.push_back(keyToSI(map.x.keys.front(), v, units));
  j["x"] = x;
  j["x_unit"] = keySIUnit(map.x.keys.front());
  j["y_key"] = yName(map.y);
  if (map.y.kind == Kind::Keys) j["y_keys"] = map.y.keys;
  std::vector<double> y = result.y;
  if (map.y.kind == Kind::Keys) {
    for (double& v : y) v = keyToSI(map.y.keys.front(), v, units);
  }
  j["y"] = y;
  j["y_unit"] = map.y.kind == Kind::Speed ? "rpm" : map.y.kind == Kind::Torque ? "N·m" : keySIUnit(map.y.keys.front());
  const bool dynamic = map.y.kind == Kind::Speed || [&] {
    for (const auto& o : map.outputs) {
      if (study::findOutput(o)->need == study::OutputNeed::Dynamic) return true;
    }
    return false;
  }();
  if (dynamic && map.y.kind != Kind::Speed) j["rpm"] = map.rpm;
  const std::size_t nx = result.x.size(), ny = result.y.size();
  Json outputs = Json::object();
  for (std::size_t o = 0; o < map.outputs.size(); ++o) {
    const study::OutputSpec& spec = *study::findOutput(map.outputs[o]);
    Json rows = Json::array();
    for (std::size_t ix = 0; ix < nx; ++ix) {
      Json row = Json::array();
      for (std::size_t iy = 0; iy < ny; ++iy) {
        const double v = result.at(ix, iy).values[o];
        row.push_back(!std::isfinite(v) ? Json(nullptr) : spec.flag ? Json(v != 0.0) : Json(v));
      }
      rows.push_back(std::move(row));
    }
    outputs[std::string(spec.name) + std::string(spec.siSuffix)] = std::move(rows);
  }
  j["outputs"] = std::move(outputs);
  Json derived = Json::object();
  if (!map.xLabel.empty()) {
    Json values = Json::array();
    for (double v : result.xDerived) values.push_back(numberOrNull(v));
    derived[map.xLabel] = std::move(values);
  }
  j["x_derived"] = std::move(derived);
  Json valid = Json::array();
  for (const auto& v : result.valid) valid.push_back(v ? Json(*v) : Json(nullptr));
  j["valid"] = std::move(valid);
  Json settled = Json::array(), status = Json::array();
  Json messages = Json::array();
  for (std::size_t ix = 0; ix < nx; ++ix) {
    Json srow = Json::array(), trow = Json::array();
    if (result.valid[ix] && !*result.valid[ix]) {
      messages.push_back({{"x_index", ix}, {"message", result.xMessage[ix]}});
    }
    for (std::size_t iy = 0; iy < ny; ++iy) {
      const study::MapPoint& p = result.at(ix, iy);
      srow.push_back(p.settled);
      trow.push_back(study::statusName(p.status));
      const bool own = (p.status == study::PointStatus::Invalid || p.status == study::PointStatus::Failed) &&
                       p.message != result.xMessage[ix];
      if (own) messages.push_back({{"x_index", ix}, {"y_index", iy}, {"message", p.message}});
    }
    settled.push_back(std::move(srow));
    status.push_back(std::move(trow));
  }
  j["settled"] = std::move(settled);
  j["status"] = std::move(status);
  j["messages"] = std::move(messages);
  j["interrupted"] = result.interrupted;
  return j;
}

std::string mapCsv(const study::Study& study, const study::MapResult& result) {
  const study::MapSettings& map = *study.map;
  const UnitSystem units = study.model.system.units;
  const io::UnitSet u = io::fileUnits(units);
  const auto suffix = [](std::string unit) {
    std::string s;
    for (char c : unit) {
      if (c == '/') {
        s += "_per_";
      } else if (std::isalnum(static_cast<unsigned char>(c))) {
        s += c;
      }
    }
    return s.empty() ? s : "_" + s;
  };
  std::vector<std::string> header{"x_index", "y_index"};
  for (const auto& k : map.x.keys) header.push_back(k + suffix(keyModelUnit(k, units)));
  if (!map.xLabel.empty()) header.push_back(map.xLabel);
  const std::string yUnit = yModelUnit(study);
  header.push_back(yName(map.y) + (map.y.kind == Kind::Speed ? "_rpm" : suffix(yUnit == "lb·in" ? "lbin" : yUnit == "N·m" ? "Nm" : yUnit)));
  for (const char* h : {"valid", "status", "settled", "response"}) header.push_back(h);
  std::vector<const io::Unit*> outputUnits;
  for (const auto& name : map.outputs) {
    const study::OutputSpec& spec = *study::findOutput(name);
    const io::Unit* unit = unitOf(spec, u);
    outputUnits.push_back(unit);
    header.push_back(std::string(spec.name) + (unit ? "_" + std::string(unit->suffix) : ""));
  }
  header.push_back("message");
  report::CsvTable table(header);
  const auto n = [](double v) { return std::isfinite(v) ? io::formatNumber(v) : std::string(); };
  const std::vector<double> y = yModelValues(study);
  for (std::size_t ix = 0; ix < result.x.size(); ++ix) {
    for (std::size_t iy = 0; iy < y.size(); ++iy) {
      const study::MapPoint& p = result.at(ix, iy);
      std::vector<std::string> cells{std::to_string(ix), std::to_string(iy)};
      for (std::size_t k = 0; k < map.x.keys.size(); ++k) cells.push_back(n(result.x[ix]));
      if (!map.xLabel.empty()) cells.push_back(n(result.xDerived[ix]));
      cells.push_back(n(y[iy]));
      cells.push_back(result.valid[ix] ? (*result.valid[ix] ? "1" : "0") : "");
      cells.push_back(study::statusName(p.status));
      cells.push_back(p.settled ? "1" : "0");
      cells.push_back(p.response);
      for (std::size_t o = 0; o < outputUnits.size(); ++o) {
        const double v = p.values[o];
        cells.push_back(n(outputUnits[o] ? outputUnits[o]->fromSI(v) : v));
      }
      cells.push_back(quoted(p.message));
      table.addCells(cells);
    }
  }
  return table.text();
}

std::string mapSummary(const study::Study& study, const study::MapResult& result) {
  const study::MapSettings& map = *study.map;
  const io::UnitSet summary = io::summaryUnits(study.model.system.units);
  std::size_t counts[5] = {};
  for (const study::MapPoint& p : result.points) ++counts[static_cast<int>(p.status)];
  std::size_t invalidX = 0;
  for (const auto& v : result.valid) invalidX += v && !*v;
  std::string keys;
  for (const auto& k : map.x.keys) keys += (keys.empty() ? "" : " = ") + k;
  std::string text = study.name + ": map of " + std::to_string(result.x.size()) + " x (" + keys + ") × " +
                     std::to_string(result.y.size()) + " " + yName(map.y) + " values, " +
                     std::to_string(result.points.size()) + " points\n";
  text += "  ok " + std::to_string(counts[0]) + ", unsettled " + std::to_string(counts[1]) + " (window statistics), " +
          "invalid " + std::to_string(counts[2]) + " (" + std::to_string(invalidX) + " x values), failed " +
          std::to_string(counts[3]) + ", not computed " + std::to_string(counts[4]) + "\n";
  for (std::size_t o = 0; o < map.outputs.size(); ++o) {
    double lo = INFINITY, hi = -INFINITY;
    std::size_t at = 0;
    for (std::size_t i = 0; i < result.points.size(); ++i) {
      const double v = result.points[i].values[o];
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, v);
      if (v > hi) {
        hi = v;
        at = i;
      }
    }
    if (!std::isfinite(hi)) continue;
    const std::size_t ny = result.y.size();
    const io::Unit* unit = unitOf(*study::findOutput(map.outputs[o]), summary);
    const auto shown = [&](double v) {
      return io::significant(unit ? unit->fromSI(v) : v, 4) + (unit ? " " + std::string(unit->label) : "");
    };
    text += "  " + map.outputs[o] + ": " + shown(lo) + " to " + shown(hi) + ", highest at x = " +
            io::formatNumber(result.x[at / ny]) + ", " + yName(map.y) + " = " +
            io::significant(yModelValues(study)[at % ny], 6) + " " + yModelUnit(study) + "\n";
  }
  for (std::size_t ix = 0; ix < result.x.size(); ++ix) {
    if (result.valid[ix] && !*result.valid[ix]) {
      text += "  invalid x = " + io::formatNumber(result.x[ix]) + ": " + result.xMessage[ix] + "\n";
    }
  }
  if (result.interrupted) {
    text += "INTERRUPTED: " + std::to_string(result.itemsDone) + " of " + std::to_string(result.items) +
            " work items completed; map.csv and map.json hold those, the others are flagged not-computed (no "
            "charts for an interrupted map).\n";
  }
  return text;
}

std::vector<std::string> mapChartNames() { return {"map_contour", "map_surface", "map_curves"}; }

std::vector<std::string> mapChartSelection(const std::optional<std::string>& plots) {
  const std::vector<std::string> names = mapChartNames();
  if (!plots || *plots == "all") return names;
  if (*plots == "none") return {};
  std::vector<std::string> chosen;
  std::stringstream list(*plots);
  std::string name;
  std::string known;
  for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
  while (std::getline(list, name, ',')) {
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      throw InputError("--plots " + *plots + ": " +
                       io::problemText("plots", name, "unknown map chart", "all, none, or a list of " + known));
    }
    chosen.push_back(name);
  }
  return chosen;
}

std::vector<OutputFile> mapChartFiles(const study::Study& study, const study::MapResult& result,
                                              const std::vector<std::string>& charts,
                                              const std::filesystem::path& folder) {
  std::vector<OutputFile> files;
  const study::MapSettings& map = *study.map;
  const UnitSystem units = study.model.system.units;
  const io::UnitSet u = io::summaryUnits(units);
  const auto wants = [&](const char* name) { return std::find(charts.begin(), charts.end(), name) != charts.end(); };
  // The derived quantity places the x values when every x has one and they ascend; otherwise
  // the x values themselves (the derived one is then in the CSV and JSON only).
  bool derived = !map.xLabel.empty();
  for (std::size_t i = 0; derived && i < result.xDerived.size(); ++i) {
    derived = std::isfinite(result.xDerived[i]) && (i == 0 || result.xDerived[i] > result.xDerived[i - 1]);
  }
  const study::DerivedSpec* derivedSpec = derived ? study::findDerived(map.xLabel) : nullptr;
  std::string keys;
  for (const auto& k : map.x.keys) keys += (keys.empty() ? "" : " = ") + k;
  const std::vector<double> y = yModelValues(study);
  const std::size_t nx = result.x.size(), ny = y.size();
  for (std::size_t o = 0; o < map.outputs.size(); ++o) {
    const study::OutputSpec& spec = *study::findOutput(map.outputs[o]);
    const io::Unit* unit = unitOf(spec, u);
    report::MapChartData d;
    d.title = std::string(spec.name) + " map";
    d.subtitle = study.name + " (" + study.modelPath.filename().string() + ")";
    d.xAxis.label = derivedSpec ? std::string(derivedSpec->text) : keys;
    d.xAxis.unit = derivedSpec ? "" : keyModelUnit(map.x.keys.front(), units);
    d.yAxis.label = map.y.kind == Kind::Speed    ? "Pinion speed"
                    : map.y.kind == Kind::Torque ? "Pinion torque"
                                                 : map.y.keys.front();
    d.yAxis.unit = yModelUnit(study);
    d.zAxis.label = std::string(spec.name);
    d.zAxis.unit = unit ? std::string(unit->label) : "";
    d.x = derivedSpec ? result.xDerived : result.x;
    d.y = y;
    d.z.resize(nx * ny);
    for (std::size_t i = 0; i < nx * ny; ++i) {
      const double v = result.points[i].values[o];
      d.z[i] = unit ? unit->fromSI(v) : v;
    }
    for (std::size_t ix = 0; ix < nx; ++ix) {
      d.curveLabels.push_back((derivedSpec ? std::string(derivedSpec->name) : map.x.keys.front()) + " = " +
                              io::significant(d.x[ix], 4));
    }
    bool any = false;
    for (double v : d.z) any = any || std::isfinite(v);
    if (!any) continue;  // nothing to draw (every point invalid, or not computed)
    if (report::drawingStopped()) break;  // a signal: the charts drawn so far
    const std::string stem = "_" + std::string(spec.name);
    // A contour and a surface need a grid: two values on each axis at least.
    const bool grid = nx >= 2 && ny >= 2;
    if (wants("map_contour") && grid) {
      files.push_back({folder / ("map_contour" + stem + ".png"), report::renderContour(d, report::ImageFormat::Png)});
      files.push_back({folder / ("map_contour" + stem + ".svg"), report::renderContour(d, report::ImageFormat::Svg)});
    }
    if (wants("map_surface") && grid && !report::drawingStopped()) {
      files.push_back({folder / ("map_surface" + stem + ".png"), report::renderSurface(d, report::ImageFormat::Png)});
      files.push_back({folder / ("map_surface" + stem + ".svg"), report::renderSurface(d, report::ImageFormat::Svg)});
    }
    if (wants("map_curves") && !report::drawingStopped()) {
      for (auto& f : report::chartFiles(report::mapCurvesChart(d), folder, "map_curves" + stem)) files.push_back(std::move(f));
    }
  }
  return files;
}

}  // namespace gearopt::report
