// DynamicResult as bytes, for the results one MPI rank computed and the others use (the
// distributed sweep): every field, so that a result read back is the result written.
#pragma once

#include <string>

#include "models/dynamic_analysis.hpp"
#include "src/parallel/batch.hpp"

namespace gearopt::parallel {

void pack(Writer& w, const DynamicResult& r);
DynamicResult unpackDynamicResult(Reader& in);

}  // namespace gearopt::parallel
