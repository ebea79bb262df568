// The nonlinear-dynamics views' unit of work: one step of a bifurcation diagram (continuation from
// the previous step's final state, then the Poincaré section) and one step of an up/down sweep.
#include <benchmark/benchmark.h>

#include "models/continuation.hpp"
#include "models/dynamic_analysis.hpp"
#include "tests/models/cases.hpp"

namespace gearopt {
namespace {

// KB-50-50 (gear-pair model, 340 N·m) at light damping, one step of 0.007 in ω_m/ω_n (300 steps
// over 0.1–2.2, as the published study) just below the primary resonance, where the teeth
// separate: the step starts from the previous step's final state.
void nonlinearStep(benchmark::State& state, int poincarePeriods, double ratio) {
  GearSystem s = testing::loadCase("KB-50-50-gear-pair.yaml");
  s.meshDampingRatio = 0.02;
  const DynamicWorkspace w = buildDynamicWorkspace(s, s.torque);
  const double before = rpmAtFrequencyRatio(w.drive, ratio - 0.007), rpm = rpmAtFrequencyRatio(w.drive, ratio);
  DynamicOptions first;
  first.poincarePeriods = poincarePeriods;
  const DynamicResult previous = solveDynamic(w.drive, w.mesh, before, first);
  DynamicOptions o = first;
  o.continuation = true;
  o.warm = previous.next.valid && previous.next.haveJacobian ? &previous.next : &previous.end;
  int periods = 0;
  std::string response;
  for (auto _ : state) {
    const DynamicResult r = solveDynamic(w.drive, w.mesh, rpm, o);
    periods = r.periodsToSteadyState;
    response = responseName(r.response, r.orbitPeriods);
    benchmark::DoNotOptimize(r.dteRms);
  }
  state.counters["periods"] = periods;
  state.SetLabel("one core, KB-50-50 at ω_m/ω_n " + std::to_string(ratio).substr(0, 5) + ", " + response);
}

void BM_BifurcationStep(benchmark::State& state) { nonlinearStep(state, 64, 0.85); }
BENCHMARK(BM_BifurcationStep)->Unit(benchmark::kMillisecond);

void BM_ContinuationSweepStep(benchmark::State& state) { nonlinearStep(state, 0, 0.85); }
BENCHMARK(BM_ContinuationSweepStep)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace gearopt
