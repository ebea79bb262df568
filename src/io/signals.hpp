// SIGINT (Ctrl-C) and SIGTERM (what schedulers send) for the whole process (docs/contract.md
// "Exit codes"): installed first thing in main, before anything is read, so that no phase of a
// run is left to the default action. The first signal only sets a flag that every phase polls
// (the computation between work items, the charts between charts, the lock wait); the run then
// publishes what it completed, marked interrupted, and exits with 130 (SIGINT) or 143 (SIGTERM).
// A second signal ends the process at once with the same code, except while a run publishes its
// files (a few renames): that finishes first (Publishing).
#pragma once

#include <atomic>
#include <stdexcept>

namespace gearopt::signals {

inline constexpr int kInterruptedCode = 130;  // 128 + SIGINT
inline constexpr int kTerminatedCode = 143;   // 128 + SIGTERM

// Installs the handlers of SIGINT and SIGTERM (once; later calls do nothing). They stay for the
// life of the process.
void install();
bool installed();

// Set by the first signal; what a computation polls.
const std::atomic<bool>* stopFlag();
bool received();
// 130 after SIGINT, 143 after SIGTERM, 0 when no signal came.
int exitCode();
// "interrupted (SIGINT)" or "terminated (SIGTERM)".
const char* what();

// While one is alive, a second signal does not end the process; when the last one ends and a
// second signal came meanwhile, the process ends at once with the signal's code.
class Publishing {
 public:
  Publishing();
  ~Publishing();
  Publishing(const Publishing&) = delete;
  Publishing& operator=(const Publishing&) = delete;
};

// A run stopped by a signal before it had anything to write (a lock wait, the inputs' checks):
// the face turns it into exitCode() and its message.
class Stopped : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws Stopped("<what()> <during>; nothing written") if a signal came.
void throwIfReceived(const char* during);

}  // namespace gearopt::signals
