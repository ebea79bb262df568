// The relief explorer's evaluator (docs/explore.md): one model, its tooth geometry and mesh
// tables built once, and a design on top of it — each gear's modification and the torque — that
// the page's sliders change and the evaluations read. It is the code the browser runs, compiled to
// WebAssembly with the same models/ sources (src/explorer/wasm/bindings.cpp exposes it to
// JavaScript), and natively the same (tests, benchmarks), so both compute the same numbers.
//
// Only models/ and the yaml-free parts of src/io and src/report are used here: the model comes in
// as a model document (src/io/model_document.hpp), the values of the sliders in the model's units
// through the one schema and unit table the model readers use.
//
// Slices (docs/explore.md, "Bevel and helical models"): a spur pair is one mesh. A model whose
// face is not plain spur (a helix, lead modifications, misalignment, a topography) is solved as
// the thin slices of models/helical_static.hpp, a bevel model as its Tredgold slices
// (models/bevel_mesh.hpp); the slices' tables are built once, and each evaluation resolves the
// design's profile modification on them and solves the sliced static problem, exactly as those
// models' own solutions do (tests/src/explorer_slices_test.cpp). The lead of the design
// (crowning, end relief, helix slope, misalignment) is set key by key (setFaceKey).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "models/bevel_mesh.hpp"
#include "models/dynamic_analysis.hpp"
#include "models/gear_system.hpp"
#include "models/helical_dynamics.hpp"
#include "models/helical_static.hpp"
#include "models/sliced_dynamics.hpp"
#include "models/static_analysis.hpp"

namespace gearopt::explorer {

// The modification of one gear as the model's keys give it, values in the model's units:
// `type` none, linear, parabolic1 or parabolic2; `startKey` one of start_roll_deg, start_diameter,
// start_percent, start_length with its value; `amount` the relief at the tip. Checked against the
// schema (the ranges and messages of the model readers) and converted to SI with the same factor;
// throws InputError naming the key, "modification.pinion.amount = -1: out of range (expected …)".
// `rootAmount` > 0 adds root relief of the same shape (the model's root_start_roll_deg, deg, and
// root_amount, the model's deviation unit: from that roll angle down to the root form point, where
// it reaches the amount), resolved as the model's own (resolveModification); 0 = none.
ModificationSpec reliefSpec(UnitSystem units, int gear, const std::string& type, const std::string& startKey,
                            double startValue, double amount, double rootStart = 0.0, double rootAmount = 0.0);

// The same modification as the lines of a YAML model: the gear's block under `modification:`
// ("  pinion:\n    type: linear\n    start_roll_deg: 24.5  # deg\n    amount: 0.001  # in\n"),
// numbers in their shortest exact form (io::formatReal), so that a model holding it reads back
// to the same SI values bit for bit; with root relief its root_start_roll_deg and root_amount lines.
// Checked as reliefSpec.
std::string reliefYaml(UnitSystem units, int gear, const std::string& type, const std::string& startKey,
                       double startValue, double amount, double rootStart = 0.0, double rootAmount = 0.0);

// The lead keys of a face the explorer sets (the model's keys: lead_modification.GEAR.crowning,
// .end_relief_i.amount, .end_relief_i.length, .end_relief_ii.amount, .end_relief_ii.length,
// .helix_slope, mesh.misalignment), `value` in the model's units, checked against the schema and
// converted as the model readers do; into `face`. Throws InputError naming the key.
void setFaceKey(FaceSpec& face, UnitSystem units, const std::string& key, double value);

// A ModelError's text in the model's units, with its first remedy: what the page shows when a
// design cannot be evaluated (a relief starting off the flank, an implausible torque).
std::string modelErrorText(const ModelError& error, UnitSystem units);

// What the session solves: one spur mesh, a face of thin slices, a bevel pair's Tredgold slices.
enum class MeshKind { Spur, Face, Bevel };

class Session {
 public:
  // Builds the geometry and the mesh tables, or the slices' (ModelError as the static solution
  // would raise).
  explicit Session(GearSystem model);

  MeshKind kind() const { return kind_; }
  const GearSystem& model() const { return model_; }
  // The model with the current modifications, lead and torque.
  const GearSystem& design() const { return design_; }
  // The spur mesh's tables (kind Spur only; std::logic_error otherwise).
  const MeshTables& tables() const;
  // The geometry the relief sliders refer to: the spur mesh's, the face's transverse section
  // (every slice's), the bevel's heel slice.
  const MeshGeometry& referenceGeometry() const;
  // Kind Face: the slices; kind Bevel: the Tredgold slices.
  const HelicalFace& face() const;
  const BevelMesh& bevel() const;

  // Sets gear `gear`'s modification (0 pinion, 1 gear); resolving it against the flank happens
  // at the next evaluation, which throws ModelError if it cannot.
  void setModification(int gear, const ModificationSpec& spec);
  // Both gears back to the model's modifications (and the face to the model's lead).
  void resetModification();
  // Kind Face: the face's lead modifications and misalignment (the design's face block).
  void setFace(const FaceSpec& face);
  // N·m on the pinion, > 0; a load that bends a tooth past a tenth of the module is refused
  // (ModelError on operating.torque, as for the model's own torque).
  void setTorque(double torque);
  double torque() const { return design_.torque; }

  // The current design at the current torque: the full static solution (STE, load sharing, fillet
  // stress) and its resolved modification. Cached until the design changes.
  const StaticResult& evaluateStatic();
  const Modification& modification();
  // The unmodified gears at the current torque.
  const StaticResult& unmodifiedStatic();

  // Kind Face: the static solution of the current design (profile and lead) at the current
  // torque, as solveHelicalStatic; and of the gears without profile or lead modification at the
  // design's misalignment.
  const HelicalStaticResult& evaluateFace();
  const HelicalStaticResult& unmodifiedFace();
  // Kind Bevel: the static solution of the current design at the current torque, as
  // solveBevelStatic with each slice's modification resolved on its own tables; and unmodified.
  const BevelStaticResult& evaluateBevel();
  const BevelStaticResult& unmodifiedBevel();

  // The PTP STE of the current design at each torque (N·m), m: the Harris map (for slices, the
  // linear STE at the reference radius, as their static solutions give it).
  std::vector<double> harris(const std::vector<double>& torques);

  // The steady state of the current design at each speed (rpm of the pinion, ascending), solved
  // as sweepDynamic does on one thread: chunks of kSurveyChunk speeds, the first of each from the
  // static state, the others from their predecessor's orbit; no spectra. `offset` is the index of
  // rpms[0] in the whole survey: a survey asked piece by piece (offset 0, then the next offsets,
  // any piece sizes, a speed at a time) gives what the whole list gives at once, the first speed
  // of a piece that is not a chunk's first starting from the previous piece's last orbit (kept
  // here; a piece that does not continue the last one is refused with std::invalid_argument).
  // Spur: the one mesh (buildDynamicMesh). Face: its thin slices side by side on the transverse
  // section's drive (buildHelicalDynamicWorkspace), the design's profile and lead. Bevel: its
  // Tredgold slices on the virtual drive (bevelDriveSystem, buildSlicedDynamicWorkspace at the
  // virtual torque T/cos δ₁), each speed mapped to the virtual pinions' (bevelSliceRpm) and
  // reported as the bevel pinion's (DynamicResult::rpm is the asked speed).
  std::vector<DynamicResult> survey(const std::vector<double>& rpms, std::size_t offset = 0);

 private:
  void designChanged();
  // The design's profile modification on the face's slices / on each bevel slice, at `torque`.
  Modification faceProfile(const GearSystem& design, double torque) const;
  std::vector<Modification> bevelProfiles(const GearSystem& design, double torque) const;
  MeshKind kind_ = MeshKind::Spur;
  GearSystem model_;
  GearSystem design_;
  std::optional<MeshGeometry> geometry_;
  std::optional<MeshTables> tables_;
  std::optional<HelicalFace> face_;
  std::optional<BevelMesh> bevel_;
  std::optional<Modification> modification_;
  std::optional<StaticResult> static_;
  std::optional<StaticResult> unmodified_;
  // A sliced solution kept between evaluations: invalidated, not freed, so that the next solve
  // (the reusing solveHelicalStatic / solveBevelStatic, bit for bit the allocating ones) fills the
  // same storage.
  template <typename Result>
  struct Reused {
    Result value;
    bool valid = false;
    void reset() { valid = false; }
  };
  Reused<HelicalStaticResult> faceStatic_;
  Reused<HelicalStaticResult> faceUnmodified_;
  Reused<BevelStaticResult> bevelStatic_;
  Reused<BevelStaticResult> bevelUnmodified_;
  FaceScratch faceScratch_;
  // The dynamic model of the current design (built at the first survey after a change) and where
  // the last survey piece ended.
  std::optional<DynamicMesh> mesh_;
  std::optional<DriveTrain> drive_;
  std::optional<SlicedDynamicWorkspace> slicedDynamic_;
  std::vector<Modification> dynamicProfiles_;  // a bevel's slice profiles the workspace was built with
  std::size_t surveyNext_ = 0;                 // the index the next piece continues at
  WarmStart surveyWarm_;                       // the last speed's orbit
  StaticScratch scratch_;
};

}  // namespace gearopt::explorer
