// Ctrl-C (SIGINT) and cluster schedulers' SIGTERM during long runs: the command line's view of
// the process-wide handlers of src/io/signals (installed first thing in main). The first signal
// sets a flag that the computation polls, so it stops cleanly and the command writes what was
// completed, marked interrupted, and exits with 130 (SIGINT) or 143 (SIGTERM) (docs/contract.md).
// A second signal ends the process at once with the same code (not while files are published).
#pragma once

#include <atomic>

#include "src/io/signals.hpp"

namespace gearopt::cli {

inline constexpr int kInterrupted = signals::kInterruptedCode;  // 128 + SIGINT
inline constexpr int kTerminated = signals::kTerminatedCode;    // 128 + SIGTERM

class InterruptScope {
 public:
  InterruptScope();  // installs the handlers if main has not; a signal that came before counts
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

  const std::atomic<bool>* flag() const;
  bool interrupted() const;
  // 130 after SIGINT, 143 after SIGTERM (0 when no signal came).
  int exitCode() const;
  // "interrupted (SIGINT)" or "terminated (SIGTERM)".
  const char* what() const;
};

}  // namespace gearopt::cli
