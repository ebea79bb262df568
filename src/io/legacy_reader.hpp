// The DANST-PC 50-line input format (manual, "INPUT DATA"), read into a ModelTree in english
// units with the DANST-PC names attached to each value's origin.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "src/io/model_tree.hpp"

namespace gearopt::io {

// True if `text` has the legacy layout: spacer lines starting with "===>", or at least 50 data
// lines and no top-level "units:" line (which only a YAML model has).
bool looksLikeLegacy(std::string_view text);

// Reads the 50-line format. Values separated by blanks and/or commas; text after '!' is a
// comment; a line whose first non-blank character is '!' is skipped; Fortran reals (30.E6, .124,
// 8., 1.5D3) and list-directed repeats (2*0.25); tokens after the needed values are ignored.
// Problems (with physical line numbers) are collected in the tree, never thrown. Imod = 4 sets
// both modification types to "digitised"; the .MOD profile is read separately
// (digitised_profile.hpp).
ModelTree parseLegacyModel(std::string_view text, const std::string& fileName);

// The blank- and comma-separated values of one legacy line (or .MOD line), comment removed and
// repeat counts expanded.
std::vector<std::string> legacyTokens(std::string_view line);

}  // namespace gearopt::io
