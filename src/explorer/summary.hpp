// What the explorer's evaluator reports of a session (src/explorer/session.hpp), as JSON and as
// named arrays: the one place they are made, for the WebAssembly bindings the page calls
// (src/explorer/wasm/bindings.cpp) and for the native build of the same calls the tests compare
// them with (tests/explorer/evaluate_native.cpp). SI in the numbers and arrays; the texts in the
// model's summary units, as the command line prints them (report::withUnit, the same digits).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/explorer/session.hpp"

namespace gearopt::explorer {

// "spur", "face" (thin slices of a helical or lead-modified face) or "bevel" (Tredgold slices).
const char* kindName(MeshKind kind);

// The page's units: "input" the model's own (sliders, number fields, the YAML), "summary" what
// `gearopt static` prints; each a label and the factor from SI.
nlohmann::ordered_json unitsJson(const Session& session);

// The geometry the sliders' ranges come from (Session::referenceGeometry): each gear's start of
// active profile and tip (roll angle deg, diameter in the model's length unit), the path length,
// the contact ratio, the relief starts the page offers, the root form roll angle (where root
// relief reaches its amount), and for slices their number and layout.
nlohmann::ordered_json geometryJson(const Session& session);

// The static solution of the current design at the current torque (evaluating it if needed):
// PTP STE, contact ratio, fillet stress, mesh stiffness, …; for a face K_Hβ, its place, the peak
// line load; for a bevel each slice's STE and load share (report::bevelSlicesJson).
nlohmann::ordered_json staticSummaryJson(Session& session);

// The arrays of the static solution the page draws, by name (staticArrayNames for the session's
// kind): over the mesh positions roll_deg, ste_m, unmodified_ste_m, mesh_stiffness_N_per_m,
// pinion_fillet_stress_Pa and gear_fillet_stress_Pa (spur: per pair, [pair · positions + k]; slices:
// the largest over slices and pairs at each position); spur pair_load_N; face face_position_m,
// cycle_line_load_N_per_m (per slice) and line_load_N_per_m ([slice · positions + k]); bevel
// slice_load_share and slice_ste_m ([slice · positions + k]). InputError for an unknown name.
std::vector<std::string> staticArrayNames(MeshKind kind);
std::vector<double> staticArray(Session& session, const std::string& name);

// A survey's steady states (Session::survey), one object each: rpm (the pinion's), dynamic_factor,
// dynamic_load_factor, max_dynamic_load_N, settled, finite, contact_loss, response.
nlohmann::ordered_json surveyJson(const std::vector<DynamicResult>& results);

}  // namespace gearopt::explorer
