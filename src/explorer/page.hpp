// explore.html (docs/explore.md): the relief explorer as one self-contained page — the
// WebAssembly evaluator, its JavaScript glue, the uPlot chart library and its licence, the page's
// script and style, the model (as a model document and as YAML) and the designs to load, all
// inlined; it opens from file:// with no server and fetches nothing.
//
// The assets come from scripts/build-explorer.sh (the test command builds them, the lean main job
// does not): explorerAssets() finds them, in $GEAROPT_EXPLORER_DIR if set, else in the folder this
// binary's build wrote them to (GEAROPT_EXPLORER_ASSETS, compiled in by CMake).
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "models/gear_system.hpp"
#include "src/io/model_tree.hpp"

namespace gearopt::explorer {

// The explorer's assets are not there: this gearopt was built without them (or they were
// removed). What it says names the folder looked in and how to build them.
class AssetsMissing : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The assets folder; throws AssetsMissing when the WebAssembly module is not in it.
std::filesystem::path explorerAssets();

// One gear's relief as the page's sliders hold it, in the model's units (see reliefSpec).
struct PageRelief {
  std::string type;      // none, linear, parabolic1, parabolic2
  std::string startKey;  // start_roll_deg, start_diameter, start_percent, start_length
  double start = 0.0;
  double amount = 0.0;
  // Root relief of the same shape (the model's root_start_roll_deg, deg, and root_amount, its
  // deviation unit); rootAmount 0 = none.
  double rootStart = 0.0;
  double rootAmount = 0.0;
};

// A design the page can load: each gear's relief, or the model's own (nullopt); for a face of
// thin slices the lead keys the page's lead sliders set (lead_modification.pinion.crowning, …,
// mesh.misalignment: the model's keys, values in its units), a key not listed the model's own.
struct PageDesign {
  std::string title;
  std::array<std::optional<PageRelief>, 2> relief;
  std::vector<std::pair<std::string, double>> lead;
};

// A design as a model holds it (the design models `report` writes, read back): each gear's relief
// as its modification keys give it (tip and root relief; nullopt for a digitised, fitted or
// conventional one) and, for a face of thin slices, every lead key the page's sliders set (0 where
// the model gives none).
PageDesign modelDesign(const std::string& title, const io::ModelTree& tree, const GearSystem& system);

// A tip relief in SI (roll angle in rad, amount in m) as a PageRelief with a start_roll_deg, the
// values the design models of `report` and `optimise` hold (study::designModelYaml).
PageRelief rollAngleRelief(UnitSystem units, std::string_view shape, double startRoll, double amount);

struct PageInputs {
  const io::ModelTree& tree;  // the model as read (for its YAML and its relief as written)
  const GearSystem& system;
  std::string title;          // what the page is about: "Test Case 1 (TEST-1.IN)"
  std::string fileStem;       // the model file's stem, naming the downloaded design ("TEST-1")
  std::string origin;         // a sentence the page shows, e.g. where its designs come from
  std::vector<PageDesign> designs;
  std::array<double, 2> speedBand{};  // rpm, the survey's default band
};

// The page, with the assets of `assets` inlined.
std::string explorerPage(const PageInputs& inputs, const std::filesystem::path& assets);

}  // namespace gearopt::explorer
