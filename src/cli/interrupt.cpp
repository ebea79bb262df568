#include "src/cli/interrupt.hpp"

namespace gearopt::cli {

InterruptScope::InterruptScope() { signals::install(); }

const std::atomic<bool>* InterruptScope::flag() const { return signals::stopFlag(); }

bool InterruptScope::interrupted() const { return signals::received(); }

int InterruptScope::exitCode() const { return signals::exitCode(); }

const char* InterruptScope::what() const { return signals::what(); }

}  // namespace gearopt::cli
