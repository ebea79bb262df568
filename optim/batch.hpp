// The one batch runner for independent evaluations (STYLE.md, "Batches, ranks and bindings"):
// samples × load cases × speeds of a robust objective, the candidates of a population. It takes
// a count of work items and a function of (item, worker) and returns when every item is done;
// results go into slots the caller indexes by item, so they come back in item order and depend
// on the item alone, never on which thread computed it (any thread count gives the same bytes).
// Across MPI ranks, the caller hands in an item distributor instead (optim/runners.hpp).
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

namespace gearopt::optim {

// Worker threads for `items` items with `threads` requested (0 = defaultThreadCount(), the
// command line's --threads or GEAROPT_THREADS, else the hardware's): never more than the items.
unsigned batchWorkers(std::size_t items, unsigned threads = 0);

// Calls work(item, worker) for every item in [0, items), worker in [0, batchWorkers(items,
// threads)), each item exactly once. Items are taken in order; an exception thrown by `work`
// stops further items from starting and is rethrown once all have finished (that of the lowest
// failing item, so the same for any thread count).
// Item failures that must not stop the batch belong in the item's result (a status), not in
// an exception.
void runBatch(std::size_t items, const std::function<void(std::size_t item, unsigned worker)>& work,
              unsigned threads = 0);

// The typed form: one workspace per worker (scratch buffers reused across that worker's items),
// results in item order.
template <typename Result, typename Workspace, typename Fn>
std::vector<Result> mapBatch(std::size_t items, Fn&& fn, unsigned threads = 0) {
  std::vector<Result> results(items);
  std::vector<Workspace> workspaces(batchWorkers(items, threads));
  runBatch(
      items, [&](std::size_t item, unsigned worker) { results[item] = fn(item, workspaces[worker]); }, threads);
  return results;
}

}  // namespace gearopt::optim
