#include "src/cli/interrupt.hpp"

#include <unistd.h>

namespace gearopt::cli {

namespace {

std::atomic<bool> gInterrupted{false};
std::atomic<int> gSignal{0};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free flag");

int codeOf(int signal) { return signal == SIGTERM ? kTerminated : kInterrupted; }

extern "C" void onSignal(int signal) {
  if (gInterrupted.load()) _exit(codeOf(gSignal.load()));  // a second signal: stop now
  gSignal = signal;  // before the flag, so whoever sees the flag sees which signal
  gInterrupted = true;
}

}  // namespace

InterruptScope::InterruptScope() {
  gInterrupted = false;
  gSignal = 0;
  struct sigaction action {};
  action.sa_handler = onSignal;
  // Neither signal interrupts the handler of the other: the first that comes names the code.
  sigemptyset(&action.sa_mask);
  sigaddset(&action.sa_mask, SIGINT);
  sigaddset(&action.sa_mask, SIGTERM);
  action.sa_flags = 0;
  sigaction(SIGINT, &action, &previousInt_);
  sigaction(SIGTERM, &action, &previousTerm_);
}

InterruptScope::~InterruptScope() {
  sigaction(SIGINT, &previousInt_, nullptr);
  sigaction(SIGTERM, &previousTerm_, nullptr);
}

const std::atomic<bool>* InterruptScope::flag() const { return &gInterrupted; }

bool InterruptScope::interrupted() const { return gInterrupted.load(); }

int InterruptScope::exitCode() const { return gInterrupted.load() ? codeOf(gSignal.load()) : 0; }

const char* InterruptScope::what() const {
  return gSignal.load() == SIGTERM ? "terminated (SIGTERM)" : "interrupted (SIGINT)";
}

}  // namespace gearopt::cli
