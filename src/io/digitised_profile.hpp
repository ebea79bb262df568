// The DANST-PC user-digitised profile file (.MOD; manual, "USER-DIGITIZED PROFILE"): a scale
// factor line, 2 to 121 lines of roll angle (deg) and deviation, a line with a negative roll
// angle ending the pinion's data, then the same for the gear.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "src/io/model_tree.hpp"

namespace gearopt::io {

// STEM.MOD or STEM.mod (any case of the extension) beside the model file, if it exists.
std::optional<std::filesystem::path> findDigitisedProfile(const std::filesystem::path& model);

// Reads both profiles of a .MOD file. For each gear g with apply[g], sets
// modification.<gear>.scale and modification.<gear>.points (replacing any inline points), each
// point with its .MOD line as origin. Structural problems (missing scale, points with one value,
// more than 121 points, missing end marker) are added to tree.problems; the values themselves
// are checked by the validator like inline points.
void readDigitisedProfile(std::string_view text, const std::string& fileName, std::array<bool, 2> apply,
                          ModelTree& tree);

}  // namespace gearopt::io
