// Tooth compliance along the real tooth shape (Cornell 1981; MODEL.md §3): a variable-section
// cantilever (bending, shear, axial) on the hob-generated outline, the fillet/foundation term,
// and Weber's local contact term.
#pragma once

#include "models/geometry.hpp"

namespace gearopt {

// A load on one tooth: the contact point in the tooth frame (y along the centreline, x the
// distance from the centreline to the point, positive toward the loaded flank) and the load
// angle β between the load line and the normal to the centreline (positive when the load has a
// component toward the root, as on an involute above the base circle).
struct ToothLoad {
  double y;
  double x;
  double beta;
};

// Structural compliance of one tooth along its load line (m/N): bending + shear + axial +
// foundation, for the effective modulus chosen for the pair.
struct ToothCompliance {
  double bending = 0.0;
  double shear = 0.0;
  double axial = 0.0;
  double foundation = 0.0;
  double total() const { return bending + shear + axial + foundation; }
};

ToothCompliance toothCompliance(const ToothGeometry& tooth, const ToothLoad& load, double faceWidth,
                                double effectiveModulus);

// Weber's local contact compliance of one tooth is a − b·ln W (MODEL.md §3). Returns {a, b} for
// a tooth whose load point lies `depth` from its centreline along the load line, in contact with
// relative radius of curvature `relativeRadius` (1/R = 1/ρ1 + 1/ρ2) against a mate with
// combined modulus `combinedModulus` (E* of Hertz).
struct WeberTerm {
  double a = 0.0;
  double b = 0.0;
  double at(double load) const;
};
struct WeberTermPair {
  WeberTerm pinion;
  WeberTerm gear;
};
WeberTerm weberTerm(double youngsModulus, double poisson, double depth, double relativeRadius,
                    double faceWidth, double combinedModulus);

// The effective modulus of a tooth under the model's elasticity choice: E (plane stress) or
// E/(1 − ν²) (plane strain).
double effectiveModulus(const GearSystem& system, double youngsModulus, double poisson);

// A point on the tooth at polar radius r and polar angle ψ from the centreline, loaded along a
// line with unit direction (dx, dy) in the tooth frame, as a ToothLoad.
ToothLoad toothLoadAt(double r, double psi, double dirX, double dirY);

}  // namespace gearopt
