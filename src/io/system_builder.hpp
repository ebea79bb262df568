// Model tree → GearSystem: checks every value, converts the source's units to SI.
#pragma once

#include <string>

#include "models/errors.hpp"
#include "models/gear_system.hpp"
#include "src/io/model_tree.hpp"

namespace gearopt::io {

// Validates the whole tree and builds the SI model. Throws gearopt::InputError holding every
// problem of the model (the readers' and --set's first, then the validator's), ordered by file
// and line, each as `FILE:LINE: FIELD = VALUE: what is wrong (expected …)`.
GearSystem buildGearSystem(const ModelTree& tree);

// The message for a ModelError the physics raised (impossible geometry, contact ratio < 1, …),
// in the same form, pointing at the input that decides the failing quantity: the key itself, or
// for derived fields the inputs behind them (mesh.contact_ratio → both outside diameters).
std::string modelErrorMessage(const ModelTree& tree, const ModelError& error);

// Runs `compute` (physics on the model of `tree`): a ModelError it throws becomes the InputError
// of modelErrorMessage, pointing at the file (docs/contract.md: the model itself is bad input).
template <typename F>
auto withModelErrors(const ModelTree& tree, F&& compute) -> decltype(compute()) {
  try {
    return compute();
  } catch (const ModelError& error) {
    throw InputError(modelErrorMessage(tree, error));
  }
}

}  // namespace gearopt::io
