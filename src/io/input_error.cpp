#include "src/io/input_error.hpp"

#include <utility>

namespace gearopt {

InputError::InputError(std::vector<std::string> messages) : messages_(std::move(messages)) {
  for (const auto& message : messages_) {
    if (!joined_.empty()) joined_ += '\n';
    joined_ += message;
  }
}

InputError::InputError(std::string message) : InputError(std::vector<std::string>{std::move(message)}) {}

}  // namespace gearopt
