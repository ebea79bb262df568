// The slice core (models/slices.hpp): N spur slices sharing the gears' rotations. Limits (N
// identical slices are the one spur), conservation (the slices' loads balance the torque), a
// closed form for staggered slices, and the optimiser's path against the full solution.
#include "models/slices.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "tests/models/slice_cases.hpp"

namespace gearopt {
namespace {

constexpr double kPi = std::numbers::pi;

GearSystem unmodified(GearSystem s) {
  for (auto& m : s.modification) m.type = ModificationType::None;
  return s;
}

// Relative difference, 0 for two zeros.
double relative(double a, double b) {
  const double scale = std::max(std::abs(a), std::abs(b));
  return scale == 0.0 ? 0.0 : std::abs(a - b) / scale;
}

// The same modification on every slice.
std::vector<SliceDesign> everySlice(const Modification& mod, std::size_t n) {
  return std::vector<SliceDesign>(n, SliceDesign{&mod, {}});
}

// N identical slices of width b/N against the one spur of width b, for the model's relief and
// for the unmodified gears.
void expectIdenticalSlicesAreTheSpur(const GearSystem& system, int N) {
  SCOPED_TRACE(system.name + ", N = " + std::to_string(N));
  const MeshGeometry g = buildGeometry(system);
  const MeshTables spurTables = buildMeshTables(system, g);
  const Modification mod = resolveModification(system, spurTables, system.torque);
  const StaticResult spur = solveStatic(spurTables, mod, system.torque);

  SliceTableCache cache;
  std::vector<std::shared_ptr<const MeshTables>> slices;
  for (int j = 0; j < N; ++j) slices.push_back(cache.tables(sliceSystem(system, system.faceWidth / N)));
  EXPECT_EQ(cache.size(), 1u);  // identical slices are built once
  const SlicedMesh mesh = buildSlicedMesh(slices);
  const SlicedStaticResult r = solveSlicedStatic(mesh, everySlice(mod, slices.size()), system.torque);
  ASSERT_TRUE(r.converged);

  // N slices of b/N: every compliance N times the spur's, Weber's a − b ln W with
  // a_N = N a − N b ln N (MODEL.md §3), so each slice carries W/N at the spur's deflection. One
  // slice is the spur's own solve (bit for bit); more differ by the rounding of those
  // logarithms and of N-term sums, ~1e-15, amplified in the PTP (a difference of two STEs).
  const double tolerance = N == 1 ? 0.0 : 1e-12;
  const auto M = static_cast<std::size_t>(spur.positions);
  ASSERT_EQ(r.ste.size(), M);
  EXPECT_LE(relative(r.stePtp, spur.stePtp), tolerance);
  for (std::size_t k = 0; k < M; ++k) {
    EXPECT_LE(relative(r.ste[k], spur.ste[k]), tolerance) << "position " << k;
    EXPECT_LE(relative(r.meshStiffness[k], spur.meshStiffness[k]), tolerance) << "position " << k;
  }
  EXPECT_LE(relative(r.meanMeshStiffness, spur.meanMeshStiffness), tolerance);
  for (const SliceStaticResult& x : r.slices) {
    EXPECT_LE(relative(x.meanLoadShare, 1.0 / N), 1e-12);  // rounding of N equal shares
    for (std::size_t k = 0; k < M; ++k) EXPECT_LE(relative(x.ste[k], spur.ste[k]), tolerance);
    for (std::size_t i = 0; i < spur.pairLoad.size(); ++i) {
      // Loads and stresses near zero (a pair just touching) differ absolutely, by rounding of the
      // transmitted load.
      EXPECT_NEAR(x.pairLoad[i] * N, spur.pairLoad[i], tolerance * spur.transmittedLoad) << "cell " << i;
      EXPECT_NEAR(x.pinionStress[i], spur.pinionStress[i], tolerance * spur.maxFilletStress[0]) << "cell " << i;
      EXPECT_NEAR(x.gearStress[i], spur.gearStress[i], tolerance * spur.maxFilletStress[1]) << "cell " << i;
    }
    EXPECT_LE(relative(x.maxFilletStress[0], spur.maxFilletStress[0]), tolerance);
    EXPECT_LE(relative(x.maxFilletStress[1], spur.maxFilletStress[1]), tolerance);
  }
}

TEST(Slices, IdenticalSlicesAreTheSpur) {
  for (const char* file : {"TEST-1.IN", "TEST-3.IN"}) {
    const GearSystem s = testing::loadCase(file);
    for (const int N : {1, 2, 3, 7}) {
      expectIdenticalSlicesAreTheSpur(s, N);
      expectIdenticalSlicesAreTheSpur(unmodified(s), N);
    }
  }
}

using testing::tredgoldBevelSlices;

TEST(Slices, LoadsOfUnequalSlicesBalanceTheTorque) {
  SliceTableCache cache;
  std::vector<Modification> mods;
  const SlicedMesh mesh = tredgoldBevelSlices(cache, mods);
  EXPECT_EQ(cache.size(), 3u);
  std::vector<SliceDesign> designs;
  for (const Modification& m : mods) designs.push_back({&m, {}});
  const SlicedStaticResult r = solveSlicedStatic(mesh, designs, 317.0);
  ASSERT_TRUE(r.converged);
  for (int k = 0; k < r.positions; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    double share = 0.0;
    for (std::size_t j = 0; j < r.slices.size(); ++j) {
      share += r.slices[j].loadShare[ku];
      // One rotation for all: each slice's approach over its own base radius is the same angle.
      EXPECT_NEAR(r.slices[j].ste[ku] / r.slices[j].baseRadius, r.angularSte[ku], 1e-15 * r.angularSte[ku]);
    }
    // Σ_j Σ_p W λ R_b1,j = T1 holds by construction up to rounding.
    EXPECT_NEAR(share, 1.0, 1e-12) << "position " << k;
  }
  // The larger slices are stiffer and sit on a longer arm: they carry more of the torque.
  EXPECT_GT(r.slices[0].meanLoadShare, r.slices[1].meanLoadShare);
  EXPECT_GT(r.slices[1].meanLoadShare, r.slices[2].meanLoadShare);
  double sum = 0.0;
  for (const auto& x : r.slices) sum += x.meanMeshStiffness;
  EXPECT_NEAR(sum / r.meanMeshStiffness, 1.0, 1e-12);  // the slices' parts add up to the mesh's
  EXPECT_GE(r.faceLoadFactor, 1.0);
}

TEST(Slices, StaggeredSlicesSmoothTheMeshStiffness) {
  // K equal slices of the unmodified TEST-1 pair, staggered evenly over one base pitch (roll
  // offsets j 2π/(z1 K)): slice j at position k is slice 0 at position k + jM/K, so the total
  // stiffness repeats every M/K positions, and its fluctuation falls as K grows.
  GearSystem s = unmodified(testing::loadCase("TEST-1.IN"));
  s.meshPositions = 120;
  const Modification none;
  double previous = std::numeric_limits<double>::infinity();
  for (const int K : {1, 2, 4}) {
    SCOPED_TRACE("K = " + std::to_string(K));
    SliceTableCache cache;
    std::vector<std::shared_ptr<const MeshTables>> slices;
    for (int j = 0; j < K; ++j) {
      slices.push_back(cache.tables(sliceSystem(s, s.faceWidth / K), j * 2.0 * kPi / (s.pinion.teeth * K)));
    }
    const SlicedMesh mesh = buildSlicedMesh(slices);
    const SlicedStaticResult r = solveSlicedStatic(mesh, everySlice(none, slices.size()), s.torque);
    ASSERT_TRUE(r.converged);
    const int period = s.meshPositions / K;
    for (int k = 0; k + period < r.positions; ++k) {
      // The same pairs at shifted roll angles: equal up to the rounding of the positions' rolls
      // and of the sums' order.
      EXPECT_NEAR(r.meshStiffness[static_cast<std::size_t>(k + period)], r.meshStiffness[static_cast<std::size_t>(k)],
                  1e-9 * r.meanMeshStiffness)
          << "position " << k;
    }
    const auto [lo, hi] = std::minmax_element(r.meshStiffness.begin(), r.meshStiffness.end());
    const double fluctuation = (*hi - *lo) / r.meanMeshStiffness;
    EXPECT_LT(fluctuation, previous);
    previous = fluctuation;
  }
}

TEST(Slices, UniformLeadSeparationShiftsTheApproach) {
  // Without contact extension every pair acts on the line of action (λ = 1): a separation L
  // added to every pair of every slice moves the rotation by L/R_b1 and changes no load.
  GearSystem s = testing::loadCase("TEST-1.IN");
  s.contactExtension = false;
  SliceTableCache cache;
  std::vector<std::shared_ptr<const MeshTables>> slices;
  for (int j = 0; j < 3; ++j) slices.push_back(cache.tables(sliceSystem(s, s.faceWidth / 3)));
  const SlicedMesh mesh = buildSlicedMesh(slices);
  const Modification mod = resolveModification(s, *slices[0], s.torque);
  std::vector<SliceDesign> plain = everySlice(mod, 3), shifted = plain;
  const double L = 2e-6;
  for (SliceDesign& d : shifted) d.lead = {0.75 * L, 0.25 * L};
  const SlicedStaticResult a = solveSlicedStatic(mesh, plain, s.torque);
  const SlicedStaticResult b = solveSlicedStatic(mesh, shifted, s.torque);
  for (int k = 0; k < a.positions; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    // λ = 1 to rounding; the approach ~2e-5 m, so 1e-15 m is a few ulps.
    EXPECT_NEAR(b.ste[ku] - a.ste[ku], L, 1e-15) << "position " << k;
  }
  EXPECT_NEAR(b.stePtp, a.stePtp, 1e-15);
  for (std::size_t i = 0; i < a.slices[0].pairLoad.size(); ++i) {
    EXPECT_NEAR(b.slices[1].pairLoad[i], a.slices[1].pairLoad[i], 1e-9 * a.referenceLoad);
  }
}

TEST(Slices, OptimiserPathEqualsTheFullSolution) {
  SliceTableCache cache;
  std::vector<Modification> mods;
  const SlicedMesh bevel = tredgoldBevelSlices(cache, mods);
  std::vector<SliceDesign> designs;
  for (const Modification& m : mods) designs.push_back({&m, {}});
  // A lead separation on one slice too (a crowned or misaligned face).
  designs[2].lead = {3e-6, 1e-6};
  StaticScratch scratch;
  bool converged = false;
  const double ptp = slicedTransmissionErrorPtp(bevel, designs, 317.0, scratch, &converged);
  EXPECT_TRUE(converged);
  EXPECT_EQ(ptp, solveSlicedStatic(bevel, designs, 317.0).stePtp);  // the same solve
  // Reusing the scratch for another design does not change a value.
  designs[2].lead = {};
  const double other = slicedTransmissionErrorPtp(bevel, designs, 317.0, scratch);
  designs[2].lead = {3e-6, 1e-6};
  EXPECT_EQ(slicedTransmissionErrorPtp(bevel, designs, 317.0, scratch), ptp);
  EXPECT_NE(other, ptp);
}

}  // namespace
}  // namespace gearopt
