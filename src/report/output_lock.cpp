#include "src/report/output_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <random>
#include <thread>

#include <nlohmann/json.hpp>

#include "src/io/numbers.hpp"
#include "src/io/signals.hpp"
#include "src/report/output_files.hpp"

namespace gearopt::report {

namespace {

namespace fs = std::filesystem;

std::string hostName() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0 || name[0] == '\0') return "unknown";
  return name;
}

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&now, &tm);
  char text[32] = {};
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

// Host names go into file names: keep letters, digits, '-' and '.'.
std::string fileSafe(const std::string& text) {
  std::string safe;
  for (const char c : text) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '.';
    safe += ok ? c : '_';
  }
  return safe.substr(0, 32);
}

// The current text of the lock file: who holds it.
std::string holderText(int fd) {
  std::string text(512, '\0');
  const ssize_t n = ::pread(fd, text.data(), text.size(), 0);
  text.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
  if (const auto owner = parseOwner(text)) return describe(*owner);
  return "a run that has not yet said who it is";
}

bool sameFile(int fd, const fs::path& path) {
  struct stat opened {};
  struct stat named {};
  if (::fstat(fd, &opened) != 0 || ::stat(path.c_str(), &named) != 0) return false;
  return opened.st_dev == named.st_dev && opened.st_ino == named.st_ino;
}

}  // namespace

RunOwner currentRun(std::string command) {
  RunOwner owner;
  owner.pid = static_cast<long>(::getpid());
  owner.host = hostName();
  owner.started = utcNow();
  owner.command = std::move(command);
  std::random_device random;
  char suffix[16] = {};
  std::snprintf(suffix, sizeof suffix, "%08x", static_cast<unsigned>(random()));
  std::string stamp = owner.started;
  std::erase(stamp, '-');
  std::erase(stamp, ':');
  owner.runId = stamp + "-" + fileSafe(owner.host) + "-" + std::to_string(owner.pid) + "-" + suffix;
  return owner;
}

std::string ownerText(const RunOwner& owner) {
  const nlohmann::ordered_json j = {{"run_id", owner.runId},   {"pid", owner.pid},         {"host", owner.host},
                                    {"started", owner.started}, {"command", owner.command}};
  return j.dump() + "\n";
}

std::optional<RunOwner> parseOwner(std::string_view text) {
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (!j.is_object() || !j.contains("run_id") || !j["run_id"].is_string()) return std::nullopt;
  RunOwner owner;
  owner.runId = j["run_id"].get<std::string>();
  if (j.contains("pid") && j["pid"].is_number_integer()) owner.pid = j["pid"].get<long>();
  if (j.contains("host") && j["host"].is_string()) owner.host = j["host"].get<std::string>();
  if (j.contains("started") && j["started"].is_string()) owner.started = j["started"].get<std::string>();
  if (j.contains("command") && j["command"].is_string()) owner.command = j["command"].get<std::string>();
  return owner;
}

std::string describe(const RunOwner& owner) {
  std::string text = "run " + owner.runId + " (";
  if (!owner.command.empty()) text += "gearopt " + owner.command + ", ";
  text += "pid " + std::to_string(owner.pid) + " on host " + owner.host;
  if (!owner.started.empty()) text += ", started " + owner.started;
  return text + ")";
}

FileLock::FileLock(fs::path lockFile, const RunOwner& me, double waitSeconds, const std::string& place)
    : path_(std::move(lockFile)) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(waitSeconds > 0 ? waitSeconds : 0.0));
  for (;;) {
    const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0666);
    if (fd < 0) throw OutputError(place + ": cannot create the lock file " + path_.string() + ": " + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      // The holder before us may have removed the file we opened: then lock the new one.
      if (sameFile(fd, path_)) {
        fd_ = fd;
        break;
      }
      ::close(fd);
      continue;
    }
    const int error = errno;
    if (error != EWOULDBLOCK && error != EINTR) {
      ::close(fd);
      throw OutputError(place + ": cannot lock " + path_.string() + ": " + std::strerror(error));
    }
    const std::string holder = holderText(fd);
    ::close(fd);
    if (waitSeconds == 0.0 || (waitSeconds > 0 && Clock::now() >= deadline)) {
      throw OutputError(place + ": another gearopt run is writing there: " + holder +
                        (waitSeconds == 0.0 ? "; let it finish, or give --wait-lock SECONDS to wait for it"
                                            : "; still running after --wait-lock " + io::formatNumber(waitSeconds) + " s"));
    }
    signals::throwIfReceived("while waiting for the lock of another run");
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  const std::string text = ownerText(me);
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size())) {
    const int error = errno;
    ::unlink(path_.c_str());
    ::close(fd_);
    throw WriteError(path_.string() + ": cannot write the lock file: " + std::strerror(error));
  }
}

FileLock::~FileLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());
  ::close(fd_);
}

}  // namespace gearopt::report
