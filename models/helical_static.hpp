// The static load distribution over the face of a helical pair, or of a spur pair with lead
// modifications, misalignment or a measured topography (MODEL.md §9): the face as N thin
// transverse slices on the slice core (models/slices.hpp).
//
// Slice j of N is the transverse section (models/helical.hpp transverseSection) of width b/N at
// face position y_j, its tooth compliance taken from the normal section (normalSectionCompliance
// below). Its mesh positions are staggered by its roll offset y_j tan β_b / r_b1 (the
// sign by the hand), the lead modifications and misalignment at y_j are its constant lead
// separation, and its profile modification is the model's (the topographic modification is
// profile × lead, superposed) or, for a gear with a measured topography, the grid's row at y_j.
// The slices couple only through the shared rotation (docs/modelling-choices.md, "Slices of the
// face": the uncoupled thin-slice model and what it does to stiffness and load distribution).
//
// Cost: the tables are built once per face (one per distinct roll offset, SliceTableCache); an
// evaluation is the slice core's solve, about N spur evaluations.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "models/helical.hpp"
#include "models/slices.hpp"

namespace gearopt {

// The number of slices when the model does not say (mesh.slices): for HELICAL-1, aligned and
// misaligned, the PTP STE at 48 slices is within 1.5 % of 192 slices' and K_Hβ within 0.01 %
// (docs/helical.md, "Convergence in N"; test HelicalStatic.ConvergesInTheNumberOfSlices).
constexpr int kDefaultFaceSlices = 48;

// The model's number of slices: mesh.slices, or kDefaultFaceSlices.
int faceSliceCount(const GearSystem& system);

// --- The slices' tooth compliance from the normal section (docs/modelling-choices.md) ------------
// A helical tooth bends in its normal section. Slice j's tooth compliance is the virtual spur
// tooth's (normalSection, of the slice's width b_j) at the same height over the reference circle,
// mapped to the transverse line of action: a slice of width b_j holds b_j / cos β_b of contact
// line, whose stiffness normal to the flank is k_n' b_j / cos β_b (k_n' the virtual pair's per
// unit length); a transverse load W_t is W_t / cos β_b normal to the flank, and a transverse
// approach δ_t is δ_t cos β_b normal to it, so the slice's stiffness along the transverse line of
// action is k_n' b_j cos β_b: per tooth, the virtual tooth's compliance of width b_j (structural
// and Weber's a, b, all linear in 1/b_j at the same line load) over cos β_b. For β = 0 the normal
// section is the transverse one and nothing is changed.
// The samples over the virtual flank (FlankCompliance: the virtual gear's reference and base radii,
// roll increasing, structural compliance and Weber's a, b), already over cos β_b (m/N).
struct NormalSectionTooth : FlankCompliance {
  // A contact at this tooth's tip corner (contact extension: the corner against the mate's flank
  // off the line of action) is loaded off its own flank normal; it keeps the transverse table's
  // value scaled by the normal section's over the transverse section's at the tip, each of
  // structural, Weber's a and b.
  double tipStructural = 1.0, tipWeberA = 1.0, tipWeberB = 1.0;
};
struct NormalSectionCompliance {
  bool active = false;  // false for β = 0: the transverse tables are kept as built
  double baseHelixAngle = 0.0;
  NormalSectionTooth tooth[2];  // pinion, gear
  // The two flanks' samples as every mapped slice table holds them (MeshTables::flankCompliance).
  std::shared_ptr<const std::array<FlankCompliance, 2>> flanks;
};

// Samples the virtual spur pair of `system` (normalSection, `helix` its helical geometry) at the
// slices' width `width` once per face: every contact on the line of action of both flanks,
// kNormalSectionPositions per base pitch (and the transverse section's, for the tip ratios).
constexpr int kNormalSectionPositions = 256;
NormalSectionCompliance normalSectionCompliance(const GearSystem& system, const HelicalGeometry& helix, double width);

// Replaces every pair's tooth compliance in `tables` (a slice of the face: faceSliceSystem) by the
// normal section's at the same height on each flank (linear between the samples, the end sample
// beyond them); an extension contact's by its own value times the normal over the transverse
// section's (at its height on its own flank, at the tip on its corner); sets the tables'
// flankCompliance (so their tooth deflections, toothDeflectionAtRoll and what uses it, are the
// normal section's too); repacks the tables.
void applyNormalSectionCompliance(const NormalSectionCompliance& n, MeshTables& tables);

// What does not change between evaluations: the slices' layout and tables.
struct HelicalFace {
  HelicalGeometry helix;
  MeshGeometry transverse;       // of the transverse section (the slices' geometry, full width)
  std::vector<FaceSlice> layout;  // from end I to end II
  std::vector<double> rollOffset;  // each slice's, rad of pinion roll (stagger / r_b1), unreduced
  SlicedMesh mesh;
  // The pinion roll of each mesh position at the face centre (zero stagger), rad.
  std::vector<double> rollAngle;
  // The transverse section of width b/N that every slice's tables were built from.
  GearSystem sliceModel;
};

// Lays out `system`'s face as `slices` slices (≥ 1) and builds their tables. Throws ModelError for
// impossible helical geometry (buildHelicalGeometry) and std::invalid_argument for slices < 1.
HelicalFace buildHelicalFace(const GearSystem& system, int slices);

// What changes between evaluations, per slice: its profile modification and its lead separation.
// `designs` point into `profiles` (one shared profile, or one per slice when a gear has a measured
// topography); copying re-points them.
struct HelicalFaceDesign {
  std::vector<Modification> profiles;
  std::vector<SliceDesign> designs;
  HelicalFaceDesign() = default;
  HelicalFaceDesign(const HelicalFaceDesign& other);
  HelicalFaceDesign& operator=(const HelicalFaceDesign& other);
  HelicalFaceDesign(HelicalFaceDesign&&) noexcept = default;
  HelicalFaceDesign& operator=(HelicalFaceDesign&&) noexcept = default;
};

// The designs of `system` on `face`: `profile` (the model's profile modification, resolved on a
// slice's tables: resolveModelProfile) on every slice, each gear's measured topography as that
// slice's row of its grid instead, and each slice's lead separation from the model's lead
// modifications and misalignment at its centre.
HelicalFaceDesign helicalFaceDesign(const GearSystem& system, const HelicalFace& face, const Modification& profile);

// The model's profile modification (face.sliceModel keeps its specs) resolved for the face: on a
// slice's tables at the slice's share of the torque, T/N (a conventional relief then takes the
// deflection of the whole face under T).
Modification resolveModelProfile(const HelicalFace& face, double torque);

struct HelicalStaticResult {
  SlicedStaticResult sliced;   // STE, mesh stiffness, per slice: line load over the positions
  std::vector<double> facePosition;  // y_j of each slice, m
  std::vector<double> rollAngle;     // pinion roll of each position at the face centre, rad
  // The line load of each slice averaged over the mesh cycle, N/m: the load distribution over the
  // face ISO 6336-1's K_Hβ describes (its c_γ is the cycle's mean stiffness).
  std::vector<double> cycleLineLoad;
  double meanLineLoad = 0.0;      // over the face and the cycle, N/m
  // K_Hβ = max over the face of the cycle's line load / meanLineLoad, the line load linear between
  // the slice centres and extrapolated linearly to the face ends; and the face position of that
  // maximum (a slice centre or ±b/2).
  double faceLoadFactor = 0.0;
  double faceLoadFactorPosition = 0.0;  // m
  // The largest line load over slices and positions (the contour's peak), N/m, and where.
  double peakLineLoad = 0.0;
  double peakLineLoadPosition = 0.0;  // y, m
  double peakLineLoadRoll = 0.0;      // pinion roll at the face centre, rad
  // K_Hβ per position: max_j w_jk / mean_j w_jk, its worst over the cycle.
  double instantaneousLoadFactor = 0.0;
};


// K_Hβ of the cycle-mean line loads `cycleLineLoad` (one per slice, N/m): the largest over the
// face / the width-weighted mean, the distribution linear between the slice centres and
// extrapolated linearly to the face ends; and where it is.
struct FaceLoadFactor {
  double factor = 0.0;
  double position = 0.0;  // m on the face coordinate y
};
FaceLoadFactor faceLoadFactor(const HelicalFace& face, const double* cycleLineLoad);

// The optimiser's K_Hβ: the static solve at the sampled positions only (no refinement of the STE
// extremes), no allocation when `scratch` is reused; equal to solveHelicalStatic's.
struct FaceScratch {
  StaticScratch solve;
  std::vector<double> lineLoad;
};
FaceLoadFactor helicalFaceLoadFactor(const HelicalFace& face, const HelicalFaceDesign& design, double torque,
                                     FaceScratch& scratch, bool* converged = nullptr);

// The static solution at pinion torque `torque` (N·m).
HelicalStaticResult solveHelicalStatic(const HelicalFace& face, const HelicalFaceDesign& design, double torque);

// The same into `result` on `scratch`, both reused between calls (an interactive redraw): no
// allocation once they have held a solution of this face, and bit for bit the call above's
// result whatever `result` held before.
void solveHelicalStatic(const HelicalFace& face, const HelicalFaceDesign& design, double torque, FaceScratch& scratch,
                        HelicalStaticResult& result);

// The optimiser's call: the PTP STE at the transverse pinion base radius, m, no allocation when
// `scratch` is reused.
double helicalTransmissionErrorPtp(const HelicalFace& face, const HelicalFaceDesign& design, double torque,
                                   StaticScratch& scratch, bool* converged = nullptr);

}  // namespace gearopt
