#include "src/io/text.hpp"

#include <algorithm>
#include <cstdio>

namespace gearopt::io {

std::size_t displayWidth(std::string_view text) {
  // Count the bytes that start a UTF-8 sequence.
  return static_cast<std::size_t>(
      std::count_if(text.begin(), text.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

std::string padRight(std::string_view text, std::size_t width) {
  const std::size_t length = displayWidth(text);
  std::string result(text);
  result.append(length < width ? width - length : 1, ' ');
  return result;
}

std::string padLeft(std::string_view text, std::size_t width) {
  const std::size_t length = displayWidth(text);
  std::string result(length < width ? width - length : 0, ' ');
  result.append(text);
  return result;
}

std::string percent(double share, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, 100.0 * share);
  return buffer;
}

std::string significant(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

std::string withUnit(double value, std::string_view unit, int digits) {
  std::string text = significant(value, digits);
  if (!unit.empty()) text.append(" ").append(unit);
  return text;
}

std::string summaryRow(std::string_view label, const std::string& a, const std::string& b, std::size_t labelWidth,
                       std::size_t valueWidth) {
  std::string line("  ");
  line += padRight(label, labelWidth);
  line += b.empty() ? a : padRight(a, valueWidth);
  line += b;
  while (!line.empty() && line.back() == ' ') line.pop_back();
  return line + "\n";
}

std::string valueList(const std::vector<double>& values, std::string_view unit, int digits, double scale) {
  std::string text;
  for (const double v : values) text.append(text.empty() ? "" : ", ").append(significant(v * scale, digits));
  if (text.empty()) return "none";
  if (!unit.empty()) text.append(" ").append(unit);
  return text;
}

}  // namespace gearopt::io
