// The batch runner of `gearopt map`, the MPI sweep and the objectives' batches across ranks: a list of independent work items, each
// turned into a result (bytes) by `work(i)`, run on the threads of this process and, in an MPI
// build launched by mpirun or srun, across the ranks. The assignment is deterministic, no
// messages while computing: the groups of items (group: the item itself, or e.g. a map's x value,
// so that one x's workspace is built on one rank) are dealt to the ranks back and forth
// (0, 1, …, R−1, R−1, …, 0, 0, 1, …), so item i's rank depends on i alone; inside a rank the threads
// take its items in order. Rank 0 gathers every result at the end. A result depends only on its
// item, so any thread or rank count gives the same bytes.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace gearopt::parallel {

// Where this process stands: rank and rank count (1 without MPI or outside a launcher).
struct Ranks {
  int rank = 0;
  int size = 1;
  bool root() const { return rank == 0; }
};

// Set up MPI for the duration of a command when this is an MPI build started by a launcher
// (mpirun, srun: OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK in the environment); otherwise
// nothing. One per process (the command line's run()).
class MpiScope {
 public:
  MpiScope();
  ~MpiScope();
  MpiScope(const MpiScope&) = delete;
  MpiScope& operator=(const MpiScope&) = delete;
};

Ranks ranks();
bool mpiBuild();

// The rank count a launcher announced in the environment (0: not launched by one), and the
// variable that said so.
struct LauncherInfo {
  int size = 0;
  std::string variable;  // "OMPI_COMM_WORLD_SIZE=2"
};
LauncherInfo launcherInfo();

// Several processes of a build without MPI would each compute and write the whole study: the
// message for that case (nothing when the build has MPI or the launcher started one process).
std::optional<std::string> launcherProblem(bool mpiBuild, const LauncherInfo& launcher);

// What a failing work item's exception stands for (the caller's classifier says), so that every
// rank ends the same way whichever rank it failed on.
enum class FailureKind { Bug, Input, Numerical };

// A work item threw: on the rank that ran it, or on another (reported through rank 0).
class BatchFailure : public std::runtime_error {
 public:
  BatchFailure(FailureKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  FailureKind kind() const { return kind_; }

 private:
  FailureKind kind_;
};

struct BatchOptions {
  unsigned threads = 0;  // per rank; 0 = defaultThreadCount()
  // Called on each rank after each of its items (serialised): its own items done and its count.
  std::function<void(int done, int total)> progress;
  // When it becomes true no further item is started (items under way finish).
  const std::atomic<bool>* stop = nullptr;
  // Items of one group go to one rank; groups are dealt to the ranks back and forth (default:
  // each item its own group).
  std::function<std::size_t(std::size_t)> group;
  // Every rank gets every result (rank 0 sends them on), e.g. to plan the next batch.
  bool everyRank = false;
  // What a failing item's exception stands for (default: a bug).
  std::function<FailureKind(const std::exception_ptr&)> classify;
};

// Runs the batch. Returns, on rank 0 (on every rank with everyRank), every item's result in item
// order (nullopt: not started after a stop); on the other ranks an empty vector. If an item throws, no further item is
// started on that rank, and every rank throws BatchFailure with the first failing rank's message
// ("rank 1: …" when it is not rank 0) and its kind, after the gather.
std::vector<std::optional<std::string>> runBatch(std::size_t count, const std::function<std::string(std::size_t)>& work,
                                                 const BatchOptions& options = {});

// CPU seconds each rank spent computing its items in the last runBatch (before the gather: no
// waiting counted), on rank 0; this process's alone elsewhere. For run.rank_cpu_seconds.
std::vector<double> lastBatchCpuSeconds();

// The exit code every rank returns: rank 0's, sent to the others (a no-op without MPI).
int shareExitCode(int code);

// Whether any rank saw a stop request (a signal): after the batch, so that every rank marks its
// result the same way.
bool anyRankStopped(bool stopped);

// Little-endian-free byte packing of the results (the same machine type on every rank).
class Writer {
 public:
  void number(double v);
  void integer(long long v);
  void text(const std::string& s);
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

class Reader {
 public:
  explicit Reader(const std::string& bytes) : bytes_(bytes) {}
  double number();
  long long integer();
  std::string text();

 private:
  void take(void* out, std::size_t n);
  const std::string& bytes_;
  std::size_t at_ = 0;
};

}  // namespace gearopt::parallel
