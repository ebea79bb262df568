// The static load-sharing core (models/load_sharing.hpp) against a plain solve of the same
// equations, and the properties the optimiser relies on: a value depends on the design alone
// (not on what the scratch solved before), and a batch gives each design's single value.
#include "models/static_analysis.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "tests/models/cases.hpp"

namespace gearopt {
namespace {

// MODEL.md §4 solved plainly at every sampled position: every pair that can touch, the
// thresholds walked in order for the piecewise-linear Δ, Newton on the Weber term from equal
// loads until a step moves no load by more than 1e-13 of W (far past the 1e-15 relative bound on
// Δ the fast solve stops at).
std::vector<double> plainApproach(const MeshTables& t, const Modification& mod, double torque) {
  const double W = torque / t.geometry.pinion.baseRadius;
  const double floor = t.contactFloorFraction * W;
  std::vector<double> approach;
  for (int k = 0; k < t.positions; ++k) {
    std::vector<double> e, lambda, q0, a, b;
    for (int p = 0; p < t.pairs; ++p) {
      const std::size_t i = t.at(p, k);
      if (t.zone[i] == PairZone::Unavailable) continue;
      e.push_back(t.gap[i] + flankDeviation(mod, 0, t.pinionRoll[i]) + flankDeviation(mod, 1, t.gearRoll[i]));
      lambda.push_back(t.lambda[i]);
      q0.push_back(t.pinionCompliance[i] + t.gearCompliance[i]);
      a.push_back(t.weber[i].pinion.a + t.weber[i].gear.a);
      b.push_back(t.weber[i].pinion.b + t.weber[i].gear.b);
    }
    const std::size_t n = e.size();
    std::vector<double> w(n, W / static_cast<double>(n)), c(n), ee(n);
    double delta = 0.0;
    for (int iteration = 0; iteration < 200; ++iteration) {
      for (std::size_t j = 0; j < n; ++j) {
        const bool floored = w[j] <= floor;
        const double q = q0[j] + a[j] - b[j] * std::log(floored ? floor : w[j]);
        c[j] = floored ? q : q - b[j];
        ee[j] = floored ? e[j] : e[j] + b[j] * w[j];
      }
      std::vector<std::size_t> order(n);
      for (std::size_t j = 0; j < n; ++j) order[j] = j;
      std::sort(order.begin(), order.end(),
                [&](std::size_t x, std::size_t y) { return ee[x] / lambda[x] < ee[y] / lambda[y]; });
      double sumK = 0.0, sumKE = 0.0;
      for (std::size_t m = 0; m < n; ++m) {
        const std::size_t j = order[m];
        sumK += lambda[j] * lambda[j] / c[j];
        sumKE += lambda[j] * ee[j] / c[j];
        delta = (W + sumKE) / sumK;
        if (m + 1 == n || delta <= ee[order[m + 1]] / lambda[order[m + 1]]) break;
      }
      double step = 0.0;
      for (std::size_t j = 0; j < n; ++j) {
        const double load = std::max(0.0, (lambda[j] * delta - ee[j]) / c[j]);
        step = std::max(step, std::abs(load - w[j]));
        w[j] = load;
      }
      if (step <= 1e-13 * W) break;
    }
    approach.push_back(delta);
  }
  return approach;
}

// A spread of reliefs over the active profile, shapes and slopes, at torques from 20 % to 150 %.
std::vector<Modification> designs(const MeshGeometry& g, int count) {
  std::vector<Modification> out;
  const ToothGeometry& p = g.pinion;
  const ToothGeometry& q = g.gear;
  for (int d = 0; d < count; ++d) {
    const double u = (d + 0.5) / count, v = std::fmod(0.618034 * d, 1.0);
    Modification m;
    m.gear[0] = TipRelief{p.sapRoll + (p.tipRoll - p.sapRoll) * (0.3 + 0.69 * u), p.tipRoll, 4e-5 * v,
                          static_cast<ReliefShape>(d % 3)};
    m.gear[1] = TipRelief{q.sapRoll + (q.tipRoll - q.sapRoll) * (0.3 + 0.69 * v), q.tipRoll, 4e-5 * u,
                          static_cast<ReliefShape>((d / 3) % 3)};
    if (d % 5 == 0) m.slope[0] = ProfileSlope{p.sapRoll, p.tipRoll, 4e-6 * (v - 0.5)};
    out.push_back(m);
  }
  return out;
}

TEST(LoadSharing, FastSolveEqualsThePlainSolve) {
  for (const char* file : {"TEST-1.IN", "TEST-2.IN", "TEST-3.IN"}) {
    for (const bool extension : {true, false}) {
      GearSystem s = testing::loadCase(file);
      s.contactExtension = extension;
      const MeshGeometry g = buildGeometry(s);
      const MeshTables t = buildMeshTables(s, g);
      int d = 0;
      for (const Modification& mod : designs(g, 24)) {
        const double torque = s.torque * (0.2 + 1.3 * ((d++ * 7) % 24) / 23.0);
        SCOPED_TRACE(std::string(file) + (extension ? "" : ", no extension") + ", design " + std::to_string(d));
        const StaticResult r = solveStatic(t, mod, torque);
        ASSERT_TRUE(r.converged);
        const std::vector<double> plain = plainApproach(t, mod, torque);
        for (std::size_t k = 0; k < plain.size(); ++k) {
          // Both solve the same equations to below 1e-15 of Δ; what is left is rounding.
          EXPECT_NEAR(r.ste[k], plain[k], 1e-13 * plain[k]) << "position " << k;
        }
      }
    }
  }
}

TEST(LoadSharing, AValueDependsOnTheDesignAlone) {
  // The optimiser's call reuses one scratch for every design; a batch gives each design the
  // value its own call gives; neither depends on the order or on what was solved before.
  const GearSystem s = testing::loadCase("TEST-1.IN");
  const MeshGeometry g = buildGeometry(s);
  const MeshTables t = buildMeshTables(s, g);
  const std::vector<Modification> mods = designs(g, 16);
  std::vector<double> single;
  for (const Modification& m : mods) {
    StaticScratch fresh;
    single.push_back(staticTransmissionErrorPtp(t, m, s.torque, fresh));
  }
  StaticScratch reused;
  for (std::size_t i = mods.size(); i-- > 0;) {
    EXPECT_EQ(staticTransmissionErrorPtp(t, mods[i], s.torque, reused), single[i]) << "design " << i;
  }
  std::vector<double> batch(mods.size());
  bool flags[16];
  staticTransmissionErrorPtpBatch(t, mods.data(), mods.size(), s.torque, reused, batch.data(), flags);
  for (std::size_t i = 0; i < mods.size(); ++i) {
    EXPECT_EQ(batch[i], single[i]) << "design " << i;
    EXPECT_TRUE(flags[i]);
    EXPECT_EQ(batch[i], solveStatic(t, mods[i], s.torque).stePtp) << "design " << i;  // the same solve
  }
}

}  // namespace
}  // namespace gearopt
