#include "src/io/model_document.hpp"

#include <array>
#include <string_view>
#include <utility>
#include <vector>

#include "models/errors.hpp"
#include "src/io/schema.hpp"
#include "src/io/units.hpp"

namespace gearopt::io {

namespace {

nlohmann::ordered_json gearJson(const GearSpec& g) {
  return {{"teeth", g.teeth},
          {"outside_diameter_m", g.outsideDiameter},
          {"cutter_addendum", g.cutterAddendum},
          {"cutter_edge_radius", g.cutterEdgeRadius},
          {"clearance", g.clearance},
          {"youngs_modulus_Pa", g.youngsModulus},
          {"poisson", g.poisson},
          {"inertia_kg_m2", g.inertia},
          {"bore_radius_m", g.boreRadius},
          {"profile_shift", g.profileShift}};
}

// The choices of the document, each value with its name: the writer and the reader use the same
// tables (the modification types named by the model's own, modificationTypeName).
std::pair<ModificationType, const char*> typeEntry(ModificationType type) {
  return {type, modificationTypeName(type).data()};
}
const std::pair<ModificationType, const char*> kModificationTypes[] = {
    typeEntry(ModificationType::None),       typeEntry(ModificationType::Conventional),
    typeEntry(ModificationType::Linear),     typeEntry(ModificationType::Parabolic1),
    typeEntry(ModificationType::Parabolic2), typeEntry(ModificationType::Digitised),
    typeEntry(ModificationType::Fitted)};
constexpr std::pair<Elasticity, const char*> kElasticities[] = {
    {Elasticity::Auto, "auto"}, {Elasticity::PlaneStress, "plane-stress"}, {Elasticity::PlaneStrain, "plane-strain"}};
constexpr std::pair<CutterType, const char*> kCutterTypes[] = {{CutterType::Hob, "hob"}, {CutterType::Shaper, "shaper"}};
constexpr std::pair<Lubrication, const char*> kLubrications[] = {{Lubrication::Buckingham, "buckingham"},
                                                                 {Lubrication::EHD, "ehd"}};
constexpr std::pair<Foundation, const char*> kFoundations[] = {{Foundation::Cornell, "cornell"},
                                                               {Foundation::Sainsot, "sainsot"}};
constexpr std::pair<FittedShape, const char*> kFittedShapes[] = {{FittedShape::TipRoot, "tip-root"},
                                                                 {FittedShape::Spline, "spline"}};
constexpr std::pair<DriveModel, const char*> kDriveModels[] = {{DriveModel::FourDof, "4-dof"},
                                                               {DriveModel::GearPair, "gear-pair"}};

template <typename E, std::size_t N>
const char* nameOf(const std::pair<E, const char*> (&names)[N], E value) {
  for (const auto& [v, name] : names) {
    if (v == value) return name;
  }
  return names[0].second;
}

nlohmann::ordered_json fittedReliefJson(const FittedRelief& r) {
  return {{"start_roll_deg", r.startRoll * kDegPerRad},
          {"end_roll_deg", r.endRoll * kDegPerRad},
          {"amount_m", r.amount},
          {"exponent", r.exponent}};
}

nlohmann::ordered_json modificationJson(const ModificationSpec& m) {
  nlohmann::ordered_json j;
  j["type"] = nameOf(kModificationTypes, m.type);
  switch (m.type) {
    case ModificationType::Linear:
    case ModificationType::Parabolic1:
    case ModificationType::Parabolic2:
      switch (m.start.kind) {
        case ReliefStart::Kind::Percent: j["start_percent"] = m.start.value; break;
        case ReliefStart::Kind::RollAngle: j["start_roll_deg"] = m.start.value * kDegPerRad; break;
        case ReliefStart::Kind::Diameter: j["start_diameter_m"] = m.start.value; break;
        case ReliefStart::Kind::Length: j["start_length_m"] = m.start.value; break;
      }
      j["amount_m"] = m.amount;
      if (m.rootAmount > 0.0 || m.rootStartRoll != 0.0) {
        j["root_start_roll_deg"] = m.rootStartRoll * kDegPerRad;
        j["root_amount_m"] = m.rootAmount;
      }
      break;
    case ModificationType::Digitised: {
      auto points = nlohmann::ordered_json::array();
      for (const auto& p : m.points) points.push_back({p.rollAngle * kDegPerRad, p.deviation});
      j["points_deg_m"] = points;
      break;
    }
    case ModificationType::Fitted: {
      const FittedModification& f = m.fitted;
      j["fitted_shape"] = nameOf(kFittedShapes, f.shape);
      if (f.shape == FittedShape::Spline) {
        auto knots = nlohmann::ordered_json::array();
        for (const auto& p : f.knots) knots.push_back({p.rollAngle * kDegPerRad, p.deviation});
        j["spline_knots_deg_m"] = knots;
      } else {
        j["tip"] = fittedReliefJson(f.tip);
        j["root"] = fittedReliefJson(f.root);
        j["blend_deg"] = f.blendWidth * kDegPerRad;
      }
      break;
    }
    case ModificationType::None:
    case ModificationType::Conventional:
      break;
  }
  return j;
}

nlohmann::ordered_json endReliefJson(const EndRelief& e) {
  return {{"amount_m", e.amount},
          {"length_m", e.length},
          {"shape", e.shape == EndReliefShape::Parabolic ? "parabolic" : "linear"}};
}

// The face width's keys (models/face_spec.hpp), present only for a face that is not plain spur so
// that spur models' documents stay as they were.
nlohmann::ordered_json faceJson(const FaceSpec& f) {
  nlohmann::ordered_json j;
  j["helix_angle_deg"] = f.helix.angle * kDegPerRad;
  j["hand"] = f.helix.hand == HelixHand::Left ? "left" : "right";
  j["misalignment_m"] = f.misalignment;
  j["slices"] = f.slices;
  for (std::size_t g = 0; g < 2; ++g) {
    const LeadModificationSpec& lead = f.lead[g];
    const char* gear = g == 0 ? "pinion" : "gear";
    j["lead_modification"][gear] = {{"crowning_m", lead.crowning},
                                    {"end_relief_i", endReliefJson(lead.endI)},
                                    {"end_relief_ii", endReliefJson(lead.endII)},
                                    {"helix_slope_m", lead.helixSlope}};
  }
  for (std::size_t g = 0; g < 2; ++g) {
    const Topography& t = f.topography[g];
    if (t.empty()) continue;
    nlohmann::ordered_json rolls = nlohmann::ordered_json::array(), rows = nlohmann::ordered_json::array();
    for (double r : t.rollAngle) rolls.push_back(r * kDegPerRad);
    const auto width = static_cast<std::ptrdiff_t>(t.rollAngle.size());
    for (std::size_t row = 0; row < t.facePosition.size(); ++row) {
      const auto first = t.deviation.begin() + static_cast<std::ptrdiff_t>(row) * width;
      rows.push_back(std::vector<double>(first, first + width));
    }
    j["topography"][g == 0 ? "pinion" : "gear"] = {
        {"roll_deg", rolls}, {"face_position_m", t.facePosition}, {"deviation_m", rows}};
  }
  return j;
}

// A bevel pair's inputs and, for the reader of the document, the Tredgold slices they give
// (written only; the reader rebuilds them from the inputs).
nlohmann::ordered_json bevelJson(const BevelPair& b) {
  nlohmann::ordered_json j = {{"pinion_teeth", b.pinionTeeth},
                              {"gear_teeth", b.gearTeeth},
                              {"shaft_angle_deg", b.shaftAngle * kDegPerRad},
                              {"outer_module_m", b.outerModule},
                              {"face_width_m", b.faceWidth},
                              {"pressure_angle_deg", b.pressureAngle * kDegPerRad},
                              {"slices", b.slices},
                              {"outer_normal_backlash_m", b.outerNormalBacklash},
                              {"addendum", b.addendum},
                              {"clearance", b.clearance},
                              {"edge_radius", b.edgeRadius},
                              {"profile_shift", b.pinionProfileShift}};
  auto given = nlohmann::ordered_json::array();
  for (const BevelSliceSpec& x : b.explicitSlices) given.push_back({{"module_m", x.module}, {"face_width_m", x.faceWidth}});
  j["explicit_slices"] = given;
  const BevelGeometry g = tredgoldSlices(b);
  j["pinion_pitch_angle_deg"] = g.pinionPitchAngle * kDegPerRad;
  j["outer_cone_distance_m"] = g.outerConeDistance;
  auto slices = nlohmann::ordered_json::array();
  for (const TredgoldSlice& x : g.slices) {
    slices.push_back({{"cone_distance_m", x.coneDistance},
                      {"module_m", x.module},
                      {"face_width_m", x.faceWidth},
                      {"pinion_virtual_teeth", x.pinionVirtualTeeth},
                      {"gear_virtual_teeth", x.gearVirtualTeeth},
                      {"pinion_tip_diameter_m", x.pinionTipDiameter},
                      {"gear_tip_diameter_m", x.gearTipDiameter},
                      {"pinion_root_diameter_m", x.pinionRootDiameter},
                      {"gear_root_diameter_m", x.gearRootDiameter},
                      {"backlash_m", x.backlash}});
  }
  j["tredgold_slices"] = slices;
  return j;
}

}  // namespace

nlohmann::ordered_json modelDocument(const GearSystem& s) {
  nlohmann::ordered_json j;
  j["name"] = s.name;
  j["units"] = unitSystemName(s.units);
  j["cutter"] = {{"type", nameOf(kCutterTypes, s.cutterType)},
                 {"hob_offset_m", s.hobOffset},
                 {"module_m", s.module},
                 {"pressure_angle_deg", s.pressureAngle * kDegPerRad},
                 {"teeth", s.cutterTeeth},
                 {"profile_shift", s.cutterProfileShift}};
  j["pinion"] = gearJson(s.pinion);
  j["gear"] = gearJson(s.gear);
  j["mesh"] = {{"face_width_m", s.faceWidth},
               {"backlash_m", s.backlash},
               {"extended_center_distance", s.extendedCenterDistance},
               {"center_distance_extension_m", s.centerDistanceExtension},
               {"center_distance_m", s.centerDistance}};
  j["operating"] = {{"torque_Nm", s.torque},
                    {"start_rpm", s.rpmStart},
                    {"end_rpm", s.rpmEnd},
                    {"step_rpm", s.rpmStep},
                    {"lubrication", nameOf(kLubrications, s.lubrication)},
                    {"damping", s.damping},
                    {"mesh_damping_ratio", s.meshDampingRatio},
                    {"shaft_damping_ratio", s.shaftDampingRatio},
                    {"lubricant_viscosity_Pa_s", s.lubricantViscosity}};
  j["drive"] = {{"model", nameOf(kDriveModels, s.driveModel)},
                {"motor_inertia_kg_m2", s.motorInertia},
                {"load_inertia_kg_m2", s.loadInertia},
                {"input_shaft_stiffness_Nm_per_rad", s.inputShaftStiffness},
                {"output_shaft_stiffness_Nm_per_rad", s.outputShaftStiffness}};
  j["solution"] = {{"dynamic", s.dynamic},
                   {"contact_extension", s.contactExtension},
                   {"mesh_positions", s.meshPositions},
                   {"elasticity", nameOf(kElasticities, s.elasticity)},
                   {"foundation", nameOf(kFoundations, s.foundation)},
                   {"steps_per_mode", s.stepsPerMode},
                   {"max_periods", s.maxPeriods},
                   {"undamped_periods", s.undampedPeriods},
                   {"allow_implausible", s.allowImplausible}};
  j["modification"] = {{"pinion", modificationJson(s.modification[0])},
                       {"gear", modificationJson(s.modification[1])}};
  if (!s.face.spur()) j["face"] = faceJson(s.face);
  if (s.bevel.active()) j["bevel"] = bevelJson(s.bevel);
  nlohmann::ordered_json plots;
  for (std::size_t i = 0; i < kPlotNames.size(); ++i) plots[kPlotNames[i]] = s.plots[i];
  plots["device"] = s.plotDevice;
  j["plots"] = plots;
  return j;
}

namespace {

// Reads the document key by key, naming the dotted key of every problem.
class DocumentReader {
 public:
  DocumentReader(const nlohmann::json& root, std::string source) : root_(root), source_(std::move(source)) {}

  // The node at a dotted key; nullptr when absent.
  const nlohmann::json* find(std::string_view key) const {
    const nlohmann::json* node = &root_;
    for (std::string_view rest = key; !rest.empty();) {
      const auto dot = rest.find('.');
      const std::string part(rest.substr(0, dot));
      rest = dot == std::string_view::npos ? std::string_view{} : rest.substr(dot + 1);
      if (!node->is_object() || !node->contains(part)) return nullptr;
      node = &(*node)[part];
    }
    return node;
  }
  bool has(std::string_view key) const { return find(key) != nullptr; }

  const nlohmann::json& at(std::string_view key, nlohmann::json::value_t type, const char* expected) const {
    const nlohmann::json* node = find(key);
    if (node == nullptr) fail(key, "missing", expected);
    const bool number = type == nlohmann::json::value_t::number_float;
    const bool integer = type == nlohmann::json::value_t::number_integer;
    const bool ok = number ? node->is_number() : integer ? node->is_number_integer() : node->type() == type;
    if (!ok) fail(key, "wrong type: " + node->dump(), expected);
    return *node;
  }

  double real(std::string_view key) const {
    return at(key, nlohmann::json::value_t::number_float, "a number").get<double>();
  }
  int integer(std::string_view key) const {
    return at(key, nlohmann::json::value_t::number_integer, "an integer").get<int>();
  }
  bool flag(std::string_view key) const { return at(key, nlohmann::json::value_t::boolean, "true or false").get<bool>(); }
  std::string text(std::string_view key) const {
    return at(key, nlohmann::json::value_t::string, "a string").get<std::string>();
  }
  template <typename E, std::size_t N>
  E choice(std::string_view key, const std::pair<E, const char*> (&names)[N]) const {
    const std::string value = text(key);
    std::string expected;
    for (const auto& [v, name] : names) {
      if (value == name) return v;
      expected += (expected.empty() ? "one of " : ", ") + std::string(name);
    }
    fail(key, "unknown value \"" + value + "\"", expected);
  }

  // [[roll_deg, deviation_m], ...]
  std::vector<DigitisedPoint> points(std::string_view key) const {
    const nlohmann::json& list = at(key, nlohmann::json::value_t::array, "a list of [roll angle deg, deviation m]");
    std::vector<DigitisedPoint> result;
    for (const auto& p : list) {
      if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
        fail(key, "not a [roll angle deg, deviation m] pair: " + p.dump(), "a list of [roll angle deg, deviation m]");
      }
      result.push_back({p[0].get<double>() / kDegPerRad, p[1].get<double>()});
    }
    return result;
  }

  [[noreturn]] void fail(std::string_view key, const std::string& what, std::string_view expected) const {
    throw InputError(source_ + ": " + std::string(key) + ": " + what + " (expected " + std::string(expected) + ")");
  }

 private:
  const nlohmann::json& root_;
  std::string source_;
};

GearSpec readGear(const DocumentReader& r, const std::string& p) {
  GearSpec g;
  g.teeth = r.integer(p + "teeth");
  g.outsideDiameter = r.real(p + "outside_diameter_m");
  g.cutterAddendum = r.real(p + "cutter_addendum");
  g.cutterEdgeRadius = r.real(p + "cutter_edge_radius");
  g.clearance = r.real(p + "clearance");
  g.youngsModulus = r.real(p + "youngs_modulus_Pa");
  g.poisson = r.real(p + "poisson");
  g.inertia = r.real(p + "inertia_kg_m2");
  g.boreRadius = r.real(p + "bore_radius_m");
  g.profileShift = r.real(p + "profile_shift");
  return g;
}

FittedRelief readFittedRelief(const DocumentReader& r, const std::string& p) {
  return {r.real(p + "start_roll_deg") / kDegPerRad, r.real(p + "end_roll_deg") / kDegPerRad, r.real(p + "amount_m"),
          r.real(p + "exponent")};
}

ModificationSpec readModification(const DocumentReader& r, const std::string& p) {
  ModificationSpec m;
  m.type = r.choice(p + "type", kModificationTypes);
  switch (m.type) {
    case ModificationType::Linear:
    case ModificationType::Parabolic1:
    case ModificationType::Parabolic2:
      if (r.has(p + "start_percent")) {
        m.start = {ReliefStart::Kind::Percent, r.real(p + "start_percent")};
      } else if (r.has(p + "start_roll_deg")) {
        m.start = {ReliefStart::Kind::RollAngle, r.real(p + "start_roll_deg") / kDegPerRad};
      } else if (r.has(p + "start_diameter_m")) {
        m.start = {ReliefStart::Kind::Diameter, r.real(p + "start_diameter_m")};
      } else if (r.has(p + "start_length_m")) {
        m.start = {ReliefStart::Kind::Length, r.real(p + "start_length_m")};
      } else {
        r.fail(p + "start_percent", "missing", "one of start_percent, start_roll_deg, start_diameter_m, start_length_m");
      }
      m.amount = r.real(p + "amount_m");
      if (r.has(p + "root_amount_m")) {  // documents without root relief leave both out
        m.rootAmount = r.real(p + "root_amount_m");
        m.rootStartRoll = r.real(p + "root_start_roll_deg") / kDegPerRad;
      }
      break;
    case ModificationType::Digitised:
      m.points = r.points(p + "points_deg_m");
      break;
    case ModificationType::Fitted:
      m.fitted.shape = r.choice(p + "fitted_shape", kFittedShapes);
      if (m.fitted.shape == FittedShape::Spline) {
        m.fitted.knots = r.points(p + "spline_knots_deg_m");
      } else {
        m.fitted.tip = readFittedRelief(r, p + "tip.");
        m.fitted.root = readFittedRelief(r, p + "root.");
        m.fitted.blendWidth = r.real(p + "blend_deg") / kDegPerRad;
      }
      break;
    case ModificationType::None:
    case ModificationType::Conventional:
      break;
  }
  return m;
}

// The face block, written only for a face that is not plain spur: absent, the spur face.
FaceSpec readFace(const DocumentReader& r) {
  FaceSpec f;
  if (!r.has("face")) return f;
  f.helix.angle = r.real("face.helix_angle_deg") / kDegPerRad;
  const std::string hand = r.text("face.hand");
  if (hand != "right" && hand != "left") r.fail("face.hand", "unknown value \"" + hand + "\"", "right or left");
  f.helix.hand = hand == "left" ? HelixHand::Left : HelixHand::Right;
  f.misalignment = r.real("face.misalignment_m");
  if (r.has("face.slices")) f.slices = r.integer("face.slices");
  for (std::size_t g = 0; g < 2; ++g) {
    const std::string gear = g == 0 ? "pinion" : "gear";
    const std::string p = "face.lead_modification." + gear + ".";
    LeadModificationSpec& lead = f.lead[g];
    lead.crowning = r.real(p + "crowning_m");
    lead.helixSlope = r.real(p + "helix_slope_m");
    for (const auto& [leaf, end] : {std::pair{"end_relief_i.", &lead.endI}, std::pair{"end_relief_ii.", &lead.endII}}) {
      end->amount = r.real(p + leaf + "amount_m");
      end->length = r.real(p + leaf + "length_m");
      const std::string shape = r.text(p + leaf + "shape");
      if (shape != "linear" && shape != "parabolic") {
        r.fail(p + leaf + "shape", "unknown value \"" + shape + "\"", "linear or parabolic");
      }
      end->shape = shape == "parabolic" ? EndReliefShape::Parabolic : EndReliefShape::Linear;
    }
    const std::string t = "face.topography." + gear + ".";
    if (!r.has(t + "roll_deg")) continue;
    Topography& topo = f.topography[g];
    for (const auto& v : r.at(t + "roll_deg", nlohmann::json::value_t::array, "a list of numbers")) {
      topo.rollAngle.push_back(v.get<double>() / kDegPerRad);
    }
    for (const auto& v : r.at(t + "face_position_m", nlohmann::json::value_t::array, "a list of numbers")) {
      topo.facePosition.push_back(v.get<double>());
    }
    const auto& rows = r.at(t + "deviation_m", nlohmann::json::value_t::array, "a list of rows of numbers");
    for (const auto& row : rows) {
      if (!row.is_array() || row.size() != topo.rollAngle.size()) {
        r.fail(t + "deviation_m", "not one row of one number per roll angle: " + row.dump(), "rows of numbers");
      }
      for (const auto& v : row) topo.deviation.push_back(v.get<double>());
    }
  }
  return f;
}

// The bevel block, written only for a bevel model: absent, a spur pair.
BevelPair readBevel(const DocumentReader& r) {
  BevelPair b;
  if (!r.has("bevel")) return b;
  b.pinionTeeth = r.integer("bevel.pinion_teeth");
  b.gearTeeth = r.integer("bevel.gear_teeth");
  b.shaftAngle = r.real("bevel.shaft_angle_deg") / kDegPerRad;
  b.outerModule = r.real("bevel.outer_module_m");
  b.faceWidth = r.real("bevel.face_width_m");
  b.pressureAngle = r.real("bevel.pressure_angle_deg") / kDegPerRad;
  b.slices = r.integer("bevel.slices");
  b.outerNormalBacklash = r.real("bevel.outer_normal_backlash_m");
  b.addendum = r.real("bevel.addendum");
  b.clearance = r.real("bevel.clearance");
  b.edgeRadius = r.real("bevel.edge_radius");
  b.pinionProfileShift = r.real("bevel.profile_shift");
  for (const auto& x : r.at("bevel.explicit_slices", nlohmann::json::value_t::array, "a list of slices")) {
    if (!x.is_object() || !x.contains("module_m") || !x.contains("face_width_m") || !x["module_m"].is_number() ||
        !x["face_width_m"].is_number()) {
      r.fail("bevel.explicit_slices", "not a slice: " + x.dump(), "{module_m, face_width_m}");
    }
    b.explicitSlices.push_back({x["module_m"].get<double>(), x["face_width_m"].get<double>()});
  }
  return b;
}

}  // namespace

GearSystem readModelDocument(const nlohmann::json& document, const std::string& source) {
  const DocumentReader r(document, source);
  GearSystem s;
  s.name = r.text("name");
  const std::string units = r.text("units");
  const auto system = parseUnitSystem(units);
  if (!system) r.fail("units", "unknown value \"" + units + "\"", kUnitSystemChoices);
  s.units = *system;
  s.cutterType = r.choice("cutter.type", kCutterTypes);
  s.hobOffset = r.real("cutter.hob_offset_m");
  s.hobOffsetUsed = s.hobOffset != 0.0;
  s.module = r.real("cutter.module_m");
  s.pressureAngle = r.real("cutter.pressure_angle_deg") / kDegPerRad;
  s.cutterTeeth = r.integer("cutter.teeth");
  s.cutterProfileShift = r.real("cutter.profile_shift");
  s.pinion = readGear(r, "pinion.");
  s.gear = readGear(r, "gear.");
  s.faceWidth = r.real("mesh.face_width_m");
  s.backlash = r.real("mesh.backlash_m");
  s.extendedCenterDistance = r.flag("mesh.extended_center_distance");
  s.centerDistanceExtension = r.real("mesh.center_distance_extension_m");
  s.centerDistance = r.real("mesh.center_distance_m");
  s.torque = r.real("operating.torque_Nm");
  s.rpmStart = r.real("operating.start_rpm");
  s.rpmEnd = r.real("operating.end_rpm");
  s.rpmStep = r.real("operating.step_rpm");
  s.lubrication = r.choice("operating.lubrication", kLubrications);
  s.damping = r.flag("operating.damping");
  s.meshDampingRatio = r.real("operating.mesh_damping_ratio");
  s.shaftDampingRatio = r.real("operating.shaft_damping_ratio");
  s.lubricantViscosity = r.real("operating.lubricant_viscosity_Pa_s");
  // Documents written before the gear-pair model have no drive.model: the 4-DOF drive train.
  if (r.has("drive.model")) s.driveModel = r.choice("drive.model", kDriveModels);
  s.motorInertia = r.real("drive.motor_inertia_kg_m2");
  s.loadInertia = r.real("drive.load_inertia_kg_m2");
  s.inputShaftStiffness = r.real("drive.input_shaft_stiffness_Nm_per_rad");
  s.outputShaftStiffness = r.real("drive.output_shaft_stiffness_Nm_per_rad");
  s.dynamic = r.flag("solution.dynamic");
  s.contactExtension = r.flag("solution.contact_extension");
  s.meshPositions = r.integer("solution.mesh_positions");
  s.elasticity = r.choice("solution.elasticity", kElasticities);
  s.foundation = r.choice("solution.foundation", kFoundations);
  s.stepsPerMode = r.real("solution.steps_per_mode");
  s.maxPeriods = r.integer("solution.max_periods");
  s.undampedPeriods = r.integer("solution.undamped_periods");
  s.allowImplausible = r.flag("solution.allow_implausible");
  s.modification[0] = readModification(r, "modification.pinion.");
  s.modification[1] = readModification(r, "modification.gear.");
  s.face = readFace(r);
  s.bevel = readBevel(r);
  for (std::size_t i = 0; i < kPlotNames.size(); ++i) s.plots[i] = r.integer("plots." + std::string(kPlotNames[i]));
  s.plotDevice = r.integer("plots.device");
  return s;
}

}  // namespace gearopt::io
