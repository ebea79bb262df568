// Design-space maps (issue 13): configs/studies/TEST-1-contact-ratio-map.yaml, 60 outside
// diameters (contact ratio 1.3 to 2.4) × 131 speeds = 7860 steady states, on the threads of this
// process (GEAROPT_THREADS or the CPUs it may use): target under 60 s on 2 cores. The 1- and
// 2-rank MPI figures need mpirun: scripts/bench-map.sh.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>

#include "src/analysis/map.hpp"
#include "src/study/study_config.hpp"

namespace gearopt {
namespace {

void BM_ContactRatioMapTest1(benchmark::State& state) {
  const study::Study s =
      study::loadStudy(std::string(GEAROPT_SOURCE_DIR) + "/configs/studies/TEST-1-contact-ratio-map.yaml");
  // GEAROPT_THREADS as the command line reads it (0: all the CPUs this process may use).
  const char* threads = std::getenv("GEAROPT_THREADS");
  const analysis::MapRequest request{s, threads ? static_cast<unsigned>(std::atoi(threads)) : 0u, {}};
  study::MapResult r;
  for (auto _ : state) {
    r = analysis::runMap(request);
    benchmark::DoNotOptimize(r.points.data());
  }
  std::size_t settled = 0, computed = 0;
  double highest = 0.0;
  for (const study::MapPoint& p : r.points) {
    if (p.status == study::PointStatus::Ok || p.status == study::PointStatus::Unsettled) ++computed;
    if (p.settled) ++settled;
    if (!p.values.empty() && std::isfinite(p.values.front())) highest = std::max(highest, p.values.front());
  }
  state.counters["points"] = static_cast<double>(r.points.size());
  state.counters["computed"] = static_cast<double>(computed);
  state.counters["settled"] = static_cast<double>(settled);
  state.counters["steady_states_per_s"] = benchmark::Counter(static_cast<double>(computed), benchmark::Counter::kIsRate);
  state.counters["max_dynamic_load_factor"] = highest;
}
BENCHMARK(BM_ContactRatioMapTest1)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace gearopt
