#include "src/io/schema.hpp"

#include <algorithm>

#include "models/gear_system.hpp"
#include "models/helical_static.hpp"
#include "models/safety_factors.hpp"
#include "src/io/numbers.hpp"

namespace gearopt::io {

bool Bound::contains(double value) const {
  const bool aboveLo = loOpen ? value > lo : value >= lo;
  const bool belowHi = hiOpen ? value < hi : value <= hi;
  return aboveLo && belowHi;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Bound positive() { return {0.0, kInf, true, true}; }
Bound nonNegative() { return {0.0, kInf, false, true}; }
Bound closed(double lo, double hi) { return {lo, hi, false, false}; }
Bound anyNumber() { return {}; }

KeySpec real(std::string key, Quantity quantity, Bound bound, std::string defaultValue,
             std::string legacy = {}) {
  KeySpec spec;
  spec.key = std::move(key);
  spec.quantity = quantity;
  spec.bound = bound;
  spec.required = defaultValue.empty();
  spec.defaultValue = std::move(defaultValue);
  spec.legacyName = std::move(legacy);
  return spec;
}

KeySpec optionalReal(std::string key, Quantity quantity, Bound bound, std::string legacy = {}) {
  KeySpec spec = real(std::move(key), quantity, bound, "", std::move(legacy));
  spec.required = false;
  return spec;
}

KeySpec integer(std::string key, Bound bound, std::string defaultValue, std::string legacy = {}) {
  KeySpec spec = real(std::move(key), Quantity::None, bound, std::move(defaultValue), std::move(legacy));
  spec.kind = ValueKind::Integer;
  return spec;
}

KeySpec flag(std::string key, std::string defaultValue, std::string legacy = {}) {
  KeySpec spec;
  spec.key = std::move(key);
  spec.kind = ValueKind::Bool;
  spec.defaultValue = std::move(defaultValue);
  spec.legacyName = std::move(legacy);
  return spec;
}

KeySpec choice(std::string key, std::vector<std::string> choices, std::string defaultValue,
               std::string legacy = {}) {
  KeySpec spec;
  spec.key = std::move(key);
  spec.kind = ValueKind::Choice;
  spec.choices = std::move(choices);
  spec.required = defaultValue.empty();
  spec.defaultValue = std::move(defaultValue);
  spec.legacyName = std::move(legacy);
  return spec;
}

KeySpec list(std::string key, ValueKind kind, Quantity quantity) {
  KeySpec spec;
  spec.key = std::move(key);
  spec.kind = kind;
  spec.quantity = quantity;
  return spec;
}

// The face width (MODEL.md §9; models/face_spec.hpp): the helix, the mesh misalignment, each
// gear's lead modification (ISO 21771 names) and a measured topography. Kept in one block so that
// the face's keys stay together.
void appendFaceKeys(std::vector<KeySpec>& keys) {
  using Q = Quantity;
  // β at the reference circle; the cutter's module and pressure angle are the normal ones.
  keys.push_back(real("helical.helix_angle_deg", Q::AngleDeg, {0.0, 90.0, false, true}, "0"));
  keys.push_back(choice("helical.hand", {"right", "left"}, "right"));
  // f_ma, in the plane of action: the separation across the face, zero at its centre.
  keys.push_back(real("mesh.misalignment", Q::Deviation, anyNumber(), "0"));
  // The number of thin slices the face is solved as (models/helical_static.hpp); bounded so that
  // a typo cannot ask for hours of table building.
  keys.push_back(integer("mesh.slices", {1.0, 400.0, false, false}, std::to_string(kDefaultFaceSlices)));
  for (int g = 0; g < 2; ++g) {
    const std::string p = "lead_modification." + std::string(kGearNames[g]) + ".";
    keys.push_back(real(p + "crowning", Q::Deviation, nonNegative(), "0"));
    for (const std::string end : {"end_relief_i.", "end_relief_ii."}) {
      keys.push_back(real(p + end + "amount", Q::Deviation, nonNegative(), "0"));
      keys.push_back(real(p + end + "length", Q::Length, nonNegative(), "0"));
      keys.push_back(choice(p + end + "shape", {"linear", "parabolic"}, "linear"));
    }
    keys.push_back(real(p + "helix_slope", Q::Deviation, anyNumber(), "0"));
  }
  for (int g = 0; g < 2; ++g) {
    const std::string p = "topography." + std::string(kGearNames[g]) + ".";
    keys.push_back(list(p + "roll_deg", ValueKind::Numbers, Q::AngleDeg));
    keys.push_back(list(p + "face_position", ValueKind::Numbers, Q::Length));
    keys.push_back(list(p + "deviation", ValueKind::Matrix, Q::Deviation));
    keys.push_back(real(p + "scale", Q::None, positive(), "1.0"));
  }
}

// A straight bevel pair by Tredgold slices (MODEL.md §9; models/bevel.hpp): it replaces the spur
// teeth, module, pressure angle, face width, backlash and tooth proportions. The split is N equal
// slices, or `slices:` slice by slice (parallel lists, heel first).
void appendBevelKeys(std::vector<KeySpec>& keys) {
  using Q = Quantity;
  keys.push_back(integer("bevel.pinion_teeth", {5.0, kInf, false, true}, ""));
  keys.push_back(integer("bevel.gear_teeth", {5.0, kInf, false, true}, ""));
  keys.push_back(real("bevel.shaft_angle_deg", Q::AngleDeg, {0.0, 180.0, true, true}, "90"));
  keys.push_back(real("bevel.outer_module", Q::Module, positive(), ""));
  keys.push_back(real("bevel.face_width", Q::Length, positive(), ""));
  keys.push_back(real("bevel.pressure_angle_deg", Q::AngleDeg, {0.0, 45.0, true, true}, ""));
  keys.push_back(integer("bevel.slices", {1.0, 64.0, false, false}, "3"));
  keys.push_back(real("bevel.outer_normal_backlash", Q::Length, nonNegative(), "0"));
  // Tooth proportions in modules, the same at every cone distance.
  keys.push_back(real("bevel.addendum", Q::None, positive(), "1.0"));
  keys.push_back(real("bevel.clearance", Q::None, nonNegative(), "0.25"));
  keys.push_back(real("bevel.edge_radius", Q::None, nonNegative(), "0.4"));
  keys.push_back(real("bevel.profile_shift", Q::None, anyNumber(), "0"));
  keys.push_back(list("slices.module", ValueKind::Numbers, Q::Module));
  keys.push_back(list("slices.face_width", ValueKind::Numbers, Q::Length));
}

// The legacy plot-code names, in kPlotNames order (manual lines 36-48).
constexpr const char* kPlotLegacyNames[13] = {"IPmod",   "IPdef",   "IPteS", "IPteD", "IPldS",
                                              "IPldD",   "IPsfS",   "IPteFTS", "IPteFTD",
                                              "IPcof",   "IPtqf",   "IPdyS", "IPspd"};

std::vector<KeySpec> buildSchema() {
  using Q = Quantity;
  std::vector<KeySpec> keys;
  KeySpec name;
  name.key = "name";
  name.kind = ValueKind::Text;
  name.legacyName = "title";
  keys.push_back(name);
  keys.push_back(choice("units", {"english", "si", "metric"}, ""));

  keys.push_back(real("cutter.hob_offset", Q::Length, anyNumber(), "0", "Wcut"));
  keys.push_back(optionalReal("cutter.diametral_pitch", Q::DiametralPitch, positive(), "DP"));
  keys.push_back(optionalReal("cutter.module", Q::Module, positive()));
  keys.push_back(real("cutter.pressure_angle_deg", Q::AngleDeg, {0.0, 45.0, true, true}, "", "PhiDc"));
  keys.push_back(choice("cutter.type", {"hob", "shaper"}, "hob"));
  keys.push_back(integer("cutter.teeth", nonNegative(), "0", "NTC"));
  keys.push_back(real("cutter.profile_shift", Q::None, anyNumber(), "0"));

  const char* inertiaNames[2] = {"zJ(2)", "zJ(3)"};
  for (int g = 0; g < 2; ++g) {
    const std::string p = std::string(kGearNames[g]) + ".";
    keys.push_back(integer(p + "teeth", {5.0, kInf, false, true}, "", "NT"));
    keys.push_back(real(p + "outside_diameter", Q::Length, nonNegative(), "0", "OD"));
    keys.push_back(real(p + "cutter_addendum", Q::None, positive(), "1.0", "Ac"));
    keys.push_back(real(p + "cutter_edge_radius", Q::None, nonNegative(), "0.4", "RCEG"));
    keys.push_back(real(p + "clearance", Q::None, nonNegative(), "0.25", "Cs"));
    keys.push_back(real(p + "youngs_modulus", Q::Pressure, positive(), "", "E"));
    keys.push_back(real(p + "poisson", Q::None, {0.0, 0.5, false, true}, "0.3", "Poi"));
    keys.push_back(real(p + "inertia", Q::Inertia, positive(), "", inertiaNames[g]));
    keys.push_back(real(p + "bore_diameter", Q::Length, nonNegative(), "0"));
    keys.push_back(real(p + "profile_shift", Q::None, anyNumber(), "0"));
    // Allowable stress numbers (ISO 6336-5) for the safety factors: a named grade
    // (`material: case-hardened-MQ`, short for `material: {name: ...}`) or the numbers; numbers
    // given beside a name replace the grade's.
    std::vector<std::string> grades;
    for (const IsoMaterial& m : kIsoMaterials) grades.emplace_back(m.name);
    KeySpec grade = choice(p + "material.name", grades, "");
    grade.required = false;
    keys.push_back(grade);
    keys.push_back(optionalReal(p + "material.sigma_F_lim", Q::Pressure, positive()));
    keys.push_back(optionalReal(p + "material.sigma_H_lim", Q::Pressure, positive()));
  }

  keys.push_back(real("mesh.face_width", Q::Length, positive(), "", "FW"));
  keys.push_back(real("mesh.backlash", Q::Length, nonNegative(), "0", "BK"));
  keys.push_back(flag("mesh.center_distance_code", "", "IDC"));
  keys.push_back(real("mesh.center_distance_extension", Q::Length, anyNumber(), "0", "CDd"));
  keys.push_back(optionalReal("mesh.center_distance", Q::Length, positive()));

  keys.push_back(real("operating.torque", Q::Torque, positive(), "", "AT"));
  keys.push_back(real("operating.rpm_start", Q::Speed, positive(), "", "rpm1"));
  keys.push_back(optionalReal("operating.rpm_end", Q::Speed, positive(), "rpm2"));
  keys.push_back(real("operating.rpm_step", Q::Speed, anyNumber(), "0", "rpmI"));
  keys.push_back(choice("operating.lubrication", {"buckingham", "ehd"}, "buckingham", "Ilube"));
  keys.push_back(flag("operating.damping", "true", "Idamp"));
  keys.push_back(real("operating.mesh_damping_ratio", Q::None, {0.0, 1.0, false, true}, "0.1", "psiG"));
  keys.push_back(real("operating.shaft_damping_ratio", Q::None, {0.0, 1.0, false, true}, "0.02"));
  keys.push_back(real("operating.lubricant_viscosity_cp", Q::Viscosity, positive(), "10"));

  // The 4-DOF model needs the four drive-train values (src/io/system_builder.cpp reports them
  // missing); the gear-pair model uses none of them.
  keys.push_back(choice("drive.model", {"4-dof", "gear-pair"}, "4-dof"));
  keys.push_back(optionalReal("drive.motor_inertia", Q::Inertia, positive(), "zJ(1)"));
  keys.push_back(optionalReal("drive.load_inertia", Q::Inertia, positive(), "zJ(4)"));
  keys.push_back(optionalReal("drive.input_shaft_stiffness", Q::TorsionalStiffness, positive(), "Sstif"));
  keys.push_back(optionalReal("drive.output_shaft_stiffness", Q::TorsionalStiffness, positive(), "Sstif"));

  keys.push_back(flag("solution.dynamic", "false", "Isoln"));
  keys.push_back(flag("solution.contact_extension", "true", "Isoln"));
  keys.push_back(integer("solution.mesh_positions", {16.0, kInf, false, true}, "121"));
  keys.push_back(choice("solution.elasticity", {"auto", "plane-stress", "plane-strain"}, "auto"));
  keys.push_back(choice("solution.foundation", {"cornell", "sainsot"}, "cornell"));
  keys.push_back(real("solution.steps_per_mode", Q::None, {4.0, kInf, false, true}, "30"));
  keys.push_back(integer("solution.max_periods", {1.0, kInf, false, true}, "20000"));
  keys.push_back(integer("solution.undamped_periods", {1.0, kInf, false, true}, "100"));
  keys.push_back(flag("solution.allow_implausible", "false"));

  for (int g = 0; g < 2; ++g) {
    const std::string p = "modification." + std::string(kGearNames[g]) + ".";
    keys.push_back(choice(p + "type",
                          {"none", "conventional", "linear", "parabolic1", "parabolic2", "digitised", "fitted"},
                          "none", "Imod"));
    keys.push_back(optionalReal(p + "start_percent", Q::None, {0.0, 100.0, true, false}, "Pmod"));
    keys.push_back(optionalReal(p + "start_roll_deg", Q::AngleDeg, {0.0, 90.0, true, true}, "Pmod"));
    // ISO 21771's d_Ca and L_Ca (along the path of contact from the tip); the active profile
    // bounds them once the geometry is known (models/static_analysis.cpp).
    keys.push_back(optionalReal(p + "start_diameter", Q::Length, positive()));
    keys.push_back(optionalReal(p + "start_length", Q::Length, positive()));
    keys.push_back(real(p + "amount", Q::Deviation, nonNegative(), "0", "Amod"));
    keys.push_back(real(p + "scale", Q::None, positive(), "1.0"));
    KeySpec points;
    points.key = p + "points";
    points.kind = ValueKind::Points;
    points.quantity = Q::Deviation;  // the deviation; the roll angle is always in degrees
    keys.push_back(points);
    // type fitted (gearopt fit-profile): tip and root relief of free exponent, or a spline.
    keys.push_back(choice(p + "fitted_shape", {"tip-root", "spline"}, "tip-root"));
    for (const std::string relief : {"tip_", "root_"}) {
      keys.push_back(optionalReal(p + relief + "start_roll_deg", Q::AngleDeg, {0.0, 90.0, true, true}));
      keys.push_back(optionalReal(p + relief + "end_roll_deg", Q::AngleDeg, {0.0, 90.0, true, true}));
      keys.push_back(real(p + relief + "amount", Q::Deviation, nonNegative(), "0"));
      keys.push_back(real(p + relief + "exponent", Q::None, {1.0, kInf, false, true}, "1.0"));
    }
    keys.push_back(real(p + "blend_deg", Q::AngleDeg, nonNegative(), "1.0"));
    KeySpec knots;
    knots.key = p + "spline_knots";
    knots.kind = ValueKind::Points;
    knots.quantity = Q::Deviation;
    keys.push_back(knots);
    // The fitted parameters' covariance (fit-profile --write-model; src/io/fitted_covariance.hpp).
    for (const auto& [leaf, kind] : {std::pair{"parameters", ValueKind::Names}, std::pair{"matrix", ValueKind::Matrix},
                                     std::pair{"not_identifiable", ValueKind::Names}}) {
      KeySpec spec;
      spec.key = p + "covariance." + leaf;
      spec.kind = kind;
      keys.push_back(spec);
    }
  }

  appendFaceKeys(keys);
  appendBevelKeys(keys);

  for (std::size_t i = 0; i < kPlotNames.size(); ++i) {
    keys.push_back(integer("plots." + std::string(kPlotNames[i]), closed(0, 3), "0", kPlotLegacyNames[i]));
  }
  keys.push_back(integer("plots.device", closed(0, 4), "0", "Idevice"));
  return keys;
}

std::string_view stripIndex(std::string_view key) {
  const auto bracket = key.find('[');
  return bracket == std::string_view::npos ? key : key.substr(0, bracket);
}

std::string boundText(const Bound& b, std::string_view unit) {
  const std::string lo = formatNumber(b.lo);
  const std::string hi = formatNumber(b.hi);
  std::string u;
  if (!unit.empty()) u.append(" ").append(unit);
  const bool hasLo = b.lo != -kInf;
  const bool hasHi = b.hi != kInf;
  if (hasLo && hasHi) {
    return lo + (b.loOpen ? " < x " : " ≤ x ") + (b.hiOpen ? "< " : "≤ ") + hi + u;
  }
  if (hasLo) return std::string(b.loOpen ? "> " : "≥ ") + lo + u;
  if (hasHi) return std::string(b.hiOpen ? "< " : "≤ ") + hi + u;
  return unit.empty() ? "" : "in " + std::string(unit);
}

}  // namespace

std::span<const KeySpec> modelKeys() {
  static const std::vector<KeySpec> keys = buildSchema();
  return keys;
}

const KeySpec* findKey(std::string_view key) {
  key = stripIndex(key);
  for (const auto& spec : modelKeys()) {
    if (spec.key == key) return &spec;
  }
  return nullptr;
}

bool isSection(std::string_view path) {
  if (path.empty()) return false;
  for (const auto& spec : modelKeys()) {
    if (spec.key.size() > path.size() && spec.key.compare(0, path.size(), path) == 0 &&
        spec.key[path.size()] == '.') {
      return true;
    }
  }
  return false;
}

std::vector<std::string> sectionChildren(std::string_view section) {
  const std::string prefix = section.empty() ? "" : std::string(section) + ".";
  std::vector<std::string> children;
  for (const auto& spec : modelKeys()) {
    if (spec.key.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = spec.key.substr(prefix.size());
    const std::string child = rest.substr(0, rest.find('.'));
    if (std::find(children.begin(), children.end(), child) == children.end()) children.push_back(child);
  }
  return children;
}

std::string expectedText(const KeySpec& spec, UnitSystem units) {
  switch (spec.kind) {
    case ValueKind::Text:
      return "text";
    case ValueKind::Bool:
      return "true or false";
    case ValueKind::Choice: {
      std::string text = "one of";
      for (std::size_t i = 0; i < spec.choices.size(); ++i) text += (i ? ", " : " ") + spec.choices[i];
      return text;
    }
    case ValueKind::Integer: {
      const Bound& b = spec.bound;
      if (b.lo != -kInf && b.hi != kInf) {
        return "an integer from " + formatNumber(b.lo) + " to " + formatNumber(b.hi);
      }
      return "an integer " + boundText(b, "");
    }
    case ValueKind::Real: {
      const std::string range = boundText(spec.bound, unitLabel(spec.quantity, units));
      return range.empty() ? "a number" : "a number " + range;
    }
    case ValueKind::Points:
      return "a list of [roll angle in deg, deviation in " +
             std::string(unitLabel(Quantity::Deviation, units)) + "] pairs";
    case ValueKind::Names:
      return "a list of fitted parameter names, e.g. [tip_start_roll_deg, tip_amount]";
    case ValueKind::Matrix:
      if (spec.quantity != Quantity::None) {
        return "a matrix, one list of numbers per row, in " + std::string(unitLabel(spec.quantity, units));
      }
      return "a square matrix, one list of numbers per row, in the model's units";
    case ValueKind::Numbers: {
      const std::string unit(unitLabel(spec.quantity, units));
      return "a list of numbers" + (unit.empty() ? std::string() : " in " + unit);
    }
  }
  return {};
}

}  // namespace gearopt::io
