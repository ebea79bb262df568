// When a computed result may not be reported (CONTRACT.md exit code 3): the solver did not
// converge, or a number in it is NaN or infinite.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "models/static_analysis.hpp"

namespace gearopt::cli {

// What is wrong with a static result ("the static solution did not converge (61 iterations)",
// "ste[12] is not finite (nan)"), or nothing if it can be reported.
std::optional<std::string> staticResultProblem(const StaticResult& result);

// The first non-finite value of `values`, named `what[index]`.
std::optional<std::string> nonFinite(const std::vector<double>& values, const std::string& what);

}  // namespace gearopt::cli
