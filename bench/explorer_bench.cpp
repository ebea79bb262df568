// The explorer's evaluations natively (src/explorer/session.hpp), the same calls its WebAssembly
// build makes in the browser: scripts/time-explorer.sh runs these against the module under Node
// (tests/explorer/evaluate.js --repeat) for the WebAssembly-to-native ratio in docs/performance.md.
#include <benchmark/benchmark.h>

#include <vector>

#include "src/explorer/session.hpp"
#include "tests/models/cases.hpp"

namespace gearopt {
namespace {

// A slider move: the pinion's relief amount changes (0.5 to 1.5 times the model's), the design
// is resolved and solved again.
void BM_ExplorerStaticEvaluation(benchmark::State& state) {
  explorer::Session session(testing::loadCase("TEST-1.IN"));
  ModificationSpec spec = session.model().modification[0];
  const double base = spec.amount;
  int i = 0;
  for (auto _ : state) {
    spec.amount = base * (0.5 + 0.001 * (i++ % 1000));
    session.setModification(0, spec);
    benchmark::DoNotOptimize(session.evaluateStatic().stePtp);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ExplorerStaticEvaluation);

// The page's static redraw, its evaluations: the above and a 15-torque Harris map up to twice
// the model's torque.
void BM_ExplorerStaticRedraw(benchmark::State& state) {
  explorer::Session session(testing::loadCase("TEST-1.IN"));
  ModificationSpec spec = session.model().modification[0];
  const double base = spec.amount;
  std::vector<double> torques;
  for (int k = 1; k <= 15; ++k) torques.push_back(2.0 * session.model().torque * k / 15.0);
  int i = 0;
  for (auto _ : state) {
    spec.amount = base * (0.5 + 0.001 * (i++ % 1000));
    session.setModification(0, spec);
    benchmark::DoNotOptimize(session.evaluateStatic().stePtp);
    benchmark::DoNotOptimize(session.harris(torques));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ExplorerStaticRedraw);

// The same on a helical face (HELICAL-1, 48 slices): a slider move of the pinion's tip relief
// (linear from 27°, 12 µm × 0.5 to 1.5), the face's static solution; and with the 15-torque
// Harris map the page draws after it.
void helicalRedraw(benchmark::State& state, bool withHarris) {
  explorer::Session session(testing::loadCase("HELICAL-1.yaml"));
  ModificationSpec spec = explorer::reliefSpec(UnitSystem::Metric, 0, "linear", "start_roll_deg", 27.0, 12.0);
  const double base = spec.amount;
  std::vector<double> torques;
  for (int k = 1; k <= 15; ++k) torques.push_back(2.0 * session.model().torque * k / 15.0);
  session.unmodifiedFace();  // the page's, once: it does not change with the relief
  int i = 0;
  for (auto _ : state) {
    spec.amount = base * (0.5 + 0.001 * (i++ % 1000));
    session.setModification(0, spec);
    benchmark::DoNotOptimize(session.evaluateFace().faceLoadFactor);
    if (withHarris) benchmark::DoNotOptimize(session.harris(torques));
  }
  state.SetItemsProcessed(state.iterations());
}
void BM_ExplorerHelicalStaticEvaluation(benchmark::State& state) { helicalRedraw(state, false); }
void BM_ExplorerHelicalStaticRedraw(benchmark::State& state) { helicalRedraw(state, true); }
BENCHMARK(BM_ExplorerHelicalStaticEvaluation)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ExplorerHelicalStaticRedraw)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace gearopt
