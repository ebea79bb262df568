// The input problems of a YAML model text, for the reader tests: the messages of the InputError
// that reading and building it throws ("bad.yaml:LINE: ..."), a test failure if it is accepted.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "models/errors.hpp"
#include "src/io/system_builder.hpp"
#include "src/io/yaml_reader.hpp"

namespace gearopt::testing {

inline std::vector<std::string> problemsOf(const std::string& yaml) {
  try {
    io::buildGearSystem(io::parseYamlModel(yaml, "bad.yaml"));
  } catch (const InputError& error) {
    return error.messages();
  }
  ADD_FAILURE() << "the model was accepted";
  return {};
}

}  // namespace gearopt::testing
