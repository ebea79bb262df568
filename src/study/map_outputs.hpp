// The vocabulary of a design-space map (gearopt map, a study's `map:` section): what it can show at
// each point and what each needs, and what a computed map holds. The
// dynamic outputs a steady state at a speed, the static ones only the static solution at the
// map's torque (constant along a speed axis, so a speed axis does not take them), and a few
// the dynamic solution reports as well (ste_ptp, max_static_load: static, but allowed on a
// speed axis, where they repeat the x's static value).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace gearopt::study {

enum class OutputNeed { Dynamic, Either, Static };
// The unit family of a value (io::UnitSet's members), for the CSV's model units.
enum class OutputUnit { None, Deviation, Force, Stress, Stiffness };  // Deviation: transmission errors (µm for metric)

struct OutputSpec {
  std::string_view name;       // as the study writes it: "dynamic_load_factor"
  OutputNeed need;
  OutputUnit unit;             // None: a ratio or a flag
  std::string_view siSuffix;   // JSON key suffix ("_N", "_m", "_Pa", "_N_per_m"), empty for ratios
  bool flag = false;           // true/false (contact_loss)
};

std::span<const OutputSpec> outputSpecs();
const OutputSpec* findOutput(std::string_view name);
std::string outputNamesText();  // "dynamic_load_factor, dynamic_factor, ..." for messages

// Quantities of an x axis that a map can derive from each x's model (x_label).
struct DerivedSpec {
  std::string_view name;  // "contact_ratio"
  std::string_view text;  // axis label: "Contact ratio"
};
std::span<const DerivedSpec> derivedSpecs();
const DerivedSpec* findDerived(std::string_view name);
std::string derivedNamesText();

enum class PointStatus { Ok, Unsettled, Invalid, Failed, NotComputed };
// "ok", "unsettled" (no orbit: window statistics), "invalid" (the point's model cannot be built
// or solved statically), "failed" (the dynamic solution is not finite), "not-computed" (stopped).
const char* statusName(PointStatus status);

struct MapPoint {
  PointStatus status = PointStatus::NotComputed;
  bool settled = false;        // an orbit (or undamped, or static outputs only)
  std::string response;        // the dynamic response ("periodic", "period-2", ...); empty if static only
  std::vector<double> values;  // one per output, SI; NaN where none
  std::string message;         // invalid or failed: why
};

// A computed map (src/analysis/map.hpp), every point flagged rather than fatal.
struct MapResult {
  std::vector<double> x;          // the x values, model units
  std::vector<double> y;          // model units (keys), rpm (speed), N·m (torque)
  std::vector<std::optional<bool>> valid;      // [x]: the x's model could be built and solved
  std::vector<std::string> xMessage;           // [x]: why not
  std::vector<double> xDerived;                // [x]: the x_label quantity, NaN where none
  std::vector<MapPoint> points;                // [ix * y.size() + iy]
  bool interrupted = false;
  std::size_t items = 0;                       // work items, and how many were completed
  std::size_t itemsDone = 0;
  const MapPoint& at(std::size_t ix, std::size_t iy) const { return points[ix * y.size() + iy]; }
};

struct MapSettings;
// The --set arguments of x value `ix` (and y value `iy` of a keys axis): `KEY=VALUE` for each
// tied key, VALUE in the shortest form that reads back to the same number.
std::vector<std::string> pointOverrides(const MapSettings& map, std::size_t ix, std::optional<std::size_t> iy);

}  // namespace gearopt::study
