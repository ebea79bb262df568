// Child processes for the tests, never waited for without a limit (no test may hang CI):
// - Child: the built gearopt with its standard streams redirected and a hard time limit; a child
//   that overruns is killed (SIGKILL) and the test fails within seconds of its limit.
// - ChildProcess: a program the signal tests interrupt, started with GEAROPT_STARTED_FILE in its
//   environment, so that the test sends its signal once the marker file exists (gearopt creates
//   it at the computation's first progress, its handlers installed) instead of after a fixed
//   sleep; every wait has a deadline, after which the child (and its process group) is killed.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tests/src/test_support.hpp"

namespace gearopt::testing {

struct ChildOptions {
  // Standard output: a file (relative to the working folder), "" for a closed descriptor.
  std::string out = ".child-stdout";
  std::string err = ".child-stderr";
  std::string in = "/dev/null";
  std::chrono::milliseconds limit{120000};  // generous for a loaded machine or the sanitizers
  std::vector<std::pair<std::string, std::string>> env;  // set in the child
};

struct ChildResult {
  int exitCode = -1;   // -1 if it ended by a signal
  int signal = 0;      // the signal that ended it
  bool overran = false;
  double seconds = 0.0;
  std::string out, err;
};

class Child {
 public:
  Child(const std::vector<std::string>& args, const std::filesystem::path& cwd, ChildOptions options = {})
      : cwd_(cwd), options_(std::move(options)), start_(std::chrono::steady_clock::now()) {
    pid_ = fork();
    if (pid_ == 0) {
      if (chdir(cwd.c_str()) != 0) _exit(127);
      const auto redirect = [](const std::string& path, int fd, int flags) {
        if (path.empty()) {
          close(fd);
          return;
        }
        const int opened = open(path.c_str(), flags, 0644);
        if (opened < 0) _exit(127);
        dup2(opened, fd);
        if (opened != fd) close(opened);
      };
      for (const auto& [name, value] : options_.env) setenv(name.c_str(), value.c_str(), 1);
      redirect(options_.in, STDIN_FILENO, O_RDONLY);
      redirect(options_.out, STDOUT_FILENO, O_WRONLY | O_CREAT | O_TRUNC);
      redirect(options_.err, STDERR_FILENO, O_WRONLY | O_CREAT | O_TRUNC);
      std::vector<std::string> copy = args;
      std::string binary = GEAROPT_BINARY;
      std::vector<char*> argv{binary.data()};
      for (auto& a : copy) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(binary.c_str(), argv.data());
      _exit(127);
    }
  }
  ~Child() {
    if (pid_ > 0 && !reaped_) {
      kill(pid_, SIGKILL);
      int status = 0;
      waitpid(pid_, &status, 0);
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  pid_t pid() const { return pid_; }
  // Whether the child has installed its SIGINT and SIGTERM handlers (/proc/PID/status SigCgt): from
  // then on a signal is the program's to handle, not the default action's.
  bool handlesSignals() const {
    std::ifstream status("/proc/" + std::to_string(pid_) + "/status");
    for (std::string line; std::getline(status, line);) {
      if (line.rfind("SigCgt:", 0) != 0) continue;
      const unsigned long long mask = std::stoull(line.substr(7), nullptr, 16);
      const auto bit = [](int sig) { return 1ull << (sig - 1); };
      return (mask & bit(SIGINT)) && (mask & bit(SIGTERM));
    }
    return false;
  }
  void signal(int sig) const { kill(pid_, sig); }
  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  // Whether it has ended (without waiting).
  bool ended() {
    if (reaped_) return true;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      record(status);
      return true;
    }
    return false;
  }
  // Waits for the end, at most the limit (then SIGKILL and a test failure).
  ChildResult wait() {
    const auto deadline = start_ + options_.limit;
    while (!ended()) {
      if (std::chrono::steady_clock::now() > deadline) {
        kill(pid_, SIGKILL);
        int status = 0;
        waitpid(pid_, &status, 0);
        record(status);
        result_.overran = true;
        ADD_FAILURE() << "gearopt ran past its limit of " << options_.limit.count() << " ms and was killed";
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (!options_.out.empty() && options_.out[0] != '/') {
      result_.out = readFile(cwd_ / options_.out);
      std::filesystem::remove(cwd_ / options_.out);
    }
    if (!options_.err.empty() && options_.err[0] != '/') {
      result_.err = readFile(cwd_ / options_.err);
      std::filesystem::remove(cwd_ / options_.err);
    }
    return result_;
  }

 private:
  void record(int status) {
    reaped_ = true;
    result_.seconds = elapsed();
    if (WIFEXITED(status)) result_.exitCode = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) result_.signal = WTERMSIG(status);
  }

  std::filesystem::path cwd_;
  ChildOptions options_;
  std::chrono::steady_clock::time_point start_;
  pid_t pid_ = -1;
  bool reaped_ = false;
  ChildResult result_;
};

inline ChildResult runChild(const std::vector<std::string>& args, const std::filesystem::path& cwd,
                            ChildOptions options = {}) {
  Child child(args, cwd, std::move(options));
  return child.wait();
}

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
