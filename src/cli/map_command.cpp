// `gearopt map STUDY`: a design-space map (the study's `map:` section, src/analysis/map.hpp) on
// every core, and across MPI ranks in an MPI build.
#include <filesystem>
#include <memory>

#include <CLI/CLI.hpp>

#include "src/analysis/map.hpp"
#include "src/cli/commands.hpp"
#include "src/cli/progress.hpp"
#include "src/report/map_report.hpp"

namespace gearopt::cli {

namespace {

struct MapOptions {
  std::string study;                 // STUDY
  Delivery delivery;
  std::optional<std::string> plots;  // --plots all|none|LIST of map_contour, map_surface, map_curves
  std::optional<unsigned> threads;   // --threads N (per rank)
};

}  // namespace

Command mapCommand(CLI::App& app) {
  auto o = std::make_shared<MapOptions>();
  CLI::App* command = app.add_subcommand(
      "map", "Design-space map from a study's map: section: outputs (dynamic load factor, PTP STE, ...) over any model "
             "key against the speed, the torque or another key; map.csv, JSON, contour, surface and curve charts "
             "(all cores; MPI ranks in an MPI build)");
  command->add_option("STUDY", o->study, "Study file (YAML) with a map: section")->required()->type_name("FILE");
  addDelivery(command, o->delivery,
              {"Also write the JSON document (SI units) to PATH; '-' = standard output, the summary then goes to "
               "standard error",
               "Output folder (default results/<study-name>/map/)", "Print neither progress nor the summary"});
  command->add_option("--plots", o->plots,
                      "Charts to draw (PNG and SVG, one of each per output): all (default), none, or a comma-separated "
                      "list of map_contour, map_surface, map_curves")
      ->type_name("all|none|LIST");
  command->add_option("--threads", o->threads,
                      "Threads per process (default: the CPUs this process may run on, or GEAROPT_THREADS); results do "
                      "not depend on it")
      ->check(strictNumber())
      ->check(CLI::Range(1u, 1024u))
      ->type_name("N");
  return {command, [o](Face& face) {
            analysis::Destination destination = o->delivery.destination();
            const study::Study s = study::loadStudy(o->study);
            const analysis::MapRequest request{s, o->threads.value_or(face.threads), report::mapChartSelection(o->plots)};
            if (destination.folder.empty()) destination.folder = std::filesystem::path("results") / s.name / "map";
            int failed = 0;
            const auto transaction =
                beginOutputs(face, o->delivery, {"map", destination.folder, {}, studyInputs(s), "map.json", false}, failed);
            if (failed != 0) return failed;
            const InterruptScope interrupt;
            ProgressLine line(face.err, face.ranks.root() && progressWanted(o->delivery.quiet));
            const study::MapResult result = analysis::runMap(request, progressOf(line, face), interrupt.flag());
            line.clear();
            return deliver(face, o->delivery, transaction.get(), analysis::mapOutputs(request, result, destination),
                           &interrupt);
          },
          true};
}

}  // namespace gearopt::cli
