// A program run as a child by the signal tests, never waited for without a limit: started with
// GEAROPT_STARTED_FILE in its environment, so that the test sends its signal once the marker file
// exists (gearopt creates it at the computation's first progress, its handlers installed) instead
// of after a fixed sleep; every wait has a deadline, after which the child (and its process group)
// is killed and the test fails at once.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace gearopt::testing {

class ChildProcess {
 public:
  // Runs argv[0] (a path) with its arguments in `cwd`, standard output and error to stdout.txt
  // and stderr.txt there, in a process group of its own, GEAROPT_STARTED_FILE=`started`.
  ChildProcess(const std::vector<std::string>& argv, const std::filesystem::path& cwd,
               const std::filesystem::path& started) {
    pid_ = fork();
    if (pid_ == 0) {
      setpgid(0, 0);
      if (chdir(cwd.c_str()) != 0) _exit(127);
      if (!freopen("stdout.txt", "w", stdout) || !freopen("stderr.txt", "w", stderr)) _exit(127);
      setenv("GEAROPT_STARTED_FILE", started.c_str(), 1);
      std::vector<std::string> copy = argv;
      std::vector<char*> args;
      for (auto& a : copy) args.push_back(a.data());
      args.push_back(nullptr);
      execv(args[0], args.data());
      _exit(127);
    }
    setpgid(pid_, pid_);
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() {
    if (!reaped_) {
      kill(-pid_, SIGKILL);
      kill(pid_, SIGKILL);
      int status = 0;
      waitpid(pid_, &status, 0);
    }
  }

  pid_t pid() const { return pid_; }

  // Whether every one of `files` exists within `limit`; false as soon as the child has ended.
  bool waitForFiles(const std::vector<std::filesystem::path>& files, std::chrono::milliseconds limit) {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    for (;;) {
      bool all = true;
      for (const auto& f : files) all = all && std::filesystem::exists(f);
      if (all) return true;
      int status = 0;
      if (!reaped_ && waitpid(pid_, &status, WNOHANG) == pid_) {
        reaped_ = true;
        status_ = status;
        return false;
      }
      if (reaped_ || std::chrono::steady_clock::now() > deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  void signal(int sig) const { kill(pid_, sig); }

  // The child's exit code within `limit` (-1 when a signal ended it); nullopt when it did not
  // end in time, the child then killed.
  std::optional<int> wait(std::chrono::milliseconds limit) {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    while (!reaped_) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        reaped_ = true;
        status_ = status;
        break;
      }
      if (std::chrono::steady_clock::now() > deadline) {
        kill(-pid_, SIGKILL);
        kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
        reaped_ = true;
        return std::nullopt;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
  }

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
  int status_ = 0;
};

// How long a test waits for a child's marker and for its end after the signal: far beyond what a
// loaded machine or the sanitizer build needs (seconds), far below a hung run.
inline constexpr std::chrono::seconds kStartLimit{120};
inline constexpr std::chrono::seconds kEndLimit{120};

}  // namespace gearopt::testing
