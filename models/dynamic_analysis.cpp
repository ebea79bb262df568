#include "models/dynamic_analysis.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace gearopt {

std::vector<double> naturalFrequencies(const GearSystem& sys, const MeshGeometry& g, double meanMeshStiffness) {
  // Coordinates (θ_M, θ_1, θ_2, θ_L), θ_2 positive in the gear's driven sense so that the mesh
  // deflection is R_b1 θ_1 − R_b2 θ_2.
  const double rb1 = g.pinion.baseRadius, rb2 = g.gear.baseRadius;
  const double k1 = sys.inputShaftStiffness, k2 = sys.outputShaftStiffness, km = meanMeshStiffness;
  Eigen::Matrix4d K = Eigen::Matrix4d::Zero();
  K(0, 0) = k1;
  K(0, 1) = K(1, 0) = -k1;
  K(1, 1) = k1 + km * rb1 * rb1;
  K(1, 2) = K(2, 1) = -km * rb1 * rb2;
  K(2, 2) = km * rb2 * rb2 + k2;
  K(2, 3) = K(3, 2) = -k2;
  K(3, 3) = k2;
  const Eigen::Vector4d J(sys.motorInertia, sys.pinion.inertia, sys.gear.inertia, sys.loadInertia);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix4d> solver(K, J.asDiagonal().toDenseMatrix());
  std::vector<double> hz;
  const double largest = solver.eigenvalues().maxCoeff();
  for (int i = 0; i < 4; ++i) {
    const double w2 = solver.eigenvalues()(i);
    if (w2 > 1e-9 * largest) hz.push_back(std::sqrt(w2) / (2.0 * std::numbers::pi));
  }
  std::sort(hz.begin(), hz.end());
  return hz;
}

}  // namespace gearopt
