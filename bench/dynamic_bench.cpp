// Dynamic evaluator cost: one steady-state solution (the dynamic optimiser's unit of work) and a
// whole speed survey on all cores.
#include <benchmark/benchmark.h>

#include "models/continuation.hpp"
#include "models/dynamic_analysis.hpp"
#include "models/helical_dynamics.hpp"
#include "tests/models/cases.hpp"

namespace gearopt {
namespace {

void BM_DynamicSteadyStateTest1At6000rpm(benchmark::State& state) {
  const GearSystem s = testing::loadCase("TEST-1.IN");
  const DynamicWorkspace w = buildDynamicWorkspace(s, s.torque);
  int periods = 0;
  for (auto _ : state) {
    const DynamicResult r = solveDynamic(w.drive, w.mesh, 6000.0);
    periods = r.periodsToSteadyState;
    benchmark::DoNotOptimize(r.dynamicFactor);
  }
  state.counters["periods"] = periods;
  state.SetLabel("one core, shooting");
}
BENCHMARK(BM_DynamicSteadyStateTest1At6000rpm)->Unit(benchmark::kMillisecond);

void BM_DynamicSurveyTest3(benchmark::State& state) {
  const GearSystem s = testing::loadCase("TEST-3.IN");
  const DynamicWorkspace w = buildDynamicWorkspace(s, s.torque);
  std::vector<double> rpms;
  for (int i = 0; i <= 200; ++i) rpms.push_back(3000.0 + 25.0 * i);
  for (auto _ : state) {
    const std::vector<DynamicResult> r = sweepDynamic(w.drive, w.mesh, rpms);
    benchmark::DoNotOptimize(r.back().dynamicFactor);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(rpms.size()));
  state.SetLabel("201 speeds, 3000-8000 rpm, all cores");
}
BENCHMARK(BM_DynamicSurveyTest3)->Unit(benchmark::kMillisecond)->UseRealTime();

// The helical face in the dynamic model (models/helical_dynamics.hpp): HELICAL-1 (4-DOF drive) as N
// slices, one steady state at 0.8 of the gear-pair mode (shooting from the static state, as the
// first speed of a survey). The cost per pair per step against the spur's above: the integrator
// loops over every slice's pairs at every force evaluation.
void BM_HelicalDynamicSteadyState(benchmark::State& state) {
  const GearSystem s = testing::loadCase("HELICAL-1.yaml");
  const int slices = static_cast<int>(state.range(0));
  const HelicalFace face = buildHelicalFace(s, slices);
  const HelicalFaceDesign design = helicalFaceDesign(s, face, resolveModelProfile(face, s.torque));
  const SlicedDynamicWorkspace w = buildHelicalDynamicWorkspace(s, face, design, s.torque);
  const double rpm = rpmAtFrequencyRatio(w.drive, 0.8);
  int periods = 0, steps = 0;
  for (auto _ : state) {
    const HelicalDynamicResult r = solveHelicalDynamic(face, w, rpm);
    periods = r.dynamic.periodsToSteadyState;
    steps = r.dynamic.stepsPerPeriod;
    benchmark::DoNotOptimize(r.peakDynamicLineLoad);
  }
  state.counters["pairs"] = w.mesh.pairs;
  state.counters["periods"] = periods;
  state.counters["steps"] = steps;
  // CPU time per pair per integrator step (4 force evaluations), periods integrated counted.
  state.counters["ns_per_pair_step"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * periods * steps * w.mesh.pairs * 1e-9,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel("HELICAL-1, one core, 0.8 of the gear-pair mode");
}
BENCHMARK(BM_HelicalDynamicSteadyState)->Arg(12)->Arg(48)->Arg(96)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace gearopt
