// Aligned plain-text columns for the human summaries. Widths count characters, not UTF-8 bytes,
// so units such as "lb·in" line up.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace gearopt::io {

std::size_t displayWidth(std::string_view text);

// `text` followed by blanks up to `width` characters (at least one blank).
std::string padRight(std::string_view text, std::size_t width);

// Blanks up to `width` characters, then `text`.
std::string padLeft(std::string_view text, std::size_t width);

// printf's %.*g: `digits` significant digits.
std::string significant(double value, int digits = 6);

// A share as a percentage with `decimals` decimals and no exponent: 1.0 → "100.0", 0.0004 → "0.0".
std::string percent(double share, int decimals = 1);

// "value unit" (just the value when `unit` is empty), `digits` significant digits.
std::string withUnit(double value, std::string_view unit, int digits = 6);

// A summary row "  label  a  b": label and a padded to their widths, no trailing blanks.
std::string summaryRow(std::string_view label, const std::string& a, const std::string& b, std::size_t labelWidth,
                       std::size_t valueWidth);

// The rows of one summary, its columns at the same widths.
struct SummaryColumns {
  std::size_t labelWidth = 0;
  std::size_t valueWidth = 0;
  std::string row(std::string_view label, const std::string& a, const std::string& b = {}) const {
    return summaryRow(label, a, b, labelWidth, valueWidth);
  }
};

// "a, b, c unit": each value × scale to `digits` significant digits; "none" when there are none.
std::string valueList(const std::vector<double>& values, std::string_view unit, int digits = 6, double scale = 1.0);

}  // namespace gearopt::io
