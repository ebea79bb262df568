// Straight bevel gears as equivalent spur slices (MODEL.md §9): Tredgold's back-cone
// approximation. The face, measured along the pitch cone from the heel (outer cone distance R_e)
// towards the apex, is cut into N slices of width b/N; the slice centred at cone distance R is the
// spur pair whose teeth are the back-cone development of the bevel teeth there: module
// m = m_e R/R_e, virtual teeth z_v = z/cos δ on each gear (pitch radius R tan δ), the bevel's
// tooth proportions scaled with the module. Pure geometry, no I/O.
#pragma once

#include <vector>

namespace gearopt {

struct GearSystem;

// One slice of an explicit split (the model's `slices:`), heel first: its module and its width
// along the pitch cone. Its cone distance follows from the module, R = R_e m/m_e.
struct BevelSliceSpec {
  double module = 0.0;     // m
  double faceWidth = 0.0;  // m
};

// A straight bevel pair as a catalogue states it (SI). Tooth proportions are in modules, as for
// the spur cutter, applied at every cone distance (a constant-proportion, "tapered-depth" tooth).
struct BevelPair {
  int pinionTeeth = 0;
  int gearTeeth = 0;
  double shaftAngle = 1.5707963267948966;  // Σ, rad (90°)
  double outerModule = 0.0;                // m_e at the heel, m
  double faceWidth = 0.0;                  // b along the pitch cone, m
  double pressureAngle = 0.0;              // rad
  int slices = 3;
  double addendum = 1.0;     // h_a / m
  double clearance = 0.25;   // c / m (dedendum = addendum + clearance)
  double pinionProfileShift = 0.0;  // x₁ (the gear gets −x₁, as the bevel standards' addendum modification)
  double edgeRadius = 0.4;   // ρ / m, the generating tool's tip round
  // The normal backlash at the outer cone (heel), m; each slice's circumferential backlash at its
  // virtual pitch circle is j_n,e/cos α · R/R_e (the gap is one angle of the whole tooth).
  double outerNormalBacklash = 0.0;
  // Given: the split slice by slice (`slices` is then their number); empty: N equal slices.
  std::vector<BevelSliceSpec> explicitSlices;
  bool active() const { return pinionTeeth > 0; }  // a GearSystem holds a bevel pair
};

// One equivalent spur slice, j = 0 at the heel.
struct TredgoldSlice {
  double coneDistance = 0.0;        // R of the slice's mid-plane, m
  double module = 0.0;              // m = m_e R/R_e, m
  double faceWidth = 0.0;           // b/N, m
  double pinionVirtualTeeth = 0.0;  // z₁/cos δ₁ (not an integer)
  double gearVirtualTeeth = 0.0;
  double pinionTipDiameter = 0.0;   // of the virtual spur gear: m (z_v + 2 (h_a + x)), m
  double gearTipDiameter = 0.0;
  double pinionRootDiameter = 0.0;  // m (z_v − 2 (h_a + c − x)), m
  double gearRootDiameter = 0.0;
  double backlash = 0.0;            // circumferential at the virtual pitch circle, m
};

struct BevelGeometry {
  double pinionPitchAngle = 0.0;    // δ₁, rad: tan δ₁ = sin Σ/(z₂/z₁ + cos Σ)
  double gearPitchAngle = 0.0;      // δ₂ = Σ − δ₁
  double outerConeDistance = 0.0;   // R_e = m_e z₁/(2 sin δ₁), m
  std::vector<TredgoldSlice> slices;
};

// Throws ModelError (field names as the model's `bevel.` keys) for a pair that cannot be built:
// fewer than 5 teeth, a shaft angle outside (0°, 180°), a face width not below the outer cone
// distance, no slices; for an explicit split, a slice outside the face (its module above the
// outer one, or the slices' widths reaching past the inner end of the face).
BevelGeometry tredgoldSlices(const BevelPair& pair);

// The equivalent spur pair of the back cone at a slice of module `module` (Tredgold's m at its mid
// cone distance), `width` wide, with `backlash` circumferential at its virtual pitch circle, and
// the virtual pinion torque T/cos δ₁ (models/bevel_mesh.hpp says how its teeth and module are
// chosen). Its `bevel` is inactive.
GearSystem bevelEquivalentSpur(const GearSystem& system, const BevelGeometry& geometry, double module, double width,
                               double backlash);

// The equivalent spur pair at the mean cone distance R_e − b/2 over the whole face width: what a
// bevel model's spur fields hold (src/io fills them with this), for the plausibility checks.
GearSystem bevelMeanSpur(const GearSystem& system, const BevelGeometry& geometry);

// The single-mesh paths (one spur MeshTables) refuse a bevel pair: it is solved on its slices
// (models/bevel_mesh.hpp). Throws ModelError at bevel.pinion_teeth when `pair` is active.
void requireNoBevel(const BevelPair& pair);

}  // namespace gearopt
