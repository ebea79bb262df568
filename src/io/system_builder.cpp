#include "src/io/system_builder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "models/bevel.hpp"
#include "models/errors.hpp"
#include "models/lead_modification.hpp"
#include "models/safety_factors.hpp"
#include "src/io/fitted_covariance.hpp"
#include "src/io/model_messages.hpp"
#include "src/io/numbers.hpp"
#include "src/io/plausibility.hpp"
#include "src/io/problem_list.hpp"
#include "src/io/schema.hpp"
#include "src/io/speed_range.hpp"
#include "src/io/units.hpp"

namespace gearopt::io {

namespace {

// Reads typed values from the tree, reporting each bad one and carrying on with the default so
// that one run lists every problem of the file.
class Checker {
 public:
  Checker(const ModelTree& tree, UnitSystem units, std::vector<Problem>& problems)
      : tree_(tree), units_(units), problems_(problems) {}

  UnitSystem units() const { return units_; }
  bool given(const std::string& key) const { return tree_.has(key); }
  bool reported(const std::string& key) const { return tree_.reported.count(key) > 0; }
  std::size_t problemCount() const { return problems_.size(); }
  const ModelTree& tree() const { return tree_; }
  std::vector<Problem>& problems() { return problems_; }

  void report(const std::string& key, std::string_view what, std::string_view expected) {
    problems_.push_back(problemAt(tree_, key, what, expected));
  }
  void report(const std::string& key, std::string_view what) { report(key, what, expectedText(spec(key), units_)); }

  // The value in SI (the spec's quantity; diametral pitch stays in 1/in), or the default.
  double real(const std::string& key, bool required = false) {
    const KeySpec& s = spec(key);
    const double fallback = s.defaultValue.empty() ? 0.0 : *parseReal(s.defaultValue);
    return validReal(key, required).value_or(toSI(s, fallback));
  }

  // The value in SI if it is given and valid; nothing when absent or bad (reported).
  std::optional<double> validReal(const std::string& key, bool required = false) {
    const auto value = number(key, required, [](std::string_view t) { return parseReal(t); }, "not a number");
    if (!value) return std::nullopt;
    const KeySpec& s = spec(key);
    const double si = toSI(s, *value);
    // In range in the model's units but not representable in SI: 1e308 psi, or a diametral
    // pitch so small that the module 0.0254 m / P overflows.
    if (!std::isfinite(si) || (s.quantity == Quantity::DiametralPitch && !std::isfinite(kMetresPerInch / si))) {
      report(key, "out of range: overflows in SI units");
      return std::nullopt;
    }
    return si;
  }

  int integer(const std::string& key) {
    const KeySpec& s = spec(key);
    const int fallback = s.defaultValue.empty() ? 0 : *parseInteger(s.defaultValue);
    const auto value = number(key, false, [](std::string_view t) -> std::optional<double> {
      const auto i = parseInteger(t);
      return i ? std::optional<double>(*i) : std::nullopt;
    }, parseReal(tree_.text(key)) ? "not an integer" : "not a number");
    return value ? static_cast<int>(*value) : fallback;
  }

  bool flag(const std::string& key) {
    const KeySpec& s = spec(key);
    const bool fallback = s.defaultValue == "true";
    const auto text = scalar(key, false);
    if (!text) return fallback;
    if (const auto value = parseBool(*text)) return *value;
    report(key, "not true or false", tree_.originOf(key) && tree_.originOf(key)->legacy ? "0 or 1" : "true or false");
    return fallback;
  }

  std::string choice(const std::string& key) {
    const KeySpec& s = spec(key);
    const auto text = scalar(key, s.required);
    if (!text) return s.defaultValue;
    if (std::find(s.choices.begin(), s.choices.end(), *text) != s.choices.end()) return *text;
    report(key, "unknown value");
    return s.defaultValue;
  }

  // Digitised chart points (or fitted spline knots) in SI: roll angle (deg → rad), deviation ×
  // scale (→ m).
  std::vector<DigitisedPoint> points(const std::string& key, double scale,
                                     std::string_view requiredFor = "a digitised modification") {
    std::vector<DigitisedPoint> result;
    if (tree_.reported.count(key)) return result;
    const YAML::Node list = tree_.find(key);
    const std::string expected = expectedText(spec(key), units_);
    if (!list.IsDefined()) {
      report(key, "required for " + std::string(requiredFor), expected);
      return result;
    }
    if (!list.IsSequence()) {
      report(key, "not a list", expected);
      return result;
    }
    const double toMetres = scale * siFactor(Quantity::Deviation, units_);
    const double toRadians = siFactor(Quantity::AngleDeg, units_);
    std::optional<double> previous;
    bool valid = true;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string itemKey = key + "[" + std::to_string(i) + "]";
      const auto point = pointValue(list[i]);
      if (!point) {
        report(itemKey, "not a pair of numbers", "[roll angle in deg, deviation]");
        valid = false;
        continue;
      }
      const auto [roll, deviation] = *point;
      if (roll < 0.0) {
        report(itemKey, "negative roll angle", "a roll angle ≥ 0 deg");
        valid = false;
      } else if (previous && roll <= *previous) {
        report(itemKey, "roll angle not above the previous point's " + formatNumber(*previous) + " deg",
               "strictly increasing roll angles");
        valid = false;
      }
      previous = roll;
      if (!std::isfinite(deviation * toMetres)) {
        report(itemKey, "deviation times the scale factor overflows in SI units", expected);
        valid = false;
        continue;
      }
      result.push_back({roll * toRadians, deviation * toMetres});
    }
    if (valid && result.size() < 2) report(key, "fewer than 2 points", "at least 2 points");
    return result;
  }

 private:
  const KeySpec& spec(const std::string& key) const { return *findKey(key); }

  double toSI(const KeySpec& s, double value) const {
    return s.quantity == Quantity::DiametralPitch ? value : value * siFactor(s.quantity, units_);
  }

  // The scalar text of a key: nullopt when absent (reported if required) or not a scalar.
  std::optional<std::string> scalar(const std::string& key, bool required) {
    if (tree_.reported.count(key)) return std::nullopt;
    const YAML::Node node = tree_.find(key);
    if (!node.IsDefined()) {
      if (required || spec(key).required) report(key, "required");
      return std::nullopt;
    }
    if (!node.IsScalar()) {
      report(key, "not a single value");
      return std::nullopt;
    }
    return node.Scalar();
  }

  template <typename Parse>
  std::optional<double> number(const std::string& key, bool required, Parse parse, std::string_view notA) {
    const auto text = scalar(key, required);
    if (!text) return std::nullopt;
    const auto value = parse(*text);
    if (!value) {
      report(key, notA);
      return std::nullopt;
    }
    if (!spec(key).bound.contains(*value)) {
      report(key, "out of range");
      return std::nullopt;
    }
    return value;
  }

  static std::optional<std::pair<double, double>> pointValue(const YAML::Node& item) {
    if (!item.IsSequence() || item.size() != 2 || !item[0].IsScalar() || !item[1].IsScalar()) return std::nullopt;
    const auto roll = parseReal(item[0].Scalar());
    const auto deviation = parseReal(item[1].Scalar());
    if (!roll || !deviation) return std::nullopt;
    return std::make_pair(*roll, *deviation);
  }

  const ModelTree& tree_;
  UnitSystem units_;
  std::vector<Problem>& problems_;
};

void readCutter(Checker& c, GearSystem& s, bool bevel) {
  if (bevel) return;  // the bevel block sets the tool (readBevel)
  const bool english = c.units() == UnitSystem::English;
  s.hobOffset = c.real("cutter.hob_offset");
  s.hobOffsetUsed = s.hobOffset != 0.0;
  s.cutterType = c.choice("cutter.type") == "shaper" ? CutterType::Shaper : CutterType::Hob;
  const std::string wanted = english ? "cutter.diametral_pitch" : "cutter.module";
  const std::string other = english ? "cutter.module" : "cutter.diametral_pitch";
  if (c.given(other)) {
    c.report(other, english ? "a module belongs in an si model" : "a diametral pitch belongs in an english model",
             wanted + (english ? " in 1/in" : " in mm"));
  }
  const double pitch = c.real(wanted, true);
  s.module = english ? (pitch > 0.0 ? kMetresPerInch / pitch : 0.0) : pitch;
  s.pressureAngle = c.real("cutter.pressure_angle_deg");
  s.cutterTeeth = c.integer("cutter.teeth");
  s.cutterProfileShift = c.real("cutter.profile_shift");
  if (s.cutterType == CutterType::Shaper && s.cutterTeeth < 5 && !c.reported("cutter.teeth")) {
    // Point at what the user wrote: the number if given (a legacy NTC of 0), else the type.
    if (c.given("cutter.teeth")) {
      c.report("cutter.teeth", "a shaper cutter needs its number of teeth", "an integer ≥ 5 with cutter.type shaper");
    } else {
      c.report("cutter.type", "the shaper's number of teeth is not given",
               "cutter.teeth, an integer ≥ 5, with cutter.type shaper");
    }
  }
}

// The hob position: a legacy hob offset e (the pinion at x = e/m, the gear at −e/m, so the pair
// keeps the standard centre distance) or each gear's own profile shift, not both.
void readProfileShifts(Checker& c, GearSystem& s, bool bevel) {
  if (bevel) return;
  const bool shiftGiven = c.given("pinion.profile_shift") || c.given("gear.profile_shift");
  if (s.hobOffset != 0.0 && s.module > 0.0) {
    if (shiftGiven) {
      c.report(c.given("pinion.profile_shift") ? "pinion.profile_shift" : "gear.profile_shift",
               "given together with a non-zero cutter.hob_offset",
               "one of them: cutter.hob_offset e shifts the pinion by x = e/m and the gear by −e/m; set "
               "cutter.hob_offset to 0 to give each gear its own profile shift");
    }
    s.pinion.profileShift = s.hobOffset / s.module;
    s.gear.profileShift = -s.pinion.profileShift;
    return;
  }
  s.pinion.profileShift = c.real("pinion.profile_shift");
  s.gear.profileShift = c.real("gear.profile_shift");
}

void readGear(Checker& c, const std::string& name, GearSpec& g, bool bevel) {
  const std::string p = name + ".";
  if (!bevel) {  // a bevel model's teeth and proportions are the bevel block's
    g.teeth = c.integer(p + "teeth");
    g.outsideDiameter = c.real(p + "outside_diameter");
    g.cutterAddendum = c.real(p + "cutter_addendum");
    g.cutterEdgeRadius = c.real(p + "cutter_edge_radius");
    g.clearance = c.real(p + "clearance");
  }
  g.youngsModulus = c.real(p + "youngs_modulus");
  g.poisson = c.real(p + "poisson");
  g.inertia = c.real(p + "inertia");
  g.boreRadius = 0.5 * c.real(p + "bore_diameter");
  const std::string grade = c.given(p + "material.name") ? c.choice(p + "material.name") : std::string();
  if (const IsoMaterial* m = findIsoMaterial(grade)) {
    g.material = {std::string(m->name), m->bendingLimit, m->contactLimit};
  }
  if (const auto bending = c.validReal(p + "material.sigma_F_lim")) g.material.bendingLimit = *bending;
  if (const auto contact = c.validReal(p + "material.sigma_H_lim")) g.material.contactLimit = *contact;
}

void readMesh(Checker& c, GearSystem& s, bool bevel) {
  if (bevel) return;
  s.faceWidth = c.real("mesh.face_width");
  s.backlash = c.real("mesh.backlash");
  const double extension = c.real("mesh.center_distance_extension");
  // Legacy IDC decides; without it a non-zero extension means an extended centre distance.
  s.extendedCenterDistance =
      c.given("mesh.center_distance_code") ? c.flag("mesh.center_distance_code") : extension != 0.0;
  s.centerDistanceExtension = s.extendedCenterDistance ? extension : 0.0;
  // A given operating centre distance sets the backlash (what the teeth leave there) and
  // replaces the extension.
  if (const auto distance = c.validReal("mesh.center_distance")) {
    s.centerDistance = *distance;
    for (const char* other : {"mesh.backlash", "mesh.center_distance_extension", "mesh.center_distance_code"}) {
      if (c.given(other)) {
        c.report("mesh.center_distance", std::string("given together with ") + other,
                 "mesh.center_distance alone (the backlash results from it) or mesh.backlash and "
                 "mesh.center_distance_extension");
        break;
      }
    }
  }
}

void readOperating(Checker& c, GearSystem& s) {
  s.torque = c.real("operating.torque");
  s.rpmStart = c.real("operating.rpm_start");
  s.rpmEnd = s.rpmStart;
  if (const auto end = c.validReal("operating.rpm_end")) {
    if (*end < s.rpmStart) {
      c.report("operating.rpm_end", "below rpm_start", "≥ rpm_start = " + formatNumber(s.rpmStart) + " rpm");
    } else {
      s.rpmEnd = *end;
    }
  }
  const bool stepGiven = c.given("operating.rpm_step");
  const auto step = c.validReal("operating.rpm_step");
  s.rpmStep = step.value_or(0.0);
  if (s.rpmEnd > s.rpmStart && (step || !stepGiven) && !(s.rpmStep > 0.0)) {
    c.report("operating.rpm_step", "not positive while rpm_end > rpm_start", "> 0 rpm");
  } else if (s.rpmEnd > s.rpmStart && s.rpmStep > 0.0 && speedCount(s.rpmStart, s.rpmEnd, s.rpmStep) > kMaxSpeeds) {
    c.report("operating.rpm_step", "gives more than 100000 speeds from rpm_start to rpm_end",
             "a step ≥ " + formatNumber((s.rpmEnd - s.rpmStart) / kMaxSpeeds) + " rpm");
  }
  s.lubrication = c.choice("operating.lubrication") == "ehd" ? Lubrication::EHD : Lubrication::Buckingham;
  s.damping = c.flag("operating.damping");
  s.meshDampingRatio = c.real("operating.mesh_damping_ratio");
  s.shaftDampingRatio = c.real("operating.shaft_damping_ratio");
  s.lubricantViscosity = c.real("operating.lubricant_viscosity_cp");
}

void readDrive(Checker& c, GearSystem& s) {
  s.driveModel = c.choice("drive.model") == "gear-pair" ? DriveModel::GearPair : DriveModel::FourDof;
  // The gear-pair model has no motor, load or shafts: their values, if the model gives them (as
  // `--set drive.model=gear-pair` on a 4-DOF model does), are read and checked but not used.
  const bool fourDof = s.driveModel == DriveModel::FourDof;
  s.motorInertia = c.real("drive.motor_inertia", fourDof);
  s.loadInertia = c.real("drive.load_inertia", fourDof);
  s.inputShaftStiffness = c.real("drive.input_shaft_stiffness", fourDof);
  s.outputShaftStiffness = c.real("drive.output_shaft_stiffness", fourDof);
}

void readSolution(Checker& c, GearSystem& s) {
  s.dynamic = c.flag("solution.dynamic");
  s.contactExtension = c.flag("solution.contact_extension");
  s.meshPositions = c.integer("solution.mesh_positions");
  const std::string elasticity = c.choice("solution.elasticity");
  s.elasticity = elasticity == "plane-stress"   ? Elasticity::PlaneStress
                 : elasticity == "plane-strain" ? Elasticity::PlaneStrain
                                                : Elasticity::Auto;
  s.foundation = c.choice("solution.foundation") == "sainsot" ? Foundation::Sainsot : Foundation::Cornell;
  s.stepsPerMode = c.real("solution.steps_per_mode");
  s.maxPeriods = c.integer("solution.max_periods");
  s.undampedPeriods = c.integer("solution.undamped_periods");
  s.allowImplausible = c.flag("solution.allow_implausible");
}

ModificationType modificationType(const std::string& name) {
  for (const ModificationType type : {ModificationType::Conventional, ModificationType::Linear, ModificationType::Parabolic1,
                                      ModificationType::Parabolic2, ModificationType::Digitised, ModificationType::Fitted}) {
    if (name == modificationTypeName(type)) return type;
  }
  return ModificationType::None;
}

// One relief of a fitted tip-root shape: start and end are required once the amount is > 0, and
// the relief must grow away from its start (towards the tip for tip relief, the root for root).
FittedRelief readFittedRelief(Checker& c, const std::string& p, bool tip) {
  const std::string r = p + (tip ? "tip_" : "root_");
  FittedRelief relief;
  relief.amount = c.real(r + "amount");
  relief.exponent = c.real(r + "exponent");
  const bool needed = relief.amount > 0.0;
  const auto start = c.validReal(r + "start_roll_deg", needed);
  const auto end = c.validReal(r + "end_roll_deg", needed);
  if (start && end) {
    relief.startRoll = *start;
    relief.endRoll = *end;
    if (tip ? !(*end > *start) : !(*end < *start)) {
      c.report(r + "end_roll_deg", tip ? "not above tip_start_roll_deg" : "not below root_start_roll_deg",
               std::string(tip ? "a roll angle above " : "a roll angle below ") +
                   formatNumber(*start / siFactor(Quantity::AngleDeg, c.units())) + " deg");
    }
  }
  return relief;
}

// Keys a type does not use are ignored, so switching the type with --set needs no clean-up.
ModificationSpec readModification(Checker& c, std::string_view gear) {
  const std::string p = "modification." + std::string(gear) + ".";
  ModificationSpec m;
  m.type = modificationType(c.choice(p + "type"));
  switch (m.type) {
    case ModificationType::Linear:
    case ModificationType::Parabolic1:
    case ModificationType::Parabolic2: {
      // One start of four: the first given (in this order) is used, each further one reported.
      const std::pair<const char*, ReliefStart::Kind> starts[] = {{"start_percent", ReliefStart::Kind::Percent},
                                                                  {"start_roll_deg", ReliefStart::Kind::RollAngle},
                                                                  {"start_diameter", ReliefStart::Kind::Diameter},
                                                                  {"start_length", ReliefStart::Kind::Length}};
      const char* first = nullptr;
      for (const auto& [leaf, kind] : starts) {
        if (!c.given(p + leaf)) continue;
        if (first) {
          c.report(p + leaf, std::string("given together with ") + first,
                   "one of start_percent, start_roll_deg, start_diameter and start_length");
          continue;
        }
        first = leaf;
        m.start = {kind, c.real(p + leaf)};
      }
      m.amount = c.real(p + "amount");
      // Root relief of the same shape (the fitted type's root_ keys, without its end and exponent:
      // it ends at the root form point).
      m.rootAmount = c.real(p + "root_amount");
      if (const auto start = c.validReal(p + "root_start_roll_deg", m.rootAmount > 0.0)) m.rootStartRoll = *start;
      break;
    }
    case ModificationType::Digitised:
      m.points = c.points(p + "points", c.real(p + "scale"));
      break;
    case ModificationType::Fitted:
      m.fitted.blendWidth = c.real(p + "blend_deg");
      if (c.choice(p + "fitted_shape") == "spline") {
        m.fitted.shape = FittedShape::Spline;
        m.fitted.knots = c.points(p + "spline_knots", 1.0, "a fitted spline");
      } else {
        m.fitted.shape = FittedShape::TipRoot;
        m.fitted.tip = readFittedRelief(c, p, true);
        m.fitted.root = readFittedRelief(c, p, false);
      }
      m.fitted.covariance = readFittedCovariance(c.tree(), c.units(), p, m.fitted, c.problems());
      break;
    case ModificationType::None:
    case ModificationType::Conventional:
      break;
  }
  return m;
}

// --- The face width (MODEL.md §9): helix, misalignment, lead modifications, topographies ---------

// A list of numbers in the key's quantity, in SI; nullopt (reported) when it is not one.
std::optional<std::vector<double>> readNumbers(Checker& c, const std::string& key, double factor, bool increasing) {
  const YAML::Node list = c.tree().find(key);
  if (c.reported(key) || !list.IsDefined()) return std::nullopt;
  if (!list.IsSequence()) {
    c.report(key, "not a list");
    return std::nullopt;
  }
  std::vector<double> values;
  bool valid = true;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string item = key + "[" + std::to_string(i) + "]";
    const auto v = list[i].IsScalar() ? parseReal(list[i].Scalar()) : std::nullopt;
    if (!v || !std::isfinite(*v * factor)) {
      c.report(item, "not a number", "a finite number");
      valid = false;
      continue;
    }
    if (increasing && !values.empty() && !(*v * factor > values.back())) {
      c.report(item, "not above the previous value " + formatNumber(values.back() / factor),
               "strictly increasing values");
      valid = false;
    }
    values.push_back(*v * factor);
  }
  if (!valid) return std::nullopt;
  return values;
}

// One gear's measured topography: roll_deg (R values), face_position (F values, inside the face)
// and deviation (F rows of R numbers), times scale. Absent: empty.
Topography readTopography(Checker& c, const std::string& gear, const GearSystem& s) {
  const std::string p = "topography." + gear + ".";
  Topography t;
  const bool any = c.given(p + "roll_deg") || c.given(p + "face_position") || c.given(p + "deviation");
  if (!any) return t;
  bool valid = true;
  for (const char* leaf : {"roll_deg", "face_position", "deviation"}) {
    if (!c.given(p + leaf)) {
      c.report(p + leaf, "required for a measured topography");
      valid = false;
    }
  }
  const double scale = c.real(p + "scale");
  const auto rolls = readNumbers(c, p + "roll_deg", siFactor(Quantity::AngleDeg, c.units()), true);
  const auto positions = readNumbers(c, p + "face_position", siFactor(Quantity::Length, c.units()), true);
  if (!valid || !rolls || !positions) return t;
  if (rolls->size() < 2) {
    c.report(p + "roll_deg", "fewer than 2 roll angles", "at least 2 roll angles");
    return t;
  }
  const double half = 0.5 * s.faceWidth;
  for (std::size_t f = 0; f < positions->size(); ++f) {
    if (std::abs((*positions)[f]) > half * (1.0 + 1e-12)) {
      c.report(p + "face_position[" + std::to_string(f) + "]", "outside the face",
               "a face position from −" + formatNumber(half / siFactor(Quantity::Length, c.units())) + " to " +
                   formatNumber(half / siFactor(Quantity::Length, c.units())) + " " +
                   std::string(unitLabel(Quantity::Length, c.units())) + " (0 at the face centre, end I negative)");
      valid = false;
    }
  }
  const std::string key = p + "deviation";
  const YAML::Node rows = c.tree().find(key);
  const std::string shape = std::to_string(positions->size()) + " rows (one per face_position) of " +
                            std::to_string(rolls->size()) + " numbers (one per roll_deg) in " +
                            std::string(unitLabel(Quantity::Deviation, c.units()));
  if (!rows.IsSequence() || rows.size() != positions->size()) {
    c.report(key, rows.IsSequence() ? std::to_string(rows.size()) + " rows, not one per face_position"
                                    : "not a list of rows",
             shape);
    return t;
  }
  const double toMetres = scale * siFactor(Quantity::Deviation, c.units());
  std::vector<double> deviation;
  for (std::size_t f = 0; f < rows.size(); ++f) {
    const std::string rowKey = key + "[" + std::to_string(f) + "]";
    if (!rows[f].IsSequence() || rows[f].size() != rolls->size()) {
      c.report(rowKey, "not a row of one number per roll_deg", shape);
      valid = false;
      continue;
    }
    for (std::size_t r = 0; r < rows[f].size(); ++r) {
      const auto v = rows[f][r].IsScalar() ? parseReal(rows[f][r].Scalar()) : std::nullopt;
      if (!v || !std::isfinite(*v * toMetres)) {
        c.report(rowKey, "entry " + std::to_string(r) + " is not a finite number", shape);
        valid = false;
        break;
      }
      deviation.push_back(*v * toMetres);
    }
  }
  if (!valid) return t;
  t.rollAngle = *rolls;
  t.facePosition = *positions;
  t.deviation = std::move(deviation);
  return t;
}

EndRelief readEndRelief(Checker& c, const std::string& p) {
  EndRelief e;
  e.amount = c.real(p + "amount");
  e.length = c.real(p + "length");
  e.shape = c.choice(p + "shape") == "parabolic" ? EndReliefShape::Parabolic : EndReliefShape::Linear;
  if (e.amount > 0.0 && !(e.length > 0.0) && !c.reported(p + "length")) {
    c.report(p + "length", c.given(p + "length") ? "zero with a non-zero amount" : "required with a non-zero amount",
             "a length > 0 " + std::string(unitLabel(Quantity::Length, c.units())) + " from the face end");
  }
  return e;
}

// One gear's lead modification, and the checks that need the face width and the tooth: the end
// reliefs fit on the face without overlapping, and no deviation reaches through the tooth (its
// normal thickness at the reference circle, s_n = m_n (π/2 + 2 x tan α_n)).
LeadModificationSpec readLead(Checker& c, const std::string& gear, const GearSystem& s, const GearSpec& spec) {
  const std::string p = "lead_modification." + gear + ".";
  LeadModificationSpec lead;
  lead.crowning = c.real(p + "crowning");
  lead.endI = readEndRelief(c, p + "end_relief_i.");
  lead.endII = readEndRelief(c, p + "end_relief_ii.");
  lead.helixSlope = c.real(p + "helix_slope");
  const double b = s.faceWidth;
  if (!(b > 0.0)) return lead;
  const std::string lengthUnit(unitLabel(Quantity::Length, c.units()));
  const double toLength = siFactor(Quantity::Length, c.units());
  if (lead.endI.length + lead.endII.length > b * (1.0 + 1e-12)) {
    const std::string key =
        c.given(p + "end_relief_ii.length") ? p + "end_relief_ii.length" : p + "end_relief_i.length";
    c.report(key, "the end reliefs at ends I and II overlap: their lengths add up to more than the face width",
             "lengths adding up to at most the face width, " + formatNumber(b / toLength) + " " + lengthUnit);
  }
  const double thickness = s.module * (std::numbers::pi / 2.0 + 2.0 * spec.profileShift * std::tan(s.pressureAngle));
  const double worst = maxLeadDeviation(lead, b);
  // Only a lead that removes something can be too large; a tooth too thin for its own shift is
  // the geometry's error, reported there.
  if (s.module > 0.0 && worst > 0.0 && thickness > 0.0 && worst >= thickness) {
    std::string key = p + "crowning";
    for (const char* leaf : {"crowning", "end_relief_i.amount", "end_relief_ii.amount", "helix_slope"}) {
      if (c.given(p + leaf)) {
        key = p + leaf;
        break;
      }
    }
    const double toDeviation = siFactor(Quantity::Deviation, c.units());
    const std::string unit(unitLabel(Quantity::Deviation, c.units()));
    c.report(key,
             "the lead modification removes " + messageNumber(worst / toDeviation) + " " + unit +
                 " at a face end: more than the whole tooth (normal tooth thickness " +
                 messageNumber(thickness / toDeviation) + " " + unit + ")",
             "a lead modification well below the tooth thickness (crownings are some µm)");
  }
  return lead;
}

void readFace(Checker& c, GearSystem& s) {
  FaceSpec& f = s.face;
  f.helix.angle = c.real("helical.helix_angle_deg");
  f.helix.hand = c.choice("helical.hand") == "left" ? HelixHand::Left : HelixHand::Right;
  f.misalignment = c.real("mesh.misalignment");
  f.slices = c.integer("mesh.slices");
  for (int g = 0; g < 2; ++g) {
    const std::string gear(kGearNames[g]);
    const auto i = static_cast<std::size_t>(g);
    const GearSpec& spec = g == 0 ? s.pinion : s.gear;
    f.lead[i] = readLead(c, gear, s, spec);
    f.topography[i] = readTopography(c, gear, s);
    if (f.topography[i].empty()) continue;
    // A measured topography is the flank's whole deviation.
    const std::string clash = s.modification[i].type != ModificationType::None ? "modification." + gear + ".type"
                              : !f.lead[i].empty()                            ? "lead_modification." + gear
                                                                               : "";
    if (!clash.empty()) {
      c.report("topography." + gear + ".deviation", "given together with " + clash,
               "a measured topography alone: it is the flank's whole deviation, profile and lead");
    }
  }
}

// --- A straight bevel pair (MODEL.md §9; models/bevel.hpp) ---------------------------------------

// The spur keys a bevel block replaces: given beside it, they are reported, never silently unused.
std::vector<std::string> keysBevelReplaces() {
  std::vector<std::string> keys = {"cutter.diametral_pitch", "cutter.module", "cutter.pressure_angle_deg",
                                   "cutter.hob_offset",      "cutter.type",   "cutter.teeth",
                                   "cutter.profile_shift",   "mesh.face_width", "mesh.backlash",
                                   "mesh.center_distance",   "mesh.center_distance_extension",
                                   "mesh.center_distance_code", "helical.helix_angle_deg"};
  for (const auto gear : kGearNames) {
    for (const char* leaf : {"teeth", "outside_diameter", "cutter_addendum", "cutter_edge_radius", "clearance",
                             "profile_shift"}) {
      keys.push_back(std::string(gear) + "." + leaf);
    }
  }
  return keys;
}

bool bevelGiven(const Checker& c) {
  for (const KeySpec& spec : modelKeys()) {
    if ((spec.key.rfind("bevel.", 0) == 0 || spec.key.rfind("slices.", 0) == 0) && c.given(spec.key)) return true;
  }
  return false;
}

void readBevel(Checker& c, GearSystem& s) {
  for (const std::string& key : keysBevelReplaces()) {
    if (c.given(key)) {
      c.report(key, "given together with a bevel block",
               "the bevel block alone: bevel.pinion_teeth, gear_teeth, outer_module, pressure_angle_deg, face_width, "
               "outer_normal_backlash and the tooth proportions set the slices' spur pairs");
    }
  }
  BevelPair& b = s.bevel;
  b.pinionTeeth = c.integer("bevel.pinion_teeth");
  b.gearTeeth = c.integer("bevel.gear_teeth");
  b.shaftAngle = c.real("bevel.shaft_angle_deg");
  b.outerModule = c.real("bevel.outer_module");
  b.faceWidth = c.real("bevel.face_width");
  b.pressureAngle = c.real("bevel.pressure_angle_deg");
  b.slices = c.integer("bevel.slices");
  b.outerNormalBacklash = c.real("bevel.outer_normal_backlash");
  b.addendum = c.real("bevel.addendum");
  b.clearance = c.real("bevel.clearance");
  b.edgeRadius = c.real("bevel.edge_radius");
  b.pinionProfileShift = c.real("bevel.profile_shift");
  const bool modules = c.given("slices.module"), widths = c.given("slices.face_width");
  if (modules != widths) {
    c.report(modules ? "slices.module" : "slices.face_width",
             std::string("given without slices.") + (modules ? "face_width" : "module"),
             "both lists, one entry per slice, heel first");
  }
  if (modules && widths) {
    const auto m = readNumbers(c, "slices.module", siFactor(Quantity::Module, c.units()), false);
    const auto w = readNumbers(c, "slices.face_width", siFactor(Quantity::Length, c.units()), false);
    if (m && w) {
      if (m->size() != w->size() || m->empty()) {
        c.report("slices.face_width", std::to_string(w->size()) + " widths for " + std::to_string(m->size()) + " modules",
                 "one width per slice module");
      } else if (c.given("bevel.slices") && static_cast<std::size_t>(b.slices) != m->size()) {
        c.report("bevel.slices", "not the number of slices given in slices:",
                 std::to_string(m->size()) + ", or leave bevel.slices out");
      } else {
        b.slices = static_cast<int>(m->size());
        for (std::size_t j = 0; j < m->size(); ++j) b.explicitSlices.push_back({(*m)[j], (*w)[j]});
      }
    }
  }
}

// Once every value is read: the pair's Tredgold geometry (its errors at the bevel keys) and the
// spur fields of the equivalent pair at the mean cone distance.
void completeBevel(Checker& c, GearSystem& s) {
  try {
    const BevelGeometry g = tredgoldSlices(s.bevel);
    const BevelPair bevel = s.bevel;
    const double torque = s.torque;
    s = bevelMeanSpur(s, g);
    s.bevel = bevel;
    s.torque = torque;  // the model's torque stays the bevel pinion's
  } catch (const ModelError& e) {
    std::string expected;
    if (!e.remedies().empty()) expected = formatInUnits(e.remedies().front().expected, e.remedies().front().values, c.units());
    c.report(e.field(), formatInUnits(e.message(), e.values(), c.units()), expected);
  }
}

void readPlots(Checker& c, GearSystem& s) {
  for (std::size_t i = 0; i < kPlotNames.size(); ++i) s.plots[i] = c.integer("plots." + std::string(kPlotNames[i]));
  s.plotDevice = c.integer("plots.device");
}

// Messages grouped by file in order of first appearance (model, then .MOD), then by line; the
// command line's last.
std::vector<std::string> orderedMessages(std::vector<Problem> problems) {
  ProblemList list;
  for (auto& p : problems) list.add(std::move(p));
  return list.messages();
}

}  // namespace

GearSystem buildGearSystem(const ModelTree& tree) {
  std::vector<Problem> problems = tree.problems;
  if (!tree.readable) throw InputError(orderedMessages(std::move(problems)));
  UnitSystem units = UnitSystem::English;
  if (!tree.reported.count("units")) {
    if (!tree.has("units")) {
      problems.push_back(problemAt(tree, "units", "required", kUnitSystemChoices));
    } else if (const auto parsed = parseUnitSystem(tree.text("units"))) {
      units = *parsed;
    } else {
      problems.push_back(problemAt(tree, "units", "unknown unit system", kUnitSystemChoices));
    }
  }
  Checker c(tree, units, problems);
  GearSystem s;
  s.name = tree.text("name");
  s.units = units;
  const bool bevel = bevelGiven(c);
  readCutter(c, s, bevel);
  readGear(c, "pinion", s.pinion, bevel);
  readGear(c, "gear", s.gear, bevel);
  readProfileShifts(c, s, bevel);
  readMesh(c, s, bevel);
  if (bevel) readBevel(c, s);
  readOperating(c, s);
  readDrive(c, s);
  readSolution(c, s);
  for (int g = 0; g < 2; ++g) s.modification[static_cast<std::size_t>(g)] = readModification(c, kGearNames[g]);
  readFace(c, s);
  readPlots(c, s);
  if (bevel && problems.empty()) completeBevel(c, s);
  // Valid numbers that no gear of this size has (a unit slip, most likely): only once every value
  // has been read, as the ranges depend on the module.
  if (problems.empty() && !s.allowImplausible) {
    for (auto& problem : implausibleValues(tree, s)) problems.push_back(std::move(problem));
  }
  if (!problems.empty()) throw InputError(orderedMessages(std::move(problems)));
  return s;
}

namespace {

// The inputs behind a quantity the physics derives: the first one locates the message.
// Alternatives that stand for the same input: a model holds one of each pair.
std::string presentAlternative(const ModelTree& tree, const std::string& key) {
  static const std::vector<std::vector<std::string>> groups = [] {
    std::vector<std::vector<std::string>> list = {{"cutter.diametral_pitch", "cutter.module"}};
    for (const auto gear : kGearNames) {
      const std::string p = "modification." + std::string(gear) + ".";
      list.push_back({p + "start_roll_deg", p + "start_percent", p + "start_diameter", p + "start_length"});
    }
    return list;
  }();
  if (tree.has(key)) return key;
  for (const auto& group : groups) {
    if (std::find(group.begin(), group.end(), key) == group.end()) continue;
    for (const auto& other : group) {
      if (tree.has(other)) return other;
    }
  }
  return key;
}

std::vector<std::string> inputsBehind(const ModelTree& tree, const std::string& field) {
  if (findKey(field)) return {presentAlternative(tree, field)};
  if (field == "mesh.contact_ratio") return {"pinion.outside_diameter", "gear.outside_diameter"};
  if (field.rfind("mesh.", 0) == 0) return {"mesh.center_distance_extension"};
  for (const auto gear : kGearNames) {
    const std::string p(gear);
    // Tooth shape failures (tip inside the base circle, pointed tip, interference) hinge on the
    // addendum, i.e. the outside diameter.
    if (field.rfind(p + ".", 0) == 0) return {p + ".outside_diameter"};
    if (field.rfind("modification." + p + ".", 0) == 0) return {"modification." + p + ".type"};
  }
  if (field.rfind("cutter.", 0) == 0) return {"cutter.pressure_angle_deg"};
  if (field.rfind("operating.", 0) == 0) return {"operating.torque"};
  if (field.rfind("solution.", 0) == 0) return {"solution.mesh_positions"};
  return {};
}

std::string quotedValue(const ModelTree& tree, const std::string& key) {
  if (tree.has(key)) return valueText(tree.find(key));
  const KeySpec* spec = findKey(key);
  return spec && !spec->defaultValue.empty() ? "(default " + spec->defaultValue + ")" : "(missing)";
}

}  // namespace

std::string modelErrorMessage(const ModelTree& tree, const ModelError& error) {
  const UnitSystem units = parseUnitSystem(tree.text("units")).value_or(UnitSystem::English);
  const std::string what = formatInUnits(error.message(), error.values(), units);
  // A derived quantity is named; an input key (or its alternative) speaks for itself.
  const std::string derived = findKey(error.field()) ? "" : error.field() + ": ";
  const auto fieldsText = [&](const std::vector<std::string>& keys) {
    std::string fields;
    for (const auto& key : keys) {
      const Origin* own = tree.originOf(key);
      fields += (fields.empty() ? "" : ", ") + fieldLabel(key, own ? *own : Origin{}) + " = " + quotedValue(tree, key);
    }
    return fields;
  };
  if (!error.remedies().empty()) {
    // The first remedy that changes an input the user gave: the message points at it, never at a
    // default the user did not set. None given: the first remedy, at the model file.
    const Remedy* chosen = nullptr;
    std::vector<std::string> keys;
    for (const Remedy& remedy : error.remedies()) {
      for (const auto& key : remedy.keys) {
        if (tree.has(key)) keys.push_back(key);
      }
      if (!keys.empty()) {
        chosen = &remedy;
        break;
      }
    }
    const bool anyGiven = chosen != nullptr;
    if (!chosen) {
      chosen = &error.remedies().front();
      keys = chosen->keys;
    }
    const std::string expected = formatInUnits(chosen->expected, chosen->values, units);
    const std::string where = anyGiven ? tree.locate(keys.front()).where() : tree.source;
    return where + ": " + fieldsText(keys) + ": " + derived + what + (expected.empty() ? "" : " (expected " + expected + ")");
  }
  const auto keys = inputsBehind(tree, error.field());
  if (keys.empty()) return tree.source + ": " + error.field() + ": " + what;
  return tree.locate(keys.front()).where() + ": " + fieldsText(keys) + ": " + derived + what;
}

}  // namespace gearopt::io
