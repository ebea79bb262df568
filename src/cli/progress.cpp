#include "src/cli/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <ostream>

namespace gearopt::cli {

bool progressWanted(bool quiet) { return !quiet && ::isatty(STDERR_FILENO) == 1; }

void ProgressLine::show(const analysis::Progress& p) {
  if (!enabled_) return;
  if (p.total > 0) {
    show(bar(p.stage, p.done, p.total, p.unit), p.milestone || p.done == p.total);
  } else if (p.done > 0) {
    show((p.stage.empty() ? "" : p.stage + ": ") + std::to_string(p.done) + " " + p.unit +
             (p.best.empty() ? "" : ", " + p.best),
         p.milestone);
  } else {
    show(p.stage, p.milestone);
  }
}

void ProgressLine::show(const std::string& text, bool force) {
  if (!enabled_) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (!force && shown_ && now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  // Pad over a longer previous line.
  std::string line = "\r  " + text;
  const std::size_t width = text.size() + 2;
  if (width < width_) line += std::string(width_ - width, ' ');
  width_ = std::max(width_, width);
  err_ << line << std::flush;
  shown_ = true;
}

void ProgressLine::clear() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (!shown_) return;
  err_ << "\r" << std::string(width_ + 2, ' ') << "\r" << std::flush;
  shown_ = false;
}

std::string ProgressLine::bar(const std::string& label, int done, int total, const std::string& unit) {
  constexpr int kWidth = 40;
  const int filled = total > 0 ? std::clamp(kWidth * done / total, 0, kWidth) : 0;
  return label + " [" + std::string(static_cast<std::size_t>(filled), '#') +
         std::string(static_cast<std::size_t>(kWidth - filled), '.') + "] " + std::to_string(done) + "/" +
         std::to_string(total) + " " + unit;
}

}  // namespace gearopt::cli
