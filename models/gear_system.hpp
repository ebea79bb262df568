// The gear-system model: a plain, copyable value in SI units (m, N, Pa, N·m, kg·m², rad, rpm).
// Everything the DANST-PC 50-line input holds, by name. Readers (src/io) fill it and convert
// units at the edge; models/ only reads it.
#pragma once

#include <array>
#include <exception>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "models/bevel.hpp"
#include "models/face_spec.hpp"

namespace gearopt {

// Angles are radians inside and degrees at the edges (model files, *_deg JSON keys, summaries).
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;
inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;

// english: in, lb, psi; si: m, N, Pa (module in mm); metric: mm, µm for deviations, N, MPa
// (src/io/units.hpp holds the one table of what each system uses).
enum class UnitSystem { English, SI, Metric };

// How the teeth are cut (MODEL.md §1): a hob generates them with its rack, a shaper with a
// pinion-type cutter of `GearSystem::cutterTeeth` teeth; DANST-PC knows only the hob.
enum class CutterType { Hob, Shaper };

// How a gear's flank deviates from the involute (MODEL.md §2). Deviation removes material and is
// measured along the line of action, as a function of the gear's own roll angle.
enum class ModificationType {
  None,          // Imod 0
  Conventional,  // Imod -1: linear from the first transition point, amount = pair deflection
  Linear,        // Imod 1
  Parabolic1,    // Imod 2: tangent to the involute at the start
  Parabolic2,    // Imod 3: vertical at the tip
  Digitised,     // Imod 4: roll angle / deviation table, linearly inter- and extrapolated
  Fitted,        // not in DANST: a smooth curve fitted to a chart (gearopt fit-profile)
};

// A modification type as models, studies and the JSON documents name it ("linear", "fitted", …);
// the optimiser's shapes (optim::shapeName) and every reader and writer use it.
std::string_view modificationTypeName(ModificationType type);

// Where relief starts, the manual's Pmod: a percentage of the roll-angle length from the first
// transition point to the tip (measured from the tip; 100 = starts at the transition point), or
// an explicit roll angle; or, as ISO 21771 states it, a diameter d_Ca or a length L_Ca along the
// path of contact measured from the tip.
struct ReliefStart {
  enum class Kind { Percent, RollAngle, Diameter, Length } kind = Kind::Percent;
  double value = 100.0;  // percent, roll angle in rad, d_Ca in m, or L_Ca in m
};

struct DigitisedPoint {
  double rollAngle;  // rad, the gear's own roll angle
  double deviation;  // m, already multiplied by the chart scale factor
};

// A fitted modification (models/fitted_profile.hpp): tip relief plus root relief, each
// A·(r(x)/r(x_end))^p with a C¹ ramp r blending its start over blendWidth, or a natural cubic
// spline through knot values.
enum class FittedShape { TipRoot, Spline };

struct FittedRelief {
  double startRoll = 0.0;  // rad, where the relief begins
  double endRoll = 0.0;    // rad, where it reaches `amount` (above the start for tip relief, below for root)
  double amount = 0.0;     // m at endRoll
  double exponent = 1.0;   // 1 linear, 2 parabolic, free in between
};

// How uncertain a fitted modification is (gearopt fit-profile): the covariance of its fitted
// parameters, the fit's own uncertainty plus, for a chart of several teeth, their tooth-to-tooth
// spread. A robust study samples the parameters from N(nominal, matrix) (models/fitted_profile.hpp:
// fittedParameterValues, withFittedParameters). Parameters are named by their model keys:
// tip_start_roll_deg, tip_amount, tip_exponent, root_start_roll_deg, root_amount, root_exponent
// (tip-root), spline_knots[j] (the spline's value at knot j). SI: rad for roll angles, m for
// amounts and knot values, whatever the key's name says.
struct FittedCovariance {
  std::vector<std::string> parameters;       // identifiable parameters, the matrix's order
  std::vector<double> matrix;                // row-major parameters² entries, symmetric, PSD
  std::vector<std::string> notIdentifiable;  // what the chart could not determine: held at its value
  bool empty() const { return parameters.empty(); }
};

struct FittedModification {
  FittedShape shape = FittedShape::TipRoot;
  FittedRelief tip;
  FittedRelief root;
  double blendWidth = 0.0;            // rad
  std::vector<DigitisedPoint> knots;  // Spline only: knot roll angles and the curve's values there
  FittedCovariance covariance;        // empty when the model gives none
};

struct ModificationSpec {
  ModificationType type = ModificationType::None;
  ReliefStart start;
  double amount = 0.0;                 // m at the tip (ignored for Conventional and Digitised)
  // Root relief with the tip-relief types (Linear, Parabolic1, Parabolic2): the same shape from
  // rootStartRoll down to the root form point, where it reaches rootAmount; 0 = none.
  double rootStartRoll = 0.0;          // rad, the gear's own roll angle
  double rootAmount = 0.0;             // m at the root form point
  std::vector<DigitisedPoint> points;  // Digitised only, increasing roll angle
  FittedModification fitted;           // Fitted only
};

// The allowable stress numbers of a gear's material (ISO 6336-5), for the safety factors of
// models/safety_factors.hpp: given as numbers or by the name of an ISO 6336-5 grade
// (kIsoMaterials there). 0 = not given (that safety factor is not computed).
struct MaterialAllowables {
  std::string name;           // the ISO 6336-5 grade named, empty when the numbers were given
  double bendingLimit = 0.0;  // σ_F,lim, Pa: the nominal stress number for bending (ISO 6336-3)
  double contactLimit = 0.0;  // σ_H,lim, Pa: the allowable stress number for contact (ISO 6336-2)
  bool any() const { return bendingLimit > 0.0 || contactLimit > 0.0; }
};

struct GearSpec {
  int teeth = 0;
  double outsideDiameter = 0.0;   // m; 0 = computed from the cutter addendum and hob offset
  double cutterAddendum = 1.0;    // normalised by the module (Ac)
  double cutterEdgeRadius = 0.4;  // normalised by the module (RCEG)
  double clearance = 0.25;        // normalised by the module (Cs)
  double youngsModulus = 0.0;     // Pa
  double poisson = 0.3;
  double inertia = 0.0;           // kg·m², gear body including its shaft
  double boreRadius = 0.0;        // m, the held bore of the Sainsot foundation; 0 = its default
  // Profile shift x of the generating cutter (positive = withdrawn), in modules. A DANST-PC hob
  // offset e gives the pinion e/m and the gear −e/m.
  double profileShift = 0.0;
  MaterialAllowables material;
};

enum class Lubrication { Buckingham, EHD };

// Plane stress suits narrow faces, plane strain wide ones (MODEL.md §3); Auto picks by face
// width against module (plane strain when b >= 5 m).
enum class Elasticity { Auto, PlaneStress, PlaneStrain };

// The fillet-foundation term of the tooth compliance (MODEL.md §3): Cornell's semi-infinite body
// with O'Donnell's constants (DANST's), or the Sainsot–Velex–Duverger (2004) fits for a body held
// at its bore (GearSpec::boreRadius; 0 = kDefaultBoreToRoot of the root radius).
enum class Foundation { Cornell, Sainsot };

// The torsional model of the dynamic solution (MODEL.md §5): DANST's 4-DOF drive train (motor,
// pinion, gear, load, two shafts), or the gear pair alone (pinion and gear inertias, constant input
// torque on the pinion and the braking torque that balances it on the gear, no shafts), as
// nonlinear gear-dynamics studies use it.
enum class DriveModel { FourDof, GearPair };
constexpr double kDefaultBoreToRoot = 0.5;

struct GearSystem {
  std::string name;
  UnitSystem units = UnitSystem::English;  // the unit system of the source, for output

  // Cutter (hob or shaper) and basic rack.
  CutterType cutterType = CutterType::Hob;
  // The legacy hob offset as given (Icut, Wcut): already folded into the gears' profileShift,
  // kept for the model's JSON only.
  bool hobOffsetUsed = false;
  double hobOffset = 0.0;           // m, on the pinion; positive = withdrawn hob
  // The basic rack's: for a helical gear the normal module m_n and normal pressure angle α_n
  // (ISO 21771), the transverse ones following from the helix angle (models/helical.hpp).
  double module = 0.0;              // m (= 25.4 mm / diametral pitch)
  double pressureAngle = 0.0;       // rad
  int cutterTeeth = 0;              // NTC: the shaper's number of teeth (carried only for a hob)
  double cutterProfileShift = 0.0;  // the shaper's own profile shift x0, in modules

  GearSpec pinion;  // gear 1, the driver
  GearSpec gear;    // gear 2

  double faceWidth = 0.0;                // m
  double backlash = 0.0;                 // m, circumferential at the pitch circle
  bool extendedCenterDistance = false;   // IDC
  double centerDistanceExtension = 0.0;  // m, added to the tight-mesh centre distance if IDC = 1
  // m; > 0: the operating centre distance is given and the backlash results from it (then
  // `backlash` is not used). 0: the tight-mesh centre distance of the profile shifts (plus the
  // extension) with the given backlash.
  double centerDistance = 0.0;

  // Operating point.
  double torque = 0.0;           // N·m on the pinion
  double rpmStart = 0.0;         // pinion speed, rpm
  double rpmEnd = 0.0;
  double rpmStep = 0.0;
  Lubrication lubrication = Lubrication::Buckingham;
  bool damping = true;           // Idamp: damping and friction on
  double meshDampingRatio = 0.1; // psiG
  double shaftDampingRatio = 0.02;  // not in the legacy format; MODEL.md §5 default
  double lubricantViscosity = 0.01;  // Pa·s (10 cP), EHD friction only; not in the legacy format

  // Drive train. The gear-pair model uses none of the four values below.
  DriveModel driveModel = DriveModel::FourDof;
  double motorInertia = 0.0;          // kg·m²
  double loadInertia = 0.0;           // kg·m²
  double inputShaftStiffness = 0.0;   // N·m/rad
  double outputShaftStiffness = 0.0;  // N·m/rad

  // Solution.
  bool dynamic = false;           // Isoln |2|
  bool contactExtension = true;   // Isoln > 0
  int meshPositions = 121;        // samples per base pitch of pinion rotation
  Elasticity elasticity = Elasticity::Auto;
  // Values outside the plausible ranges for a gear of this module (Young's modulus, face width,
  // module, profile shift, the tooth deflection under the torque) are input errors unless set.
  bool allowImplausible = false;
  Foundation foundation = Foundation::Cornell;
  // Dynamic solution settings, not in the legacy format (MODEL.md §5).
  double stepsPerMode = 30.0;  // time steps per period of the highest natural frequency, at least
  int maxPeriods = 20000;      // mesh periods integrated before the steady state is declared unsettled
  int undampedPeriods = 100;   // Idamp 0: mesh periods integrated from the static state

  std::array<ModificationSpec, 2> modification;  // [0] pinion, [1] gear
  // Helix, lead modifications, misalignment, measured topography (MODEL.md §9).
  FaceSpec face;
  // A straight bevel pair (MODEL.md §9, models/bevel_mesh.hpp): when active, the spur fields above
  // hold the equivalent spur pair at the mean cone distance over the whole face (what the
  // plausibility checks see), and the solution runs on the Tredgold slices of `bevel`.
  BevelPair bevel;

  // The manual's 13 plot codes (lines 36-48) and output device (line 50), carried for the
  // plotting stage.
  std::array<int, 13> plots{};
  int plotDevice = 0;
};

// The legacy format's plot-code names, in line order 36..48 (docs/contract.md's `plots:` keys).
inline constexpr std::array<const char*, 13> kPlotNames = {
    "profile_modification",      "tooth_deflection",        "static_transmission_error",
    "dynamic_transmission_error", "static_tooth_load",       "dynamic_and_static_load",
    "static_tooth_stiffness",    "fft_static_transmission_error", "fft_dynamic_load",
    "friction_coefficient",      "friction_torque",         "dynamic_stress",
    "dynamic_factor_speed_survey"};

// What a value quoted by a ModelError measures, so that the application can show it in the
// model's unit system (models/ only knows SI).
enum class MessageUnit { Plain, Length, Pressure, Torque, Force, Angle };

struct MessageValue {
  double si = 0.0;  // m, Pa, N·m, N or rad; Plain as it is
  MessageUnit unit = MessageUnit::Plain;
};
inline MessageValue lengthValue(double metres) { return {metres, MessageUnit::Length}; }
inline MessageValue pressureValue(double pascals) { return {pascals, MessageUnit::Pressure}; }
inline MessageValue torqueValue(double newtonMetres) { return {newtonMetres, MessageUnit::Torque}; }
inline MessageValue forceValue(double newtons) { return {newtons, MessageUnit::Force}; }
inline MessageValue angleValue(double radians) { return {radians, MessageUnit::Angle}; }
inline MessageValue plainValue(double value) { return {value, MessageUnit::Plain}; }

// One way out of a failure: the model keys the user may change (one message names them all) and
// what they should become, with the values it quotes ("{0}", "{1}", ... in the text).
struct Remedy {
  std::vector<std::string> keys;
  std::string expected;
  std::vector<MessageValue> values;
};

// A message's text with each "{i}" replaced by format(values[i]); an index out of range is left as
// it is.
template <typename Format>
std::string fillPlaceholders(const std::string& text, const std::vector<MessageValue>& values, Format&& format) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const std::size_t close = text[i] == '{' ? text.find('}', i) : std::string::npos;
    if (close != std::string::npos && close > i + 1 && close - i <= 3) {
      std::size_t index = 0;
      bool digits = true;
      for (std::size_t k = i + 1; k < close; ++k) {
        digits = digits && text[k] >= '0' && text[k] <= '9';
        index = index * 10 + static_cast<std::size_t>(text[k] - '0');
      }
      if (digits && index < values.size()) {
        out += format(values[index]);
        i = close;
        continue;
      }
    }
    out += text[i];
  }
  return out;
}

// The SI text of a message (4 significant digits; angles in degrees), for what() and for
// programs that do not go through the application's formatting.
inline std::string formatSI(const std::string& text, const std::vector<MessageValue>& values) {
  return fillPlaceholders(text, values, [](const MessageValue& v) {
    std::ostringstream os;
    os.precision(4);
    switch (v.unit) {
      case MessageUnit::Plain: os << v.si; break;
      case MessageUnit::Length: os << v.si << " m"; break;
      case MessageUnit::Pressure: os << v.si << " Pa"; break;
      case MessageUnit::Torque: os << v.si << " N·m"; break;
      case MessageUnit::Force: os << v.si << " N"; break;
      case MessageUnit::Angle: os << v.si * 180.0 / 3.14159265358979323846 << " deg"; break;
    }
    return os.str();
  });
}

// A model that is internally inconsistent or physically impossible. `field` is the model key or
// the derived quantity that failed (e.g. "pinion.outside_diameter", "mesh.contact_ratio");
// `message` says what is wrong, quoting `values` as "{0}", "{1}", ... The remedies, in order of
// preference, name the inputs the user can change: the application points at the first whose
// keys the user has given and formats every value in the model's units.
class ModelError : public std::exception {
 public:
  ModelError(std::string field, std::string message, std::vector<MessageValue> values = {},
             std::vector<Remedy> remedies = {})
      : field_(std::move(field)),
        message_(std::move(message)),
        values_(std::move(values)),
        remedies_(std::move(remedies)),
        what_(formatSI(message_, values_)) {
    if (!remedies_.empty()) what_ += " (expected " + formatSI(remedies_.front().expected, remedies_.front().values) + ")";
  }
  const std::string& field() const { return field_; }
  // The text with "{i}" placeholders, without the remedy.
  const std::string& message() const { return message_; }
  const std::vector<MessageValue>& values() const { return values_; }
  const std::vector<Remedy>& remedies() const { return remedies_; }
  // In SI, with the first remedy.
  const char* what() const noexcept override { return what_.c_str(); }

 private:
  std::string field_;
  std::string message_;
  std::vector<MessageValue> values_;
  std::vector<Remedy> remedies_;
  std::string what_;
};

}  // namespace gearopt
