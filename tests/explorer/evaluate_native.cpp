// The explorer's evaluations natively: the calls tests/explorer/evaluate.js makes of the
// WebAssembly module, made of the same session code built by g++ (src/explorer/session.hpp,
// summary.hpp), printing the same JSON. tests/python/test_explorer.py compares the two builds for
// the slice models, which `gearopt static` does not solve yet; and a model file (a design the page
// downloaded) goes in through the model reader instead of a document.
//
//   gearopt_explorer_native REQUEST.json
//
// REQUEST as evaluate.js's, with "model": a model file path instead of "document" if wanted.
// Exit 1 with the message on standard error when a call fails.
#include <algorithm>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "src/explorer/session.hpp"
#include "src/explorer/summary.hpp"
#include "src/io/model_document.hpp"
#include "src/io/model_loader.hpp"
#include "src/io/units.hpp"

namespace {

using Json = nlohmann::ordered_json;
using namespace gearopt;

Json readJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  return Json::parse(in);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: gearopt_explorer_native REQUEST.json\n";
    return 2;
  }
  try {
    const Json request = readJson(argv[1]);
    GearSystem model = request.contains("model")
                           ? io::loadModel(request["model"].get<std::string>()).system
                           : io::readModelDocument(readJson(request["document"].get<std::string>()), "model document");
    explorer::Session session(std::move(model));
    const UnitSystem units = session.model().units;
    Json out;
    out["cases"] = Json::array();
    for (const Json& c : request["cases"]) {
      for (int g = 0; g < 2; ++g) {
        const Json r = c.contains("relief") && c["relief"].is_array() ? c["relief"][g] : Json();
        if (r.is_array()) {
          session.setModification(g, explorer::reliefSpec(units, g, r[0].get<std::string>(), r[1].get<std::string>(),
                                                          r[2].get<double>(), r[3].get<double>(),
                                                          r.size() > 4 ? r[4].get<double>() : 0.0,
                                                          r.size() > 5 ? r[5].get<double>() : 0.0));
        } else {
          session.setModification(g, session.model().modification[static_cast<std::size_t>(g)]);
        }
      }
      if (c.contains("face") && c["face"].is_object()) {
        FaceSpec face = session.design().face;
        for (const auto& [key, value] : c["face"].items()) explorer::setFaceKey(face, units, key, value.get<double>());
        session.setFace(face);
      }
      if (c.contains("torque") && c["torque"].is_number()) {
        session.setTorque(c["torque"].get<double>() * io::siFactor(io::Quantity::Torque, units));
      }
      Json result = explorer::staticSummaryJson(session);
      for (const std::string& name : explorer::staticArrayNames(session.kind())) {
        result[name] = explorer::staticArray(session, name);
      }
      if (c.contains("harris") && c["harris"].is_array()) {
        std::vector<double> torques;
        for (const Json& t : c["harris"]) torques.push_back(t.get<double>() * io::siFactor(io::Quantity::Torque, units));
        result["harris_ste_ptp_m"] = session.harris(torques);
      }
      if (c.contains("survey") && c["survey"].is_array()) {
        const std::vector<double> rpms = c["survey"].get<std::vector<double>>();
        const std::size_t piece = c.contains("survey_piece") ? c["survey_piece"].get<std::size_t>() : rpms.size();
        std::vector<DynamicResult> results;
        for (std::size_t from = 0; from < rpms.size(); from += piece) {
          const std::vector<double> part(rpms.begin() + static_cast<std::ptrdiff_t>(from),
                                         rpms.begin() + static_cast<std::ptrdiff_t>(std::min(rpms.size(), from + piece)));
          for (DynamicResult& r : session.survey(part, from)) results.push_back(std::move(r));
        }
        result["survey"] = explorer::surveyJson(results);
      }
      out["cases"].push_back(result);
    }
    std::cout << out.dump() << '\n';
    return 0;
  } catch (const ModelError& e) {
    std::cerr << explorer::modelErrorText(e, UnitSystem::SI) << '\n';
  } catch (const std::exception& e) {
    std::cerr << e.what() << '\n';
  }
  return 1;
}
