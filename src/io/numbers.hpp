// Number syntax shared by the legacy reader, the YAML reader and --set: what a Fortran
// list-directed read or a YAML scalar may hold, and how GearOpt writes numbers back.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace gearopt::io {

// A finite real: `30.E6`, `.124`, `8.`, `+3`, `-2.5e-3`, and the Fortran double-precision
// exponent `1.5D3`. Leading/trailing blanks are ignored; anything else (trailing text, inf, nan,
// hex, overflow) is rejected.
std::optional<double> parseReal(std::string_view text);

// An integer field: any real syntax whose value is integral and fits an int (`28`, `28.`,
// `2.8E1`); `28.5` is rejected.
std::optional<int> parseInteger(std::string_view text);

// true/false, yes/no, on/off (any case) and the legacy codes 1/0.
std::optional<bool> parseBool(std::string_view text);

// Shortest text that reads back to exactly `value`, always with a decimal point or exponent so
// that YAML 1.1 and 1.2 readers both see a float ("30000000.0", "0.007", "1.5e-07").
std::string formatReal(double value);

// Shortest round-trip text for CSV and tables ("3e+07", "0.007").
std::string formatNumber(double value);

std::string_view trim(std::string_view text);

}  // namespace gearopt::io
