#include "src/analysis/arguments.hpp"

#include <cmath>

#include "models/errors.hpp"
#include "src/io/model_messages.hpp"
#include "src/io/model_tree.hpp"
#include "src/io/numbers.hpp"
#include "src/io/units.hpp"
#include "src/study/fitted_spread.hpp"

namespace gearopt::analysis {

ArgumentNames ArgumentNames::functions() {
  ArgumentNames names;
  names.rpm = "rpm";
  names.torque = "torque";
  names.torques = "torques";
  names.from = "from_rpm";
  names.to = "to_rpm";
  names.step = "step";
  names.strict = "strict";
  names.samples = "samples";
  names.lossScale = "loss_scale";
  names.direction = "direction";
  names.ratio = "ratio";
  names.points = "points";
  names.periods = "periods";
  return names;
}

std::string fieldOf(const std::string& name) { return name.substr(name.find_first_not_of('-')); }

double positiveArgument(const std::string& name, const std::string& field, double value, std::string_view unit) {
  if (!(std::isfinite(value) && value > 0.0)) {
    const std::string text = io::formatNumber(value);
    throw InputError(name + " " + text + ": " +
                     io::problemText(field, text, "out of range", "a number > 0 " + std::string(unit)));
  }
  return value;
}

double torqueArgument(const std::string& name, double value, UnitSystem units) {
  positiveArgument(name, "torque", value, io::unitLabel(io::Quantity::Torque, units));
  return value * io::siFactor(io::Quantity::Torque, units);
}

void checkTorqueArgument(const std::string& name, double value, double torque, const io::LoadedModel& model,
                         const MeshTables& tables, double share) {
  if (model.system.allowImplausible) return;
  try {
    checkLoadPlausible(tables, torque, "operating.torque", share);
  } catch (const ModelError& error) {
    const UnitSystem units = model.system.units;
    std::string expected;
    if (!error.remedies().empty()) {
      const Remedy& r = error.remedies().front();
      expected = io::formatInUnits(r.expected, r.values, units);
    }
    const std::string text = io::formatNumber(value);
    throw InputError(name + " " + text + ": " +
                     io::problemText("torque", text + " " + std::string(io::unitLabel(io::Quantity::Torque, units)),
                                     io::formatInUnits(error.message(), error.values(), units), expected));
  }
}

std::string torqueText(double torque, UnitSystem units) {
  return "at " + io::formatNumber(torque / io::siFactor(io::Quantity::Torque, units)) + " " +
         std::string(io::unitLabel(io::Quantity::Torque, units));
}

int checkSamples(int samples, const GearSystem& system, const std::string& name) {
  if (samples < 1 || samples > 100000) {
    throw InputError(name + " " + std::to_string(samples) + ": " +
                     io::problemText("samples", std::to_string(samples), "out of range", "an integer from 1 to 100000"));
  }
  if (!study::hasFittedCovariance(system)) {
    throw InputError(name + " " + std::to_string(samples) + ": " +
                     io::problemText("samples", std::to_string(samples),
                                     "the model has no fitted modification with a covariance to sample",
                                     "a model written by gearopt fit-profile --write-model"));
  }
  return samples;
}

void checkSliceTorque(const std::string& name, double value, double torque, const io::LoadedModel& model,
                      const BevelMesh& mesh) {
  const std::vector<double> shares = bevelTorqueShares(mesh, model.system.torque);
  const std::size_t j = tightestSlice(mesh.mesh.slices, shares, torque);
  checkTorqueArgument(name, value, torque, model, *mesh.mesh.slices[j], shares[j]);
}

void checkSliceTorque(const std::string& name, double value, double torque, const io::LoadedModel& model,
                      const HelicalFace& face) {
  checkTorqueArgument(name, value, torque, model, *face.mesh.slices.front(), 1.0 / static_cast<double>(face.layout.size()));
}

}  // namespace gearopt::analysis
