// What a model says about the face width (MODEL.md §9): the helix, the lead modifications of each
// gear, the mesh misalignment and a measured flank topography. Plain data in SI, filled by src/io
// and read by models/helical.hpp and models/lead_modification.hpp. ISO 21771 notation throughout.
//
// The face coordinate y runs along the gear axes from end I (y = −b/2, ISO 21771's reference face
// I) to end II (y = +b/2); both gears share it. Every deviation is measured along the line of
// action (normal to the transverse involute), positive = material removed, as a profile
// modification is (models/modification.hpp).
#pragma once

#include <array>
#include <vector>

namespace gearopt {

// The hand of the pinion's helix; the gear of an external pair has the other hand. It decides
// the sense of the stagger: with a right-hand pinion the contact at face position y lies
// y·tan β_b further along the line of action than at the face centre, with a left-hand one
// y·tan β_b less (docs/helical.md).
enum class HelixHand { Right, Left };

struct HelixSpec {
  double angle = 0.0;  // β at the reference circle, rad; 0 = spur
  HelixHand hand = HelixHand::Right;
};

// End relief at one end of the face (ISO 21771: C_I, L_I at end I; C_II, L_II at end II): the
// deviation grows from 0 at `length` inside the end to `amount` at the end, linearly or as a
// parabola tangent to the unmodified lead at its start.
enum class EndReliefShape { Linear, Parabolic };

struct EndRelief {
  double amount = 0.0;  // m at the face end
  double length = 0.0;  // m, measured from the face end
  EndReliefShape shape = EndReliefShape::Linear;
  bool active() const { return amount > 0.0 && length > 0.0; }
};

// One gear's lead (helix) modification and its helix slope deviation, superposed:
//   C_β (y / (b/2))²                          crowning, zero at the face centre
// + end relief at end I and end II
// + f_Hβ · y / b                              helix slope deviation, zero at the face centre
// (ISO 1328-1's f_Hβ as a linear tilt of the lead; positive removes material towards end II).
struct LeadModificationSpec {
  double crowning = 0.0;  // C_β, m at either face end
  EndRelief endI;
  EndRelief endII;
  double helixSlope = 0.0;  // f_Hβ, m across the face width (signed)
  bool empty() const { return crowning == 0.0 && !endI.active() && !endII.active() && helixSlope == 0.0; }
};

// A measured flank topography (a `digitised` topography): deviations on a grid of the gear's own
// roll angles × face positions, interpolated linearly in both (linear extrapolation in roll angle
// as for a digitised profile, the end rows held beyond the outermost face positions). It is the
// whole measured deviation of the flank and so replaces that gear's profile and lead
// modifications.
struct Topography {
  std::vector<double> rollAngle;     // rad, strictly increasing, size R
  std::vector<double> facePosition;  // m on the face coordinate y, strictly increasing, size F
  std::vector<double> deviation;     // m, row-major [f * R + r], already multiplied by the scale
  bool empty() const { return facePosition.empty(); }
};

struct FaceSpec {
  HelixSpec helix;
  std::array<LeadModificationSpec, 2> lead{};  // [0] pinion, [1] gear
  // f_ma, the mesh misalignment in the plane of action (ISO 6336-1): the separation of the
  // unloaded flanks grows linearly across the face by f_ma, zero at the centre, +f_ma/2 at end
  // II (so the load gathers at end I for f_ma > 0).
  double misalignment = 0.0;
  std::array<Topography, 2> topography{};  // [0] pinion, [1] gear; empty = none
  // mesh.slices: the number of thin slices the face is solved as; 0 = the default
  // (models/helical_static.hpp kDefaultFaceSlices). Not part of what the face is (spur()).
  int slices = 0;
  // Is anything here not a plain spur face?
  bool spur() const {
    return helix.angle == 0.0 && lead[0].empty() && lead[1].empty() && misalignment == 0.0 && topography[0].empty() &&
           topography[1].empty();
  }
};

}  // namespace gearopt
