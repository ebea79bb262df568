// Progress on standard error for a person watching a terminal: one status line, redrawn in place
// at most every 200 ms (or at once for a new stage), cleared when done. Never drawn into pipes or
// files, nor with --quiet.
#pragma once

#include <chrono>
#include <iosfwd>
#include <mutex>
#include <string>

#include "src/analysis/analysis.hpp"

namespace gearopt::cli {

class ProgressLine {
 public:
  // enabled: !quiet and standard error is a terminal (progressWanted()).
  ProgressLine(std::ostream& err, bool enabled) : err_(err), enabled_(enabled) {}
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  ~ProgressLine() { clear(); }

  bool enabled() const { return enabled_; }
  // A computation's progress: "stage [#####.....] done/total unit" when the total is known, else
  // "stage: done unit, best" (or the stage alone).
  void show(const analysis::Progress& progress);
  void show(const std::string& text, bool force = false);
  void clear();

  // "label [#####.....] done/total unit", a 40-character bar.
  static std::string bar(const std::string& label, int done, int total, const std::string& unit);

 private:
  std::ostream& err_;
  bool enabled_;
  std::mutex mutex_;
  bool shown_ = false;
  std::size_t width_ = 0;
  std::chrono::steady_clock::time_point last_{};
};

// !quiet and standard error is a terminal.
bool progressWanted(bool quiet);

}  // namespace gearopt::cli
