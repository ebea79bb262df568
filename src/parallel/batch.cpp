#include "src/parallel/batch.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <thread>
#include <time.h>

#include "models/dynamic_analysis.hpp"

#ifdef GEAROPT_MPI
#include <mpi.h>
#endif

namespace gearopt::parallel {

namespace {

Ranks gRanks;
std::vector<double> gCpuSeconds;

double processCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
#ifdef GEAROPT_MPI
bool gMpiStarted = false;
#endif

// The launchers' variables: Open MPI's mpirun, PMI (MPICH, Slurm's srun --mpi=pmi2), PMIx.
constexpr const char* kSizeVariables[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"};

FailureKind classifyDefault(const std::exception_ptr&) { return FailureKind::Bug; }

std::string whatOf(const std::exception_ptr& failure) {
  try {
    std::rethrow_exception(failure);
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "an unknown exception";
  }
}

#ifdef GEAROPT_MPI
// Rank 0's results to every rank, in place.
void shareResults(std::vector<std::optional<std::string>>& results) {
  std::string bytes;
  if (gRanks.root()) {
    Writer w;
    for (const auto& item : results) {
      w.integer(item ? 1 : 0);
      if (item) w.text(*item);
    }
    bytes = w.take();
  }
  long long length = static_cast<long long>(bytes.size());
  MPI_Bcast(&length, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  bytes.resize(static_cast<std::size_t>(length));
  MPI_Bcast(bytes.data(), static_cast<int>(length), MPI_CHAR, 0, MPI_COMM_WORLD);
  if (gRanks.root()) return;
  Reader in(bytes);
  for (auto& item : results) {
    item.reset();
    if (in.integer() != 0) item = in.text();
  }
}
#endif

}  // namespace

LauncherInfo launcherInfo() {
  for (const char* name : kSizeVariables) {
    if (const char* v = std::getenv(name); v && *v) {
      return {std::max(1, std::atoi(v)), std::string(name) + "=" + v};
    }
  }
  if (const char* v = std::getenv("PMIX_RANK"); v && *v) return {1, std::string("PMIX_RANK=") + v};
  return {};
}

std::optional<std::string> launcherProblem(bool withMpi, const LauncherInfo& launcher) {
  if (withMpi || launcher.size <= 1) return std::nullopt;
  return launcher.variable + ": started as one of " + std::to_string(launcher.size) +
         " MPI processes, but this gearopt was built without MPI (expected one process, or a build configured with "
         "-DGEAROPT_MPI=ON; docs: building)";
}

bool mpiBuild() {
#ifdef GEAROPT_MPI
  return true;
#else
  return false;
#endif
}

MpiScope::MpiScope() {
#ifdef GEAROPT_MPI
  if (launcherInfo().size == 0 || gMpiStarted) return;
  int provided = 0;
  // Only the main thread talks to MPI; the worker threads compute.
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &gRanks.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &gRanks.size);
  gMpiStarted = true;
#endif
}

MpiScope::~MpiScope() {
#ifdef GEAROPT_MPI
  if (!gMpiStarted) return;
  MPI_Finalize();
  gMpiStarted = false;
  gRanks = {};
#endif
}

Ranks ranks() { return gRanks; }

void Writer::number(double v) { bytes_.append(reinterpret_cast<const char*>(&v), sizeof v); }
void Writer::integer(long long v) { bytes_.append(reinterpret_cast<const char*>(&v), sizeof v); }
void Writer::text(const std::string& s) {
  integer(static_cast<long long>(s.size()));
  bytes_ += s;
}

void Reader::take(void* out, std::size_t n) {
  if (at_ + n > bytes_.size()) throw std::runtime_error("batch result truncated");
  std::memcpy(out, bytes_.data() + at_, n);
  at_ += n;
}
double Reader::number() {
  double v = 0.0;
  take(&v, sizeof v);
  return v;
}
long long Reader::integer() {
  long long v = 0;
  take(&v, sizeof v);
  return v;
}
std::string Reader::text() {
  const auto n = static_cast<std::size_t>(integer());
  if (at_ + n > bytes_.size()) throw std::runtime_error("batch result truncated");
  std::string s = bytes_.substr(at_, n);
  at_ += n;
  return s;
}

std::vector<std::optional<std::string>> runBatch(std::size_t count, const std::function<std::string(std::size_t)>& work,
                                                 const BatchOptions& options) {
  const Ranks r = ranks();
  // Groups are dealt to the ranks in turn, back and forth (0, 1, …, R−1, R−1, …, 1, 0, 0, 1, …):
  // neighbouring groups (a map's x values, a sweep's chunks) cost about the same, and a cost that
  // drifts along the groups (a map's low contact ratios cost 2.4 times the high ones) is shared
  // out too, where plain turns (g mod R) gave rank 0 the costlier of every pair.
  const auto owner = [&](std::size_t i) {
    const std::size_t g = options.group ? options.group(i) : i;
    const auto R = static_cast<std::size_t>(r.size);
    const std::size_t turn = g % R;
    return static_cast<int>((g / R) % 2 == 0 ? turn : R - 1 - turn);
  };
  std::vector<std::size_t> items;  // this rank's, in order
  for (std::size_t i = 0; i < count; ++i) {
    if (owner(i) == r.rank) items.push_back(i);
  }
  const std::size_t mine = items.size();

  // A failure on purpose, to test that a failing rank is reported through rank 0 (docs: testing).
  bool injected = false;
  if (const char* fail = std::getenv("GEAROPT_FAIL_RANK"); fail && *fail && std::atoi(fail) == r.rank) injected = true;

  const double cpuStart = processCpuSeconds();
  std::vector<std::optional<std::string>> local(mine);
  std::mutex mutex;
  std::size_t next = 0;
  int done = 0;
  std::exception_ptr failure;
  const auto worker = [&] {
    for (;;) {
      std::size_t i;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (next >= mine || failure || (options.stop && options.stop->load())) return;
        i = next++;
      }
      try {
        if (injected) throw std::runtime_error("GEAROPT_FAIL_RANK=" + std::to_string(r.rank) + ": a failure injected for testing");
        std::string result = work(items[i]);
        std::lock_guard<std::mutex> lock(mutex);
        local[i] = std::move(result);
        ++done;
        if (options.progress) options.progress(done, static_cast<int>(mine));
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        return;
      }
    }
  };
  unsigned threads = options.threads ? options.threads : defaultThreadCount();
  threads = std::min<unsigned>(threads, static_cast<unsigned>(std::max<std::size_t>(1, mine)));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  double cpu = processCpuSeconds() - cpuStart;
  gCpuSeconds = {cpu};

  // The failure as a number every rank can reduce: 0 none, else 1 + its kind.
  int code = 0;
  std::string message;
  if (failure) {
    code = 1 + static_cast<int>((options.classify ? options.classify : classifyDefault)(failure));
    message = whatOf(failure);
  }
  const auto kindOf = [](int c) { return static_cast<FailureKind>(c - 1); };

  if (r.size == 1) {
    if (failure) throw BatchFailure(kindOf(code), message);
    return local;  // items == 0 … count − 1
  }
#ifdef GEAROPT_MPI
  gCpuSeconds.assign(static_cast<std::size_t>(r.size), 0.0);
  MPI_Gather(&cpu, 1, MPI_DOUBLE, gCpuSeconds.data(), 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  if (!r.root()) gCpuSeconds = {cpu};
  Writer w;
  w.integer(code);
  w.text(message);
  for (const auto& item : local) {
    w.integer(item ? 1 : 0);
    if (item) w.text(*item);
  }
  const std::string bytes = w.take();
  const int length = static_cast<int>(bytes.size());
  std::vector<int> lengths(r.root() ? static_cast<std::size_t>(r.size) : 0);
  MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<int> offsets(lengths.size(), 0);
  std::string all;
  if (r.root()) {
    long long total = 0;
    for (std::size_t k = 0; k < lengths.size(); ++k) {
      offsets[k] = static_cast<int>(total);
      total += lengths[k];
    }
    all.resize(static_cast<std::size_t>(total));
  }
  MPI_Gatherv(bytes.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
  // Every rank learns whether any failed, so that all of them end the same way.
  int anyFailure = code, worst = 0;
  MPI_Allreduce(&anyFailure, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (!r.root()) {
    if (worst != 0) throw BatchFailure(kindOf(code ? code : worst), message);
    if (!options.everyRank) return {};
    std::vector<std::optional<std::string>> results(count);
    shareResults(results);
    return results;
  }
  std::vector<std::optional<std::string>> results(count);
  int failedCode = 0;
  std::string failedMessage;
  for (int k = 0; k < r.size; ++k) {
    const std::string part = all.substr(static_cast<std::size_t>(offsets[static_cast<std::size_t>(k)]),
                                        static_cast<std::size_t>(lengths[static_cast<std::size_t>(k)]));
    Reader in(part);
    const int c = static_cast<int>(in.integer());
    const std::string m = in.text();
    if (c != 0 && failedCode == 0) {
      failedCode = c;
      failedMessage = k == 0 ? m : "rank " + std::to_string(k) + ": " + m;
    }
    for (std::size_t i = 0; i < count; ++i) {
      if (owner(i) == k && in.integer() != 0) results[i] = in.text();
    }
  }
  if (failedCode != 0) throw BatchFailure(kindOf(failedCode), failedMessage);
  if (options.everyRank) shareResults(results);
  return results;
#else
  return local;
#endif
}

std::vector<double> lastBatchCpuSeconds() { return gCpuSeconds; }

int shareExitCode(int code) {
#ifdef GEAROPT_MPI
  if (ranks().size > 1) MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
  return code;
}

bool anyRankStopped(bool stopped) {
#ifdef GEAROPT_MPI
  if (ranks().size > 1) {
    int mine = stopped ? 1 : 0, any = 0;
    MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return any != 0;
  }
#endif
  return stopped;
}

}  // namespace gearopt::parallel
