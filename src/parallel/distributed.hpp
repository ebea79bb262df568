// The work of one computation across MPI ranks. A sweep: the survey's chunks of kSurveyChunk
// speeds (and each batch of speeds refinement adds) are work items of the batch runner, solved
// exactly as sweepDynamic and refinedSweep solve them in one process (the first speed of a chunk
// from the static state, or for added speeds from the orbit of the nearest lower speed already
// solved; the others from their predecessor), so the results are the one-process results, bit
// for bit. Every rank gets every batch's results (refinement plans the next batch from them);
// rank 0 writes. An objective's batches: the runners of optim/runners.hpp, handed to the
// objectives of a search that every rank runs alike.
#pragma once

#include <atomic>
#include <functional>
#include <vector>

#include "models/dynamic_analysis.hpp"
#include "optim/runners.hpp"

namespace gearopt::parallel {

// As refinedSweep (refine) or sweepDynamic (not), `threads` per rank; `progress` counts each rank's
// own chunks of each batch.
std::vector<DynamicResult> distributedSweep(const DriveTrain& drive, const DynamicMesh& mesh,
                                            const std::vector<double>& rpms, bool refine, unsigned threads,
                                            const std::function<void(int done, int total)>& progress,
                                            const std::atomic<bool>* stop);

// solveDynamicBatch's items (an objective's speed band) across the ranks, every result to every
// rank; each item solved as solveDynamicBatch solves it (its own warm start, no spectra). After
// each batch `collectiveStop` becomes true on every rank together if any rank's `localStop` is
// set, so that ranks running the same search stop at the same evaluation.
std::vector<DynamicResult> distributedBatch(const DriveTrain& drive, const DynamicMesh& mesh,
                                            const std::vector<double>& rpms, const std::vector<const WarmStart*>& warm,
                                            unsigned threads, const std::atomic<bool>* localStop,
                                            std::atomic<bool>* collectiveStop);

// A robust objective's items (samples × cases × speeds) across the ranks,
// every result to every rank, with the collective stop as distributedBatch's. An item that throws
// ends the batch on every rank: NumericalFailure with its message when it was one, else
// std::runtime_error ("rank 1: …" when not rank 0's).
std::vector<std::string> distributedItems(std::size_t count, const optim::ItemWork& work, unsigned threads,
                                          const std::atomic<bool>* localStop, std::atomic<bool>* collectiveStop);

// The ranks of one computation: under several ranks every rank runs the same searches, their
// objectives' batches (an objective's speed band, a robust objective's items) going across the
// ranks through runners(); a search whose objective does so takes `stop()`, which turns true on
// every rank together after the batch in which any rank saw `localStop`. With one rank the
// runners are this process's threads and `stop()` is `localStop`.
class DistributedObjectives {
 public:
  explicit DistributedObjectives(const std::atomic<bool>* localStop);
  DistributedObjectives(const DistributedObjectives&) = delete;
  DistributedObjectives& operator=(const DistributedObjectives&) = delete;
  bool active() const { return active_; }
  const std::atomic<bool>* stop() const { return active_ ? &collective_ : local_; }
  // Whether any rank saw its local stop, agreed by all (a collective call under several ranks):
  // for the checks between a computation's stages.
  bool anyStopped() const;
  // Runners for the objectives of searches every rank runs alike, `threads` per rank (0: all
  // CPUs); they refer to this object, which must outlive them.
  optim::Runners runners(unsigned threads);

 private:
  const std::atomic<bool>* local_;
  std::atomic<bool> collective_{false};
  bool active_ = false;
};

}  // namespace gearopt::parallel
