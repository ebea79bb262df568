#include "src/io/numbers.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <limits>

namespace gearopt::io {

std::string_view trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t\r\n");
  return text.substr(first, last - first + 1);
}

std::optional<double> parseReal(std::string_view text) {
  text = trim(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty() || text.size() > 64) return std::nullopt;
  // Fortran writes double-precision exponents with D; from_chars knows only E.
  std::array<char, 64> buffer{};
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    buffer[i] = (c == 'd' || c == 'D') ? 'e' : c;
  }
  // from_chars would accept "inf"/"nan"; a model value must be an ordinary number.
  const char first = buffer[0] == '-' ? buffer[1] : buffer[0];
  if (first != '.' && (first < '0' || first > '9')) return std::nullopt;
  double value = 0.0;
  const char* end = buffer.data() + text.size();
  const auto [ptr, ec] = std::from_chars(buffer.data(), end, value);
  if (ec != std::errc{} || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<int> parseInteger(std::string_view text) {
  const auto value = parseReal(text);
  if (!value || std::trunc(*value) != *value) return std::nullopt;
  if (std::fabs(*value) > static_cast<double>(std::numeric_limits<int>::max())) return std::nullopt;
  return static_cast<int>(*value);
}

namespace {

bool equalsIgnoreCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto lower = [](char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; };
    if (lower(a[i]) != lower(b[i])) return false;
  }
  return true;
}

std::string shortest(double value, std::chars_format format) {
  std::array<char, 400> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value, format);
  return std::string(buffer.data(), result.ptr);
}

}  // namespace

std::optional<bool> parseBool(std::string_view text) {
  text = trim(text);
  for (const char* word : {"true", "yes", "on", "1"}) {
    if (equalsIgnoreCase(text, word)) return true;
  }
  for (const char* word : {"false", "no", "off", "0"}) {
    if (equalsIgnoreCase(text, word)) return false;
  }
  return std::nullopt;
}

std::string formatReal(double value) {
  const double magnitude = std::fabs(value);
  if (value == 0.0 || (magnitude >= 1e-5 && magnitude < 1e16)) {
    std::string text = shortest(value, std::chars_format::fixed);
    if (text.find('.') == std::string::npos) text += ".0";
    return text;
  }
  std::string text = shortest(value, std::chars_format::scientific);
  const auto e = text.find('e');
  if (text.find('.') == std::string::npos) text.insert(e, ".0");
  return text;
}

std::string formatNumber(double value) { return shortest(value, std::chars_format::general); }

}  // namespace gearopt::io
