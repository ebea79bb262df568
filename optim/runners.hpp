// Where an objective's independent evaluations run (STYLE.md "Batches, ranks and bindings"): the
// threads of this process, unless the caller hands in runners that spread them wider (an MPI
// command's, src/parallel/distributed.hpp) — as Ceres takes num_threads and pagmo a batch
// evaluator, never through a process-global hook. Whoever runs them, each result depends on its
// item alone, so any thread or rank count gives the same numbers.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "models/dynamic_analysis.hpp"

namespace gearopt::optim {

// The steady states of a dynamic objective's band (solveDynamicBatch's items: each speed from its
// own warm start, no spectra), every result in item order to every caller.
using DynamicBatchRunner = std::function<std::vector<DynamicResult>(
    const DriveTrain&, const DynamicMesh&, const std::vector<double>& rpms, const std::vector<const WarmStart*>& warm)>;

// Items whose results are bytes (a robust objective's samples × cases × speeds): every caller makes
// the same calls in the same order and gets every item's result, in item order.
using ItemWork = std::function<std::string(std::size_t item)>;
using ItemDistributor = std::function<std::vector<std::string>(std::size_t items, const ItemWork& work)>;

struct Runners {
  // A thread count is runners on this process's threads alone: DynamicObjective(…, 2).
  Runners(unsigned threadCount = 0) : threads(threadCount) {}  // NOLINT(google-explicit-constructor)
  unsigned threads;                 // 0 = defaultThreadCount(), the CPUs this process may run on
  DynamicBatchRunner dynamicBatch;  // empty: solveDynamicBatch on `threads`
  ItemDistributor items;            // empty: optim::mapBatch on `threads`
};

}  // namespace gearopt::optim
