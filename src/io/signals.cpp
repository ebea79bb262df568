#include "src/io/signals.hpp"

#include <csignal>
#include <string>

#include <unistd.h>

namespace gearopt::signals {

namespace {

std::atomic<bool> gReceived{false};
std::atomic<int> gSignal{0};
std::atomic<int> gPublishing{0};
std::atomic<bool> gSecond{false};
std::atomic<bool> gInstalled{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs lock-free flags");
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs lock-free flags");

int codeOf(int signal) { return signal == SIGTERM ? kTerminatedCode : kInterruptedCode; }

extern "C" void onSignal(int signal) {
  if (gReceived.load()) {
    if (gPublishing.load() > 0) {
      gSecond = true;  // Publishing's end exits
      return;
    }
    _exit(codeOf(gSignal.load()));
  }
  gSignal = signal;  // before the flag, so whoever sees the flag sees which signal
  gReceived = true;
}

}  // namespace

void install() {
  if (gInstalled.exchange(true)) return;
  struct sigaction action {};
  action.sa_handler = onSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // reads and writes under way carry on; the flag is polled
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool installed() { return gInstalled.load(); }

const std::atomic<bool>* stopFlag() { return &gReceived; }

bool received() { return gReceived.load(); }

int exitCode() { return gReceived.load() ? codeOf(gSignal.load()) : 0; }

const char* what() { return gSignal.load() == SIGTERM ? "terminated (SIGTERM)" : "interrupted (SIGINT)"; }

Publishing::Publishing() { ++gPublishing; }

Publishing::~Publishing() {
  if (--gPublishing == 0 && gSecond.load()) _exit(codeOf(gSignal.load()));
}

void throwIfReceived(const char* during) {
  if (received()) throw Stopped(std::string(what()) + " " + during + "; nothing written");
}

}  // namespace gearopt::signals
