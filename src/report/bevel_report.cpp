#include "src/report/bevel_report.hpp"

#include <algorithm>

namespace gearopt::report {

nlohmann::ordered_json bevelSlicesJson(const BevelMesh& mesh, const BevelStaticResult& result) {
  auto slices = nlohmann::ordered_json::array();
  for (std::size_t j = 0; j < mesh.geometry.slices.size(); ++j) {
    const TredgoldSlice& t = mesh.geometry.slices[j];
    const MeshGeometry& g = mesh.mesh.slices[j]->geometry;
    const SliceStaticResult& x = result.sliced.slices[j];
    const auto [lo, hi] = std::minmax_element(x.ste.begin(), x.ste.end());
    slices.push_back({{"cone_distance_m", t.coneDistance},
                      {"virtual_teeth", t.pinionVirtualTeeth},
                      {"gear_virtual_teeth", t.gearVirtualTeeth},
                      {"equivalent_teeth", g.pinion.teeth},
                      {"gear_equivalent_teeth", g.gear.teeth},
                      {"module_m", t.module},
                      {"face_width_m", t.faceWidth},
                      {"tip_diameter_m", 2.0 * g.pinion.outsideRadius},
                      {"root_diameter_m", 2.0 * g.pinion.rootRadius},
                      {"gear_tip_diameter_m", 2.0 * g.gear.outsideRadius},
                      {"gear_root_diameter_m", 2.0 * g.gear.rootRadius},
                      {"mean_mesh_stiffness_N_per_m", x.meanMeshStiffness},
                      {"load_share", x.meanLoadShare},
                      {"ste_ptp_m", x.ste.empty() ? 0.0 : *hi - *lo},
                      {"max_line_load_N_per_m", *std::max_element(x.lineLoad.begin(), x.lineLoad.end())}});
  }
  return slices;
}

}  // namespace gearopt::report
