// What `gearopt map` writes from a MapResult: the JSON document (SI), map.csv (long format, one
// row per point, the model's units), the summary and the charts (src/report/plots_map.hpp).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "src/report/output_files.hpp"
#include "src/study/map_outputs.hpp"
#include "src/study/study_config.hpp"

namespace gearopt::report {

// The JSON document without "run": x_keys, x (SI), y_key, y, outputs {name_unit: [x][y]},
// x_derived, valid [x], settled [x][y], status [x][y], messages, interrupted.
nlohmann::ordered_json mapJson(const study::Study& study, const study::MapResult& result);

std::string mapCsv(const study::Study& study, const study::MapResult& result);

std::string mapSummary(const study::Study& study, const study::MapResult& result);

// The chart names --plots takes for a map: map_contour, map_surface, map_curves.
std::vector<std::string> mapChartNames();
// The charts --plots all|none|LIST names (all when unset); an unknown name is an InputError.
std::vector<std::string> mapChartSelection(const std::optional<std::string>& plots);
// One contour, surface and family of curves per output (map_contour_<output>.png/.svg, ...),
// those of `charts` (names of mapChartNames()).
std::vector<OutputFile> mapChartFiles(const study::Study& study, const study::MapResult& result,
                                              const std::vector<std::string>& charts,
                                              const std::filesystem::path& folder);

// The x value's SI value and unit ("m", "rad", "rpm", ...) of a model key's quantity.
double keyToSI(const std::string& key, double value, UnitSystem units);
std::string keySIUnit(const std::string& key);
std::string keyModelUnit(const std::string& key, UnitSystem units);

}  // namespace gearopt::report
