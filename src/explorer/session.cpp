#include "src/explorer/session.hpp"

#include <stdexcept>
#include <string>
#include <utility>

#include "models/geometry.hpp"
#include "models/errors.hpp"
#include "src/io/model_messages.hpp"
#include "src/io/numbers.hpp"
#include "src/io/schema.hpp"
#include "src/io/units.hpp"

namespace gearopt::explorer {

namespace {

// The reliefs the page's sliders set, named as in a model (modificationTypeName).
constexpr ModificationType kReliefTypes[] = {ModificationType::None, ModificationType::Linear,
                                             ModificationType::Parabolic1, ModificationType::Parabolic2};
constexpr std::pair<const char*, ReliefStart::Kind> kStartKeys[] = {{"start_roll_deg", ReliefStart::Kind::RollAngle},
                                                                    {"start_diameter", ReliefStart::Kind::Diameter},
                                                                    {"start_percent", ReliefStart::Kind::Percent},
                                                                    {"start_length", ReliefStart::Kind::Length}};

// The value of a model key in SI, as the model reader converts it, or the reader's message.
double keyValue(const std::string& key, double value, UnitSystem units) {
  const io::KeySpec* spec = io::findKey(key);
  if (spec == nullptr) throw InputError(key + ": not a model key");
  if (!spec->bound.contains(value)) {
    throw InputError(key + " = " + io::formatNumber(value) + ": out of range (expected " +
                     io::expectedText(*spec, units) + ")");
  }
  return value * io::siFactor(spec->quantity, units);
}

}  // namespace

void setFaceKey(FaceSpec& face, UnitSystem units, const std::string& key, double value) {
  const double si = keyValue(key, value, units);
  if (key == "mesh.misalignment") {
    face.misalignment = si;
    return;
  }
  for (std::size_t g = 0; g < 2; ++g) {
    const std::string prefix = "lead_modification." + std::string(io::kGearNames[g]) + ".";
    if (key.rfind(prefix, 0) != 0) continue;
    LeadModificationSpec& lead = face.lead[g];
    const std::string leaf = key.substr(prefix.size());
    if (leaf == "crowning") lead.crowning = si;
    else if (leaf == "helix_slope") lead.helixSlope = si;
    else if (leaf == "end_relief_i.amount") lead.endI.amount = si;
    else if (leaf == "end_relief_i.length") lead.endI.length = si;
    else if (leaf == "end_relief_ii.amount") lead.endII.amount = si;
    else if (leaf == "end_relief_ii.length") lead.endII.length = si;
    else break;
    return;
  }
  throw InputError(key + ": not a lead key the explorer sets (expected mesh.misalignment or "
                   "lead_modification.pinion|gear.crowning, .helix_slope, .end_relief_i|ii.amount|length)");
}

ModificationSpec reliefSpec(UnitSystem units, int gear, const std::string& type, const std::string& startKey,
                            double startValue, double amount, double rootStart, double rootAmount) {
  if (gear != 0 && gear != 1) throw InputError("gear " + std::to_string(gear) + ": not 0 (pinion) or 1 (gear)");
  const std::string prefix = "modification." + std::string(io::kGearNames[gear]) + ".";
  ModificationSpec spec;
  bool known = false;
  for (const ModificationType value : kReliefTypes) {
    if (type == modificationTypeName(value)) {
      spec.type = value;
      known = true;
    }
  }
  if (!known) throw InputError(prefix + "type = " + type + ": not a relief shape (expected none, linear, parabolic1 or parabolic2)");
  if (spec.type == ModificationType::None) return spec;
  known = false;
  for (const auto& [name, kind] : kStartKeys) {
    if (startKey == name) {
      spec.start = {kind, keyValue(prefix + startKey, startValue, units)};
      known = true;
    }
  }
  if (!known) {
    throw InputError(prefix + startKey + ": not a relief start (expected start_roll_deg, start_diameter, start_percent or start_length)");
  }
  spec.amount = keyValue(prefix + "amount", amount, units);
  // Root relief as the model reader takes it (src/io/system_builder.cpp): its start only with an amount.
  spec.rootAmount = keyValue(prefix + "root_amount", rootAmount, units);
  if (spec.rootAmount > 0.0) spec.rootStartRoll = keyValue(prefix + "root_start_roll_deg", rootStart, units);
  return spec;
}

std::string reliefYaml(UnitSystem units, int gear, const std::string& type, const std::string& startKey,
                       double startValue, double amount, double rootStart, double rootAmount) {
  const ModificationSpec spec = reliefSpec(units, gear, type, startKey, startValue, amount, rootStart, rootAmount);
  const std::string prefix = "modification." + std::string(io::kGearNames[gear]) + ".";
  const auto line = [&](const std::string& leaf, const std::string& value) {
    const std::string unit(io::unitLabel(io::findKey(prefix + leaf)->quantity, units));
    return "    " + leaf + ": " + value + (unit.empty() ? "" : "  # " + unit) + "\n";
  };
  std::string text = "  " + std::string(io::kGearNames[gear]) + ":\n" + line("type", type);
  if (spec.type == ModificationType::None) return text;
  text += line(startKey, io::formatReal(startValue)) + line("amount", io::formatReal(amount));
  if (spec.rootAmount > 0.0) {
    text += line("root_start_roll_deg", io::formatReal(rootStart)) + line("root_amount", io::formatReal(rootAmount));
  }
  return text;
}

std::string modelErrorText(const ModelError& error, UnitSystem units) {
  std::string text = error.field() + ": " + io::formatInUnits(error.message(), error.values(), units);
  if (!error.remedies().empty()) {
    const Remedy& remedy = error.remedies().front();
    text += " (expected " + io::formatInUnits(remedy.expected, remedy.values, units) + ")";
  }
  return text;
}

Session::Session(GearSystem model) : model_(std::move(model)), design_(model_) {
  if (model_.bevel.active()) {
    kind_ = MeshKind::Bevel;
    SliceTableCache cache;
    bevel_ = buildBevelMesh(model_, cache);
  } else if (!model_.face.spur()) {
    kind_ = MeshKind::Face;
    face_ = buildHelicalFace(model_, faceSliceCount(model_));
  } else {
    geometry_ = buildGeometry(model_);
    tables_ = buildMeshTables(model_, *geometry_);
  }
}

const MeshTables& Session::tables() const {
  if (!tables_) throw std::logic_error("Session::tables: a sliced model has no single mesh");
  return *tables_;
}

const MeshGeometry& Session::referenceGeometry() const {
  switch (kind_) {
    case MeshKind::Face: return face_->transverse;
    case MeshKind::Bevel: return bevel_->mesh.slices.front()->geometry;
    case MeshKind::Spur: break;
  }
  return tables_->geometry;
}

const HelicalFace& Session::face() const {
  if (!face_) throw std::logic_error("Session::face: not a helical face");
  return *face_;
}

const BevelMesh& Session::bevel() const {
  if (!bevel_) throw std::logic_error("Session::bevel: not a bevel model");
  return *bevel_;
}

void Session::designChanged() {
  modification_.reset();
  static_.reset();
  faceStatic_.reset();
  bevelStatic_.reset();
  mesh_.reset();
  drive_.reset();
  slicedDynamic_.reset();
  surveyNext_ = 0;
  surveyWarm_ = {};
}

void Session::setFace(const FaceSpec& face) {
  if (kind_ != MeshKind::Face) throw InputError("lead modifications and misalignment: not a model of thin face slices");
  // The slices' layout and tables stay: only the lead and misalignment are the design's.
  design_.face.lead = face.lead;
  if (face.misalignment != design_.face.misalignment) faceUnmodified_.reset();  // it keeps the design's
  design_.face.misalignment = face.misalignment;
  designChanged();
}

void Session::setModification(int gear, const ModificationSpec& spec) {
  design_.modification.at(static_cast<std::size_t>(gear)) = spec;
  designChanged();
}

void Session::resetModification() {
  design_.modification = model_.modification;
  design_.face = model_.face;
  faceUnmodified_.reset();
  designChanged();
}

void Session::setTorque(double torque) {
  if (!(torque > 0.0)) {
    throw ModelError("operating.torque", "torque {0} is not positive", {torqueValue(torque)},
                     {{{"operating.torque"}, "a torque > 0", {}}});
  }
  // Each slice as the slices' own tables check their share of the model's torque.
  switch (kind_) {
    case MeshKind::Spur: checkLoadPlausible(*tables_, torque, "operating.torque"); break;
    case MeshKind::Face:
      checkLoadPlausible(*face_->mesh.slices.front(), torque, "operating.torque",
                         1.0 / static_cast<double>(face_->layout.size()));
      break;
    case MeshKind::Bevel:
      {
        const std::vector<double> shares = bevelTorqueShares(*bevel_, model_.torque);
        const std::size_t j = tightestSlice(bevel_->mesh.slices, shares, torque);
        checkLoadPlausible(*bevel_->mesh.slices[j], torque, "operating.torque", shares[j]);
      }
      break;
  }
  if (torque == design_.torque) return;
  design_.torque = torque;
  unmodified_.reset();
  faceUnmodified_.reset();
  bevelUnmodified_.reset();
  designChanged();
}

const Modification& Session::modification() {
  if (!modification_) {
    switch (kind_) {
      case MeshKind::Spur: modification_ = resolveModification(design_, *tables_, design_.torque); break;
      case MeshKind::Face: modification_ = faceProfile(design_, design_.torque); break;
      case MeshKind::Bevel: modification_ = bevelProfiles(design_, design_.torque).front(); break;
    }
  }
  return *modification_;
}

const StaticResult& Session::evaluateStatic() {
  if (!static_) static_ = solveStatic(tables(), modification(), design_.torque);
  return *static_;
}

const StaticResult& Session::unmodifiedStatic() {
  if (!unmodified_) unmodified_ = solveStatic(tables(), Modification{}, design_.torque);
  return *unmodified_;
}

Modification Session::faceProfile(const GearSystem& design, double torque) const {
  // As resolveModelProfile: on a slice's tables at the slice's share T/N, the slice model (the
  // transverse section) holding the design's profile specs.
  GearSystem slice = face().sliceModel;
  slice.modification = design.modification;
  return resolveModification(slice, *face_->mesh.slices.front(), torque / static_cast<double>(face_->layout.size()));
}

std::vector<Modification> Session::bevelProfiles(const GearSystem& design, double torque) const {
  // As bevelModifications, each slice at its share of the virtual torque for `torque`.
  std::vector<Modification> mods;
  for (std::size_t j = 0; j < bevel().sliceSystems.size(); ++j) {
    GearSystem s = bevel_->sliceSystems[j];
    s.modification = design.modification;
    if (torque != model_.torque) s.torque *= torque / model_.torque;
    mods.push_back(resolveModification(s, *bevel_->mesh.slices[j], s.torque));
  }
  return mods;
}

const HelicalStaticResult& Session::evaluateFace() {
  if (!faceStatic_.valid) {
    solveHelicalStatic(face(), helicalFaceDesign(design_, *face_, faceProfile(design_, design_.torque)), design_.torque,
                       faceScratch_, faceStatic_.value);
    faceStatic_.valid = true;
  }
  return faceStatic_.value;
}

const HelicalStaticResult& Session::unmodifiedFace() {
  if (!faceUnmodified_.valid) {
    GearSystem plain = design_;
    plain.face.lead = {};
    solveHelicalStatic(face(), helicalFaceDesign(plain, *face_, Modification{}), design_.torque, faceScratch_,
                       faceUnmodified_.value);
    faceUnmodified_.valid = true;
  }
  return faceUnmodified_.value;
}

const BevelStaticResult& Session::evaluateBevel() {
  if (!bevelStatic_.valid) {
    const std::vector<Modification> mods = bevelProfiles(design_, design_.torque);  // the designs point into it
    solveBevelStatic(bevel(), bevelSliceDesigns(mods), design_.torque, scratch_, bevelStatic_.value);
    bevelStatic_.valid = true;
  }
  return bevelStatic_.value;
}

const BevelStaticResult& Session::unmodifiedBevel() {
  if (!bevelUnmodified_.valid) {
    const std::vector<Modification> none(bevel().sliceSystems.size());
    solveBevelStatic(bevel(), bevelSliceDesigns(none), design_.torque, scratch_, bevelUnmodified_.value);
    bevelUnmodified_.valid = true;
  }
  return bevelUnmodified_.value;
}

std::vector<double> Session::harris(const std::vector<double>& torques) {
  std::vector<double> ptp;
  ptp.reserve(torques.size());
  for (const double torque : torques) {
    // Conventional relief depends on the torque; the others resolve the same at any torque.
    switch (kind_) {
      case MeshKind::Spur: {
        const Modification mod = resolveModification(design_, *tables_, torque);
        ptp.push_back(staticTransmissionErrorPtp(*tables_, mod, torque, scratch_));
        break;
      }
      case MeshKind::Face: {
        const HelicalFaceDesign d = helicalFaceDesign(design_, *face_, faceProfile(design_, torque));
        ptp.push_back(helicalTransmissionErrorPtp(*face_, d, torque, scratch_));
        break;
      }
      case MeshKind::Bevel: {
        const std::vector<Modification> mods = bevelProfiles(design_, torque);
        ptp.push_back(bevelTransmissionErrorPtp(*bevel_, bevelSliceDesigns(mods), torque, scratch_));
        break;
      }
    }
  }
  return ptp;
}

std::vector<DynamicResult> Session::survey(const std::vector<double>& rpms, std::size_t offset) {
  if (offset % static_cast<std::size_t>(kSurveyChunk) != 0 && offset != surveyNext_) {
    throw std::invalid_argument("Session::survey: a piece starting at speed " + std::to_string(offset) +
                                " inside a chunk must continue the last piece (which ended at " +
                                std::to_string(surveyNext_) + ")");
  }
  if (!drive_ && !slicedDynamic_) {
    switch (kind_) {
      case MeshKind::Spur: {
        // As buildDynamicWorkspace: the design's and the unmodified static solutions at the torque.
        const StaticResult& modified = evaluateStatic();
        mesh_ = buildDynamicMesh(*tables_, modified, unmodifiedStatic());
        drive_ = buildDriveTrain(design_, *geometry_, modified.meanMeshStiffness, design_.torque);
        break;
      }
      case MeshKind::Face:
        slicedDynamic_ = buildHelicalDynamicWorkspace(
            design_, *face_, helicalFaceDesign(design_, *face_, faceProfile(design_, design_.torque)), design_.torque);
        break;
      case MeshKind::Bevel: {
        dynamicProfiles_ = bevelProfiles(design_, design_.torque);
        slicedDynamic_ = buildSlicedDynamicWorkspace(bevelDriveSystem(design_, *bevel_), bevel_->mesh,
                                                     bevelSliceDesigns(dynamicProfiles_),
                                                     design_.torque * bevel_->torqueFactor, "bevel.slices");
        break;
      }
    }
  }
  const DriveTrain& drive = slicedDynamic_ ? slicedDynamic_->drive : *drive_;
  const DynamicMesh& mesh = slicedDynamic_ ? slicedDynamic_->mesh : *mesh_;
  // sweepDynamic's chunks on one thread (surveyChunks), a speed at a time so that a piece may end
  // anywhere.
  DynamicOptions options;
  options.spectra = false;
  std::vector<DynamicResult> results;
  results.reserve(rpms.size());
  for (std::size_t i = 0; i < rpms.size(); ++i) {
    const std::size_t index = offset + i;
    options.warm = index % static_cast<std::size_t>(kSurveyChunk) == 0 ? nullptr
                   : surveyWarm_.valid                                  ? &surveyWarm_
                                                                        : nullptr;
    const double rpm = kind_ == MeshKind::Bevel ? bevelSliceRpm(design_, *bevel_, rpms[i]) : rpms[i];
    DynamicResult r = solveDynamic(drive, mesh, rpm, options);
    r.rpm = rpms[i];
    surveyWarm_ = r.next;
    surveyNext_ = index + 1;
    results.push_back(std::move(r));
  }
  return results;
}

}  // namespace gearopt::explorer
