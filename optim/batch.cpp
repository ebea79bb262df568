#include "optim/batch.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>

#include "models/dynamic_analysis.hpp"

namespace gearopt::optim {

unsigned batchWorkers(std::size_t items, unsigned threads) {
  if (threads == 0) threads = defaultThreadCount();
  return static_cast<unsigned>(std::clamp<std::size_t>(items, 1, std::max(1u, threads)));
}

void runBatch(std::size_t items, const std::function<void(std::size_t, unsigned)>& work, unsigned threads) {
  if (items == 0) return;
  const unsigned workers = batchWorkers(items, threads);
  if (workers == 1) {
    for (std::size_t i = 0; i < items; ++i) work(i, 0);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::exception_ptr failure;
  std::size_t failedItem = items;
  auto worker = [&](unsigned index) {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= items) return;
      try {
        work(i, index);
      } catch (...) {
        // Every item below this one was taken before it and runs to its end, so keeping the
        // lowest failing item makes the exception the same for any thread count.
        std::lock_guard<std::mutex> lock(mutex);
        if (i < failedItem) failedItem = i, failure = std::current_exception();
        next = items;  // no new items; those under way finish
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  for (unsigned t = 1; t < workers; ++t) pool.emplace_back(worker, t);
  worker(0);
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace gearopt::optim
