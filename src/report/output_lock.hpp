// The lock a run holds on each place it writes (docs/contract.md "Outputs land whole"): an
// advisory flock(2) on a lock file, which the kernel keeps per open file, so it holds between
// processes of one host whatever their PID namespaces (containers sharing a volume), and on NFS.
// The holder writes who it is into the file, for the message a second run prints.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace gearopt::report {

// Who a run is: written into its lock file and its staging folder, and read back by the next run
// (the message of a run that finds the lock held; the line of one that removes a dead run's files).
struct RunOwner {
  std::string runId;    // "20250101T120000Z-host-1234-9f3ac2d1"
  long pid = 0;
  std::string host;
  std::string started;  // UTC, ISO 8601
  std::string command;  // "sweep"
};

RunOwner currentRun(std::string command);  // a fresh run id for this process
std::string ownerText(const RunOwner& owner);  // one line of JSON
std::optional<RunOwner> parseOwner(std::string_view text);
// "run R (pid P on host H, started T)"
std::string describe(const RunOwner& owner);

class FileLock {
 public:
  // Takes the lock of `lockFile` (created if missing; its folder must exist), waiting up to
  // `waitSeconds` (0: not at all; negative: as long as it takes) and giving up at a signal
  // (signals::Stopped). A lock held by another run throws OutputError naming `place`, the holder
  // and --wait-lock.
  FileLock(std::filesystem::path lockFile, const RunOwner& me, double waitSeconds, const std::string& place);
  // Removes the lock file, then releases the lock: a run waiting on the removed file sees it is
  // gone and takes the new one (so a failed run leaves no lock file behind).
  ~FileLock();
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

}  // namespace gearopt::report
