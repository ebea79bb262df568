#include "src/analysis/explore.hpp"

#include <string>

#include "src/explorer/explore.hpp"
#include "src/report/build_info.hpp"

namespace gearopt::analysis {

namespace fs = std::filesystem;

Outputs explore(const ExploreRequest& request, const Destination& destination) {
  const explorer::ExplorePage page = explorer::explorePage(request.input, request.load, request.resultsRoot);
  const fs::path folder = !destination.folder.empty() ? destination.folder
                          : page.study                ? request.resultsRoot / page.name
                                                      : request.resultsRoot / page.name / "explore";
  Outputs out;
  Json& json = out.document;
  json["explore_html"] = absolutePath(folder / "explore.html");
  json["bytes"] = page.html.size();
  json["designs"] = page.designs;
  json["designs_from"] = page.designsFrom.empty() ? Json(nullptr) : Json(page.designsFrom);
  Json run = runHead(destination, request.threads);
  report::addBuildInfo(run);
  run["model_path"] = absolutePath(request.input);
  run["out_dir"] = absolutePath(folder);
  addJsonPath(run, destination);
  json["run"] = run;
  out.summary = "explore.html: " + (folder / "explore.html").string() + " (" +
                std::to_string((page.html.size() + 512) / 1024) + " KiB, opens from disk in any browser)\n";
  if (!page.designs.empty()) {
    out.summary += std::to_string(page.designs.size()) + " designs from " + page.designsFrom + "\n";
  }
  json["interrupted"] = false;
  out.files.push_back({folder / "explore.html", page.html});
  out.folder = folder;
  if (!page.designsFrom.empty()) out.inputs.emplace_back(page.designsFrom);
  return out;
}

}  // namespace gearopt::analysis
