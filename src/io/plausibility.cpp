#include "src/io/plausibility.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <optional>
#include <string>

#include "src/io/model_messages.hpp"
#include "src/io/schema.hpp"
#include "src/io/units.hpp"

namespace gearopt::io {

namespace {

// A unit a value may have been written in by mistake: the value × toSI is what was meant, in SI
// (for the module field: in metres).
struct Slip {
  const char* unit;
  double toSI;
};

// The units tried, in order, for a value of `quantity` in a model written in `units`; the model's
// own unit is left out. Within a unit system's family first (GPa before psi in an si model).
std::vector<Slip> slipsFor(Quantity quantity, UnitSystem units) {
  const bool english = units == UnitSystem::English;
  std::vector<Slip> all;
  switch (quantity) {
    case Quantity::Pressure:
      all = english ? std::vector<Slip>{{"Msi", 1e6 * kPascalsPerPsi}, {"ksi", 1e3 * kPascalsPerPsi}, {"Pa", 1.0},
                                        {"kPa", 1e3}, {"MPa", 1e6}, {"GPa", 1e9}}
                    : std::vector<Slip>{{"GPa", 1e9}, {"MPa", 1e6}, {"kPa", 1e3}, {"Pa", 1.0}, {"psi", kPascalsPerPsi},
                                        {"ksi", 1e3 * kPascalsPerPsi}, {"Msi", 1e6 * kPascalsPerPsi}};
      break;
    case Quantity::Length:
      all = {{"mm", 1e-3}, {"m", 1.0}, {"cm", 1e-2}, {"µm", 1e-6}, {"in", kMetresPerInch}};
      break;
    case Quantity::Module:
      all = {{"mm", 1e-3}, {"m", 1.0}, {"µm", 1e-6}, {"in", kMetresPerInch}};
      break;
    case Quantity::Deviation:
      all = {{"mm", 1e-3}, {"µm", 1e-6}, {"in", kMetresPerInch}, {"m", 1.0}};
      break;
    case Quantity::Inertia: {
      // lb·in²: a pound mass at an inch, the weight-based inertia catalogues quote.
      constexpr double kPoundMass = 0.45359237;  // kg
      const Slip poundInch2{"lb·in²", kPoundMass * kMetresPerInch * kMetresPerInch};
      all = english ? std::vector<Slip>{poundInch2, {"kg·m²", 1.0}, {"kg·cm²", 1e-4}, {"kg·mm²", 1e-6}, {"g·cm²", 1e-7}}
                    : std::vector<Slip>{{"kg·mm²", 1e-6}, {"g·cm²", 1e-7}, {"kg·cm²", 1e-4}, poundInch2,
                                        {"lb·in·s²", kNewtonMetresPerPoundInch}};
      break;
    }
    case Quantity::Viscosity:
      all = {{"Pa·s", 1.0}, {"P", 0.1}, {"cP", 1e-3}};
      break;
    default:
      break;
  }
  std::vector<Slip> slips;
  const std::string own(unitLabel(quantity, units));
  for (const Slip& s : all) {
    if (own != s.unit) slips.push_back(s);
  }
  return slips;
}

// The first slip that makes the entered value plausible (`plausible` takes SI).
std::optional<Slip> findSlip(double entered, Quantity quantity, UnitSystem units,
                             const std::function<bool(double)>& plausible) {
  for (const Slip& s : slipsFor(quantity, units)) {
    if (plausible(entered * s.toSI)) return s;
  }
  return std::nullopt;
}

class Checks {
 public:
  Checks(const ModelTree& tree, const GearSystem& s) : tree_(tree), s_(s), units_(s.units) {}

  std::vector<Problem> run() {
    if (!moduleIsPlausible()) return std::move(problems_);
    for (int g = 0; g < 2; ++g) {
      const std::string key = std::string(kGearNames[g]) + ".youngs_modulus";
      const GearSpec& spec = g == 0 ? s_.pinion : s_.gear;
      checkBand(key, Quantity::Pressure, spec.youngsModulus, kMinYoungsModulus, kMaxYoungsModulus,
                "for a gear material");
    }
    const double m = s_.module;
    const std::size_t beforeFace = problems_.size();
    checkBand("mesh.face_width", Quantity::Length, s_.faceWidth, kMinFaceWidthModules * m, kMaxFaceWidthModules * m,
              "for a gear of " + moduleText() + ": " + messageNumber(s_.faceWidth / m) + " modules wide");
    if (s_.hobOffset != 0.0) {
      const double bound = kMaxProfileShiftModules * m;
      checkBand("cutter.hob_offset", Quantity::Length, std::abs(s_.hobOffset), 0.0, bound,
                "for a gear of " + moduleText() + ": a shift of " + messageNumber(s_.hobOffset / m) +
                    " modules",
                s_.hobOffset);
    } else {
      for (int g = 0; g < 2; ++g) {
        const GearSpec& spec = g == 0 ? s_.pinion : s_.gear;
        checkShift(std::string(kGearNames[g]) + ".profile_shift", spec.profileShift);
      }
    }
    if (s_.cutterType == CutterType::Shaper) checkShift("cutter.profile_shift", s_.cutterProfileShift);
    checkReliefAmounts();
    // The disc estimate needs a plausible face width: a face in the wrong unit is its own message.
    if (problems_.size() == beforeFace) {
      for (int g = 0; g < 2; ++g) checkInertia(g);
    }
    if (tree_.has("mesh.backlash")) {
      checkBand("mesh.backlash", Quantity::Length, s_.backlash, 0.0, kMaxBacklashModules * m,
                "for a gear of " + moduleText() + ": " + messageNumber(s_.backlash / m) + " modules");
    }
    if (tree_.has("operating.lubricant_viscosity_cp")) {
      checkBand("operating.lubricant_viscosity_cp", Quantity::Viscosity, s_.lubricantViscosity, kMinViscosity,
                kMaxViscosity, "for a lubricant");
    }
    return std::move(problems_);
  }

 private:
  void add(const std::string& key, const std::string& value, const std::string& what, const std::string& expected) {
    Problem p;
    p.origin = tree_.locate(key);
    const Origin* own = tree_.originOf(key);
    p.text = problemText(fieldLabel(key, own ? *own : Origin{}), value, what, expected);
    problems_.push_back(std::move(p));
  }

  std::string withUnit(double value, Quantity quantity) const {
    const std::string label(unitLabel(quantity, units_));
    const std::string number = messageNumber(value);
    return label.empty() ? number : number + " " + label;
  }
  std::string entered(const std::string& key, Quantity quantity) const {
    const std::string text = valueText(tree_.find(key));
    const std::string label(unitLabel(quantity, units_));
    return label.empty() ? text : text + " " + label;
  }
  // The gear's size as the model states it: "diametral pitch 8 1/in" or "module 3.175 mm".
  std::string pitchText(double module) const {
    if (units_ == UnitSystem::English) return "diametral pitch " + messageNumber(kMetresPerInch / module) + " 1/in";
    return "module " + messageNumber(module * 1e3) + " mm";
  }
  std::string moduleText() const { return pitchText(s_.module); }

  // A value (SI) of a key outside [lo, hi]: the message, with the slip that explains it if one
  // does. `signedValue` is what the hint scales (the offset keeps its sign).
  void checkBand(const std::string& key, Quantity quantity, double si, double lo, double hi, const std::string& what,
                 std::optional<double> signedValue = std::nullopt) {
    if (si >= lo && si <= hi) return;
    const double factor = siFactor(quantity, units_);
    const double value = signedValue.value_or(si) / factor;  // as entered
    const auto slip = findSlip(value, quantity, units_, [&](double meant) {
      const double a = std::abs(meant);
      return a >= lo && a <= hi;
    });
    std::string expected;
    if (slip) {
      expected = "about " + withUnit(value * slip->toSI / factor, quantity) + "; " + slip->unit + " entered?";
    } else {
      expected = (lo > 0.0 ? withUnit(lo / factor, quantity) + " to " : "at most ") + withUnit(hi / factor, quantity);
    }
    add(key, entered(key, quantity), "implausible " + what, expected);
  }

  // Every relief amount the model gives that is not 0 (no relief), in the deviation unit.
  void checkReliefAmounts() {
    const double lo = kMinReliefAmount, hi = kMaxReliefModules * s_.module;
    for (int g = 0; g < 2; ++g) {
      const ModificationSpec& spec = s_.modification[static_cast<std::size_t>(g)];
      const std::string p = "modification." + std::string(kGearNames[g]) + ".";
      std::vector<std::pair<std::string, double>> amounts;
      switch (spec.type) {
        case ModificationType::Linear:
        case ModificationType::Parabolic1:
        case ModificationType::Parabolic2: amounts.push_back({p + "amount", spec.amount}); break;
        // A fitted curve's amounts are what a chart showed (an insignificant root relief fits to
        // a fraction of a micrometre), not values typed in a unit.
        default: break;
      }
      for (const auto& [key, amount] : amounts) {
        if (amount == 0.0 || !tree_.has(key)) continue;
        checkBand(key, Quantity::Deviation, amount, lo, hi,
                  amount < lo ? "for a tip relief: far below any manufacturable relief (" +
                                    withUnit(lo / siFactor(Quantity::Deviation, units_), Quantity::Deviation) +
                                    " and up)"
                              : "for a tip relief of a gear of " + moduleText() + ": above any tooth deflection (" +
                                    messageNumber(amount / s_.module) + " modules)");
      }
    }
  }

  // A gear's inertia against its own solid steel disc.
  void checkInertia(int g) {
    const GearSpec& spec = g == 0 ? s_.pinion : s_.gear;
    const std::string key = std::string(kGearNames[g]) + ".inertia";
    if (!tree_.has(key) || !(spec.inertia > 0.0)) return;
    // A gear without a root circle has no body to compare with: the geometry says what is wrong.
    if (!(spec.teeth / 2.0 - spec.cutterAddendum - spec.clearance + spec.profileShift > 0.0)) return;
    const double d = s_.module * spec.teeth;
    const double disc = std::numbers::pi * kSteelDensity * s_.faceWidth * d * d * d * d / 32.0;
    const double ratio = spec.inertia / disc;
    checkBand(key, Quantity::Inertia, spec.inertia, disc / kInertiaMismatchFactor, disc * kInertiaMismatchFactor,
              "for a gear of " + std::to_string(spec.teeth) + " teeth of " + moduleText() + ": " +
                  messageNumber(ratio) + " times its solid steel disc of the reference diameter and face width (" +
                  withUnit(disc / siFactor(Quantity::Inertia, units_), Quantity::Inertia) + ")");
  }

  void checkShift(const std::string& key, double x) {
    if (std::abs(x) <= kMaxProfileShiftModules) return;
    add(key, valueText(tree_.find(key)), "implausible: a profile shift of " + messageNumber(x) + " modules",
        "|x| at most " + messageNumber(kMaxProfileShiftModules) + "; profile_shift is in modules, not a length");
  }

  // The module against the absolute range and against the outside diameters given: each implies
  // a module OD/(z + 2A + 2x). Disagreeing diameters are blamed on the module when they all
  // disagree and the module is absurd, else on themselves.
  bool moduleIsPlausible() {
    const bool english = units_ == UnitSystem::English;
    const std::string key = english ? "cutter.diametral_pitch" : "cutter.module";
    const double m = s_.module;
    std::array<std::optional<double>, 2> implied;
    for (int g = 0; g < 2; ++g) {
      const GearSpec& spec = g == 0 ? s_.pinion : s_.gear;
      if (spec.outsideDiameter > 0.0) {
        // An implausible shift is reported on its own; it must not make the diameter look wrong.
        const double x = std::clamp(spec.profileShift, -kMaxProfileShiftModules, kMaxProfileShiftModules);
        implied[static_cast<std::size_t>(g)] = spec.outsideDiameter / (spec.teeth + 2.0 * spec.cutterAddendum + 2.0 * x);
      }
    }
    const auto agrees = [&](double module, std::size_t g) {
      if (!implied[g] || !(*implied[g] > 0.0)) return true;
      const double ratio = module / *implied[g];
      return ratio <= kModuleMismatchFactor && ratio >= 1.0 / kModuleMismatchFactor;
    };
    const auto plausibleModule = [&](double module) {
      return module >= kMinModule && module <= kMaxModule && agrees(module, 0) && agrees(module, 1);
    };
    const bool absolute = m >= kMinModule && m <= kMaxModule;
    bool bothDisagree = implied[0] && implied[1] && !agrees(m, 0) && !agrees(m, 1);
    if (absolute && bothDisagree) {
      // Both diameters written in another unit (mm in an si model) rather than the module?
      bool diametersSlipped = true;
      for (std::size_t g = 0; g < 2; ++g) {
        const GearSpec& spec = g == 0 ? s_.pinion : s_.gear;
        const double perModule = spec.outsideDiameter / *implied[g];
        const double entered = spec.outsideDiameter / siFactor(Quantity::Length, units_);
        diametersSlipped = diametersSlipped && findSlip(entered, Quantity::Length, units_, [&](double meant) {
                                                 const double ratio = m / (meant / perModule);
                                                 return ratio <= kModuleMismatchFactor &&
                                                        ratio >= 1.0 / kModuleMismatchFactor;
                                               }).has_value();
      }
      bothDisagree = !diametersSlipped;
    }
    if (absolute && !bothDisagree) {
      // The module is fine; a single diameter that disagrees is the slip.
      for (std::size_t g = 0; g < 2; ++g) {
        if (agrees(m, g)) continue;
        const GearSpec& spec = g == 0 ? s_.pinion : s_.gear;
        const double scale = spec.outsideDiameter / *implied[g];  // OD per module
        checkBand(std::string(kGearNames[g]) + ".outside_diameter", Quantity::Length, spec.outsideDiameter,
                  scale * m / kModuleMismatchFactor, scale * m * kModuleMismatchFactor,
                  "for " + std::to_string(spec.teeth) + " teeth of " + moduleText() + ": it implies " +
                      pitchText(*implied[g]));
      }
      return true;
    }
    std::string what = "for a gear module";
    if (implied[0] || implied[1]) {
      what += ": the outside diameters imply " + pitchText(*(implied[0] ? implied[0] : implied[1]));
    }
    std::string expected;
    if (english) {
      // A module in millimetres written as the diametral pitch: P = 25.4 mm / m.
      const double pitch = kMetresPerInch / m;
      if (plausibleModule(pitch * 1e-3)) {
        expected = "about " + messageNumber(kMetresPerInch / (pitch * 1e-3)) + " 1/in; a module in mm entered?";
      } else {
        expected = messageNumber(kMetresPerInch / kMaxModule) + " to " + messageNumber(kMetresPerInch / kMinModule) +
                   " 1/in";
      }
      add(key, valueText(tree_.find(key)) + " 1/in", "implausible " + what, expected);
      return false;
    }
    const double enteredMm = m * 1e3;
    if (const auto slip = findSlip(enteredMm, Quantity::Module, units_, plausibleModule)) {
      expected = "about " + messageNumber(enteredMm * slip->toSI * 1e3) + " mm; " + slip->unit + " entered?";
    } else {
      expected = messageNumber(kMinModule * 1e3) + " to " + messageNumber(kMaxModule * 1e3) + " mm";
    }
    add(key, valueText(tree_.find(key)) + " mm", "implausible " + what, expected);
    return false;
  }

  const ModelTree& tree_;
  const GearSystem& s_;
  UnitSystem units_;
  std::vector<Problem> problems_;
};

}  // namespace

std::vector<Problem> implausibleValues(const ModelTree& tree, const GearSystem& system) {
  return Checks(tree, system).run();
}

}  // namespace gearopt::io
