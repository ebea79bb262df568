// The failures GearOpt reports, defined once for every layer (docs/contract.md exit codes): bad
// input (2), a result the physics could not deliver (3) and a file that could not be written (2).
// The readers, the physics' callers, the searches, the computation layer and every face throw
// and catch these same types; the C++ package names them api::Error, api::InputError, … Anything
// else thrown is a bug. (ModelError, models/gear_system.hpp, is the physics' own: the layers above
// turn it into an InputError that points at the model file.)
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace gearopt {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline std::string joinedLines(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& line : lines) text += (text.empty() ? "" : "\n") + line;
  return text;
}

// Every problem found in one input (model file, .MOD profile, study, --set options, arguments),
// each already formatted as `FILE:LINE: FIELD = VALUE: what is wrong (expected …)`; what() joins
// them by newlines.
class InputError : public Error {
 public:
  // At most this many messages are kept, then one line saying how many more there were (a file of
  // thousands of unknown keys: the first problems say what is wrong).
  static constexpr std::size_t kMaxMessages = 100;

  explicit InputError(std::vector<std::string> messages) : InputError(capped(std::move(messages)), Capped{}) {}
  explicit InputError(const std::string& message) : InputError(std::vector<std::string>{message}) {}
  const std::vector<std::string>& messages() const { return messages_; }

 private:
  struct Capped {};
  InputError(std::vector<std::string> messages, Capped)
      : Error(joinedLines(messages)), messages_(std::move(messages)) {}
  static std::vector<std::string> capped(std::vector<std::string> messages) {
    if (messages.size() > kMaxMessages) {
      const std::size_t more = messages.size() - kMaxMessages;
      messages.resize(kMaxMessages);
      messages.push_back("(and " + std::to_string(more) + " more problems; the first " + std::to_string(kMaxMessages) +
                         " are shown)");
    }
    return messages;
  }

  std::vector<std::string> messages_;
};

// A result the physics could not deliver: a solution that did not converge, NaN or infinity. A
// search stops and reports it; the command line exits with 3.
class NumericalFailure : public Error {
 public:
  using Error::Error;
};

// A file or folder could not be written (the user chose the place).
class OutputError : public Error {
 public:
  using Error::Error;
};

}  // namespace gearopt
