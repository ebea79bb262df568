// `map`: a design-space map (a study's `map:` section) — every (x, y) point on the batch runner
// (threads, MPI ranks), each point flagged rather than fatal (study::MapResult).
//
// Work items: with a speed axis, one x and a chunk of kSurveyChunk consecutive speeds, solved as
// `gearopt sweep --no-refine` solves them (the first from the static state, each other from its
// predecessor's orbit), so a map row equals that sweep with the x's --set values, whatever the
// thread or rank count. With a torque or keys axis, one point: the static solution at the
// point's model and torque, and the steady state at map.rpm when a dynamic output is asked for.
// A sliced model (helical, lead-modified, misaligned, bevel) is solved dynamically on the setup
// `dynamic` and `sweep` build (analysis::dynamicSetup: a bevel pair at the virtual pinions' speed,
// its speeds and torques the bevel pinion's), statically on its slices (docs/map.md "Sliced models").
#pragma once

#include <string>
#include <vector>

#include "src/analysis/analysis.hpp"
#include "src/study/map_outputs.hpp"
#include "src/study/study_config.hpp"

namespace gearopt::analysis {

struct MapRequest {
  const study::Study& study;     // with a map: section (InputError without one)
  unsigned threads = 0;          // per process; 0 = all CPUs
  std::vector<std::string> charts;  // of report::mapChartNames(); checked before the computation
};

// The whole map (on rank 0; other ranks return an empty result after doing their share). Point
// problems are in the points; a failing work item (a bug) throws parallel::BatchFailure.
// `progress` after each of rank 0's items; `stop` ends it, the items not started not computed.
study::MapResult runMap(const MapRequest& request, const ProgressFn& progress = {}, StopFlag stop = nullptr);

// map.csv, map.json and (unless interrupted) the charts in destination.folder (default
// results/<study-name>/map/), the document (with "run") and the summary; a map stopped before its
// first point has nothing to report.
Outputs mapOutputs(const MapRequest& request, const study::MapResult& result, const Destination& destination);

}  // namespace gearopt::analysis
