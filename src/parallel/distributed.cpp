#include "src/parallel/distributed.hpp"

#include <algorithm>
#include <stdexcept>

#include "models/errors.hpp"
#include "src/parallel/batch.hpp"
#include "src/parallel/dynamic_pack.hpp"

namespace gearopt::parallel {

namespace {

// The speeds in chunks on the ranks; `firstWarm(i)` the warm start of chunk-first speed i.
// Returns the completed prefix (as surveyChunks does).
std::vector<DynamicResult> chunks(const DriveTrain& drive, const DynamicMesh& mesh, const std::vector<double>& rpms,
                                  const FirstWarm& firstWarm,
                                  unsigned threads, const std::function<void(int, int)>& progress,
                                  const std::atomic<bool>* stop) {
  const std::size_t count = rpms.size();
  const std::size_t n = (count + kSurveyChunk - 1) / kSurveyChunk;
  BatchOptions options;
  options.threads = threads;  // each rank's chunks on its threads (sweep --threads, GEAROPT_THREADS)
  options.progress = progress;
  options.stop = stop;
  options.everyRank = true;
  const auto results = runBatch(
      n,
      [&](std::size_t c) {
        const std::size_t first = c * kSurveyChunk, last = std::min(count, first + kSurveyChunk);
        DynamicOptions o;
        o.warm = firstWarm(first);
        const std::vector<double> part(rpms.begin() + static_cast<std::ptrdiff_t>(first),
                                       rpms.begin() + static_cast<std::ptrdiff_t>(last));
        const std::vector<DynamicResult> solved = sweepDynamic(drive, mesh, part, o, 1, {}, stop);
        Writer w;
        w.integer(static_cast<long long>(solved.size()));
        for (const DynamicResult& r : solved) pack(w, r);
        return w.take();
      },
      options);
  std::vector<DynamicResult> out;
  for (std::size_t c = 0; c < n; ++c) {
    if (!results[c]) break;
    Reader in(*results[c]);
    const auto solved = static_cast<std::size_t>(in.integer());
    for (std::size_t k = 0; k < solved; ++k) out.push_back(unpackDynamicResult(in));
    if (solved < std::min<std::size_t>(kSurveyChunk, count - c * kSurveyChunk)) break;
  }
  return out;
}

}  // namespace

std::vector<DynamicResult> distributedSweep(const DriveTrain& drive, const DynamicMesh& mesh,
                                            const std::vector<double>& rpms, bool refine, unsigned threads,
                                            const std::function<void(int, int)>& progress,
                                            const std::atomic<bool>* stop) {
  const auto survey = [&](const std::vector<double>& speeds, const FirstWarm& first) {
    return chunks(drive, mesh, speeds, first, threads, progress, stop);
  };
  if (!refine) return survey(rpms, [](std::size_t) -> const WarmStart* { return nullptr; });
  // A stop seen by any rank ends the sweep on every rank.
  return refineSurvey(drive, rpms, survey, [&] { return anyRankStopped(stop && stop->load()); });
}

std::vector<DynamicResult> distributedBatch(const DriveTrain& drive, const DynamicMesh& mesh,
                                            const std::vector<double>& rpms, const std::vector<const WarmStart*>& warm,
                                            unsigned threads, const std::atomic<bool>* localStop,
                                            std::atomic<bool>* collectiveStop) {
  BatchOptions options;
  options.threads = threads;
  options.everyRank = true;  // no stop inside a batch: an objective needs all its speeds
  const auto results = runBatch(
      rpms.size(),
      [&](std::size_t i) {
        DynamicOptions o;
        o.warm = i < warm.size() ? warm[i] : nullptr;
        o.spectra = false;  // as solveDynamicBatch: objectives read the peaks only
        Writer w;
        pack(w, solveDynamic(drive, mesh, rpms[i], o));
        return w.take();
      },
      options);
  std::vector<DynamicResult> out;
  for (const auto& bytes : results) {
    Reader in(*bytes);
    out.push_back(unpackDynamicResult(in));
  }
  if (collectiveStop && anyRankStopped(localStop && localStop->load())) collectiveStop->store(true);
  return out;
}

std::vector<std::string> distributedItems(std::size_t count, const optim::ItemWork& work, unsigned threads,
                                          const std::atomic<bool>* localStop, std::atomic<bool>* collectiveStop) {
  BatchOptions options;
  options.threads = threads;
  options.everyRank = true;  // no stop inside a batch: an objective needs all its items
  options.classify = [](const std::exception_ptr& failure) {
    try {
      std::rethrow_exception(failure);
    } catch (const NumericalFailure&) {
      return FailureKind::Numerical;
    } catch (...) {
      return FailureKind::Bug;
    }
  };
  std::vector<std::optional<std::string>> results;
  try {
    results = runBatch(count, work, options);
  } catch (const BatchFailure& failure) {
    if (failure.kind() == FailureKind::Numerical) throw NumericalFailure(failure.what());
    throw std::runtime_error(failure.what());
  }
  std::vector<std::string> out;
  out.reserve(results.size());
  for (auto& bytes : results) out.push_back(std::move(*bytes));
  if (collectiveStop && anyRankStopped(localStop && localStop->load())) collectiveStop->store(true);
  return out;
}

DistributedObjectives::DistributedObjectives(const std::atomic<bool>* localStop)
    : local_(localStop), active_(ranks().size > 1) {}

optim::Runners DistributedObjectives::runners(unsigned threads) {
  optim::Runners r(threads);
  if (!active_) return r;
  r.dynamicBatch = [this, threads](const DriveTrain& d, const DynamicMesh& m, const std::vector<double>& rpms,
                                   const std::vector<const WarmStart*>& warm) {
    return distributedBatch(d, m, rpms, warm, threads, local_, &collective_);
  };
  r.items = [this, threads](std::size_t count, const optim::ItemWork& work) {
    return distributedItems(count, work, threads, local_, &collective_);
  };
  return r;
}

bool DistributedObjectives::anyStopped() const {
  const bool mine = local_ != nullptr && local_->load();
  return active_ ? anyRankStopped(mine) || collective_.load() : mine;
}

}  // namespace gearopt::parallel
