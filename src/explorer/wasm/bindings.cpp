// The explorer's evaluator as JavaScript sees it (embind): src/explorer/session.hpp behind a small
// class. Compiled only by em++ (scripts/build-explorer.sh), never into the native build.
//
// Every call that can fail returns its message ("" on success) instead of throwing: a C++
// exception reaching JavaScript carries no text. Values in and out of the page are in the model's
// units where the page shows them (slider values, the printed numbers) and SI in the arrays, which
// the page scales with the factors of units(); printed numbers are formatted here, as the command
// line prints them (io::withUnit, the same significant digits).
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/explorer/session.hpp"
#include "models/errors.hpp"
#include "src/explorer/summary.hpp"
#include "src/io/model_document.hpp"
#include "src/io/numbers.hpp"
#include "src/io/units.hpp"
#include "src/io/text.hpp"

namespace gearopt::explorer {

namespace {

using emscripten::val;
using Json = nlohmann::ordered_json;

val floats(const std::vector<double>& values) {
  val array = val::global("Float64Array").new_(values.size());
  array.call<void>("set", val(emscripten::typed_memory_view(values.size(), values.data())));
  return array;
}

std::vector<double> numbers(const val& array) { return emscripten::convertJSArrayToNumberVector<double>(array); }

}  // namespace

class Explorer {
 public:
  // A model document (gearopt convert --json): builds the geometry and the mesh tables, or the
  // slices' of a helical, lead-modified or bevel model.
  std::string load(const std::string& document) {
    return guarded([&] {
      session_ = std::make_unique<Session>(io::readModelDocument(Json::parse(document), "model document"));
    });
  }

  // See src/explorer/summary.hpp.
  std::string units() const { return session_ ? unitsJson(*session_).dump() : "{}"; }
  std::string geometry() const { return session_ ? geometryJson(*session_).dump() : "{}"; }
  std::string kind() const { return session_ ? kindName(session_->kind()) : ""; }

  // Tip relief, and root relief when rootAmount > 0 (root_start_roll_deg, root_amount): reliefSpec.
  std::string setRelief(int gear, const std::string& type, const std::string& startKey, double start, double amount,
                        double rootStart, double rootAmount) {
    return guarded([&] {
      session().setModification(
          gear, reliefSpec(session().model().units, gear, type, startKey, start, amount, rootStart, rootAmount));
    });
  }
  std::string useModelRelief(int gear) {
    return guarded([&] {
      if (gear != 0 && gear != 1) throw InputError("gear " + std::to_string(gear) + ": not 0 (pinion) or 1 (gear)");
      session().setModification(gear, session().model().modification[static_cast<std::size_t>(gear)]);
    });
  }
  // The torque in the model's units (lb·in, N·m).
  std::string setTorque(double torque) {
    return guarded([&] { session().setTorque(torque * io::siFactor(io::Quantity::Torque, session().model().units)); });
  }
  // A lead key of the face (setFaceKey: crowning, end relief, helix slope, mesh.misalignment),
  // in the model's units; the model's lead for the other keys.
  std::string setFaceKey(const std::string& key, double value) {
    return guarded([&] {
      FaceSpec face = session().design().face;
      explorer::setFaceKey(face, session().model().units, key, value);
      session().setFace(face);
    });
  }
  std::string reliefYaml(int gear, const std::string& type, const std::string& startKey, double start,
                         double amount, double rootStart, double rootAmount) {
    try {
      return explorer::reliefYaml(session().model().units, gear, type, startKey, start, amount, rootStart, rootAmount);
    } catch (const std::exception& e) {
      return std::string("# ") + e.what();
    }
  }

  // The static solution of the current design (and of the unmodified gears) at the current torque.
  std::string evaluateStatic() {
    return guarded([&] {
      switch (session().kind()) {
        case MeshKind::Spur: session().evaluateStatic(); session().unmodifiedStatic(); break;
        case MeshKind::Face: session().evaluateFace(); session().unmodifiedFace(); break;
        case MeshKind::Bevel: session().evaluateBevel(); session().unmodifiedBevel(); break;
      }
    });
  }
  // Its numbers, and their text as `gearopt static` prints them (model's summary units).
  std::string staticSummary() { return staticSummaryJson(session()).dump(); }
  // Its arrays by name (staticArrayNames); arrayNames() lists this model's.
  std::string arrayNames() const {
    return session_ ? Json(staticArrayNames(session_->kind())).dump() : "[]";
  }
  val array(const std::string& name) { return floats(staticArray(session(), name)); }
  val rollAngleDeg() { return array("roll_deg"); }
  val ste() { return array("ste_m"); }
  val unmodifiedSte() { return array("unmodified_ste_m"); }
  val pairLoad() { return array("pair_load_N"); }
  val pinionStress() { return array("pinion_fillet_stress_Pa"); }
  val gearStress() { return array("gear_fillet_stress_Pa"); }
  val meshStiffness() { return array("mesh_stiffness_N_per_m"); }

  // PTP STE (m) of the current design at each torque (model's units).
  std::string harris(const val& torques) {
    return guarded([&] {
      const double factor = io::siFactor(io::Quantity::Torque, session().model().units);
      std::vector<double> si = numbers(torques);
      for (double& t : si) t *= factor;
      harris_ = session().harris(si);
    });
  }
  val harrisPtp() const { return floats(harris_); }

  // The steady state at each speed (rpm of the pinion), `offset` the index of the first in the
  // whole survey; see Session::survey.
  std::string survey(const val& rpms, int offset) {
    return guarded([&] {
      if (offset < 0) throw InputError("survey offset " + std::to_string(offset) + ": not >= 0");
      const std::vector<DynamicResult> results = session().survey(numbers(rpms), static_cast<std::size_t>(offset));
      survey_ = surveyJson(results).dump();
    });
  }
  std::string surveyResult() const { return survey_; }

  // printf's %.*g, as the command line prints numbers.
  static std::string significant(double value, int digits) { return io::significant(value, digits); }
  // The shortest text that reads back exactly, as model files are written (io::formatReal).
  static std::string formatReal(double value) { return io::formatReal(value); }

 private:
  template <typename F>
  std::string guarded(F&& work) {
    try {
      work();
      return "";
    } catch (const ModelError& e) {
      return session_ ? modelErrorText(e, session_->model().units) : std::string(e.what());
    } catch (const std::exception& e) {
      return e.what();
    }
  }
  // Every call but load() needs a model.
  Session& session() {
    if (!session_) throw InputError("no model loaded");
    return *session_;
  }

  std::unique_ptr<Session> session_;
  std::vector<double> harris_;
  std::string survey_ = "[]";
};

}  // namespace gearopt::explorer

EMSCRIPTEN_BINDINGS(gearopt_explorer) {
  using gearopt::explorer::Explorer;
  emscripten::class_<Explorer>("Explorer")
      .constructor<>()
      .function("load", &Explorer::load)
      .function("units", &Explorer::units)
      .function("geometry", &Explorer::geometry)
      .function("kind", &Explorer::kind)
      .function("setFaceKey", &Explorer::setFaceKey)
      .function("arrayNames", &Explorer::arrayNames)
      .function("array", &Explorer::array)
      .function("setRelief", &Explorer::setRelief)
      .function("useModelRelief", &Explorer::useModelRelief)
      .function("setTorque", &Explorer::setTorque)
      .function("reliefYaml", &Explorer::reliefYaml)
      .function("evaluateStatic", &Explorer::evaluateStatic)
      .function("staticSummary", &Explorer::staticSummary)
      .function("rollAngleDeg", &Explorer::rollAngleDeg)
      .function("ste", &Explorer::ste)
      .function("unmodifiedSte", &Explorer::unmodifiedSte)
      .function("pairLoad", &Explorer::pairLoad)
      .function("pinionStress", &Explorer::pinionStress)
      .function("gearStress", &Explorer::gearStress)
      .function("meshStiffness", &Explorer::meshStiffness)
      .function("harris", &Explorer::harris)
      .function("harrisPtp", &Explorer::harrisPtp)
      .function("survey", &Explorer::survey)
      .function("surveyResult", &Explorer::surveyResult)
      .class_function("significant", &Explorer::significant)
      .class_function("formatReal", &Explorer::formatReal);
}
